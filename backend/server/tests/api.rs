//! The HTTP API against a real server on loopback: the conventions (problem
//! bodies, ETags, If-Match, pagination) and the bad-input cases.

mod common;

use common::TestServer;
use serde_json::json;
use taskstudio::ServerConfig;

#[tokio::test]
async fn projects_round_trip_with_etags_and_history() {
    let s = TestServer::start().await;
    let created = s
        .post(
            "/api/v1/projects",
            json!({"name": " T-shirt folding ", "description": "six teachers"}),
        )
        .await;
    assert_eq!(created.status, 201);
    assert_eq!(created.etag(), "\"1\"");
    let p = created.json();
    assert_eq!(p["name"], "T-shirt folding");
    let id = p["id"].as_str().unwrap();
    let path = format!("/api/v1/projects/{id}");

    let got = s.get(&path).await;
    assert_eq!((got.status, got.etag()), (200, "\"1\"".to_string()));

    let no_precondition = s.patch(&path, None, json!({"name": "x"})).await;
    assert_eq!(no_precondition.status, 428);
    assert_eq!(no_precondition.json()["field"], "If-Match");

    let updated = s
        .patch(
            &path,
            Some("\"1\""),
            json!({"description": "seven teachers"}),
        )
        .await;
    assert_eq!(updated.status, 200, "{}", updated.text());
    assert_eq!(updated.etag(), "\"2\"");
    assert_eq!(updated.json()["name"], "T-shirt folding");

    let stale = s
        .patch(&path, Some("\"1\""), json!({"name": "lost update"}))
        .await;
    assert_eq!(stale.status, 412);
    assert_eq!(
        stale.header("content-type").as_deref(),
        Some("application/problem+json")
    );
    assert_eq!(stale.json()["current_revision"], 2);
    assert_eq!(s.get(&path).await.json()["description"], "seven teachers");

    assert_eq!(s.delete(&path, Some("\"1\"")).await.status, 412);
    assert_eq!(s.delete(&path, Some("\"2\"")).await.status, 204);
    assert_eq!(s.get(&path).await.status, 404);
    assert_eq!(
        s.get("/api/v1/projects").await.json()["items"]
            .as_array()
            .unwrap()
            .len(),
        0
    );
}

#[tokio::test]
async fn bad_requests_say_what_and_where() {
    let s = TestServer::start().await;
    let malformed = s
        .post_raw(
            "/api/v1/projects",
            "application/json",
            "{\n  \"name\": \"a\",\n  oops\n}",
        )
        .await;
    assert_eq!(malformed.status, 400);
    let problem = malformed.json();
    assert_eq!(
        (problem["line"].as_u64(), problem["column"].as_u64()),
        (Some(3), Some(3)),
        "{problem}"
    );
    assert_eq!(problem["status"], 400);
    assert!(problem["type"].as_str().unwrap().starts_with("/problems/"));

    let wrong_type = s.post("/api/v1/projects", json!({"name": 5})).await;
    assert_eq!(
        (wrong_type.status, wrong_type.json()["field"].as_str()),
        (400, Some("name"))
    );
    let unknown_field = s
        .post("/api/v1/projects", json!({"name": "a", "colour": "red"}))
        .await;
    assert_eq!(unknown_field.status, 400);
    assert!(
        unknown_field.json()["detail"]
            .as_str()
            .unwrap()
            .contains("colour")
    );
    let empty_name = s.post("/api/v1/projects", json!({"name": "  "})).await;
    assert_eq!(
        (empty_name.status, empty_name.json()["field"].as_str()),
        (400, Some("name"))
    );
    let not_json = s.post_raw("/api/v1/projects", "text/plain", "name=a").await;
    assert_eq!(not_json.status, 415);

    for path in [
        "/api/v1/projects/nope",
        "/api/v1/demonstrations/nope",
        "/api/v1/demonstrations/nope/utterances",
        "/api/v1/demonstrations/nope/media/video",
        "/api/v1/no/such/path",
    ] {
        let r = s.get(path).await;
        assert_eq!(r.status, 404, "{path}");
        assert_eq!(
            r.header("content-type").as_deref(),
            Some("application/problem+json"),
            "{path}"
        );
    }
    assert_eq!(
        s.patch("/api/v1/utterances/nope", Some("\"1\""), json!({}))
            .await
            .status,
        404
    );
    let bad_etag = s
        .patch("/api/v1/utterances/nope", Some("yesterday"), json!({}))
        .await;
    assert_eq!(bad_etag.status, 400);
    assert_eq!(s.get("/api/v1/projects?limit=many").await.status, 400);
    assert_eq!(s.get("/api/v1/projects?cursor=x&limit=2").await.status, 200);
}

