//! The OpenAPI document is generated from the code; `web/src/api/openapi.json`
//! is its snapshot, from which the web client's types are generated. This test
//! fails when the two differ. Refresh the snapshot with
//! `UPDATE_OPENAPI=1 cargo test -p taskstudio --test openapi` (or `make openapi`).

mod common;

#[tokio::test]
async fn the_web_snapshot_matches_the_generated_document() {
    let server = common::TestServer::start().await;
    let generated = taskstudio::app::openapi_json(&server.state);
    let snapshot_path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../web/src/api/openapi.json");
    if std::env::var_os("UPDATE_OPENAPI").is_some() {
        std::fs::write(&snapshot_path, &generated).unwrap();
        return;
    }
    let snapshot = std::fs::read_to_string(&snapshot_path).unwrap_or_default();
    assert!(
        snapshot == generated,
        "{} is stale: run `make openapi` and commit it",
        snapshot_path.display()
    );
}

#[tokio::test]
async fn the_document_describes_every_resource_path() {
    let server = common::TestServer::start().await;
    let doc: serde_json::Value =
        serde_json::from_str(&taskstudio::app::openapi_json(&server.state)).unwrap();
    let paths = doc["paths"].as_object().unwrap();
    for (path, methods) in [
        ("/api/v1/projects", &["get", "post"][..]),
        ("/api/v1/projects/{id}", &["get", "patch", "delete"]),
        ("/api/v1/projects/{id}/demonstrations", &["get", "post"]),
        ("/api/v1/demonstrations/{id}", &["get", "patch", "delete"]),
        ("/api/v1/demonstrations/{id}/media/{kind}", &["get", "put"]),
        (
            "/api/v1/demonstrations/{id}/streams/{name}",
            &["get", "put"],
        ),
        ("/api/v1/demonstrations/{id}/utterances", &["get", "post"]),
        ("/api/v1/utterances/{id}", &["patch", "delete"]),
        ("/api/v1/demonstrations/{id}/alignments", &["get", "post"]),
        ("/api/v1/alignments/{id}", &["patch", "delete"]),
        ("/api/v1/demonstrations/{id}/labels", &["get", "post"]),
        ("/api/v1/labels/{id}", &["patch", "delete"]),
        ("/api/v1/demonstrations/{id}/events", &["get"]),
    ] {
        let entry = paths
            .get(path)
            .unwrap_or_else(|| panic!("{path} is not documented"));
        for m in methods {
            assert!(entry.get(*m).is_some(), "{m} {path} is not documented");
        }
    }
    // The served document is the same one.
    let served = server.get("/api/v1/openapi.json").await;
    assert_eq!(served.status, 200);
    assert_eq!(
        served.json()["openapi"].as_str().map(|s| &s[..2]),
        Some("3.")
    );
}
