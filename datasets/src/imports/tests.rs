use super::{labelstudio, lerobot};
use crate::export::lerobot::{LeRobotWriter, Plan, StreamFeature, VideoFeature};
use crate::export::tests::generated;
use serde_json::{Value, json};
use std::path::Path;

fn write_dataset(dir: &Path, video: Option<&Path>) -> Vec<crate::export::DemoRecord> {
    let plan = Plan {
        fps: 10.0,
        streams: vec![StreamFeature {
            stream: "states".into(),
            dim: 2,
            names: vec!["a".into(), "b".into()],
        }],
        video: video.map(|_| VideoFeature {
            key: "observation.images.camera".into(),
            width: 8,
            height: 8,
            codec: "vp9".into(),
        }),
        subtask_tier: Some("action".into()),
        robot_type: None,
    };
    let mut w = LeRobotWriter::create(dir, plan).unwrap();
    let demos: Vec<_> = (10..14).map(generated).collect();
    for d in &demos {
        w.add(d, video).unwrap();
    }
    w.finish().unwrap();
    demos
}

fn edit_info(dir: &Path, edit: impl FnOnce(&mut Value)) {
    let path = dir.join("meta/info.json");
    let mut info: Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    edit(&mut info);
    std::fs::write(path, serde_json::to_vec(&info).unwrap()).unwrap();
}

fn import_error(dir: &Path) -> String {
    let out = tempfile::tempdir().unwrap();
    lerobot::to_bundle(dir, &out.path().join("b"), "x", None)
        .map(|_| ())
        .unwrap_err()
        .to_string()
}

#[test]
fn a_lerobot_export_reads_back_as_a_valid_bundle() {
    let data = tempfile::tempdir().unwrap();
    let fake_video = data.path().join("v.mp4");
    std::fs::write(&fake_video, b"not really a video").unwrap();
    let demos = write_dataset(&data.path().join("ds"), Some(&fake_video));
    let out = tempfile::tempdir().unwrap();
    let bundle_dir = out.path().join("bundle");
    let (manifest, notes) =
        lerobot::to_bundle(&data.path().join("ds"), &bundle_dir, "round trip", None).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    assert_eq!(manifest.demonstrations.len(), demos.len());
    let bundle =
        crate::bundle::read(&bundle_dir).expect("the bundle passes the bundle reader's checks");
    for (d, (entry, original)) in bundle
        .manifest
        .demonstrations
        .iter()
        .zip(&demos)
        .enumerate()
    {
        let frames = ((original.duration_ms() as f64 / 100.0).round() as usize).max(1);
        let states = &bundle.streams[d][0];
        assert_eq!(entry.streams[0].name, "states");
        assert_eq!(states.samples.t_ms.len(), frames, "one sample per frame");
        assert_eq!(
            states.schema.as_deref(),
            Some(&["a".to_string(), "b".to_string()][..])
        );
        assert!(
            entry.video.is_some(),
            "the episode's own video file is copied"
        );
        // Every utterance is one of the episode's tasks (its spoken texts).
        for u in &entry.utterances {
            assert!(
                original.utterances.iter().any(|o| o.text == u.text) || u.text == original.name,
                "{u:?}"
            );
        }
        // Subtasks come back as labels of the action tier's values.
        for l in &entry.labels {
            assert_eq!(l.tier, "subtask");
            assert!(
                original
                    .labels
                    .iter()
                    .any(|o| o.tier == "action" && o.value == l.value)
            );
        }
    }
}

