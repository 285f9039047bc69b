//! Bundles: export then import reproduces the same data; bad bundles import
//! nothing and say what is wrong.

mod common;

use serde_json::{Value, json};
use std::collections::HashMap;
use taskstudio::io::bundle as bundle_io;
use taskstudio_datasets::bundle::{self, MANIFEST, Manifest};
use taskstudio_storage::Store;

/// The manifest with every id replaced by its position, so two imports of
/// the same data compare equal.
fn normalised(m: &Manifest) -> Value {
    let mut v = serde_json::to_value(m).unwrap();
    v["project"]["id"] = Value::Null;
    let mut names: HashMap<String, String> = HashMap::new();
    for (d, demo) in v["demonstrations"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .enumerate()
    {
        demo["id"] = json!(format!("d{d}"));
        for key in ["utterances", "alignments", "labels"] {
            for (i, item) in demo[key].as_array_mut().unwrap().iter_mut().enumerate() {
                let new = format!("d{d}.{key}{i}");
                names.insert(item["id"].as_str().unwrap().to_string(), new.clone());
                item["id"] = json!(new);
            }
        }
        for a in demo["alignments"].as_array_mut().unwrap() {
            a["utterance_id"] = json!(names[a["utterance_id"].as_str().unwrap()]);
        }
    }
    v
}

async fn store(dir: &std::path::Path) -> Store {
    Store::open(dir, None).await.unwrap()
}

#[tokio::test]
async fn export_then_import_reproduces_the_data() {
    let work = tempfile::tempdir().unwrap();
    let sample = work.path().join("sample");
    taskstudio_datasets::sample::write_bundle(&sample, None).unwrap();
    // Give one demonstration media so blobs travel too.
    let mut m: Manifest =
        serde_json::from_slice(&std::fs::read(sample.join(MANIFEST)).unwrap()).unwrap();
    std::fs::create_dir_all(sample.join("media")).unwrap();
    let clip = common::media::webm_with_audio();
    std::fs::write(sample.join("media/clip.webm"), &clip).unwrap();
    m.demonstrations[0].video = Some(taskstudio_datasets::bundle::MediaEntry {
        path: "media/clip.webm".into(),
        media_type: "video/webm".into(),
        sha256: None,
    });
    std::fs::write(sample.join(MANIFEST), serde_json::to_vec(&m).unwrap()).unwrap();

    let a = store(&work.path().join("a")).await;
    let first = bundle_io::import(&a, &sample, "test").await.unwrap();
    let utterances: usize = m.demonstrations.iter().map(|d| d.utterances.len()).sum();
    assert_eq!(
        (first.demonstrations, first.utterances, first.media_files),
        (m.demonstrations.len(), utterances, 1)
    );
    bundle_io::export(&a, &first.project.id, &work.path().join("one.tar"))
        .await
        .unwrap();
    let exported = bundle::read(&work.path().join("one.tar")).unwrap().manifest;

    let b = store(&work.path().join("b")).await;
    let second = bundle_io::import(&b, &work.path().join("one.tar"), "test")
        .await
        .unwrap();
    let summary = bundle_io::export(&b, &second.project.id, &work.path().join("two"))
        .await
        .unwrap();
    let again = bundle::read(&work.path().join("two")).unwrap().manifest;
    assert_eq!(summary.demonstrations, again.demonstrations.len());

    assert_eq!(normalised(&exported), normalised(&again));
    // And both equal what went in, apart from what the export adds (hashes, paths).
    // (The studio lists labels by tier, so compare them as sets.)
    let source = normalised(&m);
    let out = normalised(&again);
    assert_eq!(source["project"]["name"], out["project"]["name"]);
    for key in ["utterances", "alignments", "labels"] {
        let strip = |v: &Value| {
            let mut items: Vec<String> = v
                .as_array()
                .unwrap()
                .iter()
                .map(|i| {
                    let mut i = i.clone();
                    i["id"] = Value::Null;
                    i.to_string()
                })
                .collect();
            items.sort();
            items
        };
        assert_eq!(
            strip(&source["demonstrations"][1][key]),
            strip(&out["demonstrations"][1][key]),
            "{key}"
        );
    }
    let sha = again.demonstrations[0]
        .video
        .as_ref()
        .unwrap()
        .sha256
        .clone()
        .unwrap();
    let bytes = std::fs::read(work.path().join("two").join(format!("media/{sha}.webm"))).unwrap();
    assert_eq!(bytes, clip);
    let (_, states_a) = a
        .stream(
            &a.demonstrations(&first.project.id, &Default::default(), &Default::default())
                .await
                .unwrap()
                .items[0]
                .id,
            "states",
        )
        .await
        .unwrap();
    let (_, states_b) = b
        .stream(
            &b.demonstrations(&second.project.id, &Default::default(), &Default::default())
                .await
                .unwrap()
                .items[0]
                .id,
            "states",
        )
        .await
        .unwrap();
    assert_eq!(states_a, states_b);
}

fn write_bundle(dir: &std::path::Path, manifest: Value, files: &[(&str, &[u8])]) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(
        dir.join(MANIFEST),
        serde_json::to_vec_pretty(&manifest).unwrap(),
    )
    .unwrap();
    for (p, body) in files {
        let path = dir.join(p);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, body).unwrap();
    }
}

