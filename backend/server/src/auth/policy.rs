//! Every API route's rule: the role it needs, and where the project it acts
//! on comes from. [`authorize`] applies the rule of the matched route before
//! its handler runs; a route without a rule is refused (403), and a test
//! walks the API document so none is forgotten.
//!
//! Roles: viewer reads; reviewer also labels and answers dialogues; teacher
//! also edits demonstrations, utterances, media and streams and runs jobs;
//! owner also manages members and deletes the project. Admins and open
//! mode pass every rule.

use super::{Principal, require_role};
use crate::http::error::ApiError;
use crate::state::AppState;
use axum::extract::{FromRequestParts, MatchedPath, RawPathParams, Request, State};
use axum::http::{Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use taskstudio_storage::{Owned, Role};

/// Where a rule finds the project.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scope {
    /// The path's `{id}` names a row of this kind.
    Path(Owned),
    /// The path's `{id}`, and also the query's `against` (both must be visible).
    PathAndOther(Owned),
    /// A required query parameter names a row of this kind.
    Query(&'static str, Owned),
    /// The handler checks the project its body names.
    Body,
    /// Any signed-in user (the handler shows only what they may see).
    SignedIn,
    /// Administrators only.
    Admin,
}

/// One route's rule.
#[derive(Debug, Clone, Copy)]
pub struct Rule {
    pub method: &'static str,
    /// As in the API document, under `/api/v1`.
    pub path: &'static str,
    pub role: Role,
    pub scope: Scope,
}

pub(crate) const fn rule(
    method: &'static str,
    path: &'static str,
    role: Role,
    scope: Scope,
) -> Rule {
    Rule {
        method,
        path,
        role,
        scope,
    }
}

use Owned::*;
use Role::*;
use Scope::*;

/// The rules, by route.
/// The rules of the routes every method shares; each method lists its own
/// (`methods::<m>::RULES`), and [`all_rules`] chains them.
pub const RULES: &[Rule] = &[
    // Accounts.
    rule("GET", "/auth/me", Viewer, SignedIn),
    rule("POST", "/auth/logout", Viewer, SignedIn),
    rule("GET", "/auth/tokens", Viewer, SignedIn),
    rule("POST", "/auth/tokens", Viewer, SignedIn),
    rule("DELETE", "/auth/tokens/{id}", Viewer, SignedIn),
    rule("GET", "/users", Viewer, Admin),
    rule("POST", "/users", Viewer, Admin),
    rule("GET", "/projects/{id}/members", Viewer, Path(Project)),
    rule(
        "PUT",
        "/projects/{id}/members/{username}",
        Owner,
        Path(Project),
    ),
    rule(
        "DELETE",
        "/projects/{id}/members/{username}",
        Owner,
        Path(Project),
    ),
    // Projects.
    rule("GET", "/projects", Viewer, SignedIn),
    rule("POST", "/projects", Viewer, SignedIn),
    rule("POST", "/projects/import", Viewer, SignedIn),
    rule("GET", "/projects/{id}", Viewer, Path(Project)),
    rule("PATCH", "/projects/{id}", Teacher, Path(Project)),
    rule("DELETE", "/projects/{id}", Owner, Path(Project)),
    rule(
        "GET",
        "/projects/{id}/demonstrations",
        Viewer,
        Path(Project),
    ),
    rule(
        "POST",
        "/projects/{id}/demonstrations",
        Teacher,
        Path(Project),
    ),
    rule("GET", "/projects/{id}/export", Viewer, Path(Project)),
    rule("GET", "/projects/{id}/frame-grammar", Viewer, Path(Project)),
    rule(
        "PUT",
        "/projects/{id}/frame-grammar",
        Teacher,
        Path(Project),
    ),
    rule(
        "POST",
        "/projects/{id}/frame-grammar/apply",
        Teacher,
        Path(Project),
    ),
    rule(
        "POST",
        "/projects/{id}/frame-grammar/try",
        Viewer,
        Path(Project),
    ),
    // Demonstrations and what hangs off them.
    rule("GET", "/demonstrations/{id}", Viewer, Path(Demonstration)),
    rule(
        "PATCH",
        "/demonstrations/{id}",
        Teacher,
        Path(Demonstration),
    ),
    rule(
        "DELETE",
        "/demonstrations/{id}",
        Teacher,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/alignments",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "POST",
        "/demonstrations/{id}/alignments",
        Teacher,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/events",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/export",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/labels",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "POST",
        "/demonstrations/{id}/labels",
        Reviewer,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/media/video/thumbnail",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/media/{kind}",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "PUT",
        "/demonstrations/{id}/media/{kind}",
        Teacher,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/media/{kind}/peaks",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/recording.rrd",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "POST",
        "/demonstrations/{id}/undo",
        Reviewer,
        Path(Demonstration),
    ),
    rule(
        "POST",
        "/demonstrations/{id}/redo",
        Reviewer,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/streams/{name}",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "PUT",
        "/demonstrations/{id}/streams/{name}",
        Teacher,
        Path(Demonstration),
    ),
    rule(
        "POST",
        "/demonstrations/{id}/transcripts",
        Teacher,
        Path(Demonstration),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/utterances",
        Viewer,
        Path(Demonstration),
    ),
    rule(
        "POST",
        "/demonstrations/{id}/utterances",
        Teacher,
        Path(Demonstration),
    ),
    rule(
        "POST",
        "/demonstrations/{id}/proposals",
        Teacher,
        Path(Demonstration),
    ),
    rule("PATCH", "/utterances/{id}", Teacher, Path(Utterance)),
    rule("DELETE", "/utterances/{id}", Teacher, Path(Utterance)),
    rule("PATCH", "/alignments/{id}", Teacher, Path(Alignment)),
    rule("DELETE", "/alignments/{id}", Teacher, Path(Alignment)),
    rule("PATCH", "/labels/{id}", Reviewer, Path(Label)),
    rule("DELETE", "/labels/{id}", Reviewer, Path(Label)),
    // Parses, whichever method made them.
    rule(
        "GET",
        "/parses",
        Viewer,
        Query("demonstration_id", Demonstration),
    ),
    rule("GET", "/parses/{id}", Viewer, Path(Parse)),
    // Models.
    rule("GET", "/models", Viewer, Query("project_id", Project)),
    rule("GET", "/models/{id}", Viewer, Path(Model)),
    rule("DELETE", "/models/{id}", Teacher, Path(Model)),
    rule("GET", "/models/{id}/export", Viewer, Path(Model)),
    // Jobs.
    rule("GET", "/jobs", Viewer, SignedIn),
    rule("POST", "/jobs", Teacher, Body),
    rule("GET", "/jobs/{id}", Viewer, Path(Job)),
    rule("POST", "/jobs/{id}/cancel", Teacher, Path(Job)),
    rule("GET", "/jobs/{id}/events", Viewer, Path(Job)),
    // Checks of drafts that touch no project.
    rule("POST", "/frame-grammar/check", Viewer, SignedIn),
];

/// Every rule: the shared routes', then each method's.
pub fn all_rules() -> impl Iterator<Item = &'static Rule> {
    RULES
        .iter()
        .chain(crate::methods::rules().into_iter().flatten())
}

