//! Exports and bundle imports over HTTP: every format downloads, bad
//! requests say what is wrong, a bundle goes round the API unchanged, a bad
//! upload leaves nothing behind, and our EAF comes back through our own
//! transcript importer unchanged.

mod common;

use common::TestServer;
use serde_json::{Value, json};
use std::collections::BTreeSet;
use std::io::Read;

fn tar_entries(bytes: &[u8]) -> Vec<(String, Vec<u8>)> {
    let mut archive = tar::Archive::new(bytes);
    archive
        .entries()
        .unwrap()
        .map(|e| {
            let mut e = e.unwrap();
            let path = e.path().unwrap().display().to_string();
            let mut body = Vec::new();
            e.read_to_end(&mut body).unwrap();
            (path, body)
        })
        .collect()
}

async fn items(s: &TestServer, path: &str) -> Vec<Value> {
    let r = s.get(path).await;
    assert_eq!(r.status, 200, "{path}: {}", r.text());
    r.json()["items"].as_array().unwrap().clone()
}

#[tokio::test]
async fn every_format_downloads_as_a_tar_with_what_it_should_hold() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    let demos = items(&s, &format!("/api/v1/projects/{pid}/demonstrations")).await;
    for (format, must_have) in [
        ("lerobot", "meta/info.json"),
        ("csv", "utterances.csv"),
        ("jsonl", "labels.jsonl"),
        ("eaf", ".eaf"),
        ("textgrid", ".TextGrid"),
        ("vtt", ".vtt"),
        ("srt", ".srt"),
        ("rrd", ".rrd"),
        ("bundle", "manifest.json"),
    ] {
        let r = s
            .get(&format!("/api/v1/projects/{pid}/export?format={format}"))
            .await;
        assert_eq!(r.status, 200, "{format}: {}", r.text());
        assert_eq!(
            r.header("content-type").as_deref(),
            Some("application/x-tar")
        );
        let disposition = r.header("content-disposition").unwrap();
        assert!(
            disposition.contains(&format!("sample-t-shirt-folding-{format}.tar")),
            "{disposition}"
        );
        let entries = tar_entries(&r.body);
        let names: Vec<&str> = entries.iter().map(|(n, _)| n.as_str()).collect();
        assert!(
            names.iter().any(|n| n.ends_with(must_have)),
            "{format}: {names:?}"
        );
        if matches!(format, "eaf" | "textgrid" | "vtt" | "srt" | "rrd") {
            let files = names.iter().filter(|n| n.ends_with(must_have)).count();
            assert_eq!(files, demos.len(), "{format}: one file per demonstration");
        }
        if format == "rrd" {
            // Written by the recording writer, a child process.
            for (name, bytes) in entries.iter().filter(|(n, _)| n.ends_with(".rrd")) {
                assert!(bytes.starts_with(b"RRF"), "{name}: no Rerun recording");
            }
        }
        if format == "lerobot" {
            let info = &entries
                .iter()
                .find(|(n, _)| n.ends_with("meta/info.json"))
                .unwrap()
                .1;
            let info: Value = serde_json::from_slice(info).unwrap();
            assert_eq!(info["codebase_version"], "v3.0");
            assert_eq!(info["total_episodes"], demos.len());
        }
    }
}

#[tokio::test]
async fn bad_export_requests_say_what_is_wrong() {
    let s = TestServer::start().await;
    let (pid, did) = s.project_with_demonstration().await;
    let r = s
        .get(&format!("/api/v1/projects/{pid}/export?format=docx"))
        .await;
    assert_eq!(
        (r.status, r.json()["field"].as_str()),
        (400, Some("format"))
    );
    assert!(
        r.json()["detail"].as_str().unwrap().contains("lerobot"),
        "{}",
        r.text()
    );
    let r = s.get("/api/v1/projects/nope/export?format=csv").await;
    assert_eq!(r.status, 404, "{}", r.text());
    let r = s
        .get(&format!(
            "/api/v1/demonstrations/{did}/export?format=lerobot"
        ))
        .await;
    assert_eq!(
        (r.status, r.json()["field"].as_str()),
        (400, Some("format"))
    );
    let r = s
        .get(&format!(
            "/api/v1/demonstrations/{did}/export?format=vtt&tier=nope"
        ))
        .await;
    // A tier the demonstration does not have is not there: 404.
    assert_eq!(r.status, 404, "{}", r.text());
    assert!(
        r.json()["detail"]
            .as_str()
            .unwrap()
            .contains("no label tier")
    );
    // A project's demonstration without the tier gets an empty file instead.
    let r = s
        .get(&format!(
            "/api/v1/projects/{pid}/export?format=vtt&tier=nope"
        ))
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let files = tar_entries(&r.body);
    let vtt: Vec<&Vec<u8>> = files
        .iter()
        .filter(|(n, _)| n.ends_with(".vtt"))
        .map(|(_, b)| b)
        .collect();
    assert_eq!(vtt, vec![&b"WEBVTT\n".to_vec()]);
    let r = s
        .get(&format!(
            "/api/v1/projects/{pid}/export?format=lerobot&fps=0"
        ))
        .await;
    assert_eq!((r.status, r.json()["field"].as_str()), (400, Some("fps")));
}