#[test]
fn broken_lerobot_datasets_are_refused_with_where() {
    let data = tempfile::tempdir().unwrap();
    let fake_video = data.path().join("v.mp4");
    std::fs::write(&fake_video, b"x").unwrap();
    let fresh = |name: &str| {
        let dir = data.path().join(name);
        write_dataset(&dir, Some(&fake_video));
        dir
    };
    let dir = fresh("version");
    edit_info(&dir, |i| i["codebase_version"] = json!("v2.1"));
    assert!(import_error(&dir).contains("only LeRobot v3.0"));

    let dir = fresh("enormous");
    edit_info(&dir, |i| i["total_frames"] = json!(1u64 << 62));
    assert!(
        import_error(&dir).contains("more than this importer takes"),
        "{}",
        import_error(&dir)
    );

    let dir = fresh("count");
    edit_info(&dir, |i| i["total_episodes"] = json!(3));
    assert!(import_error(&dir).contains("total_episodes is 3"));

    let dir = fresh("schema");
    edit_info(&dir, |i| {
        i["features"]["observation.force"] =
            json!({"dtype": "float32", "shape": [3], "names": null})
    });
    let e = import_error(&dir);
    assert!(
        e.contains("observation.force") && e.contains("schema mismatch"),
        "{e}"
    );

    let dir = fresh("shape");
    edit_info(&dir, |i| {
        i["features"]["observation.states"]["shape"] = json!([3])
    });
    assert!(import_error(&dir).contains("schema mismatch"));

    // A faster clock than the data: the frames no longer fit their video.
    let dir = fresh("video");
    edit_info(&dir, |i| i["fps"] = json!(2.0));
    let e = import_error(&dir);
    assert!(e.contains("need") && e.contains("of video"), "{e}");

    let dir = fresh("missing");
    std::fs::remove_file(dir.join("data/chunk-000/file-000.parquet")).unwrap();
    assert!(import_error(&dir).contains("data/chunk-000/file-000.parquet"));

    let dir = fresh("garbage");
    std::fs::write(dir.join("meta/tasks.parquet"), b"PAR1 not really").unwrap();
    assert!(import_error(&dir).contains("meta/tasks.parquet"));
}

/// The header's path templates name files of the upload and nothing else:
/// an absolute path, a `..` or a link out of the dataset is refused before
/// anything is read (the probe copied the server's own database this way).
#[test]
fn lerobot_paths_are_confined_to_the_dataset() {
    let data = tempfile::tempdir().unwrap();
    let secret = data.path().join("secret.db");
    std::fs::write(&secret, b"the server's database").unwrap();
    let fake_video = data.path().join("v.mp4");
    std::fs::write(&fake_video, b"x").unwrap();
    let fresh = |name: &str| {
        let dir = data.path().join(name);
        write_dataset(&dir, Some(&fake_video));
        dir
    };
    let dir = fresh("absolute_video");
    let target = secret.display().to_string();
    edit_info(&dir, |i| i["video_path"] = json!(target));
    let e = import_error(&dir);
    assert!(e.contains("is absolute"), "{e}");

    let dir = fresh("parent_video");
    edit_info(&dir, |i| i["video_path"] = json!("../secret.db"));
    let e = import_error(&dir);
    assert!(e.contains("leaves the bundle"), "{e}");

    let dir = fresh("parent_data");
    edit_info(&dir, |i| {
        i["data_path"] = json!("data/../../secret.db{chunk_index:03d}{file_index:03d}")
    });
    let e = import_error(&dir);
    assert!(e.contains("leaves the bundle"), "{e}");

    let dir = fresh("linked_video");
    std::os::unix::fs::symlink(&secret, dir.join("linked.mp4")).unwrap();
    edit_info(&dir, |i| i["video_path"] = json!("linked.mp4"));
    let e = import_error(&dir);
    assert!(e.contains("goes through a link"), "{e}");

    let dir = fresh("linked_folder");
    std::fs::rename(dir.join("videos"), data.path().join("elsewhere")).unwrap();
    std::os::unix::fs::symlink(data.path().join("elsewhere"), dir.join("videos")).unwrap();
    let e = import_error(&dir);
    assert!(e.contains("goes through a link"), "{e}");
}

