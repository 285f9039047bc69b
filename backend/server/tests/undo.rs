//! Undo and redo over HTTP, in the order the editor uses them.

mod common;

use common::TestServer;
use serde_json::json;

async fn end(s: &TestServer, list: &str) -> Option<i64> {
    s.get(list).await.json()["items"][0]["end_ms"].as_i64()
}

#[tokio::test]
async fn undo_and_redo_an_edit_over_http() {
    let s = TestServer::start().await;
    let (_, did) = s.project_with_demonstration().await;
    let created = s
        .post(
            &format!("/api/v1/demonstrations/{did}/utterances"),
            json!({"start_ms": 0, "end_ms": 900, "text": "fold"}),
        )
        .await;
    let uid = created.json()["id"].as_str().unwrap().to_string();
    let patched = s
        .patch(
            &format!("/api/v1/utterances/{uid}"),
            Some(&created.etag()),
            json!({"end_ms": 1500}),
        )
        .await;
    assert_eq!(patched.status, 200);
    let list = format!("/api/v1/demonstrations/{did}/utterances");
    let undo = s
        .post(&format!("/api/v1/demonstrations/{did}/undo"), json!({}))
        .await;
    assert_eq!(undo.status, 200, "{}", undo.text());
    assert_eq!(undo.json()["report"]["action"], "update");
    assert_eq!(end(&s, &list).await, Some(900));
    let redo = s
        .post(&format!("/api/v1/demonstrations/{did}/redo"), json!({}))
        .await
        .json();
    assert_eq!(redo["done"], true);
    assert_eq!(end(&s, &list).await, Some(1500));
    assert_eq!(
        s.post(&format!("/api/v1/demonstrations/{did}/redo"), json!({}))
            .await
            .json()["done"],
        false
    );
    // Undo twice: the edit, then the creation.
    s.post(&format!("/api/v1/demonstrations/{did}/undo"), json!({}))
        .await;
    let gone = s
        .post(&format!("/api/v1/demonstrations/{did}/undo"), json!({}))
        .await
        .json();
    assert_eq!(gone["report"]["action"], "delete");
    assert_eq!(end(&s, &list).await, None);
    assert_eq!(
        s.post("/api/v1/demonstrations/nope/undo", json!({}))
            .await
            .status,
        404
    );
}
