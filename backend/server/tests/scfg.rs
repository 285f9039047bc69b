//! Stochastic action grammars over HTTP: checking and saving grammars,
//! recognition as a job over `detectors` streams, the stored result the
//! timeline draws, the confusion matrix, object associations and EM
//! re-estimation.

mod common;

use common::TestServer;
use serde_json::{Value, json};

const GRAMMAR: &str = "BEGIN -> DROP [0.5] | PLACE [0.5]
DROP -> AOBJ CONTACT ABOX LOBJ OGONE [1.0]
PLACE -> AOBJ CONTACT ABOX OGONE LOBJ [1.0]
AOBJ -> AOBJ aobj [0.5] | aobj [0.4] | SKIP aobj [0.1]
ABOX -> ABOX abox [0.5] | abox [0.4] | SKIP abox [0.1]
CONTACT -> CONTACT contact [0.5] | contact [0.4] | SKIP contact [0.1]
LOBJ -> LOBJ lobj [0.5] | lobj [0.4] | SKIP lobj [0.1]
OGONE -> OGONE ogone [0.5] | ogone [0.4] | SKIP ogone [0.1]
";

/// Table II of the paper (a DROP).
const TABLE_II: &str = "t_ms,abox,lbox,aobj,lobj,contact,ogone,hgone
0,0.1174,0.1426,0.6868,0.0532,0.0000,0.1800,0.1985
100,0.5284,0.0136,0.0336,0.4245,0.0000,0.3826,0.1726
200,0.4796,0.0216,0.0512,0.4476,0.0000,0.3627,0.2095
300,0.2098,0.0640,0.6849,0.0413,0.0000,0.3103,0.2053
400,0.1590,0.0681,0.7359,0.0370,0.0000,0.3186,0.3366
500,0.1598,0.0654,0.7477,0.0270,0.0001,0.1427,0.5125
600,0.1208,0.0930,0.7614,0.0248,0.0013,0.2728,0.5846
700,0.3048,0.0277,0.6464,0.0210,1.0000,0.2159,0.6022
800,0.3261,0.0254,0.6296,0.0189,1.0000,0.1977,0.6196
900,0.2905,0.2511,0.1193,0.3392,0.0000,0.8438,0.2689
1000,0.3092,0.2697,0.1366,0.2846,0.0000,0.8446,0.2708
1100,0.4722,0.4753,0.0328,0.0197,0.0000,0.8549,0.2335
";

