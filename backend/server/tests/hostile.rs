//! Hostile requests against a real server, one per hole the security probe
//! found (see docs/security.md): each was answered wrongly before its fix, and after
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

/// The server still answers, and the process (server and test together)
/// stays under 1 GiB through the corpus.
async fn still_up(s: &TestServer) {
    assert_eq!(s.get("/healthz").await.status, 200);
    let rss = taskstudio::jobs::resident_bytes().unwrap_or(0);
    assert!(rss < 1 << 30, "resident memory {} MiB", rss >> 20);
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

/// Deep nesting is refused before anything recurses: before the bounds one
/// EAF of 200,000 nested elements or a frame grammar of 100,000 `(` (or a
/// million `?`) overflowed the stack and killed the whole process.
#[tokio::test]
async fn deeply_nested_input_is_refused_and_the_server_stays_up() {
    let s = TestServer::start().await;
    let (pid, did) = s.project_with_demonstration().await;
    let depth = 200_000;
    let eaf = format!(
        "<?xml version=\"1.0\"?><ANNOTATION_DOCUMENT>{}{}</ANNOTATION_DOCUMENT>",
        "<a>".repeat(depth),
        "</a>".repeat(depth)
    );
    let r = s
        .post_raw(
            &format!("/api/v1/demonstrations/{did}/transcripts?format=eaf"),
            "application/xml",
            eaf,
        )
        .await;
    assert_eq!(r.status, 400, "{}", r.text());
    still_up(&s).await;

    for grammar in [
        format!(
            "FRAME F\n  verb: {}x{}\n",
            "(".repeat(100_000),
            ")".repeat(100_000)
        ),
        format!("FRAME F\n  verb: a{}\n", "?".repeat(1_000_000)),
    ] {
        let check = s
            .post("/api/v1/frame-grammar/check", json!({"text": grammar}))
            .await;
        assert_eq!(check.status, 200, "{}", check.text());
        assert_eq!(check.json()["ok"], false);
        let save = s
            .put_json(
                &format!("/api/v1/projects/{pid}/frame-grammar"),
                json!({"text": grammar}),
            )
            .await;
        assert_eq!(save.status, 400);
        still_up(&s).await;
    }
}

/// Text too long to be an utterance is refused, quickly, with the length
/// error (the probe saw 18 s of matching on 6 MB). A regression guard over
/// HTTP: here it passed both with and without the server-side guard once the
/// matcher's own bounds (`frames::MAX_UTTERANCE_WORDS`, `MAX_MATCH_WORK`,
/// with the unit tests that failed before them) were in.
#[tokio::test]
async fn an_oversized_utterance_is_refused_before_it_is_parsed() {
    let s = TestServer::start().await;
    let (_, did) = s.project_with_demonstration().await;
    let text = "fold the left sleeve to the middle ".repeat(180_000);
    let started = std::time::Instant::now();
    let r = s
        .post(
            &format!("/api/v1/demonstrations/{did}/utterances"),
            json!({"start_ms": 0, "end_ms": 1000, "text": text}),
        )
        .await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert!(r.text().contains("longer than"), "{}", r.text());
    // Generous for a debug build on two cores; the matching took far longer.
    assert!(
        started.elapsed().as_secs_f64() < 5.0,
        "{:?}",
        started.elapsed()
    );
    still_up(&s).await;
}

/// Idle and slow connections are closed once the header-read timeout runs
/// out, and past the connection cap new ones wait instead of using up every
/// descriptor (19,990 idle sockets once did).
#[tokio::test]
async fn idle_connections_are_closed_and_capped() {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let config = taskstudio::ServerConfig {
        header_read_timeout: std::time::Duration::from_millis(800),
        max_connections: 2,
        ..Default::default()
    };
    let s = TestServer::start_with(config).await;
    let addr = s.base.trim_start_matches("http://").to_string();
    let idle_a = tokio::net::TcpStream::connect(&addr).await.unwrap();
    let mut slow = tokio::net::TcpStream::connect(&addr).await.unwrap();
    // A slowloris: half a header, then nothing.
    slow.write_all(b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n")
        .await
        .unwrap();
    // Both slots are taken: a third client waits until the timeout frees one.
    let started = std::time::Instant::now();
    let mut third = tokio::net::TcpStream::connect(&addr).await.unwrap();
    third
        .write_all(b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n")
        .await
        .unwrap();
    let mut answer = String::new();
    tokio::time::timeout(
        std::time::Duration::from_secs(10),
        third.read_to_string(&mut answer),
    )
    .await
    .expect("answered once a slot is free")
    .unwrap();
    assert!(answer.starts_with("HTTP/1.1 200"), "{answer}");
    assert!(
        started.elapsed() >= std::time::Duration::from_millis(600),
        "it waited for a slot: {:?}",
        started.elapsed()
    );
    // The idle and the slow connection were closed by the server.
    for mut c in [idle_a, slow] {
        let mut buf = Vec::new();
        let read = tokio::time::timeout(std::time::Duration::from_secs(5), c.read_to_end(&mut buf))
            .await
            .expect("closed by the server");
        assert!(read.is_ok());
        let text = String::from_utf8_lossy(&buf);
        assert!(!text.contains("200 OK"), "{text}");
    }
    still_up(&s).await;
}

/// Every answer carries the security headers; the Rerun embed page keeps its
/// script in a file so the policy needs no inline script.
#[tokio::test]
async fn answers_carry_the_security_headers() {
    let s = TestServer::start().await;
    for path in ["/api/v1/projects", "/healthz", "/rerun-embed.html", "/nope"] {
        let r = s.get(path).await;
        let csp = r.header("content-security-policy").unwrap_or_default();
        assert!(csp.contains("frame-ancestors 'self'"), "{path}: {csp}");
        assert!(!csp.contains("script-src 'self' 'unsafe-inline'"), "{csp}");
        assert_eq!(
            r.header("x-content-type-options").as_deref(),
            Some("nosniff")
        );
        assert_eq!(r.header("referrer-policy").as_deref(), Some("same-origin"));
    }
    let page = s.get("/rerun-embed.html").await.text();
    assert!(page.contains("<script src=\"/rerun-embed.js\"></script>"));
    assert!(!page.contains("<script>"), "no inline script");
    let js = s.get("/rerun-embed.js").await;
    assert_eq!(js.status, 200);
    assert!(js.text().contains("wasm_bindgen"));
}

/// An import of 60,000 rows no longer holds up every other write. Before,
/// each utterance and label recounted its demonstration's utterances, so an
/// import was quadratic and held the only write connection throughout
/// (40,000 rows took 83 s in a debug build; 60,000, about two minutes);
/// now rows go in a few hundred to a statement (4 s for 60,000 in debug).
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_large_import_holds_up_other_writes_only_briefly() {
    use std::time::{Duration, Instant};
    let s = TestServer::start().await;
    let (pid, _) = s.project_with_demonstration().await;
    let etag = s.get(&format!("/api/v1/projects/{pid}")).await.etag();
    let n = 30_000;
    let utterances: Vec<Value> = (0..n)
        .map(|i| json!({"id": format!("u{i}"), "start_ms": i * 10, "end_ms": i * 10 + 5, "text": "pick up the cup"}))
        .collect();
    let labels: Vec<Value> = (0..n)
        .map(|i| json!({"id": format!("l{i}"), "tier": "action", "unit": "ms", "start": i * 10, "end": i * 10 + 5, "value": "grasp"}))
        .collect();
    let manifest = json!({"format": "taskstudio-bundle", "version": 1, "project": {"name": "big"},
        "demonstrations": [{"id": "d", "name": "long", "utterances": utterances, "labels": labels}]});
    let manifest = serde_json::to_vec(&manifest).unwrap();
    let mut tar = tar::Builder::new(Vec::new());
    let mut header = tar::Header::new_gnu();
    header.set_size(manifest.len() as u64);
    header.set_mode(0o644);
    header.set_cksum();
    tar.append_data(&mut header, "manifest.json", manifest.as_slice())
        .unwrap();
    let tar = tar.into_inner().unwrap();

    let started = Instant::now();
    let (import, (rename, waited)) = tokio::join!(
        s.post_raw(
            "/api/v1/projects/import?format=bundle",
            "application/x-tar",
            tar
        ),
        async {
            tokio::time::sleep(Duration::from_millis(300)).await;
            let asked = Instant::now();
            let reply = s
                .patch(
                    &format!("/api/v1/projects/{pid}"),
                    Some(&etag),
                    json!({"name": "renamed meanwhile"}),
                )
                .await;
            (reply, asked.elapsed())
        }
    );
    let took = started.elapsed();
    assert_eq!(import.status, 201, "{}", import.text());
    assert_eq!(import.json()["utterances"], n);
    assert_eq!(rename.status, 200, "{}", rename.text());
    // Generous bounds for a shared debug build; the quadratic import missed both by minutes.
    assert!(took < Duration::from_secs(40), "the import took {took:?}");
    assert!(
        waited < Duration::from_secs(20),
        "a rename waited {waited:?} for the import"
    );
    still_up(&s).await;
}
