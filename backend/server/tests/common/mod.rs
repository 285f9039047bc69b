//! An in-process server on a free loopback port over a temporary data
//! directory, and a small HTTP client for the tests.
#![allow(dead_code)] // each test binary uses a different part

pub mod media;

use std::time::Duration;
use taskstudio::{AppState, ServerConfig};
use taskstudio_storage::Store;

pub struct TestServer {
    pub base: String,
    pub state: AppState,
    pub dir: tempfile::TempDir,
    client: reqwest::Client,
}

pub struct Reply {
    pub status: u16,
    pub headers: reqwest::header::HeaderMap,
    pub body: Vec<u8>,
}

impl Reply {
    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.text()))
    }

    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).to_string()
    }

    pub fn header(&self, name: &str) -> Option<String> {
        self.headers
            .get(name)
            .and_then(|v| v.to_str().ok())
            .map(str::to_string)
    }

    pub fn etag(&self) -> String {
        self.header("etag").expect("an ETag")
    }
}

impl TestServer {
    pub async fn start() -> TestServer {
        Self::start_with(ServerConfig::default()).await
    }

    pub async fn start_with(config: ServerConfig) -> TestServer {
        Self::start_with_budget(config, taskstudio::jobs::JobBudget::default()).await
    }

    /// A server whose jobs run under `budget`.
    pub async fn start_with_budget(
        config: ServerConfig,
        budget: taskstudio::jobs::JobBudget,
    ) -> TestServer {
        Self::start_inner(config, budget, true).await
    }

    /// A server whose job runner never starts: queued jobs stay queued.
    pub async fn start_without_workers() -> TestServer {
        let budget = taskstudio::jobs::JobBudget::default();
        Self::start_inner(ServerConfig::default(), budget, false).await
    }

    async fn start_inner(
        config: ServerConfig,
        budget: taskstudio::jobs::JobBudget,
        workers: bool,
    ) -> TestServer {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path(), None).await.unwrap();
        let runner = taskstudio::jobs::RunnerConfig {
            workers: 1,
            speech_python: std::env::var_os("TASKSTUDIO_SPEECH_PYTHON").map(Into::into),
            budget,
        };
        let state = AppState::new(store, config, runner);
        if workers {
            state.jobs.start().await.unwrap();
        }
        let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
        let base = format!("http://{}", listener.local_addr().unwrap());
        let serving = state.clone();
        tokio::spawn(async move {
            taskstudio::app::serve_until(listener, serving, std::future::pending()).await
        });
        TestServer {
            base,
            state,
            dir,
            client: reqwest::Client::builder()
                .timeout(Duration::from_secs(60))
                .build()
                .unwrap(),
        }
    }

    pub fn url(&self, path: &str) -> String {
        format!("{}{path}", self.base)
    }

    pub async fn send(&self, req: reqwest::RequestBuilder) -> Reply {
        let r = req.send().await.unwrap();
        Reply {
            status: r.status().as_u16(),
            headers: r.headers().clone(),
            body: r.bytes().await.unwrap().to_vec(),
        }
    }

    pub async fn get(&self, path: &str) -> Reply {
        self.send(self.client.get(self.url(path))).await
    }

    pub async fn post(&self, path: &str, body: serde_json::Value) -> Reply {
        self.send(self.client.post(self.url(path)).json(&body))
            .await
    }

    pub async fn post_raw(
        &self,
        path: &str,
        content_type: &str,
        body: impl Into<reqwest::Body>,
    ) -> Reply {
        self.send(
            self.client
                .post(self.url(path))
                .header("content-type", content_type)
                .body(body),
        )
        .await
    }

    pub async fn patch(
        &self,
        path: &str,
        if_match: Option<&str>,
        body: serde_json::Value,
    ) -> Reply {
        let mut req = self.client.patch(self.url(path)).json(&body);
        if let Some(tag) = if_match {
            req = req.header("if-match", tag);
        }
        self.send(req).await
    }

    pub async fn delete(&self, path: &str, if_match: Option<&str>) -> Reply {
        let mut req = self.client.delete(self.url(path));
        if let Some(tag) = if_match {
            req = req.header("if-match", tag);
        }
        self.send(req).await
    }

    pub async fn put_json(&self, path: &str, body: serde_json::Value) -> Reply {
        self.send(self.client.put(self.url(path)).json(&body)).await
    }

    pub async fn put(&self, path: &str, content_type: &str, body: Vec<u8>) -> Reply {
        self.send(
            self.client
                .put(self.url(path))
                .header("content-type", content_type)
                .body(body),
        )
        .await
    }

    pub fn client(&self) -> &reqwest::Client {
        &self.client
    }

    /// A project with one demonstration: (project id, demonstration id).
    pub async fn project_with_demonstration(&self) -> (String, String) {
        let p = self
            .post("/api/v1/projects", serde_json::json!({"name": "Folding"}))
            .await;
        assert_eq!(p.status, 201, "{}", p.text());
        let pid = p.json()["id"].as_str().unwrap().to_string();
        let d = self
            .post(
                &format!("/api/v1/projects/{pid}/demonstrations"),
                serde_json::json!({"name": "demo 1", "teacher": "Ana"}),
            )
            .await;
        assert_eq!(d.status, 201, "{}", d.text());
        (pid, d.json()["id"].as_str().unwrap().to_string())
    }

    /// Imports the simulated sample project (ten cloth demonstrations); its id.
    pub async fn import_sample(&self) -> String {
        let dir = tempfile::tempdir().unwrap();
        let bundle = dir.path().join("sample");
        taskstudio_datasets::sample::write_bundle(&bundle, None).unwrap();
        let report = taskstudio::io::bundle::import(&self.state.store, &bundle, "test")
            .await
            .unwrap();
        report.project.id
    }

    /// Polls a queued job (as `POST /jobs` answered it) until it ends.
    pub async fn finish_job(&self, job: serde_json::Value) -> serde_json::Value {
        let id = job["id"].as_str().expect("a job").to_string();
        let start = std::time::Instant::now();
        loop {
            let j = self.get(&format!("/api/v1/jobs/{id}")).await.json();
            if j["status"] != "queued" && j["status"] != "running" {
                return j;
            }
            assert!(start.elapsed() < Duration::from_secs(180), "{j}");
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    }
}
