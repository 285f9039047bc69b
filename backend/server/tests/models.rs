//! A learn-aog job over HTTP on the sample project, then the model it stored:
//! listed, read, with the graph's nodes and edges.

mod common;

use common::TestServer;
use serde_json::json;

#[tokio::test]
async fn a_learning_job_stores_a_model_with_its_graph() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;

    let refused = s.post("/api/v1/jobs", json!({"kind": "learn-aog"})).await;
    assert_eq!(refused.status, 400);
    assert!(
        refused.json()["detail"]
            .as_str()
            .unwrap()
            .contains("project_id")
    );

    let job = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "learn-aog", "project_id": pid, "config": {"lambda": 0.5, "beam": 2}}),
        )
        .await;
    assert_eq!(job.status, 202, "{}", job.text());
    let done = s.finish_job(job.json()).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let model_id = done["model_id"].as_str().unwrap().to_string();

    let list = s
        .get(&format!("/api/v1/models?project_id={pid}"))
        .await
        .json();
    assert_eq!(list["items"].as_array().unwrap().len(), 1);
    assert_eq!(
        list["items"][0]["training_data"].as_array().unwrap().len(),
        10
    );
    let m = s.get(&format!("/api/v1/models/{model_id}")).await.json();
    assert_eq!(
        (m["kind"].as_str(), m["version"].as_i64()),
        (Some("aog"), Some(1))
    );
    assert_eq!(m["config"]["aog"]["induction"]["lambda"], 0.5);
    let nodes = m["nodes"].as_array().unwrap();
    let edges = m["edges"].as_array().unwrap();
    assert_eq!(nodes.iter().filter(|n| n["root"] == true).count(), 1);
    for or in nodes.iter().filter(|n| n["kind"] == "or") {
        let sum: f64 = edges
            .iter()
            .filter(|e| e["from"] == or["id"])
            .map(|e| e["probability"].as_f64().unwrap())
            .sum();
        assert!(
            (sum - 1.0).abs() < 1e-9,
            "branches of {} sum to {sum}",
            or["id"]
        );
    }
    assert!(
        edges
            .iter()
            .all(|e| nodes.iter().any(|n| n["id"] == e["to"]))
    );

    let bad = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "learn-aog", "project_id": pid, "config": {"lamda": 1}}),
        )
        .await;
    assert_eq!(bad.status, 400, "a misspelt setting is refused at the door");
    assert!(
        bad.json()["detail"].as_str().unwrap().contains("lamda"),
        "{}",
        bad.text()
    );
    assert_eq!(s.get("/api/v1/models/nope").await.status, 404);
}
