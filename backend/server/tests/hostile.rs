//! Hostile requests against a real server, one per hole the security probe
//! of issue 15 found: each was answered wrongly before its fix, and after
//! each the server must still answer `/healthz`.

mod common;

use common::TestServer;
use serde_json::{Value, json};
use std::io::Read;

/// The sample exported as LeRobot, its `meta/info.json` edited, packed again.
async fn lerobot_tar_with(s: &TestServer, pid: &str, edit: impl Fn(&mut Value)) -> Vec<u8> {
    let dataset = s
        .get(&format!("/api/v1/projects/{pid}/export?format=lerobot"))
        .await;
    assert_eq!(dataset.status, 200);
    let mut archive = tar::Archive::new(dataset.body.as_slice());
    let mut out = tar::Builder::new(Vec::new());
    for entry in archive.entries().unwrap() {
        let mut entry = entry.unwrap();
        let path = entry.path().unwrap().to_path_buf();
        let mut body = Vec::new();
        entry.read_to_end(&mut body).unwrap();
        if path.ends_with("meta/info.json") {
            let mut info: Value = serde_json::from_slice(&body).unwrap();
            edit(&mut info);
            body = serde_json::to_vec(&info).unwrap();
        }
        let mut header = entry.header().clone();
        header.set_size(body.len() as u64);
        header.set_cksum();
        out.append_data(&mut header, &path, body.as_slice())
            .unwrap();
    }
    out.into_inner().unwrap()
}

async fn still_up(s: &TestServer) {
    assert_eq!(s.get("/healthz").await.status, 200);
}

/// A LeRobot header whose path templates name a file outside the upload
/// (here the server's own database) is refused; before the fix the file was
/// read (as a video it became a demonstration's, and `GET …/media/video`
/// served it back; the sample has no video, so its data file is the one read).
#[tokio::test]
async fn a_lerobot_upload_cannot_read_the_servers_files() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    let database = s.dir.path().join("taskstudio.db");
    assert!(database.is_file());
    let projects_before = s.get("/api/v1/projects").await.json()["items"]
        .as_array()
        .unwrap()
        .len();
    for template in [
        database.display().to_string(),
        "../../../../../../../../../../..".to_string() + &database.display().to_string(),
        "videos/../../secret.mp4".to_string(),
    ] {
        let tar = lerobot_tar_with(&s, &pid, |info| {
            info["data_path"] = json!(template);
            info["video_path"] = json!(template);
        })
        .await;
        let r = s
            .post_raw(
                "/api/v1/projects/import?format=lerobot",
                "application/x-tar",
                tar,
            )
            .await;
        assert_eq!(r.status, 400, "{template}: {}", r.text());
        let detail = r.json()["detail"].as_str().unwrap().to_string();
        assert!(
            detail.contains("is absolute") || detail.contains("leaves the bundle"),
            "{detail}"
        );
        still_up(&s).await;
    }
    let projects_after = s.get("/api/v1/projects").await.json()["items"]
        .as_array()
        .unwrap()
        .len();
    assert_eq!(projects_after, projects_before, "nothing half-imported");
}

/// Another web page cannot drive the studio through the teacher's browser,
/// and a page that points its own name at 127.0.0.1 (DNS rebinding) is
/// not answered.
#[tokio::test]
async fn other_origins_and_other_host_names_are_refused() {
    let s = TestServer::start().await;
    let project = |origin: Option<&str>, site: Option<&str>| {
        let mut req = s
            .client()
            .post(s.url("/api/v1/projects"))
            .header("content-type", "text/plain")
            .body(r#"{"name": "planted"}"#);
        if let Some(o) = origin {
            req = req.header("origin", o);
        }
        if let Some(f) = site {
            req = req.header("sec-fetch-site", f);
        }
        req
    };
    let cross = s.send(project(Some("http://evil.example"), None)).await;
    assert_eq!(cross.status, 403, "{}", cross.text());
    assert!(cross.text().contains("evil.example"));
    let fetch_site = s.send(project(None, Some("cross-site"))).await;
    assert_eq!(fetch_site.status, 403);
    let null_origin = s.send(project(Some("null"), None)).await;
    assert_eq!(null_origin.status, 403);
    let undo = s
        .send(
            s.client()
                .post(s.url("/api/v1/demonstrations/any/undo"))
                .header("origin", "http://evil.example")
                .header("content-type", "text/plain")
                .body("{}"),
        )
        .await;
    assert_eq!(undo.status, 403);
    let listed = s.get("/api/v1/projects").await.json();
    assert!(
        listed["items"].as_array().unwrap().is_empty(),
        "nothing was planted: {listed}"
    );
    // The studio's own page, and programs that are not browsers, still can.
    let own = s
        .send(
            s.client()
                .post(s.url("/api/v1/projects"))
                .header("origin", s.base.clone())
                .header("sec-fetch-site", "same-origin")
                .json(&json!({"name": "mine"})),
        )
        .await;
    assert_eq!(own.status, 201, "{}", own.text());

    let rebound = s
        .send(
            s.client()
                .get(s.url("/api/v1/projects"))
                .header("host", "evil.example:8080"),
        )
        .await;
    assert_eq!(rebound.status, 421, "{}", rebound.text());
    let ui = s
        .send(s.client().get(s.url("/")).header("host", "rebind.example"))
        .await;
    assert_eq!(ui.status, 421);
    still_up(&s).await;
}
