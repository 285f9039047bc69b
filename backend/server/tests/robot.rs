//! The logic-words robot over HTTP: a train-rnn job stores an `rnn` model
//! (exported as the model file), the robot runs an instruction closed-loop
//! from it, refuses words it does not know and models of other kinds, and
//! a project's scene is a WebSocket only.

mod common;

use common::TestServer;
use serde_json::{Value, json};
use taskstudio_learn::rnn::{Lstm, ModelFile};

async fn project(s: &TestServer, name: &str) -> String {
    let r = s.post("/api/v1/projects", json!({"name": name})).await;
    assert_eq!(r.status, 201, "{}", r.text());
    r.json()["id"].as_str().unwrap().to_string()
}

/// A model trained for a few updates: enough to run, not to be right.
async fn train(s: &TestServer, project: &str) -> Value {
    train_task(s, project, "flag").await
}

async fn train_task(s: &TestServer, project: &str, task: &str) -> Value {
    let config = json!({"task": task, "situations": "one", "hidden_size": 8, "updates": 120,
        "batch": 4, "episodes": 2, "trials": 1});
    let r = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "train-rnn", "project_id": project, "config": config}),
        )
        .await;
    assert_eq!(r.status, 202, "{}", r.text());
    let job = s.finish_job(r.json()).await;
    assert_eq!(job["status"], "succeeded", "{job}");
    job
}