#[tokio::test]
async fn lists_page_with_cursors_and_filters() {
    let s = TestServer::start().await;
    let (pid, _) = s.project_with_demonstration().await;
    for i in 0..6 {
        let teacher = if i % 2 == 0 { "Ben" } else { "Cy" };
        let r = s
            .post(
                &format!("/api/v1/projects/{pid}/demonstrations"),
                json!({"name": format!("extra {i}"), "teacher": teacher}),
            )
            .await;
        assert_eq!(r.status, 201);
    }
    let mut names = Vec::new();
    let mut cursor: Option<String> = None;
    let mut pages = 0;
    loop {
        let q = match &cursor {
            Some(c) => format!("?limit=3&cursor={c}"),
            None => "?limit=3".into(),
        };
        let page = s
            .get(&format!("/api/v1/projects/{pid}/demonstrations{q}"))
            .await
            .json();
        pages += 1;
        names.extend(
            page["items"]
                .as_array()
                .unwrap()
                .iter()
                .map(|d| d["name"].as_str().unwrap().to_string()),
        );
        match page["next_cursor"].as_str() {
            Some(c) => cursor = Some(c.to_string()),
            None => break,
        }
    }
    assert_eq!(pages, 3);
    assert_eq!(names.len(), 7);
    assert_eq!(names[0], "demo 1");
    let bens = s
        .get(&format!(
            "/api/v1/projects/{pid}/demonstrations?teacher=Ben"
        ))
        .await
        .json();
    assert_eq!(bens["items"].as_array().unwrap().len(), 3);
    let q = s
        .get(&format!(
            "/api/v1/projects/{pid}/demonstrations?q=EXTRA%205"
        ))
        .await
        .json();
    assert_eq!(q["items"][0]["name"], "extra 5");
    let projects = s.get("/api/v1/projects").await.json();
    assert_eq!(projects["items"][0]["demonstration_count"], 7);
}