#[tokio::test]
async fn bad_bundles_import_nothing() {
    let work = tempfile::tempdir().unwrap();
    let s = store(&work.path().join("db")).await;
    let demo = |video: &str| {
        json!({"format": "taskstudio-bundle", "version": 1, "project": {"name": "P"},
               "demonstrations": [{"id": "d", "name": "demo", "video": {"path": video, "media_type": "video/webm"},
                                   "utterances": [{"id": "u", "start_ms": 0, "end_ms": 5, "text": "t"}]}]})
    };
    // (name, manifest, files, what the error must say)
    type Case<'a> = (&'a str, Value, Vec<(&'a str, &'a [u8])>, &'a str);
    let mut cases: Vec<Case> = vec![
        (
            "escape",
            demo("../secret.webm"),
            vec![],
            "leaves the bundle",
        ),
        (
            "missing",
            demo("media/gone.webm"),
            vec![],
            "is missing from the bundle",
        ),
        (
            "duplicate",
            {
                let mut m = demo("media/v.webm");
                m["demonstrations"][0]["utterances"] = json!([{"id": "u", "start_ms": 0, "end_ms": 5, "text": "a"}, {"id": "u", "start_ms": 9, "end_ms": 10, "text": "b"}]);
                m
            },
            vec![("media/v.webm", b"v")],
            "duplicate id",
        ),
        (
            "times",
            {
                let mut m = demo("media/v.webm");
                m["demonstrations"][0]["utterances"][0]["end_ms"] = json!(-3);
                m
            },
            vec![("media/v.webm", b"v")],
            "before its start",
        ),
        (
            "hash",
            {
                let mut m = demo("media/v.webm");
                m["demonstrations"][0]["video"]["sha256"] = json!("0".repeat(64));
                m
            },
            vec![("media/v.webm", b"v")],
            "hashes to",
        ),
    ];
    // Media is probed before it is stored (where ffprobe is there to do it).
    if taskstudio_datasets::video::find_ffprobe().is_some() {
        cases.push((
            "not media",
            demo("media/v.webm"),
            vec![("media/v.webm", b"not really a video")],
            "demonstrations[0].video.path: path: ffprobe cannot read the file",
        ));
    }
    for (name, manifest, files, needle) in cases {
        let dir = work.path().join(name);
        write_bundle(&dir, manifest, &files);
        let err = bundle_io::import(&s, &dir, "test")
            .await
            .unwrap_err()
            .to_string();
        assert!(err.contains(needle), "{name}: {err}");
    }
    let bad_json = work.path().join("json");
    std::fs::create_dir_all(&bad_json).unwrap();
    std::fs::write(
        bad_json.join(MANIFEST),
        "{\"format\": \"taskstudio-bundle\",\n \"version\": }",
    )
    .unwrap();
    let err = bundle_io::import(&s, &bad_json, "test")
        .await
        .unwrap_err()
        .to_string();
    assert!(err.contains("line 2"), "{err}");

    assert!(
        s.projects(None, &Default::default())
            .await
            .unwrap()
            .items
            .is_empty()
    );
    assert_eq!(s.event_count().await.unwrap(), 0, "nothing was written");
    assert!(s.referenced_blobs().await.unwrap().is_empty());
    // Checked before stored: a refused file never got a hash name.
    let hash_dirs = std::fs::read_dir(work.path().join("db/blobs"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().len() == 2)
        .count();
    assert_eq!(hash_dirs, 0, "a refused file was stored");
}