async fn demonstration(
    s: &TestServer,
    project: &str,
    name: &str,
    detectors: &str,
    truth: Option<&str>,
) -> String {
    let d = s
        .post(
            &format!("/api/v1/projects/{project}/demonstrations"),
            json!({"name": name}),
        )
        .await;
    assert_eq!(d.status, 201, "{}", d.text());
    let id = d.json()["id"].as_str().unwrap().to_string();
    let r = s
        .put(
            &format!("/api/v1/demonstrations/{id}/streams/detectors?kind=detectors"),
            "text/csv",
            detectors.as_bytes().to_vec(),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    if let Some(truth) = truth {
        let r = s
            .post(
                &format!("/api/v1/demonstrations/{id}/labels"),
                json!({"tier": "action", "unit": "ms", "start": 0, "end": 1200, "value": truth}),
            )
            .await;
        assert_eq!(r.status, 201, "{}", r.text());
    }
    id
}

async fn save_grammar(s: &TestServer, project: &str, text: &str) -> Value {
    let r = s
        .post(
            &format!("/api/v1/projects/{project}/grammars"),
            json!({"text": text}),
        )
        .await;
    assert_eq!(r.status, 201, "{}", r.text());
    r.json()
}

async fn run_job(s: &TestServer, body: Value) -> Value {
    let r = s.post("/api/v1/jobs", body).await;
    assert_eq!(r.status, 202, "{}", r.text());
    s.finish_job(r.json()).await
}

#[tokio::test]
async fn checking_a_draft_reports_every_problem_with_its_place() {
    let s = TestServer::start().await;
    let r = s
        .post(
            "/api/v1/scfg/check",
            json!({"text": "BEGIN -> DROP [1.0]\nDROP -> AOBJ aobj [0.9]\nX -> a [1.0]"}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let v = r.json();
    assert_eq!(v["ok"], false);
    let places: Vec<(u64, u64)> = v["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| (d["line"].as_u64().unwrap(), d["column"].as_u64().unwrap()))
        .collect();
    assert_eq!(places, [(2, 1), (2, 9), (3, 1)], "{v}");
    let ok = s
        .post("/api/v1/scfg/check", json!({"text": GRAMMAR}))
        .await
        .json();
    assert_eq!(ok["ok"], true);
    assert_eq!(ok["actions"], json!(["DROP", "PLACE"]));
    assert_eq!(ok["rules"], 19);
    assert!(
        ok["formatted"]
            .as_str()
            .unwrap()
            .starts_with("BEGIN   -> DROP [0.5]"),
        "{ok}"
    );
    let warned = s
        .post(
            "/api/v1/scfg/check",
            json!({"text": "S -> a [0.2] | b [0.6]", "normalise": true}),
        )
        .await
        .json();
    assert_eq!(warned["ok"], true);
    assert_eq!(warned["diagnostics"][0]["severity"], "warning");
}

#[tokio::test]
async fn a_grammar_with_errors_is_refused_with_its_line_and_column() {
    let s = TestServer::start().await;
    let (project, _) = s.project_with_demonstration().await;
    let r = s
        .post(
            &format!("/api/v1/projects/{project}/grammars"),
            json!({"text": "BEGIN -> DROP [1.0]\nDROP -> aobj [0.5] | contact"}),
        )
        .await;
    assert_eq!(r.status, 400, "{}", r.text());
    let v = r.json();
    assert_eq!(v["line"], 2);
    assert!(v["detail"].as_str().unwrap().contains("probability"), "{v}");
    let models = s
        .get(&format!("/api/v1/models?project_id={project}"))
        .await
        .json();
    assert_eq!(
        models["items"].as_array().map(Vec::len),
        Some(0),
        "{models}"
    );
}

#[tokio::test]
async fn recognition_runs_as_a_job_and_the_timeline_gets_what_it_draws() {
    let s = TestServer::start().await;
    let (project, plain) = s.project_with_demonstration().await;
    let drop = demonstration(&s, &project, "table II", TABLE_II, Some("DROP")).await;
    // Nothing any action explains: contact never seen, so only SKIP could read it.
    let noise =
        "t_ms,abox,lbox,aobj,lobj,contact,ogone,hgone\n0,0,0,0,0,0,0,0\n100,0,0,0,0,0,0,0\n";
    let failed = demonstration(&s, &project, "noise", noise, Some("PLACE")).await;
    let unlabelled = demonstration(&s, &project, "unlabelled", TABLE_II, None).await;
    let model = save_grammar(&s, &project, GRAMMAR).await;
    assert_eq!(model["kind"], "scfg");
    let model_id = model["id"].as_str().unwrap();

    let job = run_job(
        &s,
        json!({"kind": "recognise-actions", "project_id": project, "config": {"model_id": model_id}}),
    )
    .await;
    assert_eq!(job["status"], "succeeded", "{job}");
    assert_eq!(job["result"]["recognised"], 2, "{job}");
    assert_eq!(job["result"]["not_recognised"], 1, "{job}");
    assert_eq!(job["result"]["without_detectors"], 1, "{job}");

    let r = s
        .get(&format!("/api/v1/demonstrations/{drop}/recognition"))
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let v = r.json();
    assert_eq!(v["action"], "DROP");
    assert_eq!(v["model_id"], model_id);
    assert_eq!(v["path"].as_array().unwrap().len(), 12);
    assert_eq!(v["t_ms"].as_array().unwrap().len(), 12);
    assert_eq!(v["step_ms"], 100);
    assert_eq!(v["terminals"].as_array().unwrap().len(), 5);
    assert_eq!(v["detectors"].as_array().unwrap().len(), 12);
    assert_eq!(v["prefix"]["DROP"].as_array().unwrap().len(), 12);
    assert!(v["viterbi_logprob"].as_f64().unwrap() <= v["inside_logprob"].as_f64().unwrap());
    let runs: Vec<&str> = v["segments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["terminal"].as_str().unwrap())
        .filter(|t| *t != "SKIP")
        .collect();
    assert_eq!(runs, ["aobj", "contact", "abox", "lobj", "ogone"], "{v}");
    let last = v["segments"].as_array().unwrap().last().unwrap().clone();
    assert_eq!(last["end_ms"], 1200);
    let x = s
        .get(&format!("/api/v1/demonstrations/{failed}/recognition"))
        .await
        .json();
    assert_eq!(x["recognised"], false);
    assert_eq!(x["action"], Value::Null);
    let none = s
        .get(&format!("/api/v1/demonstrations/{plain}/recognition"))
        .await;
    assert_eq!(none.status, 404);
    // The AoG parse list does not show recognitions.
    let parses = s
        .get(&format!("/api/v1/parses?demonstration_id={drop}"))
        .await
        .json();
    assert_eq!(
        parses["items"].as_array().map(Vec::len),
        Some(0),
        "{parses}"
    );
    let scfg_parses = s
        .get(&format!("/api/v1/parses?demonstration_id={drop}&kind=scfg"))
        .await
        .json();
    assert_eq!(scfg_parses["items"].as_array().map(Vec::len), Some(1));

    let c = s
        .get(&format!(
            "/api/v1/projects/{project}/confusion?model_id={model_id}"
        ))
        .await;
    assert_eq!(c.status, 200, "{}", c.text());
    let c = c.json();
    assert_eq!(c["actions"], json!(["DROP", "PLACE"]));
    assert_eq!(
        c["rows"][0],
        json!({"truth": "DROP", "counts": [1, 0, 0], "total": 1})
    );
    assert_eq!(
        c["rows"][1],
        json!({"truth": "PLACE", "counts": [0, 0, 1], "total": 1})
    );
    assert_eq!(c["accuracy"], 0.5);
    assert_eq!(c["unlabelled"], 1);
    let _ = unlabelled;
}

#[tokio::test]
async fn recognition_refuses_what_it_cannot_read() {
    let s = TestServer::start().await;
    let (project, _) = s.project_with_demonstration().await;
    let short = "t_ms,aobj,contact\n0,0.5,0.5\n";
    demonstration(&s, &project, "short", short, None).await;
    let model = save_grammar(&s, &project, GRAMMAR).await;
    let job = run_job(
        &s,
        json!({"kind": "recognise-actions", "project_id": project, "config": {"model_id": model["id"]}}),
    )
    .await;
    assert_eq!(job["status"], "failed", "{job}");
    let message = job["error"]
        .as_str()
        .or(job["message"].as_str())
        .unwrap_or_default()
        .to_string();
    assert!(
        message.contains("abox") && message.contains("no column"),
        "{job}"
    );
    let bad = run_job(
        &s,
        json!({"kind": "recognise-actions", "project_id": project, "config": {"model_id": "nope"}}),
    )
    .await;
    assert_eq!(bad["status"], "failed", "{bad}");
    let r = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "estimate-scfg", "config": {"model_id": model["id"]}}),
        )
        .await;
    assert_eq!(r.status, 400, "{}", r.text());
}

#[tokio::test]
async fn em_re_estimates_the_grammar_as_its_next_version() {
    let s = TestServer::start().await;
    let (project, _) = s.project_with_demonstration().await;
    demonstration(&s, &project, "a", TABLE_II, Some("DROP")).await;
    demonstration(&s, &project, "b", TABLE_II, Some("DROP")).await;
    let model = save_grammar(&s, &project, GRAMMAR).await;
    let job = run_job(
        &s,
        json!({"kind": "estimate-scfg", "project_id": project,
               "config": {"model_id": model["id"], "iterations": 5}}),
    )
    .await;
    assert_eq!(job["status"], "succeeded", "{job}");
    let lls: Vec<f64> = job["result"]["log_likelihoods"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(lls.len() >= 2);
    assert!(lls.windows(2).all(|w| w[1] >= w[0] - 1e-9), "{lls:?}");
    assert!(lls.last() > lls.first(), "{lls:?}");
    let new_id = job["result"]["model_id"].as_str().unwrap();
    let m = s.get(&format!("/api/v1/models/{new_id}")).await.json();
    assert_eq!(m["kind"], "scfg");
    assert_eq!(m["parent_id"], model["id"]);
    assert_eq!(m["version"], 2);
    // Only DROP was seen: its share of the start grows towards 1.
    let text = m["body"]["text"].as_str().unwrap();
    assert!(text.starts_with("# Re-estimated by EM"), "{text}");
    let drop = m["body"]["grammar"]["rules"][0].clone();
    assert_eq!(drop["rhs"][0]["name"], "DROP");
    assert!(drop["probability"].as_f64().unwrap() > 0.99, "{text}");
}

#[tokio::test]
async fn a_grammar_model_reads_as_documented_and_has_no_diff() {
    let s = TestServer::start().await;
    let (project, _) = s.project_with_demonstration().await;
    let model = save_grammar(&s, &project, GRAMMAR).await;
    let id = model["id"].as_str().unwrap();
    let v = s.get(&format!("/api/v1/models/{id}")).await.json();
    // `occurrences` is a list for every kind (a grammar has none).
    assert_eq!(v["occurrences"], json!([]), "{v}");
    assert_eq!(v["body"]["grammar"]["start"], "BEGIN", "{v}");
    assert!(v["body"]["text"].is_string(), "{v}");
    // Only And-Or graphs have a diff: a grammar's is a conflict with what it is.
    let r = s
        .get(&format!("/api/v1/models/{id}/diff?against={id}"))
        .await;
    assert_eq!(r.status, 409, "{}", r.text());
    assert!(r.text().contains("only And-Or graphs"), "{}", r.text());
}

#[tokio::test]
async fn a_grammar_model_is_drawn_as_an_and_or_graph_and_exports_its_text() {
    let s = TestServer::start().await;
    let (project, _) = s.project_with_demonstration().await;
    let model = save_grammar(&s, &project, GRAMMAR).await;
    let id = model["id"].as_str().unwrap();
    let v = s.get(&format!("/api/v1/models/{id}")).await.json();
    let nodes = v["nodes"].as_array().expect("an action grammar has nodes");
    let node = |label: &str| {
        nodes
            .iter()
            .find(|n| n["label"] == label)
            .unwrap_or_else(|| panic!("no node {label} in {v}"))
    };
    // BEGIN chooses between DROP and PLACE, each an ordered sequence.
    let begin = node("BEGIN");
    assert_eq!(
        (begin["kind"].as_str(), begin["root"].as_bool()),
        (Some("or"), Some(true))
    );
    assert_eq!(node("DROP")["kind"], "and");
    assert_eq!(node("aobj")["kind"], "terminal");
    let edges = v["edges"].as_array().unwrap();
    let branches: Vec<f64> = edges
        .iter()
        .filter(|e| e["from"] == begin["id"])
        .map(|e| e["probability"].as_f64().unwrap())
        .collect();
    assert_eq!(branches, [0.5, 0.5]);

    let text = s
        .get(&format!("/api/v1/models/{id}/export?format=scfg"))
        .await;
    assert_eq!(text.status, 200);
    assert_eq!(text.text(), GRAMMAR);
    let pcfg = s
        .get(&format!("/api/v1/models/{id}/export?format=pcfg"))
        .await;
    assert_eq!(pcfg.status, 200);
    assert!(
        pcfg.text().contains("BEGIN -> DROP [0.5]"),
        "{}",
        pcfg.text()
    );
    let dot = s
        .get(&format!("/api/v1/models/{id}/export?format=dot"))
        .await;
    assert_eq!(dot.status, 400, "{}", dot.text());
}
