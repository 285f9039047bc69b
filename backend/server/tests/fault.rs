//! The fault suite: 100 trials on one data directory, each starting the real
//! binary, making a few small edits that it records once they are answered,
//! starting a heavy operation (a media upload, a bundle import, a project
//! export or a learning job), and killing the process with SIGKILL at a
//! random moment. After every trial the database passes `PRAGMA
//! integrity_check` and every edit that was answered before the kill is still
//! there. The trial order and the moments come from a fixed seed.

#[path = "common/media.rs"]
mod media;
#[path = "common/port.rs"]
mod port;
use port::free_port;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use taskstudio_storage::Store;

const BIN: &str = env!("CARGO_BIN_EXE_taskstudio");
const TRIALS: usize = 100;

/// xorshift64*: the moments and operations of the trials, reproducibly.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

async fn start(data: &Path) -> (Child, String) {
    let port = free_port();
    let child = Command::new(BIN)
        .args(["serve", "--no-sample", "--job-workers", "1", "--addr"])
        .arg(format!("127.0.0.1:{port}"))
        .arg("--data-dir")
        .arg(data)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let base = format!("http://127.0.0.1:{port}");
    let deadline = Instant::now() + Duration::from_secs(30);
    while !reqwest::get(format!("{base}/healthz"))
        .await
        .is_ok_and(|r| r.status() == 200)
    {
        assert!(Instant::now() < deadline, "the server did not start");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    (child, base)
}

/// The ids of the project's demonstrations, via the API.
async fn demonstrations(http: &reqwest::Client, base: &str, pid: &str) -> Vec<String> {
    let page: serde_json::Value = http
        .get(format!(
            "{base}/api/v1/projects/{pid}/demonstrations?limit=200"
        ))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    page["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["id"].as_str().unwrap().to_string())
        .collect()
}

#[tokio::test]
async fn a_hundred_kills_lose_no_answered_edit() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    let bundle_dir = dir.path().join("bundle");
    taskstudio_datasets::sample::write_bundle(&bundle_dir, None).unwrap();
    let tar = dir.path().join("sample.tar");
    taskstudio_datasets::bundle::pack_tar(&bundle_dir, &tar).unwrap();
    let tar = std::fs::read(&tar).unwrap();
    let http = reqwest::Client::new();

    // The project every trial edits: the sample, imported once.
    let (mut child, base) = start(&data).await;
    let reply = http
        .post(format!("{base}/api/v1/projects/import?format=bundle"))
        .header("content-type", "application/x-tar")
        .body(tar.clone())
        .send()
        .await
        .unwrap();
    let status = reply.status();
    let text = reply.text().await.unwrap();
    assert_eq!(status, 201, "{text}");
    let imported: serde_json::Value = serde_json::from_str(&text).unwrap();
    let pid = imported["project"]["id"].as_str().unwrap().to_string();
    let demos = demonstrations(&http, &base, &pid).await;
    child.kill().unwrap();
    child.wait().unwrap();

    let mut rng = Rng(0x5EED_2026);
    let mut answered: Vec<(String, String)> = Vec::new();
    let mut kinds = [0usize; 4];
    for trial in 0..TRIALS {
        let (mut child, base) = start(&data).await;
        let operation = rng.below(4) as usize;
        kinds[operation] += 1;
        let heavy = {
            let (http, base, pid, tar) = (http.clone(), base.clone(), pid.clone(), tar.clone());
            let demo = demos[rng.below(demos.len() as u64) as usize].clone();
            tokio::spawn(async move {
                let request = match operation {
                    0 => http
                        .put(format!("{base}/api/v1/demonstrations/{demo}/media/audio"))
                        .header("content-type", "audio/wav")
                        .body(media::wav(3 << 19, trial as u32)),
                    1 => http
                        .post(format!("{base}/api/v1/projects/import?format=bundle"))
                        .header("content-type", "application/x-tar")
                        .body(tar),
                    2 => http.get(format!("{base}/api/v1/projects/{pid}/export?format=bundle")),
                    _ => http
                        .post(format!("{base}/api/v1/jobs"))
                        .json(&serde_json::json!({"kind": "learn-aog", "project_id": pid})),
                };
                // Read the whole answer, so the kill can land mid-stream.
                if let Ok(r) = request.send().await {
                    let _ = r.bytes().await;
                }
            })
        };
        // Small edits while the heavy one runs; each answered one must survive.
        let kill_at = Instant::now() + Duration::from_millis(rng.below(400));
        let mut n = 0;
        while Instant::now() < kill_at {
            let demo = &demos[rng.below(demos.len() as u64) as usize];
            let text = format!("trial {trial} edit {n}");
            let r = http
                .post(format!("{base}/api/v1/demonstrations/{demo}/utterances"))
                .json(&serde_json::json!({"start_ms": 0, "end_ms": 100, "text": text}))
                .send()
                .await;
            if let Ok(r) = r
                && r.status() == 201
            {
                let id = r.json::<serde_json::Value>().await.unwrap()["id"]
                    .as_str()
                    .unwrap()
                    .to_string();
                answered.push((id, text));
            }
            n += 1;
        }
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        heavy.abort();

        let store = Store::open(&data, None).await.unwrap();
        store
            .integrity_check()
            .await
            .unwrap_or_else(|e| panic!("trial {trial}: {e}"));
        for (id, text) in &answered {
            let u = store
                .utterance(id)
                .await
                .unwrap_or_else(|e| panic!("trial {trial}: answered edit {id} lost: {e}"));
            assert_eq!(&u.text, text);
        }
        store.close().await;
    }
    assert!(answered.len() > TRIALS, "{} edits answered", answered.len());
    assert!(
        kinds.iter().all(|&k| k >= 10),
        "each operation was tried: {kinds:?}"
    );
    // The server still starts on what the trials left, and answers.
    let (mut child, base) = start(&data).await;
    let projects: serde_json::Value = http
        .get(format!("{base}/api/v1/projects"))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert!(!projects["items"].as_array().unwrap().is_empty());
    child.kill().unwrap();
    child.wait().unwrap();
}