#[tokio::test]
async fn utterances_edit_with_revisions_and_leave_events() {
    let s = TestServer::start().await;
    let (_, did) = s.project_with_demonstration().await;
    let base = format!("/api/v1/demonstrations/{did}/utterances");
    for (start, text, speaker) in [
        (3000, "now the left sleeve", "Ana"),
        (500, "fold the right sleeve", "Ana"),
        (6000, "in half", "Ben"),
    ] {
        let r = s
            .post(&base, json!({"start_ms": start, "end_ms": start + 1000, "text": text, "speaker": speaker,
                                 "verb_frame": {"verb": "FOLD", "args": [{"role": "PART", "value": "sleeve"}]}}))
            .await;
        assert_eq!(r.status, 201, "{}", r.text());
    }
    let backwards = s
        .post(&base, json!({"start_ms": 900, "end_ms": 100, "text": "x"}))
        .await;
    assert_eq!(
        (backwards.status, backwards.json()["field"].as_str()),
        (400, Some("end_ms"))
    );

    let list = s.get(&base).await.json();
    let items = list["items"].as_array().unwrap();
    assert_eq!(
        items
            .iter()
            .map(|u| u["start_ms"].as_i64().unwrap())
            .collect::<Vec<_>>(),
        [500, 3000, 6000]
    );
    assert_eq!(items[0]["source"], "typed");
    assert_eq!(items[0]["verb_frame"]["verb"], "FOLD");
    let window = s
        .get(&format!("{base}?from_ms=3500&to_ms=5000"))
        .await
        .json();
    assert_eq!(window["items"].as_array().unwrap().len(), 1);
    assert_eq!(
        s.get(&format!("{base}?speaker=Ben")).await.json()["items"][0]["text"],
        "in half"
    );

    let id = items[0]["id"].as_str().unwrap();
    let path = format!("/api/v1/utterances/{id}");
    let edited = s
        .patch(
            &path,
            Some("\"1\""),
            json!({"text": "fold the RIGHT sleeve", "verb_frame": null}),
        )
        .await;
    assert_eq!(edited.status, 200, "{}", edited.text());
    assert_eq!(edited.json()["verb_frame"], serde_json::Value::Null);
    let lost = s
        .patch(&path, Some("\"1\""), json!({"text": "another tab"}))
        .await;
    assert_eq!(
        (lost.status, lost.json()["current_revision"].as_i64()),
        (412, Some(2))
    );
    assert_eq!(
        s.get(&base).await.json()["items"][0]["text"],
        "fold the RIGHT sleeve"
    );

    let history = s
        .get(&format!(
            "/api/v1/demonstrations/{did}/events?order=desc&limit=1"
        ))
        .await
        .json();
    let last = &history["items"][0];
    assert_eq!(
        (last["entity"].as_str(), last["action"].as_str()),
        (Some("utterance"), Some("update"))
    );
    assert_eq!(last["before"]["text"], "fold the right sleeve");
    assert_eq!(last["after"]["text"], "fold the RIGHT sleeve");
    assert!(history["next_cursor"].is_string());

    assert_eq!(s.delete(&path, Some("\"2\"")).await.status, 204);
    let all = s
        .get(&format!("/api/v1/demonstrations/{did}/events"))
        .await
        .json();
    let actions: Vec<&str> = all["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["action"].as_str().unwrap())
        .collect();
    assert_eq!(
        actions,
        ["create", "create", "create", "create", "update", "delete"]
    );
}

/// Accept all and reject all: every proposal (or one source's) at once,
/// the teacher's own utterances untouched.
#[tokio::test]
async fn proposals_are_accepted_or_rejected_all_at_once() {
    let s = TestServer::start().await;
    let (_, did) = s.project_with_demonstration().await;
    let utterances = format!("/api/v1/demonstrations/{did}/utterances");
    for (start, source, proposed) in [
        (0, "typed", false),
        (1000, "recogniser", true),
        (2000, "recogniser", true),
        (3000, "speech_detector", true),
    ] {
        let r = s
            .post(
                &utterances,
                json!({"start_ms": start, "end_ms": start + 500, "text": "fold it", "source": source, "proposed": proposed}),
            )
            .await;
        assert_eq!(r.status, 201, "{}", r.text());
    }
    let proposals = format!("/api/v1/demonstrations/{did}/proposals");
    let r = s
        .post(
            &proposals,
            json!({"decision": "accept", "source": "recogniser"}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    assert_eq!(
        r.json()["utterance_ids"].as_array().unwrap().len(),
        2,
        "{}",
        r.text()
    );
    let listed = s.get(&utterances).await.json();
    let proposed: Vec<bool> = listed["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|u| u["proposed"].as_bool().unwrap())
        .collect();
    assert_eq!(proposed, [false, false, false, true], "{listed}");

    let r = s.post(&proposals, json!({"decision": "reject"})).await;
    assert_eq!(r.status, 200, "{}", r.text());
    assert_eq!(
        r.json()["utterance_ids"].as_array().unwrap().len(),
        1,
        "{}",
        r.text()
    );
    let listed = s.get(&utterances).await.json();
    assert_eq!(listed["items"].as_array().unwrap().len(), 3, "{listed}");

    // Nothing left to decide: an empty list, not an error.
    let r = s.post(&proposals, json!({"decision": "reject"})).await;
    assert_eq!(r.json()["utterance_ids"], json!([]), "{}", r.text());
    let r = s.post(&proposals, json!({"decision": "keep"})).await;
    assert_eq!(r.status, 400, "{}", r.text());
    let r = s
        .post(
            "/api/v1/demonstrations/nope/proposals",
            json!({"decision": "accept"}),
        )
        .await;
    assert_eq!(r.status, 404, "{}", r.text());
}

#[tokio::test]
async fn streams_reject_bad_rows_and_store_nothing() {
    let s = TestServer::start().await;
    let (_, did) = s.project_with_demonstration().await;
    let path = format!("/api/v1/demonstrations/{did}/streams/states");
    for (body, line, needle) in [
        ("t_ms,w,h\n0,1,2\n40,3\n80,5,6\n", 3, "2 fields"),
        ("t_ms,w\n0,1\n40,wide\n", 3, "not a number"),
        ("t_ms,w\n0,1\n40,2\n80,NaN\n", 4, "finite"),
    ] {
        let r = s.put(&path, "text/csv", body.as_bytes().to_vec()).await;
        assert_eq!(r.status, 400, "{}", r.text());
        let p = r.json();
        assert_eq!(p["line"].as_u64(), Some(line), "{p}");
        assert!(p["detail"].as_str().unwrap().contains(needle), "{p}");
    }
    assert_eq!(s.get(&path).await.status, 404);
    let d = s.get(&format!("/api/v1/demonstrations/{did}")).await;
    assert_eq!(
        d.etag(),
        "\"1\"",
        "a refused stream leaves the demonstration as it was"
    );

    let ok = s
        .put(
            &format!("{path}?kind=states"),
            "text/csv",
            b"t_ms,w,h\n0,1,2\n40,3,4.5\n".to_vec(),
        )
        .await;
    assert_eq!(ok.status, 200, "{}", ok.text());
    assert_eq!(ok.json()["n_samples"], 2);
    let data = s.get(&path).await.json();
    assert_eq!(data["values"], json!([[1.0, 2.0], [3.0, 4.5]]));
    assert_eq!(data["schema"], json!(["w", "h"]));
    assert_eq!(
        s.get(&format!("{path}?format=csv")).await.text(),
        "t_ms,w,h\n0,1,2\n40,3,4.5\n"
    );
    let bad_json = s
        .put(
            &path,
            "application/json",
            br#"{"t_ms": [0, 1], "values": [[1, 2], [3]]}"#.to_vec(),
        )
        .await;
    assert_eq!(
        (bad_json.status, bad_json.json()["field"].as_str()),
        (400, Some("values[1]"))
    );
    let as_json = s
        .put(
            &path,
            "application/json",
            serde_json::to_vec(&data).unwrap(),
        )
        .await;
    assert_eq!(
        as_json.status,
        200,
        "a GET body can be PUT back: {}",
        as_json.text()
    );
    assert_eq!(s.put(&path, "text/plain", b"x".to_vec()).await.status, 415);

    // Alignments are checked against the stream's length.
    let u = s
        .post(
            &format!("/api/v1/demonstrations/{did}/utterances"),
            json!({"start_ms": 0, "end_ms": 10, "text": "fold"}),
        )
        .await
        .json();
    let aligns = format!("/api/v1/demonstrations/{did}/alignments");
    let beyond = s
        .post(
            &aligns,
            json!({"utterance_id": u["id"], "start_index": 0, "end_index": 2}),
        )
        .await;
    assert_eq!(
        (beyond.status, beyond.json()["field"].as_str()),
        (400, Some("end_index"))
    );
    let good = s
        .post(
            &aligns,
            json!({"utterance_id": u["id"], "start_index": 0, "end_index": 1}),
        )
        .await;
    assert_eq!(good.status, 201, "{}", good.text());
    let labels = format!("/api/v1/demonstrations/{did}/labels");
    let l = s
        .post(
            &labels,
            json!({"tier": "primitive", "start": 0, "end": 40, "value": "fold sleeve"}),
        )
        .await;
    assert_eq!((l.status, l.json()["unit"].as_str()), (201, Some("ms")));
    assert_eq!(
        s.get(&format!("{labels}?tier=primitive")).await.json()["items"]
            .as_array()
            .unwrap()
            .len(),
        1
    );
    assert_eq!(
        s.get(&format!("{labels}?tier=complex")).await.json()["items"]
            .as_array()
            .unwrap()
            .len(),
        0
    );
}

#[tokio::test]
async fn media_uploads_stream_with_a_limit_and_seek_with_ranges() {
    let video = common::media::webm_with_audio();
    let size = video.len();
    let limit = size + 5000;
    let s = TestServer::start_with(ServerConfig {
        max_upload_bytes: limit as u64,
        ..ServerConfig::default()
    })
    .await;
    let (_, did) = s.project_with_demonstration().await;
    let path = format!("/api/v1/demonstrations/{did}/media/video");
    let up = s.put(&path, "video/webm", video.clone()).await;
    assert_eq!(up.status, 200, "{}", up.text());
    let d = up.json();
    assert_eq!(d["video"]["size_bytes"], size);
    assert_eq!(d["video"]["media_type"], "video/webm");
    assert_eq!(up.etag(), "\"2\"");

    let whole = s.get(&path).await;
    assert_eq!((whole.status, whole.body.len()), (200, size));
    assert_eq!(whole.header("accept-ranges").as_deref(), Some("bytes"));
    assert_eq!(whole.header("content-type").as_deref(), Some("video/webm"));
    let part = s
        .send(
            s.client()
                .get(s.url(&path))
                .header("range", "bytes=1000-1099"),
        )
        .await;
    assert_eq!(part.status, 206);
    assert_eq!(
        part.header("content-range").as_deref(),
        Some(format!("bytes 1000-1099/{size}").as_str())
    );
    assert_eq!(part.body, video[1000..1100]);

    // Over the limit, declared or not: 413, and no blob is left behind.
    let declared = s.put(&path, "video/webm", vec![7u8; 2 * limit]).await;
    assert_eq!(declared.status, 413);
    let chunks = futures_util::stream::iter(
        (0..limit / 1000 + 2).map(|_| Ok::<_, std::io::Error>(vec![9u8; 1000])),
    );
    let streamed = s
        .send(
            s.client()
                .put(s.url(&path))
                .header("content-type", "video/webm")
                .body(reqwest::Body::wrap_stream(chunks)),
        )
        .await;
    assert_eq!(streamed.status, 413);
    let blobs = s.state.store.referenced_blobs().await.unwrap();
    assert_eq!(blobs.len(), 1);
    assert!(s.state.store.blobs().partial_files().unwrap().is_empty());
    assert_eq!(
        s.get(&path).await.body,
        video,
        "the earlier video is still there"
    );

    assert_eq!(s.put(&path, "text/plain", vec![1]).await.status, 415);
    assert_eq!(
        s.put(
            &format!("/api/v1/demonstrations/{did}/media/smell"),
            "video/webm",
            vec![1]
        )
        .await
        .status,
        404
    );
    let stale = s
        .send(
            s.client()
                .put(s.url(&path))
                .header("content-type", "video/webm")
                .header("if-match", "\"1\"")
                .body(vec![1u8]),
        )
        .await;
    assert_eq!(stale.status, 412);
    // Audio goes in its own slot; the same bytes (the clip has an audio
    // track too) are stored once.
    let audio = s
        .put(
            &format!("/api/v1/demonstrations/{did}/media/audio"),
            "audio/wav",
            video.clone(),
        )
        .await;
    assert_eq!(audio.status, 200);
    assert_eq!(audio.json()["audio"]["sha256"], d["video"]["sha256"]);
    assert_eq!(s.state.store.referenced_blobs().await.unwrap().len(), 1);
}

/// Media is probed before it is stored: bytes that are not audio or video,
/// or a file without a stream of the slot's kind, answer 415 and leave no
/// blob (before, any bytes were stored and served back as "video").
#[tokio::test]
async fn uploads_that_are_not_media_of_their_slot_are_refused_before_they_are_stored() {
    if taskstudio_datasets::video::find_ffprobe().is_none() {
        eprintln!("no ffprobe: the server cannot check media here; skipped");
        return;
    }
    let s = TestServer::start().await;
    let (_, did) = s.project_with_demonstration().await;
    let video = format!("/api/v1/demonstrations/{did}/media/video");
    let not_media = s
        .put(&video, "video/webm", b"#!/bin/sh\necho hi\n".repeat(100))
        .await;
    assert_eq!(not_media.status, 415, "{}", not_media.text());
    assert_eq!(not_media.json()["type"], "/problems/not-media");
    let sound_only = s
        .put(&video, "video/webm", common::media::wav(16_000, 1))
        .await;
    assert_eq!(sound_only.status, 415, "{}", sound_only.text());
    assert!(sound_only.text().contains("no video stream"));
    // An HLS playlist naming a local file is not followed: ffprobe may not open it.
    let playlist = s
        .put(
            &video,
            "video/webm",
            b"#EXTM3U\n#EXTINF:1,\nfile:///etc/passwd\n".to_vec(),
        )
        .await;
    assert_eq!(playlist.status, 415, "{}", playlist.text());
    assert!(!playlist.text().contains("/etc/passwd"));
    assert!(s.state.store.referenced_blobs().await.unwrap().is_empty());
    assert!(s.state.store.blobs().partial_files().unwrap().is_empty());
    let demo = s.get(&format!("/api/v1/demonstrations/{did}")).await.json();
    assert!(demo["video"].is_null(), "{demo}");
    // The same sound is fine as audio.
    let audio = s
        .put(
            &format!("/api/v1/demonstrations/{did}/media/audio"),
            "audio/wav",
            common::media::wav(16_000, 1),
        )
        .await;
    assert_eq!(audio.status, 200, "{}", audio.text());
    assert_eq!(audio.json()["audio"]["probe"]["has_audio"], true);
}

/// What the API document promises at the door: a list's `limit` outside
/// 1-500 is refused (it was clamped, so `limit=0` and `limit=2147483648`
/// answered 200), a job's absent or null settings are stored as `{}` (null
/// was stored and served, where the document says an object), and a name
/// with a control character is refused even at its end (it was trimmed away).
#[tokio::test]
async fn requests_are_held_to_the_api_document() {
    let s = TestServer::start().await;
    let (pid, did) = s.project_with_demonstration().await;
    let list = format!("/api/v1/projects/{pid}/demonstrations");
    for bad in ["0", "501", "2147483648", "-1"] {
        let r = s.get(&format!("{list}?limit={bad}")).await;
        assert_eq!(r.status, 400, "limit={bad}: {}", r.text());
        assert_eq!(
            r.header("content-type").as_deref(),
            Some("application/problem+json")
        );
    }
    assert_eq!(s.get(&format!("{list}?limit=500")).await.status, 200);
    assert_eq!(s.get("/api/v1/jobs?limit=501").await.status, 400);

    let job = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "compute-peaks", "demonstration_id": did, "config": null}),
        )
        .await;
    assert_eq!(job.status, 202, "{}", job.text());
    assert_eq!(job.json()["config"], json!({}));
    let not_object = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "compute-peaks", "demonstration_id": did, "config": [1]}),
        )
        .await;
    assert_eq!(not_object.status, 400, "{}", not_object.text());

    let trailing = s.post(&list, json!({"name": "take one\u{b}"})).await;
    assert_eq!(trailing.status, 400, "{}", trailing.text());
    let bad_query = s
        .get(&format!(
            "/api/v1/projects/{pid}/export?format=bundle&fps=fast"
        ))
        .await;
    assert_eq!(bad_query.status, 400);
    assert_eq!(
        bad_query.header("content-type").as_deref(),
        Some("application/problem+json"),
        "query errors are problems, not plain text"
    );
}

#[tokio::test]
async fn health_and_ui_fallback() {
    let s = TestServer::start().await;
    let h = s.get("/healthz").await;
    assert_eq!((h.status, h.json()["status"].as_str()), (200, Some("ok")));
    let ui = s.get("/projects/anything").await;
    assert_eq!(ui.status, 404);
    assert!(ui.text().contains("not built"));
}
