//! The tactile-glove studio over HTTP: a glove demonstration's view, the
//! segmentation and T-AOG jobs and the tiers they write, the T-AOG in the
//! model inspector's graph form, and importing jAOG's OpenBottle files.

mod common;

use common::TestServer;
use serde_json::{Value, json};
use taskstudio_datasets::glove::{GloveConfig, simulate, write_bundle};

/// Imports `per_bottle` simulated demonstrations of each bottle; the project's id.
async fn glove_project(s: &TestServer, per_bottle: usize) -> String {
    let dir = tempfile::tempdir().unwrap();
    let bundle = dir.path().join("glove");
    let config = GloveConfig {
        demonstrations_per_bottle: per_bottle,
        ..Default::default()
    };
    write_bundle(&bundle, &simulate(&config, 2018)).unwrap();
    taskstudio::io::bundle::import(&s.state.store, &bundle, "test")
        .await
        .unwrap()
        .project
        .id
}

async fn demonstrations(s: &TestServer, project: &str) -> Vec<Value> {
    s.get(&format!(
        "/api/v1/projects/{project}/demonstrations?limit=100"
    ))
    .await
    .json()["items"]
        .as_array()
        .unwrap()
        .clone()
}

async fn tier(s: &TestServer, demo: &str, tier: &str) -> Vec<Value> {
    let all = s
        .get(&format!("/api/v1/demonstrations/{demo}/labels?limit=500"))
        .await
        .json();
    all["items"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| l["tier"] == tier)
        .cloned()
        .collect()
}

async fn run_job(s: &TestServer, body: Value) -> Value {
    let r = s.post("/api/v1/jobs", body).await;
    assert_eq!(r.status, 202, "{}", r.text());
    let job = s.finish_job(r.json()).await;
    assert_eq!(job["status"], "succeeded", "{job}");
    job
}

#[tokio::test]
async fn the_glove_view_has_the_channels_and_the_hand() {
    let s = TestServer::start().await;
    let project = glove_project(&s, 1).await;
    let demo = demonstrations(&s, &project).await[0]["id"]
        .as_str()
        .unwrap()
        .to_string();
    let v = s
        .get(&format!("/api/v1/demonstrations/{demo}/glove?rate_hz=10"))
        .await;
    assert_eq!(v.status, 200, "{}", v.text());
    let v = v.json();
    let t = v["t_ms"].as_array().unwrap();
    assert!(t.len() > 20);
    // At about 10 Hz.
    let gap = t[1].as_i64().unwrap() - t[0].as_i64().unwrap();
    assert!((80..=120).contains(&gap), "{gap} ms between frames");
    assert_eq!(v["pose"]["names"].as_array().unwrap().len(), 48);
    assert_eq!(v["pose"]["values"].as_array().unwrap().len(), 48);
    assert_eq!(v["force"]["values"].as_array().unwrap().len(), 26);
    assert_eq!(v["force"]["values"][0].as_array().unwrap().len(), t.len());
    let forces_in_range = v["force"]["values"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|c| c.as_array().unwrap())
        .all(|x| (0.0..1.0).contains(&x.as_f64().unwrap()));
    assert!(forces_in_range);
    let points = v["hand"]["points"].as_array().unwrap();
    assert_eq!(points.len(), t.len());
    assert_eq!(points[0].as_array().unwrap().len(), 21);
    // Every bone of the hand is a few centimetres long, in every frame.
    for frame in points {
        let p = |i: usize| -> Vec<f64> {
            frame[i]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        };
        for bone in v["hand"]["bones"].as_array().unwrap() {
            let (a, b) = (
                p(bone[0].as_u64().unwrap() as usize),
                p(bone[1].as_u64().unwrap() as usize),
            );
            let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            assert!((0.01..0.11).contains(&d), "a bone of {d} m");
        }
    }
    // A demonstration without a glove is a 404 that says so.
    let (_, plain) = s.project_with_demonstration().await;
    let r = s
        .get(&format!("/api/v1/demonstrations/{plain}/glove"))
        .await;
    assert_eq!(r.status, 404);
    assert!(r.text().contains("glove_pose"), "{}", r.text());
}

