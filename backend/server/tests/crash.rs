//! `kill -9` of the real binary during an upload, during a bundle import and
//! while a job runs: after a restart the database passes `PRAGMA
//! integrity_check`, nothing of the interrupted work is visible, earlier data
//! is intact, and the interrupted job runs again to its end (a train-rnn job
//! from its last checkpoint, to the weights an uninterrupted run reaches).

#[path = "common/media.rs"]
mod media;
#[path = "common/port.rs"]
mod port;
use port::free_port;

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use taskstudio_storage::Store;

const BIN: &str = env!("CARGO_BIN_EXE_taskstudio");

struct Server {
    child: Child,
    base: String,
}

impl Server {
    async fn start(data: &Path) -> Server {
        Self::start_with(data, None).await
    }

    /// With a failpoint set, stderr is piped so the test can wait for it.
    async fn start_with(data: &Path, failpoint: Option<&str>) -> Server {
        let port = free_port();
        let mut cmd = Command::new(BIN);
        if let Some(f) = failpoint {
            cmd.env("TASKSTUDIO_FAILPOINT", f);
        }
        let child = cmd
            .args([
                "serve",
                "--no-sample",
                "--addr",
                &format!("127.0.0.1:{port}"),
                "--data-dir",
            ])
            .arg(data)
            .stdout(Stdio::null())
            .stderr(if failpoint.is_some() {
                Stdio::piped()
            } else {
                Stdio::null()
            })
            .spawn()
            .unwrap();
        let base = format!("http://127.0.0.1:{port}");
        let deadline = Instant::now() + Duration::from_secs(30);
        loop {
            if let Ok(r) = reqwest::get(format!("{base}/healthz")).await
                && r.status() == 200
            {
                break;
            }
            assert!(Instant::now() < deadline, "the server did not start");
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
        Server { child, base }
    }

    fn kill9(mut self) {
        self.child.kill().unwrap(); // SIGKILL
        self.child.wait().unwrap();
    }

    fn stop(mut self) {
        Command::new("kill")
            .arg(self.child.id().to_string())
            .status()
            .unwrap(); // SIGTERM
        self.child.wait().unwrap();
    }
}

async fn json(r: reqwest::Response) -> serde_json::Value {
    r.json().await.unwrap()
}

/// POSTs `body` to `url` and reads the JSON answer.
async fn post_json(url: String, body: &serde_json::Value) -> serde_json::Value {
    let r = reqwest::Client::new().post(url).json(body).send().await;
    json(r.unwrap()).await
}

async fn check_database(data: &Path) -> Store {
    let store = Store::open(data, None).await.unwrap();
    store.integrity_check().await.unwrap();
    store
}

#[tokio::test]
async fn kill_9_during_an_upload_loses_only_the_upload() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    let http = reqwest::Client::new();
    let server = Server::start(&data).await;
    let project = json(
        http.post(format!("{}/api/v1/projects", server.base))
            .json(&serde_json::json!({"name": "P"}))
            .send()
            .await
            .unwrap(),
    )
    .await;
    let mut demos = Vec::new();
    for name in ["earlier", "interrupted"] {
        let d = http
            .post(format!(
                "{}/api/v1/projects/{}/demonstrations",
                server.base,
                project["id"].as_str().unwrap()
            ))
            .json(&serde_json::json!({"name": name}))
            .send()
            .await
            .unwrap();
        demos.push(json(d).await["id"].as_str().unwrap().to_string());
    }
    let earlier_video = media::webm_with_audio();
    let r = http
        .put(format!(
            "{}/api/v1/demonstrations/{}/media/video",
            server.base, demos[0]
        ))
        .header("content-type", "video/webm")
        .body(earlier_video.clone())
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), 200);

    // Send half of a declared 8 MB body, then kill the server while it waits for the rest.
    let (tx, rx) = tokio::sync::mpsc::channel::<Result<Vec<u8>, std::io::Error>>(4);
    let body = reqwest::Body::wrap_stream(futures_util::stream::unfold(rx, |mut rx| async move {
        rx.recv().await.map(|item| (item, rx))
    }));
    let upload = tokio::spawn(
        http.put(format!(
            "{}/api/v1/demonstrations/{}/media/video",
            server.base, demos[1]
        ))
        .header("content-type", "video/mp4")
        .header("content-length", (8u64 << 20).to_string())
        .body(body)
        .send(),
    );
    for _ in 0..4 {
        tx.send(Ok(vec![1u8; 1 << 20])).await.unwrap();
    }
    let tmp = data.join("blobs/tmp");
    let deadline = Instant::now() + Duration::from_secs(20);
    while std::fs::read_dir(&tmp)
        .unwrap()
        .filter_map(Result::ok)
        .all(|e| e.metadata().unwrap().len() == 0)
    {
        assert!(
            Instant::now() < deadline,
            "the upload never reached the disk"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    server.kill9();
    drop(tx);
    let _ = upload.await;
    assert_eq!(
        std::fs::read_dir(&tmp).unwrap().count(),
        1,
        "the partial file is there until the restart"
    );

    let server = Server::start(&data).await;
    let interrupted = json(
        http.get(format!(
            "{}/api/v1/demonstrations/{}",
            server.base, demos[1]
        ))
        .send()
        .await
        .unwrap(),
    )
    .await;
    assert!(interrupted["video"].is_null(), "{interrupted}");
    let missing = http
        .get(format!(
            "{}/api/v1/demonstrations/{}/media/video",
            server.base, demos[1]
        ))
        .send()
        .await
        .unwrap();
    assert_eq!(missing.status(), 404);
    let kept = http
        .get(format!(
            "{}/api/v1/demonstrations/{}/media/video",
            server.base, demos[0]
        ))
        .send()
        .await
        .unwrap();
    assert_eq!(kept.bytes().await.unwrap().to_vec(), earlier_video);
    server.stop();

    let store = check_database(&data).await;
    assert!(
        store.blobs().partial_files().unwrap().is_empty(),
        "the restart swept the partial upload"
    );
    assert_eq!(store.referenced_blobs().await.unwrap().len(), 1);
}

#[tokio::test]
async fn kill_9_during_an_import_imports_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    let bundle = dir.path().join("bundle");
    let manifest = taskstudio_datasets::sample::write_bundle(&bundle, None).unwrap();
    let demos = manifest.demonstrations.len();
    let import = |failpoint: Option<&str>| {
        let mut cmd = Command::new(BIN);
        cmd.args(["import", "--data-dir"])
            .arg(&data)
            .arg(&bundle)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        if let Some(f) = failpoint {
            cmd.env("TASKSTUDIO_FAILPOINT", f);
        }
        cmd.spawn().unwrap()
    };
    let earlier = import(None).wait_with_output().unwrap();
    assert!(
        earlier.status.success(),
        "{}",
        String::from_utf8_lossy(&earlier.stderr)
    );
    assert!(String::from_utf8_lossy(&earlier.stdout).contains(&format!("{demos} demonstrations")));
    let before = {
        let store = check_database(&data).await;
        let n = store.event_count().await.unwrap();
        store.close().await;
        n
    };

    // Stop the second import after it has written everything but before it commits.
    let mut child = import(Some("import.before_commit"));
    let stderr = child.stderr.take().unwrap();
    let mut lines = BufReader::new(stderr).lines();
    let reached = lines.any(|l| {
        l.map(|l| l.contains("failpoint import.before_commit reached"))
            .unwrap_or(false)
    });
    assert!(reached, "the import never reached its commit");
    child.kill().unwrap();
    child.wait().unwrap();

    let store = check_database(&data).await;
    let projects = store
        .projects(None, &Default::default())
        .await
        .unwrap()
        .items;
    assert_eq!(projects.len(), 1, "only the earlier import is there");
    assert_eq!(projects[0].demonstration_count, demos as i64);
    assert_eq!(store.event_count().await.unwrap(), before);
    let demos = store
        .demonstrations(&projects[0].id, &Default::default(), &Default::default())
        .await
        .unwrap()
        .items;
    let (_, states) = store.stream(&demos[0].id, "states").await.unwrap();
    let first = &manifest.demonstrations[0];
    let expected = std::fs::read_to_string(bundle.join(&first.streams[0].path))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(states.len(), expected);
}