/// The rule of `method path` (a path as the router matched it, with `/api/v1`);
/// HEAD follows GET's rule.
pub fn rule_for(method: &Method, matched: &str) -> Option<&'static Rule> {
    let path = matched.strip_prefix("/api/v1")?;
    let method = if method == Method::HEAD {
        "GET"
    } else {
        method.as_str()
    };
    all_rules().find(|r| r.method == method && r.path == path)
}

/// The query parameter that [`Scope::PathAndOther`] also checks.
pub const OTHER_PARAM: &str = "against";

fn forbidden(message: impl Into<String>) -> ApiError {
    ApiError::new(StatusCode::FORBIDDEN, "forbidden", message)
}

/// The value of query parameter `name`, keys and values decoded as the
/// handlers' `Query` decodes them (so `project%5Fid` is `project_id`).
fn query_param(query: Option<&str>, name: &str) -> Option<String> {
    query.and_then(|q| {
        q.split('&')
            .map(|kv| kv.split_once('=').unwrap_or((kv, "")))
            .find(|(k, _)| percent_decode(k) == name)
            .map(|(_, v)| percent_decode(v))
    })
}

/// `%XX` and `+` of a query value.
fn percent_decode(v: &str) -> String {
    let bytes = v.as_bytes();
    let hex = |b: u8| (b as char).to_digit(16).map(|d| d as u8);
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let escaped = match (bytes[i], bytes.get(i + 1), bytes.get(i + 2)) {
            (b'%', Some(&h), Some(&l)) => hex(h).zip(hex(l)).map(|(h, l)| h * 16 + l),
            _ => None,
        };
        match (escaped, bytes[i]) {
            (Some(b), _) => {
                out.push(b);
                i += 2;
            }
            (None, b'+') => out.push(b' '),
            (None, b) => out.push(b),
        }
        i += 1;
    }
    String::from_utf8_lossy(&out).to_string()
}