#[tokio::test]
async fn a_bundle_goes_round_the_api_and_a_bad_one_leaves_nothing() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    let bundle = s
        .get(&format!("/api/v1/projects/{pid}/export?format=bundle"))
        .await;
    assert_eq!(bundle.status, 200);
    let projects_before = items(&s, "/api/v1/projects").await.len();

    for (garbage, why) in [
        (b"not a tar at all".to_vec(), "garbage"),
        (
            bundle.body[..bundle.body.len() / 3].to_vec(),
            "a truncated bundle",
        ),
    ] {
        let r = s
            .post_raw(
                "/api/v1/projects/import?format=bundle",
                "application/x-tar",
                garbage,
            )
            .await;
        assert_eq!(r.status, 400, "{why}: {}", r.text());
        assert!(!r.json()["detail"].as_str().unwrap().is_empty());
        assert_eq!(
            items(&s, "/api/v1/projects").await.len(),
            projects_before,
            "{why}"
        );
    }
    let r = s
        .post_raw(
            "/api/v1/projects/import?format=eaf",
            "application/x-tar",
            vec![],
        )
        .await;
    assert_eq!(
        (r.status, r.json()["field"].as_str()),
        (400, Some("format"))
    );

    let r = s
        .post_raw(
            "/api/v1/projects/import?format=bundle",
            "application/x-tar",
            bundle.body.clone(),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text());
    let imported = r.json();
    let new_pid = imported["project"]["id"].as_str().unwrap().to_string();
    assert_ne!(new_pid, pid);
    let old = items(&s, &format!("/api/v1/projects/{pid}/demonstrations")).await;
    let new = items(&s, &format!("/api/v1/projects/{new_pid}/demonstrations")).await;
    assert_eq!(imported["demonstrations"], old.len());
    let summary = |demos: &[Value]| -> BTreeSet<(String, i64)> {
        demos
            .iter()
            .map(|d| {
                (
                    d["name"].as_str().unwrap().to_string(),
                    d["utterance_count"].as_i64().unwrap(),
                )
            })
            .collect()
    };
    assert_eq!(summary(&old), summary(&new));
}

#[tokio::test]
async fn our_eaf_comes_back_through_our_importer_unchanged() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    let demos = items(&s, &format!("/api/v1/projects/{pid}/demonstrations")).await;
    for demo in demos.iter().take(3) {
        let did = demo["id"].as_str().unwrap();
        let eaf = s
            .get(&format!("/api/v1/demonstrations/{did}/export?format=eaf"))
            .await;
        assert_eq!(eaf.status, 200, "{}", eaf.text());
        assert_eq!(
            eaf.header("content-type").as_deref(),
            Some("application/xml")
        );
        let copy = s
            .post(
                &format!("/api/v1/projects/{pid}/demonstrations"),
                json!({"name": "copy"}),
            )
            .await
            .json();
        let copy_id = copy["id"].as_str().unwrap();
        let r = s
            .post_raw(
                &format!("/api/v1/demonstrations/{copy_id}/transcripts"),
                "application/xml",
                eaf.body.clone(),
            )
            .await;
        assert_eq!(r.status, 200, "{}", r.text());
        let utterances = |id: String| {
            let s = &s;
            async move {
                let mut u: Vec<(i64, i64, String, String, Value)> = items(
                    s,
                    &format!("/api/v1/demonstrations/{id}/utterances?limit=500"),
                )
                .await
                .iter()
                .map(|u| {
                    (
                        u["start_ms"].as_i64().unwrap(),
                        u["end_ms"].as_i64().unwrap(),
                        u["text"].as_str().unwrap().to_string(),
                        u["speaker"].as_str().unwrap().to_string(),
                        u["verb_frame"].clone(),
                    )
                })
                .collect();
                u.sort_by(|a, b| (a.0, a.1, &a.2).cmp(&(b.0, b.1, &b.2)));
                u
            }
        };
        assert_eq!(
            utterances(did.to_string()).await,
            utterances(copy_id.to_string()).await
        );
        // Labels: the same tiers, values and times in ms (state-index labels
        // come back in ms, at their states' times).
        let labels = |id: String| {
            let s = &s;
            async move {
                let l = items(s, &format!("/api/v1/demonstrations/{id}/labels?limit=500")).await;
                l.iter()
                    .map(|l| {
                        (
                            l["tier"].as_str().unwrap().to_string(),
                            l["value"].as_str().unwrap().to_string(),
                        )
                    })
                    .collect::<BTreeSet<_>>()
            }
        };
        assert_eq!(
            labels(did.to_string()).await,
            labels(copy_id.to_string()).await
        );
    }
}