#[tokio::test]
async fn kill_9_while_a_job_runs_loses_no_job() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    let mut server = Server::start_with(&data, Some("job.running")).await;
    let client = reqwest::Client::new();
    let project = post_json(
        format!("{}/api/v1/projects", server.base),
        &serde_json::json!({"name": "jobs"}),
    )
    .await;
    let demo = json(
        client
            .post(format!(
                "{}/api/v1/projects/{}/demonstrations",
                server.base,
                project["id"].as_str().unwrap()
            ))
            .json(&serde_json::json!({"name": "d"}))
            .send()
            .await
            .unwrap(),
    )
    .await;
    let did = demo["id"].as_str().unwrap().to_string();
    // Two seconds of a tone (seed 40: 0.05 rad a sample).
    let wav = media::wav(32_000, 40);
    let put = client
        .put(format!(
            "{}/api/v1/demonstrations/{did}/media/audio",
            server.base
        ))
        .header("content-type", "audio/wav")
        .body(wav)
        .send()
        .await
        .unwrap();
    assert_eq!(put.status(), 200);
    let job = json(
        client
            .post(format!("{}/api/v1/jobs", server.base))
            .json(&serde_json::json!({"kind": "detect-speech", "demonstration_id": did}))
            .send()
            .await
            .unwrap(),
    )
    .await;
    let id = job["id"].as_str().unwrap().to_string();

    // The worker has claimed the job and stalls at the failpoint: kill it there.
    let stderr = server.child.stderr.take().unwrap();
    let reached = tokio::task::spawn_blocking(move || {
        BufReader::new(stderr).lines().any(|l| {
            l.map(|l| l.contains("failpoint job.running reached"))
                .unwrap_or(false)
        })
    })
    .await
    .unwrap();
    assert!(reached, "the job never started");
    server.kill9();
    // The upload queued a compute-peaks job before the detect-speech job; the
    // workers (two by default) have claimed both and stall at the failpoint.
    let store = check_database(&data).await;
    let running = store
        .jobs(
            &taskstudio_storage::JobFilter {
                status: Some(taskstudio_storage::JobStatus::Running),
                ..Default::default()
            },
            10,
        )
        .await
        .unwrap();
    assert!(
        !running.is_empty(),
        "a job was running when the server died"
    );
    let interrupted: Vec<String> = running.iter().map(|j| j.id.clone()).collect();
    store.close().await;

    let server = Server::start(&data).await;
    let deadline = Instant::now() + Duration::from_secs(60);
    let mut all = interrupted.clone();
    if !all.contains(&id) {
        all.push(id.clone());
    }
    for job in &all {
        let done = loop {
            let j = json(
                reqwest::get(format!("{}/api/v1/jobs/{job}", server.base))
                    .await
                    .unwrap(),
            )
            .await;
            if j["status"] != "queued" && j["status"] != "running" {
                break j;
            }
            assert!(Instant::now() < deadline, "job {job} did not finish: {j}");
            tokio::time::sleep(Duration::from_millis(100)).await;
        };
        assert_eq!(done["status"], "succeeded", "{done}");
        if interrupted.contains(job) {
            assert!(
                done["log"].as_str().unwrap().contains("re-queued"),
                "{done}"
            );
        }
    }
    server.stop();
}

