//! The teaching loop over HTTP on the sample project: learn from eight
//! demonstrations, parse a ninth (a job), correct it in a dialogue (confirm,
//! relabel, merge, a refused answer, undo), and find the corrections as
//! labels with their provenance; plus model export, diff, soft delete and a
//! cross-validation job.

mod common;

use common::TestServer;
use serde_json::{Value, json};

async fn say(s: &TestServer, dialogue: &str, text: &str) -> Value {
    let r = s
        .post(
            &format!("/api/v1/dialogues/{dialogue}/turns"),
            json!({"text": text}),
        )
        .await;
    assert_eq!(r.status, 200, "{text:?}: {}", r.text());
    r.json()
}

/// The project's demonstration ids, sorted.
async fn demonstration_ids(s: &TestServer, pid: &str) -> Vec<String> {
    let demos = s
        .get(&format!("/api/v1/projects/{pid}/demonstrations"))
        .await
        .json();
    let mut ids: Vec<String> = demos["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["id"].as_str().unwrap().to_string())
        .collect();
    ids.sort();
    ids
}

#[tokio::test]
async fn learn_parse_correct_in_a_dialogue_and_undo() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    let ids = demonstration_ids(&s, &pid).await;
    let (train, held) = (ids[..8].to_vec(), ids[9].clone());

    let learned = s.finish_job(
        s.post(
            "/api/v1/jobs",
            json!({"kind": "learn-aog", "project_id": pid, "config": {"demonstration_ids": train}}),
        )
        .await
        .json(),
    )
    .await;
    assert_eq!(learned["status"], "succeeded", "{learned}");
    let model = learned["model_id"].as_str().unwrap().to_string();
    let m = s.get(&format!("/api/v1/models/{model}")).await.json();
    let occurrences = m["occurrences"].as_array().unwrap();
    assert!(!occurrences.is_empty());
    assert!(
        occurrences
            .iter()
            .all(|o| train.iter().any(|t| o["demonstration_id"] == *t))
    );

    // Parse the held-out demonstration (a job), and read the parse back.
    let no_model = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "parse", "demonstration_id": held, "config": {}}),
        )
        .await;
    assert_eq!(no_model.status, 400, "refused at the door");
    assert!(
        no_model.json()["detail"]
            .as_str()
            .unwrap()
            .contains("model_id"),
        "{}",
        no_model.text()
    );
    let parsed = s
        .finish_job(
            s.post(
                "/api/v1/jobs",
                json!({"kind": "parse", "demonstration_id": held, "config": {"model_id": model}}),
            )
            .await
            .json(),
        )
        .await;
    assert_eq!(parsed["status"], "succeeded", "{parsed}");
    let parse_id = parsed["result"]["parse_id"].as_str().unwrap();
    let p = s.get(&format!("/api/v1/parses/{parse_id}")).await.json();
    assert_eq!(p["model_id"], model.as_str());
    assert!(!p["trees"].as_array().unwrap().is_empty(), "{p}");
    let listed = s
        .get(&format!("/api/v1/parses?demonstration_id={held}"))
        .await
        .json();
    assert_eq!(listed["items"][0]["id"], parse_id);

    // The dialogue: the first turn narrates and asks.
    let bad = s
        .post(
            "/api/v1/dialogues",
            json!({"demonstration_id": held, "model_id": model, "granularity": "fine"}),
        )
        .await;
    assert_eq!(bad.status, 400);
    let d = s
        .post(
            "/api/v1/dialogues",
            json!({"demonstration_id": held, "model_id": model, "granularity": "primitive"}),
        )
        .await;
    assert_eq!(d.status, 201, "{}", d.text());
    let d = d.json();
    let id = d["id"].as_str().unwrap().to_string();
    let first = d["turns"][0]["text"].as_str().unwrap();
    assert_eq!(d["turns"][0]["speaker"], "studio");
    assert!(
        first.starts_with("First you") || first.starts_with("You"),
        "{first}"
    );
    assert!(
        first.contains("Was ") || first.contains("What was it"),
        "{first}"
    );
    let steps = d["steps"].as_array().unwrap().len();
    assert!(steps >= 2, "{d}");
    let q = d["question"].clone();
    assert!(q.is_object(), "{d}");

    // A relabel of the question's span.
    let r = say(&s, &id, "no, that was FOLD [PART: left sleeve]").await;
    let edit = &r["edits"][0];
    assert_eq!(
        (edit["act"].as_str(), edit["tier"].as_str()),
        (Some("relabel"), Some("action"))
    );
    assert_eq!(edit["state_span"], q["state_span"]);
    assert!(edit["event_seq"].as_i64().is_some());
    let relabel_label = edit["label_id"].as_str().unwrap().to_string();
    // Ambiguous: a clarification, no edit.
    let unclear = say(&s, &id, "yes and no").await;
    assert!(unclear["edits"].as_array().unwrap().is_empty());
    assert!(
        unclear["reply"]["text"]
            .as_str()
            .unwrap()
            .contains("yes or a no")
    );
    // A merge of the first two steps.
    let merged = say(&s, &id, "steps 1 and 2 were one step").await;
    assert_eq!(merged["edits"][0]["act"], "merge");
    assert_eq!(merged["edits"][0]["value"], "one-step");
    assert_eq!(
        merged["dialogue"]["steps"].as_array().unwrap().len(),
        steps - 1,
        "{merged}"
    );

    // The corrections are labels with the dialogue turn as provenance.
    let labels = s
        .get(&format!("/api/v1/demonstrations/{held}/labels"))
        .await
        .json();
    let ours: Vec<&Value> = labels["items"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| {
            l["source"]
                .as_str()
                .unwrap()
                .starts_with(&format!("dialogue:{id}#"))
        })
        .collect();
    assert_eq!(ours.len(), 2, "{labels}");
    assert!(
        ours.iter()
            .any(|l| l["id"] == relabel_label.as_str() && l["value"] == "FOLD [PART: left sleeve]")
    );

    // "undo" reverses the merge; the reopened dialogue shows the steps again.
    let undone = say(&s, &id, "undo").await;
    assert_eq!(undone["edits"][0]["act"], "undo");
    let again = s.get(&format!("/api/v1/dialogues/{id}")).await.json();
    assert_eq!(again["steps"].as_array().unwrap().len(), steps);
    assert!(again["turns"].as_array().unwrap().len() >= 9, "{again}");
    let labels = s
        .get(&format!(
            "/api/v1/demonstrations/{held}/labels?tier=segment"
        ))
        .await
        .json();
    assert!(labels["items"].as_array().unwrap().is_empty(), "{labels}");
    let list = s
        .get(&format!("/api/v1/dialogues?demonstration_id={held}"))
        .await
        .json();
    assert_eq!(list["items"][0]["id"], id.as_str());

    // Stop closes it; a closed dialogue takes no more turns.
    let stopped = say(&s, &id, "stop").await;
    assert_eq!(stopped["dialogue"]["status"], "closed");
    let refused = s
        .post(
            &format!("/api/v1/dialogues/{id}/turns"),
            json!({"text": "yes"}),
        )
        .await;
    assert_eq!(refused.status, 409);

    // Learn again with the corrections: a child model whose training data has the held-out demonstration.
    let again = s.finish_job(
        s.post(
            "/api/v1/jobs",
            json!({"kind": "learn-aog", "project_id": pid, "config": {"parent_model_id": model}}),
        )
        .await
        .json(),
    )
    .await;
    assert_eq!(again["status"], "succeeded", "{again}");
    let child = again["model_id"].as_str().unwrap().to_string();
    let c = s.get(&format!("/api/v1/models/{child}")).await.json();
    assert_eq!(c["parent_id"], model.as_str());

    // Export, diff and soft delete.
    let pcfg = s
        .get(&format!("/api/v1/models/{model}/export?format=pcfg"))
        .await;
    assert_eq!(pcfg.status, 200);
    assert!(pcfg.text().contains(" -> "));
    let dot = s
        .get(&format!("/api/v1/models/{model}/export?format=dot"))
        .await;
    assert!(dot.text().starts_with("digraph"));
    assert_eq!(
        s.get(&format!("/api/v1/models/{model}/export?format=png"))
            .await
            .status,
        400
    );
    let same = s
        .get(&format!("/api/v1/models/{model}/diff?against={model}"))
        .await
        .json();
    assert!(
        same["added"].as_array().unwrap().is_empty()
            && same["removed"].as_array().unwrap().is_empty()
    );
    let diff = s
        .get(&format!("/api/v1/models/{child}/diff?against={model}"))
        .await
        .json();
    assert!(diff["matched"].is_array());
    assert_eq!(
        s.delete(&format!("/api/v1/models/{child}"), None)
            .await
            .status,
        204
    );
    assert_eq!(s.get(&format!("/api/v1/models/{child}")).await.status, 404);
    let models = s
        .get(&format!("/api/v1/models?project_id={pid}"))
        .await
        .json();
    assert_eq!(models["items"].as_array().unwrap().len(), 1);
}

