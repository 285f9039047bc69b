//! The Rerun recording writer is a binary of its own (`taskstudio-rrd`):
//! a server that cannot find it still serves, and answers a recording with
//! 503 and what to do, not a failure of its own.

#[path = "common/port.rs"]
mod port;
use port::free_port;

use std::process::{Child, Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_taskstudio");

struct Server(Child);

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[tokio::test]
async fn without_the_writer_a_recording_is_unavailable_and_says_how_to_build_it() {
    let dir = tempfile::tempdir().unwrap();
    let port = free_port();
    let mut server = Server(
        Command::new(BIN)
            .args([
                "serve",
                // The sample is not needed here, and loading it can take longer
                // than the wait below on a busy machine.
                "--no-sample",
                "--addr",
                &format!("127.0.0.1:{port}"),
                "--data-dir",
            ])
            .arg(dir.path())
            .args(["--web-dir", "/nonexistent"])
            .env("TASKSTUDIO_RRD_WRITER", dir.path().join("no-such-writer"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let base = format!("http://127.0.0.1:{port}");
    let client = reqwest::Client::new();
    let mut up = false;
    for _ in 0..600 {
        if let Some(status) = server.0.try_wait().unwrap() {
            panic!("the server exited before it served: {status}");
        }
        if client.get(format!("{base}/healthz")).send().await.is_ok() {
            up = true;
            break;
        }
        tokio::time::sleep(std::time::Duration::from_millis(100)).await;
    }
    assert!(up, "the server did not start");
    let get = |path: String| {
        let client = client.clone();
        let base = base.clone();
        async move { client.get(format!("{base}{path}")).send().await.unwrap() }
    };
    let post = |path: String, body: serde_json::Value| {
        let client = client.clone();
        let base = base.clone();
        async move {
            let r = client
                .post(format!("{base}{path}"))
                .json(&body)
                .send()
                .await
                .unwrap();
            assert_eq!(r.status(), 201);
            r.json::<serde_json::Value>().await.unwrap()
        }
    };
    let project = post("/api/v1/projects".into(), serde_json::json!({"name": "p"})).await;
    let project = project["id"].as_str().unwrap();
    let demo = post(
        format!("/api/v1/projects/{project}/demonstrations"),
        serde_json::json!({"name": "d"}),
    )
    .await;
    let demo = demo["id"].as_str().unwrap().to_string();

    let r = get(format!("/api/v1/demonstrations/{demo}/recording.rrd")).await;
    assert_eq!(r.status(), 503);
    assert_eq!(
        r.headers()["content-type"].to_str().unwrap(),
        "application/problem+json"
    );
    let problem: serde_json::Value = r.json().await.unwrap();
    let detail = problem["detail"].as_str().unwrap();
    assert!(
        detail.contains("cargo build --release -p taskstudio-rrd"),
        "{detail}"
    );
    // Everything else still works: another export of the same demonstration.
    let r = get(format!("/api/v1/demonstrations/{demo}/export?format=vtt")).await;
    assert_eq!(r.status(), 200);
}