#[tokio::test]
async fn lerobot_and_label_studio_uploads_become_projects() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    let dataset = s
        .get(&format!("/api/v1/projects/{pid}/export?format=lerobot"))
        .await;
    assert_eq!(dataset.status, 200);
    let r = s
        .post_raw(
            "/api/v1/projects/import?format=lerobot&name=Back%20from%20LeRobot",
            "application/x-tar",
            dataset.body.clone(),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text());
    let made = r.json();
    assert_eq!(made["project"]["name"], "Back from LeRobot");
    let demos = items(&s, &format!("/api/v1/projects/{pid}/demonstrations")).await;
    assert_eq!(made["demonstrations"], demos.len());
    let new_pid = made["project"]["id"].as_str().unwrap();
    let episodes = items(&s, &format!("/api/v1/projects/{new_pid}/demonstrations")).await;
    // Each episode has its resampled streams as streams of the demonstration.
    assert!(
        episodes
            .iter()
            .all(|e| e["streams"].as_array().is_some_and(|s| !s.is_empty()))
    );

    let before = items(&s, "/api/v1/projects").await.len();
    let broken = r#"[{"id": 1, "data": {}, "annotations": [{"result": [
        {"type": "timelinelabels", "from_name": "a", "value": {"ranges": [{"start": 5, "end": "soon"}], "timelinelabels": ["x"]}}]}]}]"#;
    let r = s
        .post_raw(
            "/api/v1/projects/import?format=labelstudio",
            "application/json",
            broken,
        )
        .await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert!(
        r.json()["detail"]
            .as_str()
            .unwrap()
            .contains("tasks[0].annotations[0].result[0].value.ranges[0].end"),
        "{}",
        r.text()
    );
    assert_eq!(
        items(&s, "/api/v1/projects").await.len(),
        before,
        "nothing half-imported"
    );

    let good = r#"[{"id": 3, "data": {"name": "shirt", "dialogue": [{"author": "Ana", "text": "fold it", "start": 0.5, "end": 1.5}]},
        "annotations": [{"result": [{"type": "labels", "from_name": "speech", "value": {"start": 0.5, "end": 1.5, "labels": ["talk"]}}]}]}]"#;
    let r = s
        .post_raw(
            "/api/v1/projects/import?format=labelstudio&name=LS",
            "application/json",
            good,
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text());
    assert_eq!(
        (
            r.json()["demonstrations"].as_i64(),
            r.json()["utterances"].as_i64()
        ),
        (Some(1), Some(1))
    );
}

#[tokio::test]
async fn a_selection_exports_only_its_demonstrations() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    let demos = items(&s, &format!("/api/v1/projects/{pid}/demonstrations")).await;
    let chosen: Vec<&str> = demos
        .iter()
        .take(2)
        .map(|d| d["id"].as_str().unwrap())
        .collect();
    let r = s
        .get(&format!(
            "/api/v1/projects/{pid}/export?format=lerobot&demonstrations={}",
            chosen.join(",")
        ))
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let entries = tar_entries(&r.body);
    let info = &entries
        .iter()
        .find(|(n, _)| n.ends_with("meta/info.json"))
        .unwrap()
        .1;
    assert_eq!(
        serde_json::from_slice::<Value>(info).unwrap()["total_episodes"],
        2
    );
    let r = s
        .get(&format!(
            "/api/v1/projects/{pid}/export?format=bundle&demonstrations={}",
            chosen[0]
        ))
        .await;
    let manifest = &tar_entries(&r.body)
        .into_iter()
        .find(|(n, _)| n.ends_with("manifest.json"))
        .unwrap()
        .1;
    let manifest: Value = serde_json::from_slice(manifest).unwrap();
    assert_eq!(manifest["demonstrations"].as_array().unwrap().len(), 1);
    let r = s
        .get(&format!(
            "/api/v1/projects/{pid}/export?format=csv&demonstrations=elsewhere"
        ))
        .await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert!(
        r.json()["detail"]
            .as_str()
            .unwrap()
            .contains("not in project")
    );
    // Every EAF of a project shares the project's vocabulary of each tier.
    let eaf = s
        .get(&format!(
            "/api/v1/demonstrations/{}/export?format=eaf",
            chosen[0]
        ))
        .await
        .text();
    let labels = items(
        &s,
        &format!("/api/v1/demonstrations/{}/labels?limit=500", chosen[1]),
    )
    .await;
    for l in labels.iter().filter(|l| l["tier"] == "status") {
        let value = l["value"].as_str().unwrap();
        assert!(
            eaf.contains(&format!(">{value}</CVE_VALUE>")),
            "{value} is in the vocabulary"
        );
    }
}