#[tokio::test]
async fn cross_validation_reports_per_fold() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    let done = s
        .finish_job(
            s.post(
                "/api/v1/jobs",
                json!({"kind": "cross-validate", "project_id": pid, "config": {"folds": 3}}),
            )
            .await
            .json(),
        )
        .await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let r = &done["result"];
    assert_eq!(r["folds"].as_array().unwrap().len(), 3);
    let f = r["complex"]["f"].as_f64().unwrap();
    let med = r["primitive_med"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&f) && med >= 0.0, "{r}");
    let tested: usize = r["folds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["test"].as_array().unwrap().len())
        .sum();
    assert_eq!(tested, 10);
}

/// Every node of a parse body's trees, depth first.
fn parse_nodes(trees: &Value, out: &mut Vec<Value>) {
    for t in trees.as_array().into_iter().flatten() {
        out.push(t.clone());
        parse_nodes(&t["children"], out);
    }
}

#[tokio::test]
async fn the_studio_asks_about_listed_steps_with_the_parse_s_own_confidence() {
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    let ids = demonstration_ids(&s, &pid).await;
    let learned = s
        .finish_job(
            s.post(
                "/api/v1/jobs",
                json!({"kind": "learn-aog", "project_id": pid}),
            )
            .await
            .json(),
        )
        .await;
    assert_eq!(learned["status"], "succeeded", "{learned}");
    let model = learned["model_id"].as_str().unwrap();
    let mut asked = 0;
    for (demo, granularity) in ids
        .iter()
        .take(3)
        .zip(["primitive", "intermediate", "task"])
    {
        let d = s
            .post(
                "/api/v1/dialogues",
                json!({"demonstration_id": demo, "model_id": model, "granularity": granularity}),
            )
            .await;
        assert_eq!(d.status, 201, "{}", d.text());
        let mut d = d.json();
        let id = d["id"].as_str().unwrap().to_string();
        let states = d["parse"]["states"].as_array().unwrap().len();
        let mut nodes = Vec::new();
        parse_nodes(&d["parse"]["trees"], &mut nodes);
        // One confidence: each step's is the parse's own for its span.
        for step in d["steps"].as_array().unwrap() {
            let c = step["confidence"].as_f64().unwrap();
            assert!(
                nodes.iter().any(|n| n["state_span"] == step["state_span"]
                    && (n["confidence"].as_f64().unwrap() - c).abs() < 1e-9),
                "step {step} has a confidence no parse node of its span has"
            );
            assert!(step["label_confidence"].as_f64().unwrap() <= c + 1e-9);
        }
        // Every question is about a step of the list shown (at the task
        // granularity, of the intermediate steps), never the whole demonstration.
        for _ in 0..12 {
            let q = &d["question"];
            if q.is_null() {
                break;
            }
            asked += 1;
            assert_ne!(
                q["state_span"],
                json!([0, states - 1]),
                "{granularity}: asked about the whole demonstration"
            );
            if granularity != "task" {
                assert!(
                    q["step"].as_u64().is_some(),
                    "{granularity}: {q} is not a listed step"
                );
            }
            d = say(&s, &id, "skip").await["dialogue"].clone();
        }
    }
    assert!(asked > 0, "the studio asked something");
}
