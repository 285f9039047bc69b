//! Accounts over HTTP: with a user in the data directory every request needs
//! a session or a token, roles decide what a member may do, a project a user
//! is not a member of looks like one that does not exist, the signed-in user
//! is the actor, and sign-in attempts are limited.

mod common;

use common::{Reply, TestServer};
use serde_json::json;
use taskstudio::auth::password;

async fn add_user(s: &TestServer, name: &str, admin: bool) {
    let hash = password::hash(&format!("{name}-password")).unwrap();
    s.state.store.create_user(name, &hash, admin).await.unwrap();
}

/// Signs in; the session cookie to send back.
async fn login(s: &TestServer, name: &str) -> String {
    let r = s
        .post(
            "/api/v1/auth/login",
            json!({"username": name, "password": format!("{name}-password")}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let set = r.header("set-cookie").expect("a session cookie");
    assert!(
        set.contains("HttpOnly") && set.contains("SameSite=Strict"),
        "{set}"
    );
    set.split(';').next().unwrap().to_string()
}

async fn as_user(
    s: &TestServer,
    cookie: &str,
    method: reqwest::Method,
    path: &str,
    body: Option<serde_json::Value>,
) -> Reply {
    let mut req = s
        .client()
        .request(method, s.url(path))
        .header("cookie", cookie);
    if let Some(b) = body {
        req = req.json(&b);
    }
    s.send(req).await
}

#[tokio::test]
async fn sign_in_roles_tokens_and_limits() {
    use reqwest::Method;
    let s = TestServer::start().await;
    // Open mode until the first user exists.
    assert_eq!(s.get("/api/v1/projects").await.status, 200);
    let me = s.get("/api/v1/auth/me").await.json();
    assert_eq!(me["accounts"], false);
    add_user(&s, "olga", false).await;
    add_user(&s, "vic", false).await;
    add_user(&s, "rita", false).await;
    add_user(&s, "nora", false).await;

    // Now every API request needs to sign in; the health check does not.
    let anonymous = s.get("/api/v1/projects").await;
    assert_eq!(anonymous.status, 401, "{}", anonymous.text());
    assert_eq!(s.get("/healthz").await.status, 200);
    let wrong = s
        .post(
            "/api/v1/auth/login",
            json!({"username": "olga", "password": "guess-guess"}),
        )
        .await;
    assert_eq!(wrong.status, 401);
    let nobody = s
        .post(
            "/api/v1/auth/login",
            json!({"username": "nobody", "password": "guess-guess"}),
        )
        .await;
    assert_eq!(nobody.status, 401);
    assert_eq!(
        wrong.json()["detail"],
        nobody.json()["detail"],
        "names are not revealed"
    );

    let olga = login(&s, "olga").await;
    let me = as_user(&s, &olga, Method::GET, "/api/v1/auth/me", None)
        .await
        .json();
    assert_eq!(me["user"]["username"], "olga");
    // The creator of a project owns it; X-Actor is ignored.
    let created = s
        .send(
            s.client()
                .post(s.url("/api/v1/projects"))
                .header("cookie", &olga)
                .header("x-actor", "mallory")
                .json(&json!({"name": "Folding"})),
        )
        .await;
    assert_eq!(created.status, 201, "{}", created.text());
    let pid = created.json()["id"].as_str().unwrap().to_string();
    let members = as_user(
        &s,
        &olga,
        Method::GET,
        &format!("/api/v1/projects/{pid}/members"),
        None,
    )
    .await
    .json();
    assert_eq!(
        members["items"],
        json!([{"username": "olga", "role": "owner"}])
    );
    let demo = as_user(
        &s,
        &olga,
        Method::POST,
        &format!("/api/v1/projects/{pid}/demonstrations"),
        Some(json!({"name": "demo 1"})),
    )
    .await;
    assert_eq!(demo.status, 201);
    let did = demo.json()["id"].as_str().unwrap().to_string();
    let events = as_user(
        &s,
        &olga,
        Method::GET,
        &format!("/api/v1/demonstrations/{did}/events"),
        None,
    )
    .await
    .json();
    assert!(
        events["items"]
            .as_array()
            .unwrap()
            .iter()
            .all(|e| e["actor"] == "olga"),
        "{events}"
    );

    // Members and their roles.
    for (who, role) in [("vic", "viewer"), ("rita", "reviewer")] {
        let put = as_user(
            &s,
            &olga,
            Method::PUT,
            &format!("/api/v1/projects/{pid}/members/{who}"),
            Some(json!({"role": role})),
        )
        .await;
        assert_eq!(put.status, 200, "{}", put.text());
    }
    let vic = login(&s, "vic").await;
    let rita = login(&s, "rita").await;
    let nora = login(&s, "nora").await;
    let project = format!("/api/v1/projects/{pid}");
    assert_eq!(
        as_user(&s, &vic, Method::GET, &project, None).await.status,
        200
    );
    let rename = as_user(
        &s,
        &vic,
        Method::PATCH,
        &project,
        Some(json!({"name": "x"})),
    )
    .await;
    assert_eq!(rename.status, 403, "{}", rename.text());
    let utterance = Some(json!({"start_ms": 0, "end_ms": 500, "text": "fold"}));
    let path = format!("/api/v1/demonstrations/{did}/utterances");
    assert_eq!(
        as_user(&s, &vic, Method::POST, &path, utterance.clone())
            .await
            .status,
        403
    );
    assert_eq!(
        as_user(&s, &rita, Method::POST, &path, utterance.clone())
            .await
            .status,
        403
    );
    assert_eq!(
        as_user(&s, &olga, Method::POST, &path, utterance)
            .await
            .status,
        201
    );
    let label = Some(json!({"tier": "action", "start": 0, "end": 500, "value": "fold"}));
    let labels = format!("/api/v1/demonstrations/{did}/labels");
    assert_eq!(
        as_user(&s, &vic, Method::POST, &labels, label.clone())
            .await
            .status,
        403
    );
    assert_eq!(
        as_user(&s, &rita, Method::POST, &labels, label)
            .await
            .status,
        201
    );
    let members_by_viewer = as_user(
        &s,
        &vic,
        Method::PUT,
        &format!("/api/v1/projects/{pid}/members/nora"),
        Some(json!({"role": "owner"})),
    )
    .await;
    assert_eq!(members_by_viewer.status, 403);
    // A non-member sees nothing of the project, not even that it exists.
    let hidden = as_user(&s, &nora, Method::GET, &project, None).await;
    assert_eq!(hidden.status, 404);
    let hidden_demo = as_user(
        &s,
        &nora,
        Method::GET,
        &format!("/api/v1/demonstrations/{did}"),
        None,
    )
    .await;
    assert_eq!(hidden_demo.status, 404);
    let listed = as_user(&s, &nora, Method::GET, "/api/v1/projects", None)
        .await
        .json();
    assert!(listed["items"].as_array().unwrap().is_empty(), "{listed}");
    let job = as_user(
        &s,
        &vic,
        Method::POST,
        "/api/v1/jobs",
        Some(json!({"kind": "learn-aog", "project_id": pid})),
    )
    .await;
    assert_eq!(job.status, 403, "a viewer runs no jobs: {}", job.text());
    // Users are the administrators' business.
    let users = as_user(&s, &olga, Method::GET, "/api/v1/users", None).await;
    assert_eq!(users.status, 403);

    // A token works as a bearer, shown once.
    let issued = as_user(
        &s,
        &rita,
        Method::POST,
        "/api/v1/auth/tokens",
        Some(json!({"name": "ci"})),
    )
    .await;
    assert_eq!(issued.status, 201, "{}", issued.text());
    let token = issued.json()["token"].as_str().unwrap().to_string();
    let by_token = s
        .send(
            s.client()
                .get(s.url(&project))
                .header("authorization", format!("Bearer {token}")),
        )
        .await;
    assert_eq!(by_token.status, 200);
    let bad_token = s
        .send(
            s.client()
                .get(s.url(&project))
                .header("authorization", "Bearer nope"),
        )
        .await;
    assert_eq!(bad_token.status, 401);
    // Listed without its secret, revoked by its owner only.
    let listed = as_user(&s, &rita, Method::GET, "/api/v1/auth/tokens", None)
        .await
        .json();
    let token_id = issued.json()["id"].as_str().unwrap().to_string();
    assert_eq!(listed["items"][0]["id"], token_id.as_str());
    assert!(listed["items"][0].get("token").is_none(), "{listed}");
    let path = format!("/api/v1/auth/tokens/{token_id}");
    assert_eq!(
        as_user(&s, &vic, Method::DELETE, &path, None).await.status,
        404
    );
    assert_eq!(
        as_user(&s, &rita, Method::DELETE, &path, None).await.status,
        204
    );
    let revoked = s
        .send(
            s.client()
                .get(s.url(&project))
                .header("authorization", format!("Bearer {token}")),
        )
        .await;
    assert_eq!(revoked.status, 401, "a revoked token no longer works");

    // Signing out ends the session.
    let out = as_user(&s, &vic, Method::POST, "/api/v1/auth/logout", None).await;
    assert_eq!(out.status, 204);
    assert!(out.header("set-cookie").unwrap().contains("Max-Age=0"));
    assert_eq!(
        as_user(&s, &vic, Method::GET, &project, None).await.status,
        401
    );

    // Guessing is slowed down: past ten attempts in ten minutes, 429.
    let mut last = 0;
    for _ in 0..11 {
        last = s
            .post(
                "/api/v1/auth/login",
                json!({"username": "nora", "password": "guess-guess"}),
            )
            .await
            .status;
    }
    assert_eq!(last, 429);
}

#[tokio::test]
async fn an_admin_sees_everything_and_adds_users() {
    use reqwest::Method;
    let s = TestServer::start().await;
    let pid = s.import_sample().await;
    add_user(&s, "ada", true).await;
    let ada = login(&s, "ada").await;
    let project = as_user(
        &s,
        &ada,
        Method::GET,
        &format!("/api/v1/projects/{pid}"),
        None,
    )
    .await;
    assert_eq!(project.status, 200);
    let added = as_user(
        &s,
        &ada,
        Method::POST,
        "/api/v1/users",
        Some(json!({"username": "bo", "password": "bo-password"})),
    )
    .await;
    assert_eq!(added.status, 201, "{}", added.text());
    let short = as_user(
        &s,
        &ada,
        Method::POST,
        "/api/v1/users",
        Some(json!({"username": "cy", "password": "short"})),
    )
    .await;
    assert_eq!(short.status, 400);
    let bo = login(&s, "bo").await;
    assert_eq!(
        as_user(
            &s,
            &bo,
            Method::GET,
            &format!("/api/v1/projects/{pid}"),
            None
        )
        .await
        .status,
        404
    );
}

/// Settings and bodies that name other rows (a job's model, a dialogue's
/// model, a similarity project) are checked too: a teacher of one project
/// cannot use a model of a project they cannot see.
#[tokio::test]
async fn rows_named_in_bodies_must_be_readable() {
    use reqwest::Method;
    let s = TestServer::start().await;
    let theirs = s.import_sample().await;
    let learned = s
        .finish_job(
            s.post(
                "/api/v1/jobs",
                json!({"kind": "learn-aog", "project_id": theirs}),
            )
            .await
            .json(),
        )
        .await;
    let model = learned["model_id"].as_str().unwrap().to_string();
    add_user(&s, "tess", false).await;
    let tess = login(&s, "tess").await;
    let mine = as_user(
        &s,
        &tess,
        Method::POST,
        "/api/v1/projects",
        Some(json!({"name": "Mine"})),
    )
    .await
    .json();
    let pid = mine["id"].as_str().unwrap();
    let demo = as_user(
        &s,
        &tess,
        Method::POST,
        &format!("/api/v1/projects/{pid}/demonstrations"),
        Some(json!({"name": "d"})),
    )
    .await
    .json();
    let did = demo["id"].as_str().unwrap();
    for config in [
        json!({"kind": "parse", "demonstration_id": did, "config": {"model_id": model}}),
        json!({"kind": "learn-aog", "project_id": pid, "config": {"parent_model_id": model}}),
        json!({"kind": "learn-aog", "project_id": pid, "config": {"similarity_project_id": theirs}}),
    ] {
        let r = as_user(
            &s,
            &tess,
            Method::POST,
            "/api/v1/jobs",
            Some(config.clone()),
        )
        .await;
        assert_eq!(r.status, 404, "{config}: {}", r.text());
    }
    // An encoded query key names the same parameter to the policy as to the handler.
    for path in [
        format!("/api/v1/models?project%5Fid={theirs}"),
        format!("/api/v1/models/{model}/diff?against={model}"),
    ] {
        let r = as_user(&s, &tess, Method::GET, &path, None).await;
        assert_eq!(r.status, 404, "{path}: {}", r.text());
    }
    let missing = as_user(&s, &tess, Method::GET, "/api/v1/models", None).await;
    assert_eq!(missing.status, 400);
    let estimate = as_user(
        &s,
        &tess,
        Method::POST,
        "/api/v1/jobs",
        Some(json!({"kind": "estimate-scfg", "project_id": pid, "config": {"model_id": model}})),
    )
    .await;
    assert_eq!(estimate.status, 404, "{}", estimate.text());
    let dialogue = as_user(
        &s,
        &tess,
        Method::POST,
        "/api/v1/dialogues",
        Some(json!({"demonstration_id": did, "model_id": model})),
    )
    .await;
    assert_eq!(dialogue.status, 404, "{}", dialogue.text());
}

/// Undo needs the role the change needs: a teacher demoted to reviewer may
/// still undo their own labels but not their earlier utterances (before,
/// undo was a reviewer's route whatever it reversed, so the demoted user
/// could delete an utterance by undoing its creation).
#[tokio::test]
async fn undo_needs_the_role_of_the_change_it_reverses() {
    use reqwest::Method;
    let s = TestServer::start().await;
    add_user(&s, "olga", false).await;
    add_user(&s, "tess", false).await;
    let olga = login(&s, "olga").await;
    let tess = login(&s, "tess").await;
    let pid = as_user(
        &s,
        &olga,
        Method::POST,
        "/api/v1/projects",
        Some(json!({"name": "P"})),
    )
    .await
    .json()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let did = as_user(
        &s,
        &olga,
        Method::POST,
        &format!("/api/v1/projects/{pid}/demonstrations"),
        Some(json!({"name": "d"})),
    )
    .await
    .json()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let members = format!("/api/v1/projects/{pid}/members/tess");
    let set_role = |role: &'static str| {
        as_user(
            &s,
            &olga,
            Method::PUT,
            &members,
            Some(json!({"role": role})),
        )
    };
    assert_eq!(set_role("teacher").await.status, 200);
    let said = as_user(
        &s,
        &tess,
        Method::POST,
        &format!("/api/v1/demonstrations/{did}/utterances"),
        Some(json!({"start_ms": 0, "end_ms": 500, "text": "fold the sleeve"})),
    )
    .await;
    assert_eq!(said.status, 201, "{}", said.text());
    let uid = said.json()["id"].as_str().unwrap().to_string();
    assert_eq!(set_role("reviewer").await.status, 200);

    let undo = format!("/api/v1/demonstrations/{did}/undo");
    let refused = as_user(&s, &tess, Method::POST, &undo, None).await;
    assert_eq!(refused.status, 403, "{}", refused.text());
    let still = as_user(
        &s,
        &tess,
        Method::GET,
        &format!("/api/v1/demonstrations/{did}/utterances"),
        None,
    )
    .await;
    assert_eq!(
        still.json()["items"][0]["id"],
        json!(uid),
        "the refused undo changed nothing"
    );

    // A method the path does not have is 405, as without accounts (it was 403).
    let no_get = as_user(
        &s,
        &tess,
        Method::GET,
        &format!("/api/v1/utterances/{uid}"),
        None,
    )
    .await;
    assert_eq!(no_get.status, 405, "{}", no_get.text());

    // A label is a reviewer's to make, and to undo.
    let label = as_user(
        &s,
        &tess,
        Method::POST,
        &format!("/api/v1/demonstrations/{did}/labels"),
        Some(json!({"tier": "action", "start": 0, "end": 10, "value": "grasp"})),
    )
    .await;
    assert_eq!(label.status, 201, "{}", label.text());
    let undone = as_user(&s, &tess, Method::POST, &undo, None).await;
    assert_eq!(undone.status, 200, "{}", undone.text());
    assert_eq!(undone.json()["report"]["entity"], "label");
}

/// Behind HTTPS the session cookie is Secure and `__Host-` prefixed, and
/// only that name is read: a cookie of the plain name (as a sibling
/// subdomain could plant) signs nobody in.
#[tokio::test]
async fn behind_https_the_session_cookie_is_host_prefixed() {
    use reqwest::Method;
    let s = TestServer::start_with(taskstudio::ServerConfig {
        public_url: Some("https://studio.lab.example".into()),
        ..Default::default()
    })
    .await;
    add_user(&s, "olga", false).await;
    let r = s
        .post(
            "/api/v1/auth/login",
            json!({"username": "olga", "password": "olga-password"}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    let set = r.header("set-cookie").unwrap();
    assert!(set.starts_with("__Host-taskstudio_session="), "{set}");
    assert!(set.contains("; Secure") && set.contains("Path=/"), "{set}");
    assert!(!set.contains("Domain"), "{set}");
    let cookie = set.split(';').next().unwrap().to_string();
    let me = as_user(&s, &cookie, Method::GET, "/api/v1/projects", None).await;
    assert_eq!(me.status, 200);
    let secret = cookie.split_once('=').unwrap().1;
    let planted = format!("taskstudio_session={secret}");
    let refused = as_user(&s, &planted, Method::GET, "/api/v1/projects", None).await;
    assert_eq!(refused.status, 401);
}

/// Tokens expire: `expires_in_days` (1-365, default 90) is stated when the
/// token is made and listed with it; out of range is 400.
#[tokio::test]
async fn tokens_say_when_they_expire() {
    use reqwest::Method;
    let s = TestServer::start().await;
    add_user(&s, "olga", false).await;
    let olga = login(&s, "olga").await;
    let made = as_user(
        &s,
        &olga,
        Method::POST,
        "/api/v1/auth/tokens",
        Some(json!({"name": "ci"})),
    )
    .await;
    assert_eq!(made.status, 201, "{}", made.text());
    let made = made.json();
    let created = chrono::Utc::now();
    let expires: chrono::DateTime<chrono::Utc> =
        made["expires_at"].as_str().unwrap().parse().unwrap();
    assert_eq!((expires - created).num_days(), 89, "about 90 days from now");
    for bad in [0, 366] {
        let r = as_user(
            &s,
            &olga,
            Method::POST,
            "/api/v1/auth/tokens",
            Some(json!({"name": "x", "expires_in_days": bad})),
        )
        .await;
        assert_eq!(r.status, 400, "{bad}: {}", r.text());
    }
    let week = as_user(
        &s,
        &olga,
        Method::POST,
        "/api/v1/auth/tokens",
        Some(json!({"name": "week", "expires_in_days": 7})),
    )
    .await
    .json();
    let listed = as_user(&s, &olga, Method::GET, "/api/v1/auth/tokens", None)
        .await
        .json();
    let items = listed["items"].as_array().unwrap();
    assert_eq!(items.len(), 2);
    assert_eq!(items[1]["expires_at"], week["expires_at"]);
    let token = week["token"].as_str().unwrap();
    let used = s
        .send(
            s.client()
                .get(s.url("/api/v1/projects"))
                .header("authorization", format!("Bearer {token}")),
        )
        .await;
    assert_eq!(used.status, 200);
}