#[tokio::test]
async fn a_trained_model_runs_an_instruction_and_exports_as_a_model_file() {
    let s = TestServer::start().await;
    let p = project(&s, "flags").await;
    // No model yet: the robot says how to make one.
    let r = s
        .post(
            &format!("/api/v1/projects/{p}/robot/run"),
            json!({"instruction": "red up true"}),
        )
        .await;
    assert_eq!(r.status, 404, "{}", r.text());
    assert!(r.json()["detail"].as_str().unwrap().contains("train-rnn"));
    let robot = s.get(&format!("/api/v1/projects/{p}/robot")).await.json();
    assert!(robot["model"].is_null());
    assert_eq!(robot["arrangements"].as_array().unwrap().len(), 6);

    let job = train(&s, &p).await;
    let model_id = job["model_id"].as_str().unwrap().to_string();
    assert_eq!(job["result"]["updates"], 120);
    assert!(
        job["result"]["scores"]["trial_success"]["one"].is_number(),
        "{job}"
    );
    let model = s.get(&format!("/api/v1/models/{model_id}")).await.json();
    assert_eq!(model["kind"], "rnn");
    assert!(model["graph"].is_null(), "an rnn model has no graph");
    // One loss per 50 updates (the last chunk is 20).
    let loss = model["body"]["loss"].as_array().unwrap();
    assert_eq!(
        loss.iter()
            .map(|l| l[0].as_f64().unwrap())
            .collect::<Vec<_>>(),
        [50.0, 100.0, 120.0]
    );

    let r = s
        .get(&format!("/api/v1/models/{model_id}/export?format=json"))
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let file: ModelFile = serde_json::from_str(&r.text()).unwrap();
    let lstm = Lstm::try_from(&file).unwrap();
    assert_eq!(
        (lstm.input_size, lstm.hidden_size, lstm.output_size),
        (14, 8, 2)
    );

    let r = s
        .post(
            &format!("/api/v1/projects/{p}/robot/run"),
            json!({"instruction": "Red UP true", "flags": "red-blue", "steps_after": 8}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let run = r.json();
    assert_eq!(run["words"], json!(["red", "up", "true"]));
    assert_eq!(run["model_id"], model_id.as_str());
    // Three steps of waiting, three words, eight after; the first is the start (both DOWN).
    assert_eq!(run["last_word_step"], 5);
    let joints = run["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 3 + 3 + 8);
    assert_eq!(joints[0], json!([-0.8, -0.8]));
    assert!(
        joints
            .iter()
            .flat_map(|j| j.as_array().unwrap())
            .all(|v| v.as_f64().unwrap().abs() <= 1.0)
    );
    let robot = s.get(&format!("/api/v1/projects/{p}/robot")).await.json();
    assert_eq!(robot["model"]["id"], model_id.as_str());
}

#[tokio::test]
async fn the_robot_refuses_unknown_words_other_kinds_and_bad_flags() {
    let s = TestServer::start().await;
    let p = project(&s, "flags").await;
    train(&s, &p).await;
    let run = |body: Value| {
        let s = &s;
        let p = p.clone();
        async move {
            s.post(&format!("/api/v1/projects/{p}/robot/run"), body)
                .await
        }
    };
    let r = run(json!({"instruction": "red sideways true"})).await;
    assert_eq!(r.status, 400);
    let e = r.json();
    assert_eq!(e["field"], "instruction");
    let detail = e["detail"].as_str().unwrap();
    assert!(
        detail.contains("\"sideways\"") && detail.contains("red, green, blue, up, down"),
        "{detail}"
    );
    let r = run(json!({"instruction": "red up true", "flags": "red-red"})).await;
    assert_eq!(r.status, 400, "{}", r.text());
    let r = run(json!({"instruction": "red up true", "start": {"left": 3.0, "right": 0.0}})).await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert_eq!(r.json()["field"], "start.left");
    // The sample's And-Or graph is not a robot's model.
    let sample = s.import_sample().await;
    let aog = train_aog(&s, &sample).await;
    let r = run(json!({"instruction": "red up true", "model_id": aog})).await;
    assert_eq!(r.status, 404, "another project's model: {}", r.text());
    let r = s
        .post(
            &format!("/api/v1/projects/{sample}/robot/run"),
            json!({"instruction": "red up true", "model_id": aog}),
        )
        .await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert_eq!(r.json()["field"], "model_id");
    // Drawing the robot answers 204; the scene is a WebSocket, a plain GET is 400.
    let r = s
        .post(
            &format!("/api/v1/projects/{p}/robot/pose"),
            json!({"flags": "blue-green", "joints": {"left": 0.8, "right": -0.8}}),
        )
        .await;
    assert_eq!(r.status, 204, "{}", r.text());
    // A body is an object: serde would read the fields from an array too.
    let r = s
        .post(
            &format!("/api/v1/projects/{p}/robot/pose"),
            json!([null, null]),
        )
        .await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert!(r.json()["detail"].as_str().unwrap().contains("JSON object"));
    let r = s.get(&format!("/api/v1/projects/{p}/scene")).await;
    assert_eq!(r.status, 400, "{}", r.text());
    assert_eq!(
        r.header("content-type").as_deref(),
        Some("application/problem+json")
    );
}

#[tokio::test]
async fn a_bell_model_runs_from_home_and_each_task_keeps_its_own_model() {
    let s = TestServer::start().await;
    let p = project(&s, "bells").await;
    let flag_job = train(&s, &p).await;
    let job = train_task(&s, &p, "bell").await;
    let bell_id = job["model_id"].as_str().unwrap().to_string();
    let model = s.get(&format!("/api/v1/models/{bell_id}")).await.json();
    assert_eq!(model["body"]["task"], "bell");
    assert_eq!(model["body"]["vocabulary"][0], "hit");
    let points = model["body"]["pca"]["points"].as_array().unwrap();
    assert!(
        points[0]["action"].is_string()
            && points[0]["arrangement"]
                .as_str()
                .unwrap()
                .split('-')
                .count()
                == 3
    );
    let robot = s.get(&format!("/api/v1/projects/{p}/robot")).await.json();
    assert_eq!(robot["task"], "bell", "the newest model's task");
    let arrangements = robot["arrangements"].as_array().unwrap();
    assert_eq!(arrangements.len(), 6);
    assert!(
        arrangements
            .iter()
            .all(|a| a.as_str().unwrap().split('-').count() == 3)
    );
    let tasks = robot["tasks"].as_array().unwrap();
    assert_eq!(tasks[0]["model"]["id"], flag_job["model_id"]);
    assert_eq!(tasks[1]["model"]["id"], bell_id.as_str());
    assert!(
        tasks[1]["vocabulary"]
            .as_array()
            .unwrap()
            .contains(&json!("slowly"))
    );

    let run = |body: Value| {
        let s = &s;
        let p = p.clone();
        async move {
            s.post(&format!("/api/v1/projects/{p}/robot/run"), body)
                .await
        }
    };
    // The task named, the bells left to their default.
    let r = run(json!({"instruction": "hit not green quickly", "task": "bell"})).await;
    assert_eq!(r.status, 200, "{}", r.text());
    let out = r.json();
    assert_eq!(
        (out["task"].as_str(), out["model_id"].as_str()),
        (Some("bell"), Some(bell_id.as_str()))
    );
    assert_eq!(out["bells"], "red-green-blue");
    assert!(out.get("flags").is_none());
    assert_eq!(out["action_steps"], 16);
    // Three steps of waiting, four words, thirty after; ten joints a step, from home.
    assert_eq!(out["last_word_step"], 6);
    let joints = out["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 3 + 4 + 30);
    assert_eq!(joints[0], json!(vec![0.0; 10]));
    assert!(joints.iter().all(|j| j.as_array().unwrap().len() == 10));
    // The flag model still runs as the flag task's.
    let r = run(json!({"instruction": "red up true"})).await;
    assert_eq!(r.status, 200, "{}", r.text());
    assert_eq!(r.json()["model_id"], flag_job["model_id"]);
    assert_eq!(r.json()["joints"][0], json!([-0.8, -0.8]));

    // Each task hears its own words, and takes its own robot's settings.
    let r = run(json!({"instruction": "red up true", "task": "bell"})).await;
    assert_eq!(r.status, 400, "{}", r.text());
    let detail = r.json()["detail"].as_str().unwrap().to_string();
    assert!(
        detail.contains("\"up\"") && detail.contains("bell task's words are: hit, point"),
        "{detail}"
    );
    for (body, field) in [
        (
            json!({"instruction": "hit red slowly", "bells": "red-green-blue", "flags": "red-blue"}),
            "flags",
        ),
        (
            json!({"instruction": "hit red slowly", "task": "bell", "start": {"left": 0.0, "right": 0.0}}),
            "start",
        ),
        (
            json!({"instruction": "hit red slowly", "bells": "red-red-blue"}),
            "bells",
        ),
        (
            json!({"instruction": "red up true", "bells": "red-green-blue", "task": "flag"}),
            "bells",
        ),
        (
            json!({"instruction": "hit red slowly", "model_id": flag_job["model_id"], "task": "bell"}),
            "task",
        ),
    ] {
        let r = run(body.clone()).await;
        assert_eq!(r.status, 400, "{body}: {}", r.text());
        assert_eq!(r.json()["field"], field, "{body}");
    }
    // Drawing the bell robot: 204; it takes no flags.
    let pose = |body: Value| {
        let s = &s;
        let p = p.clone();
        async move {
            s.post(&format!("/api/v1/projects/{p}/robot/pose"), body)
                .await
        }
    };
    assert_eq!(pose(json!({"bells": "blue-red-green"})).await.status, 204);
    let r = pose(json!({"bells": "blue-red-green", "flags": "red-blue"})).await;
    assert_eq!((r.status, r.json()["field"].as_str()), (400, Some("flags")));
}

/// An AoG model of the sample (learned by its job); its id.
async fn train_aog(s: &TestServer, project: &str) -> String {
    let r = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "learn-aog", "project_id": project}),
        )
        .await;
    assert_eq!(r.status, 202, "{}", r.text());
    let job = s.finish_job(r.json()).await;
    assert_eq!(job["status"], "succeeded", "{job}");
    job["model_id"].as_str().unwrap().to_string()
}

#[tokio::test]
async fn another_site_cannot_open_a_scene_websocket() {
    let s = TestServer::start().await;
    let p = project(&s, "flags").await;
    let upgrade = |origin: &str| {
        s.client()
            .get(s.url(&format!("/api/v1/projects/{p}/scene")))
            .header("connection", "upgrade")
            .header("upgrade", "websocket")
            .header("sec-websocket-version", "13")
            .header("sec-websocket-key", "dGhlIHNhbXBsZSBub25jZQ==")
            .header("origin", origin.to_string())
    };
    let r = s.send(upgrade("http://evil.example")).await;
    assert_eq!(r.status, 403, "{}", r.text());
    let own = s.url("");
    let r = s.send(upgrade(own.trim_end_matches('/'))).await;
    assert_eq!(r.status, 101, "{}", r.text());
}