/// Checks the matched route's rule for the request's principal.
pub async fn authorize(State(app): State<AppState>, request: Request, next: Next) -> Response {
    let principal = request.extensions().get::<Principal>().cloned();
    let outcome: Result<(), ApiError> = match principal {
        // Only the public login has no principal.
        None => Ok(()),
        Some(p) if p.is_unrestricted() => Ok(()),
        Some(p) => {
            let (mut parts, body) = request.into_parts();
            let matched = parts.extensions.get::<MatchedPath>().cloned();
            let params = RawPathParams::from_request_parts(&mut parts, &())
                .await
                .ok();
            let (method, query) = (parts.method.clone(), parts.uri.query().map(str::to_string));
            let request = Request::from_parts(parts, body);
            let outcome = check(
                &app,
                &p,
                matched.as_ref(),
                params.as_ref(),
                (&method, query.as_deref()),
            )
            .await;
            return match outcome {
                Ok(()) => next.run(request).await,
                Err(e) => e.into_response(),
            };
        }
    };
    match outcome {
        Ok(()) => next.run(request).await,
        Err(e) => e.into_response(),
    }
}

async fn check(
    app: &AppState,
    principal: &Principal,
    matched: Option<&MatchedPath>,
    params: Option<&RawPathParams>,
    (method, query): (&Method, Option<&str>),
) -> Result<(), ApiError> {
    let Some(rule) = matched.and_then(|m| rule_for(method, m.as_str())) else {
        // Every handler has a rule (tests/roles.rs checks it), so a path
        // with rules for other methods only is a method the path lacks: 405,
        // as without accounts. Anything else is closed.
        let allowed: Vec<&str> = matched
            .and_then(|m| m.as_str().strip_prefix("/api/v1"))
            .map(|path| {
                all_rules()
                    .filter(|r| r.path == path)
                    .map(|r| r.method)
                    .collect()
            })
            .unwrap_or_default();
        if !allowed.is_empty() {
            return Err(ApiError::new(
                StatusCode::METHOD_NOT_ALLOWED,
                "method-not-allowed",
                format!(
                    "{method} is not one of this path's methods: {}",
                    allowed.join(", ")
                ),
            ));
        }
        return Err(forbidden("this route declares no role, so it is closed"));
    };
    let id = params.and_then(|p| {
        p.iter()
            .find(|(k, _)| *k == "id")
            .map(|(_, v)| v.to_string())
    });
    let mut targets: Vec<(Owned, String)> = Vec::new();
    match rule.scope {
        Scope::SignedIn | Scope::Body => return Ok(()),
        Scope::Admin => return Err(forbidden("only an administrator may do this")),
        Scope::Path(kind) => targets.extend(id.map(|i| (kind, i))),
        Scope::PathAndOther(kind) => {
            targets.extend(id.map(|i| (kind, i)));
            targets.extend(query_param(query, OTHER_PARAM).map(|o| (kind, o)));
        }
        // Fail closed: without the parameter there is nothing to check against.
        Scope::Query(name, kind) => match query_param(query, name) {
            Some(v) => targets.push((kind, v)),
            None => {
                return Err(ApiError::bad_request(format!("this needs ?{name}=…")).with_field(name));
            }
        },
    }
    for (kind, id) in targets {
        let Some(project) = app.store.project_of(kind, &id).await? else {
            // Nothing to protect: the handler answers 404 as it would.
            continue;
        };
        require_role(app, principal, &project, rule.role)
            .await
            .map_err(|e| match e.status() {
                StatusCode::NOT_FOUND => ApiError::not_found(format!("{id} not found")),
                _ => e,
            })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn query_values_decode() {
        assert_eq!(
            query_param(Some("project%5Fid=P%31"), "project_id").as_deref(),
            Some("P1")
        );
        assert_eq!(
            query_param(Some("x=1&against=m"), OTHER_PARAM).as_deref(),
            Some("m")
        );
        assert_eq!(query_param(Some("project_idx=1"), "project_id"), None);
        assert!(rule_for(&Method::HEAD, "/api/v1/projects/{id}").is_some());
        assert_eq!(percent_decode("a%20b+c"), "a b c");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%zz"), "%zz");
    }

    #[test]
    fn every_rule_is_unique() {
        let rules: Vec<&Rule> = all_rules().collect();
        for (i, a) in rules.iter().enumerate() {
            for b in &rules[i + 1..] {
                assert!(
                    !(a.method == b.method && a.path == b.path),
                    "{} {} twice",
                    a.method,
                    a.path
                );
            }
        }
    }
}