/// Polls job `id` until it leaves the queue and the workers.
async fn finished(base: &str, id: &str) -> serde_json::Value {
    let deadline = Instant::now() + Duration::from_secs(240);
    loop {
        let j = json(
            reqwest::get(format!("{base}/api/v1/jobs/{id}"))
                .await
                .unwrap(),
        )
        .await;
        if j["status"] != "queued" && j["status"] != "running" {
            return j;
        }
        assert!(Instant::now() < deadline, "job {id} did not finish: {j}");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
}

#[tokio::test]
async fn kill_9_while_the_lstm_trains_resumes_from_its_checkpoint_to_the_same_weights() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    let mut server = Server::start_with(&data, Some("rnn.checkpoint")).await;
    let project = post_json(
        format!("{}/api/v1/projects", server.base),
        &serde_json::json!({"name": "robot"}),
    )
    .await;
    let pid = project["id"].as_str().unwrap().to_string();
    let train = serde_json::json!({"kind": "train-rnn", "project_id": pid, "config":
        {"situations": "one", "hidden_size": 24, "updates": 1500, "batch": 8, "episodes": 2, "trials": 1}});
    let post = |base: String| {
        let train = train.clone();
        async move {
            let job = post_json(format!("{base}/api/v1/jobs"), &train).await;
            job["id"].as_str().unwrap().to_string()
        }
    };
    let id = post(server.base.clone()).await;

    // The job stalls right after its first checkpoint (50 of 1,500 updates): kill it there.
    let stderr = server.child.stderr.take().unwrap();
    let reached = tokio::task::spawn_blocking(move || {
        BufReader::new(stderr).lines().any(|l| {
            l.map(|l| l.contains("failpoint rnn.checkpoint reached"))
                .unwrap_or(false)
        })
    })
    .await
    .unwrap();
    assert!(reached, "no checkpoint was written");
    let checkpoint = data
        .join("cache/rnn-checkpoints")
        .join(format!("{id}.json"));
    assert!(checkpoint.exists());
    server.kill9();
    let store = check_database(&data).await;
    let job = store.job(&id).await.unwrap();
    assert_eq!(
        job.status,
        taskstudio_storage::JobStatus::Running,
        "killed mid-run"
    );
    store.close().await;

    let server = Server::start(&data).await;
    let resumed = finished(&server.base, &id).await;
    assert_eq!(resumed["status"], "succeeded", "{resumed}");
    let from = resumed["result"]["resumed_from"].as_u64().unwrap();
    assert_eq!(from, 50, "resumed at the first checkpoint: {resumed}");
    assert!(
        resumed["log"]
            .as_str()
            .unwrap()
            .contains(&format!("resumed from the checkpoint at update {from}")),
        "{resumed}"
    );
    assert!(!checkpoint.exists(), "the ended job removed its checkpoint");

    // The same settings, never interrupted, end with the same weights.
    let again = finished(&server.base, &post(server.base.clone()).await).await;
    assert_eq!(again["status"], "succeeded", "{again}");
    assert_eq!(again["result"]["resumed_from"], 0);
    let weights = |model: &serde_json::Value| {
        let url = format!(
            "{}/api/v1/models/{}/export?format=json",
            server.base,
            model["result"]["model_id"].as_str().unwrap()
        );
        async move { reqwest::get(url).await.unwrap().text().await.unwrap() }
    };
    assert_eq!(weights(&resumed).await, weights(&again).await);
    server.stop();
}
