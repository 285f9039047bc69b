//! Every route of the API document × every role: a test generated from the
//! document, so a new route without a rule, or with the wrong one, fails
//! here. Each request is made so that, when the role may make it, it fails
//! harmlessly after the check (an unknown body field, a stale If-Match).

mod common;

use common::TestServer;
use serde_json::{Value, json};
use taskstudio::auth::policy::{Scope, rule_for};
use taskstudio_storage::{Owned, Role};

/// The ids the walk fills paths with, one row of each kind.
struct Fixture {
    ids: Vec<(Owned, String)>,
}

impl Fixture {
    fn id(&self, kind: Owned) -> &str {
        &self
            .ids
            .iter()
            .find(|(k, _)| *k == kind)
            .expect("a fixture of each kind")
            .1
    }
}

async fn fixture(s: &TestServer) -> Fixture {
    let pid = s.import_sample().await;
    let demos = s
        .get(&format!("/api/v1/projects/{pid}/demonstrations"))
        .await
        .json();
    let did = demos["items"][0]["id"].as_str().unwrap().to_string();
    let first = |path: String| async move {
        s.get(&path).await.json()["items"][0]["id"]
            .as_str()
            .unwrap()
            .to_string()
    };
    let uid = first(format!("/api/v1/demonstrations/{did}/utterances")).await;
    let aid = first(format!("/api/v1/demonstrations/{did}/alignments")).await;
    let lid = first(format!("/api/v1/demonstrations/{did}/labels")).await;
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
    let mid = learned["model_id"].as_str().unwrap().to_string();
    let parsed = s
        .finish_job(
            s.post(
                "/api/v1/jobs",
                json!({"kind": "parse", "demonstration_id": did, "config": {"model_id": mid}}),
            )
            .await
            .json(),
        )
        .await;
    let parse = parsed["result"]["parse_id"].as_str().unwrap().to_string();
    let dialogue = s
        .post(
            "/api/v1/dialogues",
            json!({"demonstration_id": did, "model_id": mid}),
        )
        .await;
    assert_eq!(dialogue.status, 201, "{}", dialogue.text());
    let dialogue = dialogue.json()["id"].as_str().unwrap().to_string();
    Fixture {
        ids: vec![
            (Owned::Project, pid),
            (Owned::Demonstration, did),
            (Owned::Utterance, uid),
            (Owned::Alignment, aid),
            (Owned::Label, lid),
            (Owned::Model, mid),
            (Owned::Job, learned["id"].as_str().unwrap().to_string()),
            (Owned::Parse, parse),
            (Owned::Dialogue, dialogue),
        ],
    }
}

#[tokio::test]
async fn every_route_answers_each_role_as_its_rule_says() {
    let s = TestServer::start().await;
    let f = fixture(&s).await;
    let pid = f.id(Owned::Project).to_string();
    // One member of each role, and a user who is no member; a token each.
    let roles = [
        ("outsider", None),
        ("viewer", Some(Role::Viewer)),
        ("reviewer", Some(Role::Reviewer)),
        ("teacher", Some(Role::Teacher)),
        ("owner", Some(Role::Owner)),
    ];
    let mut tokens = Vec::new();
    for (name, role) in roles {
        let hash = taskstudio::auth::password::hash("walk-password").unwrap();
        let user = s.state.store.create_user(name, &hash, false).await.unwrap();
        if let Some(r) = role {
            s.state.store.set_member(&pid, name, r).await.unwrap();
        }
        let secret = format!("token-of-{name}");
        s.state
            .store
            .create_token(&user.id, "walk", &secret, 1)
            .await
            .unwrap();
        tokens.push((name, role, secret));
    }
    let doc: Value = serde_json::from_str(&taskstudio::app::openapi_json(&s.state)).unwrap();
    let client = reqwest::Client::builder()
        .timeout(std::time::Duration::from_secs(30))
        .build()
        .unwrap();
    let mut checked = 0;
    for (path, item) in doc["paths"].as_object().unwrap() {
        for (method, _) in item.as_object().unwrap() {
            let method: reqwest::Method = match method.to_uppercase().parse::<reqwest::Method>() {
                Ok(m) if ["GET", "POST", "PUT", "PATCH", "DELETE"].contains(&m.as_str()) => m,
                _ => continue,
            };
            if path == "/api/v1/auth/login" {
                continue; // public
            }
            let rule = rule_for(&method, path)
                .unwrap_or_else(|| panic!("{method} {path} has no rule in auth::policy::RULES"));
            // Independent of the table: viewers read, and only read (a draft
            // parse with `…/try` changes nothing).
            if matches!(
                rule.scope,
                Scope::Path(_) | Scope::PathAndOther(_) | Scope::Query(..)
            ) {
                let reads = method == reqwest::Method::GET || path.ends_with("/try");
                assert_eq!(
                    rule.role == Role::Viewer,
                    reads,
                    "{method} {path}: viewers may read and only read"
                );
            }
            let kind = match rule.scope {
                Scope::Path(k) | Scope::PathAndOther(k) | Scope::Query(_, k) => Some(k),
                _ => None,
            };
            let mut url = path
                .replace("{id}", kind.map_or("none", |k| f.id(k)))
                .replace("{kind}", "video")
                .replace("{name}", "states")
                .replace("{username}", "nobody-here");
            match rule.scope {
                Scope::Query(name, k) => url = format!("{url}?{name}={}", f.id(k)),
                Scope::PathAndOther(k) => {
                    url = format!(
                        "{url}?{}={}",
                        taskstudio::auth::policy::OTHER_PARAM,
                        f.id(k)
                    )
                }
                _ => {}
            }
            for (name, role, secret) in &tokens {
                let mut req = client
                    .request(method.clone(), s.url(&url))
                    .header("authorization", format!("Bearer {secret}"))
                    .header("if-match", "\"999999\"");
                if ["POST", "PUT", "PATCH"].contains(&method.as_str()) {
                    req = req.json(&json!({"__probe": true}));
                }
                let status = req.send().await.unwrap().status().as_u16();
                let may = role.is_some_and(|r| r >= rule.role);
                let expected = match rule.scope {
                    Scope::Admin => Some(403),
                    Scope::SignedIn | Scope::Body => None,
                    _ if role.is_none() => Some(404),
                    _ if !may => Some(403),
                    _ => None,
                };
                match expected {
                    Some(code) => assert_eq!(
                        status, code,
                        "{method} {path} as {name}: expected {code}, got {status}"
                    ),
                    None => assert!(
                        ![401, 403].contains(&status),
                        "{method} {path} as {name} ({role:?}, rule {:?}): got {status}",
                        rule.role
                    ),
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 300, "walked {checked} route × role pairs");
}