const LABEL_STUDIO: &str = r#"[
  {"id": 7, "data": {"video": "/data/upload/1/fold.mp4", "name": "fold 1",
    "dialogue": [{"author": "teacher", "text": "fold the left sleeve", "start": 1.0, "end": 2.5},
                 {"author": "teacher", "text": "now the right one", "start": 3.0, "end": 4.0}]},
   "annotations": [
     {"was_cancelled": true, "result": [{"type": "labels", "from_name": "x", "value": {"start": 0, "end": 1, "labels": ["ignored"]}}]},
     {"result": [
       {"id": "a", "type": "timelinelabels", "from_name": "actions", "to_name": "video",
        "value": {"ranges": [{"start": 1, "end": 24}, {"start": 49, "end": 72}], "timelinelabels": ["fold"]}},
       {"id": "b", "type": "labels", "from_name": "sounds", "to_name": "audio",
        "value": {"start": 0.5, "end": 1.25, "channel": 0, "labels": ["speech"]}},
       {"id": "c", "type": "textarea", "from_name": "transcript", "to_name": "audio",
        "value": {"start": 5.0, "end": 6.0, "text": ["then fold it in half"]}},
       {"id": "d", "type": "paragraphlabels", "from_name": "acts", "to_name": "dialogue",
        "value": {"start": "0", "end": "1", "startOffset": 0, "endOffset": 17, "paragraphlabels": ["instruction"]}},
       {"id": "e", "type": "choices", "from_name": "quality", "value": {"choices": ["good"]}}
     ]}
   ]},
  {"id": 8, "data": {"video": "/data/upload/1/fold2.mp4"}, "annotations": []}
]"#;

#[test]
fn a_label_studio_export_becomes_demonstrations() {
    let m = labelstudio::to_manifest(LABEL_STUDIO.as_bytes(), "from LS", 24.0).unwrap();
    assert_eq!(m.demonstrations.len(), 2);
    let d = &m.demonstrations[0];
    assert_eq!(d.name, "fold 1");
    assert_eq!(m.demonstrations[1].name, "task 8");
    let u: Vec<(i64, i64, &str, &str)> = d
        .utterances
        .iter()
        .map(|u| (u.start_ms, u.end_ms, u.text.as_str(), u.speaker.as_str()))
        .collect();
    assert_eq!(
        u,
        vec![
            (1000, 2500, "fold the left sleeve", "teacher"),
            (3000, 4000, "now the right one", "teacher"),
            (5000, 6000, "then fold it in half", ""),
        ]
    );
    let l: Vec<(&str, i64, i64, &str)> = d
        .labels
        .iter()
        .map(|l| (l.tier.as_str(), l.start, l.end, l.value.as_str()))
        .collect();
    assert_eq!(
        l,
        vec![
            // Frames 1–24 at 24 fps: the first second; 49–72: the third.
            ("actions", 0, 1000, "fold"),
            ("actions", 2000, 3000, "fold"),
            ("sounds", 500, 1250, "speech"),
            ("acts", 1000, 4000, "instruction"),
        ]
    );
}

#[test]
fn broken_label_studio_exports_say_where() {
    let e = labelstudio::to_manifest(b"[{\"id\": 1,", "x", 24.0).unwrap_err();
    assert!(e.problems[0].line.is_some(), "{e}");
    let e = labelstudio::to_manifest(b"{\"tasks\": 3}", "x", 24.0).unwrap_err();
    assert!(e.to_string().contains("list of tasks"));
    let bad_range =
        LABEL_STUDIO.replace(r#"{"start": 49, "end": 72}"#, r#"{"start": 72, "end": -3}"#);
    let e = labelstudio::to_manifest(bad_range.as_bytes(), "x", 24.0)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("tasks[0].annotations[1].result[0].value.ranges[1].end"),
        "{e}"
    );
    let bad_paragraph = LABEL_STUDIO.replace(
        r#""end": "1", "startOffset""#,
        r#""end": "9", "startOffset""#,
    );
    let e = labelstudio::to_manifest(bad_paragraph.as_bytes(), "x", 24.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("names no paragraph"), "{e}");
    let no_value = LABEL_STUDIO.replace(r#""value": {"choices": ["good"]}"#, r#""nothing": 1"#);
    let e = labelstudio::to_manifest(no_value.as_bytes(), "x", 24.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("result[4]") && e.contains("no value"), "{e}");
    assert!(labelstudio::to_manifest(b"[]", "x", 0.0).is_err());
}
