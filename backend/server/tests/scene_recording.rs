//! Recording a project's meshcat scene into a demonstration over HTTP: the
//! transforms drawn while it runs become a `meshcat_poses` stream (16 matrix
//! values per moved path), one recording at a time, and the demonstration
//! then has a 3D replay (a WebSocket); one with neither that nor joints has
//! none. A bundle carries the recorded scene with the stream.

mod common;

use common::TestServer;
use serde_json::json;
use std::io::Read;

/// A bundle's files that end in `suffix`, with their bytes.
fn files_ending(tar: &[u8], suffix: &str) -> Vec<(String, Vec<u8>)> {
    let mut archive = tar::Archive::new(tar);
    let mut out = Vec::new();
    for entry in archive.entries().unwrap() {
        let mut entry = entry.unwrap();
        let path = entry.path().unwrap().display().to_string();
        if path.ends_with(suffix) {
            let mut body = Vec::new();
            entry.read_to_end(&mut body).unwrap();
            out.push((path, body));
        }
    }
    out
}

#[tokio::test]
async fn a_recording_stores_the_transforms_drawn_while_it_ran() {
    let s = TestServer::start().await;
    let (p, d) = s.project_with_demonstration().await;
    let recording = format!("/api/v1/projects/{p}/scene/recording");
    assert_eq!(s.get(&recording).await.status, 404);
    assert_eq!(s.delete(&recording, None).await.status, 404);
    // Nothing to replay yet.
    let r = s.get(&format!("/api/v1/demonstrations/{d}/scene")).await;
    assert_eq!(r.status, 404, "{}", r.text());

    // Another project's demonstration, and a bad stream name, are refused.
    let (_, other) = s.project_with_demonstration().await;
    let r = s.post(&recording, json!({"demonstration_id": other})).await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert_eq!(r.json()["field"], "demonstration_id");
    let r = s
        .post(&recording, json!({"demonstration_id": d, "stream": "a b"}))
        .await;
    assert_eq!(r.status, 400, "{}", r.text());

    let r = s.post(&recording, json!({"demonstration_id": d})).await;
    assert_eq!(r.status, 201, "{}", r.text());
    assert_eq!(r.json()["stream"], "meshcat");
    let r = s.post(&recording, json!({"demonstration_id": d})).await;
    assert_eq!(r.status, 409, "{}", r.text());

    // Drawing the robot and moving its arms sets transforms in the scene.
    let pose = format!("/api/v1/projects/{p}/robot/pose");
    let r = s.post(&pose, json!({"flags": "green-red"})).await;
    assert_eq!(r.status, 204, "{}", r.text());
    tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    let r = s
        .post(&pose, json!({"joints": {"left": 0.8, "right": -0.8}}))
        .await;
    assert_eq!(r.status, 204, "{}", r.text());
    let state = s.get(&recording).await.json();
    assert_eq!(state["transforms"], 4, "{state}");

    let r = s.delete(&recording, None).await;
    assert_eq!(r.status, 200, "{}", r.text());
    let summary = r.json();
    assert_eq!(summary["kind"], "meshcat_poses");
    assert_eq!(summary["dim"], 32, "both arms: {summary}");
    assert_eq!(summary["schema"][0], "/meshcat/robot/left_arm[0]");
    assert!(summary["n_samples"].as_i64().unwrap() >= 2, "{summary}");
    let stream = s
        .get(&format!("/api/v1/demonstrations/{d}/streams/meshcat"))
        .await
        .json();
    let last = stream["values"].as_array().unwrap().last().unwrap().clone();
    // The left arm raised: its x axis (column 0) points up (z > 0.9).
    assert!(last[2].as_f64().unwrap() > 0.9, "{last}");

    // The demonstration now has a replay, served as a WebSocket only.
    let r = s.get(&format!("/api/v1/demonstrations/{d}/scene")).await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert!(r.text().contains("WebSocket"));

    // A bundle carries the scene beside the stream, and its import keeps it.
    let bundle = s
        .get(&format!("/api/v1/projects/{p}/export?format=bundle"))
        .await;
    assert_eq!(bundle.status, 200, "{}", bundle.text());
    let scenes = files_ending(&bundle.body, ".scene");
    assert_eq!(scenes.len(), 1, "one recorded stream");
    let scene = &scenes[0].1;
    // The robot's parts, each a whole command.
    let commands = taskstudio_datasets::scene::unpack_commands(scene).unwrap();
    assert!(commands.len() >= 6, "{} commands", commands.len());
    let r = s
        .post_raw(
            "/api/v1/projects/import?format=bundle",
            "application/x-tar",
            bundle.body.to_vec(),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text());
    let copy = r.json()["project"]["id"].as_str().unwrap().to_string();
    let again = s
        .get(&format!("/api/v1/projects/{copy}/export?format=bundle"))
        .await;
    assert_eq!(files_ending(&again.body, ".scene")[0].1, *scene);
}

#[tokio::test]
async fn a_recording_in_which_nothing_moved_stores_nothing() {
    let s = TestServer::start().await;
    let (p, d) = s.project_with_demonstration().await;
    let recording = format!("/api/v1/projects/{p}/scene/recording");
    let r = s.post(&recording, json!({"demonstration_id": d})).await;
    assert_eq!(r.status, 201, "{}", r.text());
    let r = s.delete(&recording, None).await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert!(r.text().contains("nothing moved"), "{}", r.text());
    // The recording is over either way.
    assert_eq!(s.get(&recording).await.status, 404);
    let demo = s.get(&format!("/api/v1/demonstrations/{d}")).await.json();
    assert!(demo["streams"].as_array().unwrap().is_empty(), "{demo}");
}

#[tokio::test]
async fn a_joints_demonstration_has_a_replay() {
    let s = TestServer::start().await;
    let (_, d) = s.project_with_demonstration().await;
    let r = s
        .put_json(
            &format!("/api/v1/demonstrations/{d}/streams/joints"),
            json!({"t_ms": [0, 100], "values": [[-0.8, -0.8], [0.8, -0.8]]}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let r = s.get(&format!("/api/v1/demonstrations/{d}/scene")).await;
    assert_eq!(r.status, 400, "{}", r.text());
    // A one-armed joints stream cannot pose the robot.
    let r = s
        .put_json(
            &format!("/api/v1/demonstrations/{d}/streams/joints"),
            json!({"t_ms": [0], "values": [[0.1]]}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let r = s.get(&format!("/api/v1/demonstrations/{d}/scene")).await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert!(r.text().contains("2 dimensions"), "{}", r.text());
}