#[tokio::test]
async fn segmentation_then_a_taog_write_their_tiers_and_a_model() {
    let s = TestServer::start().await;
    let project = glove_project(&s, 2).await;
    let demos = demonstrations(&s, &project).await;
    assert_eq!(demos.len(), 6);
    let job = run_job(
        &s,
        json!({"kind": "segment-glove", "project_id": project, "config": {"k": 5}}),
    )
    .await;
    let result = &job["result"];
    assert_eq!(result["demonstrations"], 6);
    let accuracy = result["accuracy"].as_f64().unwrap();
    assert!((0.2..=1.0).contains(&accuracy), "{result}");
    let first = demos[0]["id"].as_str().unwrap();
    let events = tier(&s, first, "events").await;
    assert!(!events.is_empty());
    assert!(events.iter().all(|l| l["source"] == "aca"));
    // Spans tile the demonstration in order.
    for w in events.windows(2) {
        assert_eq!(w[0]["end"], w[1]["start"]);
    }
    assert!(
        events
            .iter()
            .all(|l| l["value"].as_str().unwrap().starts_with('e'))
    );

    // A teacher's correction on the events tier is what the grammar learns from.
    let label = &events[0];
    let r = s
        .patch(
            &format!("/api/v1/labels/{}", label["id"].as_str().unwrap()),
            Some(&format!("\"{}\"", label["revision"])),
            json!({"value": "e4"}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text());

    let job = run_job(
        &s,
        json!({"kind": "learn-taog", "project_id": project, "config": {"seed": 7}}),
    )
    .await;
    let model_id = job["model_id"].as_str().unwrap().to_string();
    let result = &job["result"];
    assert_eq!(result["strings"], 6);
    assert!(result["relabelled"].as_u64().is_some(), "{result}");
    let model = s.get(&format!("/api/v1/models/{model_id}")).await.json();
    assert_eq!(model["kind"], "taog");
    // The grammar covers the strings it was learned from, the corrected one included.
    assert_eq!(model["metrics"]["parsed"], 6, "{}", model["metrics"]);
    let corpus = model["body"]["corpus"].as_array().unwrap();
    assert_eq!(corpus[0][0], "e4");
    let nodes = model["nodes"].as_array().unwrap();
    assert_eq!(nodes.iter().filter(|n| n["root"] == true).count(), 1);
    assert!(nodes.iter().any(|n| n["kind"] == "terminal"));
    assert!(nodes.iter().any(|n| n["kind"] == "or"));
    assert!(!model["edges"].as_array().unwrap().is_empty());
    // It exports as NLTK's PCFG text (the inspector's PCFG tab) and as SCFG text.
    let pcfg = s
        .get(&format!("/api/v1/models/{model_id}/export?format=pcfg"))
        .await;
    assert_eq!(pcfg.status, 200);
    let parsed = taskstudio_learn::grammar::Pcfg::parse(&pcfg.text()).unwrap();
    assert_eq!(
        parsed.rules.len(),
        model["metrics"]["rules"].as_u64().unwrap() as usize
    );
    let scfg = s
        .get(&format!("/api/v1/models/{model_id}/export?format=scfg"))
        .await;
    assert_eq!(scfg.text(), model["body"]["text"].as_str().unwrap());
    let refined = tier(&s, first, "events_taog").await;
    assert_eq!(refined.len(), events.len());
    assert!(refined.iter().all(|l| l["source"] == "taog"));

    // The same seed learns the same grammar.
    let again = run_job(
        &s,
        json!({"kind": "learn-taog", "project_id": project, "config": {"seed": 7, "refine": false}}),
    )
    .await;
    let other = s
        .get(&format!(
            "/api/v1/models/{}",
            again["model_id"].as_str().unwrap()
        ))
        .await
        .json();
    assert_eq!(other["body"]["text"], model["body"]["text"]);
}

#[tokio::test]
async fn learning_without_events_says_to_segment_first() {
    let s = TestServer::start().await;
    let project = glove_project(&s, 1).await;
    let r = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "learn-taog", "project_id": project}),
        )
        .await;
    let job = s.finish_job(r.json()).await;
    assert_eq!(job["status"], "failed");
    assert!(
        job["error"]
            .as_str()
            .unwrap_or_default()
            .contains("segment-glove"),
        "{job}"
    );
}

#[tokio::test]
async fn jaogs_openbottle_grammar_imports_and_scores_as_jaog_does() {
    let s = TestServer::start().await;
    let (project, _) = s.project_with_demonstration().await;
    let r = s
        .post(
            &format!("/api/v1/projects/{project}/taog/import"),
            json!({
                "grammar": taskstudio_datasets::openbottle::JAOG_GRAMMAR,
                "corpus": taskstudio_datasets::openbottle::CORPUS,
                "names": taskstudio_datasets::openbottle::NAMES,
            }),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text());
    let model = s
        .get(&format!(
            "/api/v1/models/{}",
            r.json()["id"].as_str().unwrap()
        ))
        .await
        .json();
    let m = &model["metrics"];
    assert_eq!(m["parsed"], 65, "{m}");
    assert_eq!(m["total"], 65);
    assert!(
        (m["loglik"].as_f64().unwrap() + 176.888).abs() < 1e-3,
        "{m}"
    );
    assert_eq!(
        (m["and_nodes"].as_u64(), m["or_nodes"].as_u64()),
        (Some(12), Some(25))
    );
    let nodes = model["nodes"].as_array().unwrap();
    assert!(
        nodes.iter().any(|n| n["label"] == "approach"),
        "named terminals"
    );

    // Without a grammar, one is induced from the corpus.
    let r = s
        .post(
            &format!("/api/v1/projects/{project}/taog/import"),
            json!({"corpus": taskstudio_datasets::openbottle::CORPUS}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text());
    let induced = s
        .get(&format!(
            "/api/v1/models/{}",
            r.json()["id"].as_str().unwrap()
        ))
        .await
        .json();
    assert_eq!(induced["config"]["source"], "induced");
    assert_eq!(induced["metrics"]["parsed"], 65);

    // A broken grammar says where.
    let broken =
        taskstudio_datasets::openbottle::JAOG_GRAMMAR.replacen("AndNode# 12", "AndNode# twelve", 1);
    let r = s
        .post(
            &format!("/api/v1/projects/{project}/taog/import"),
            json!({"grammar": broken}),
        )
        .await;
    assert_eq!(r.status, 400);
    assert!(r.text().contains("line"), "{}", r.text());
    let r = s
        .post(
            &format!("/api/v1/projects/{project}/taog/import"),
            json!({}),
        )
        .await;
    assert_eq!(r.status, 400);
}
