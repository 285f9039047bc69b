//! Who is asking, and what they may do.
//!
//! - **Open mode.** With no users in the data directory (and only then may
//!   the server listen on loopback alone, see `cli`), every request is the
//!   studio's single user, named by `X-Actor` as before.
//! - **Accounts.** Once a user exists, every API request but the login needs
//!   a session cookie ([`SESSION_COOKIE`], set by `POST /auth/login`) or an
//!   `Authorization: Bearer` API token; 401 otherwise. The signed-in user is
//!   the actor of every change (`X-Actor` is ignored), and [`policy`] decides
//!   from the route and the user's role in the project whether they may.
//!
//! [`password`] hashes with Argon2id; sessions and tokens are random secrets
//! the client holds and the store keeps only as hashes.

pub mod password;
pub mod policy;
pub mod throttle;

use crate::http::error::ApiError;
use crate::state::AppState;
use axum::extract::{Request, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use rand::RngCore;
use taskstudio_storage::{Role, User};

/// The session cookie's name over plain HTTP (loopback, or a proxy that
/// does not say it is HTTPS).
pub const SESSION_COOKIE: &str = "taskstudio_session";
/// Its name behind HTTPS (`--public-url https://…`): the `__Host-` prefix
/// makes browsers refuse it unless it is Secure, for this host only and for
/// every path, so a sibling subdomain cannot plant a session of its own.
pub const SECURE_SESSION_COOKIE: &str = "__Host-taskstudio_session";

/// Whether the studio is served over HTTPS (its public URL says so): then
/// the session cookie is Secure and `__Host-` prefixed.
pub fn behind_https(app: &AppState) -> bool {
    app.config
        .public_url
        .as_deref()
        .is_some_and(|u| u.starts_with("https://"))
}

/// The session cookie's name for this studio.
pub fn session_cookie_name(app: &AppState) -> &'static str {
    if behind_https(app) {
        SECURE_SESSION_COOKIE
    } else {
        SESSION_COOKIE
    }
}
/// How long a session lasts, in seconds (14 days).
pub const SESSION_SECONDS: i64 = 14 * 24 * 3600;

/// Who a request comes from, put in its extensions by [`authenticate`].
#[derive(Debug, Clone)]
pub enum Principal {
    /// No accounts: the single user of a loopback studio.
    Open,
    User(User),
}

impl Principal {
    /// The actor recorded in the history, when accounts are on.
    pub fn username(&self) -> Option<&str> {
        match self {
            Principal::Open => None,
            Principal::User(u) => Some(&u.username),
        }
    }

    /// Whether this principal may do anything anywhere.
    pub fn is_unrestricted(&self) -> bool {
        match self {
            Principal::Open => true,
            Principal::User(u) => u.is_admin,
        }
    }
}

/// A fresh random secret for a session or token (256 bits, hex).
pub fn new_secret() -> String {
    let mut bytes = [0u8; 32];
    rand::rng().fill_bytes(&mut bytes);
    hex::encode(bytes)
}

/// The session cookie's or bearer token's secret in `headers`, and which it was.
fn credentials(headers: &HeaderMap, cookie_name: &str) -> Option<(String, bool)> {
    if let Some(bearer) = headers
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "))
    {
        return Some((bearer.trim().to_string(), true));
    }
    session_secret(headers, cookie_name).map(|s| (s, false))
}

/// The session cookie's value, if the request carries one.
pub fn session_secret(headers: &HeaderMap, cookie_name: &str) -> Option<String> {
    headers
        .get_all(header::COOKIE)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(';'))
        .filter_map(|pair| pair.trim().split_once('='))
        .find(|(name, _)| *name == cookie_name)
        .map(|(_, value)| value.to_string())
}

/// API paths that answer without signing in.
fn is_public(path: &str) -> bool {
    path == "/api/v1/auth/login"
}

/// Finds the principal of every API request; with accounts on, refuses
/// (401) a request that has neither a live session nor a valid token.
pub async fn authenticate(
    State(app): State<AppState>,
    mut request: Request,
    next: Next,
) -> Response {
    let principal = match principal_of(&app, request.headers()).await {
        Ok(p) => p,
        Err(e) => return e.into_response(),
    };
    match principal {
        Some(p) => {
            request.extensions_mut().insert(p);
        }
        None if is_public(request.uri().path()) => {}
        None => {
            return ApiError::new(
                StatusCode::UNAUTHORIZED,
                "unauthorized",
                "sign in first: POST /api/v1/auth/login, or send Authorization: Bearer <token>",
            )
            .into_response();
        }
    }
    next.run(request).await
}

/// `Some(Open)` without accounts; with them the signed-in user, or `None`.
async fn principal_of(app: &AppState, headers: &HeaderMap) -> Result<Option<Principal>, ApiError> {
    use std::sync::atomic::Ordering;
    if !app.accounts_seen.load(Ordering::Relaxed) {
        if !app.store.has_users().await? {
            return Ok(Some(Principal::Open));
        }
        app.accounts_seen.store(true, Ordering::Relaxed);
    }
    let Some((secret, bearer)) = credentials(headers, session_cookie_name(app)) else {
        return Ok(None);
    };
    let user = match bearer {
        true => app.store.token_user(&secret).await?,
        false => app.store.session_user(&secret).await?,
    };
    Ok(user.map(Principal::User))
}

/// The signed-in user's role in `project_id` (`Owner` for an admin or in
/// open mode); 404 for a project they are not a member of, as for one
/// that does not exist; 403 when their role is below `needed`.
pub async fn require_role(
    app: &AppState,
    principal: &Principal,
    project_id: &str,
    needed: Role,
) -> Result<Role, ApiError> {
    let user = match principal {
        _ if principal.is_unrestricted() => return Ok(Role::Owner),
        Principal::User(u) => u,
        Principal::Open => unreachable!("open mode is unrestricted"),
    };
    let role = app
        .store
        .member_role(project_id, &user.id)
        .await?
        .ok_or_else(|| ApiError::not_found(format!("project {project_id} not found")))?;
    if role < needed {
        return Err(ApiError::new(
            StatusCode::FORBIDDEN,
            "forbidden",
            format!(
                "a {} of this project may not do this; it needs a {}",
                role.as_str(),
                needed.as_str()
            ),
        ));
    }
    Ok(role)
}

impl<S: Send + Sync> axum::extract::FromRequestParts<S> for Principal {
    type Rejection = ApiError;

    async fn from_request_parts(
        parts: &mut axum::http::request::Parts,
        _: &S,
    ) -> Result<Self, ApiError> {
        parts
            .extensions
            .get::<Principal>()
            .cloned()
            .ok_or_else(|| ApiError::new(StatusCode::UNAUTHORIZED, "unauthorized", "sign in first"))
    }
}

/// Of `ids`, the projects `principal` may see (all of them when unrestricted).
pub async fn visible_projects(
    app: &AppState,
    principal: &Principal,
) -> Result<Option<std::collections::HashSet<String>>, ApiError> {
    match principal {
        _ if principal.is_unrestricted() => Ok(None),
        Principal::User(u) => Ok(Some(
            app.store
                .member_projects(&u.id)
                .await?
                .into_iter()
                .collect(),
        )),
        Principal::Open => Ok(None),
    }
}

/// Makes the creator of a project its owner (with accounts on).
pub async fn own(app: &AppState, principal: &Principal, project_id: &str) -> Result<(), ApiError> {
    if let Principal::User(u) = principal {
        app.store
            .set_member(project_id, &u.username, Role::Owner)
            .await?;
    }
    Ok(())
}

/// A row another one refers to (a job's model, a dialogue's model, a
/// similarity project) must be one `principal` may read: 404 otherwise, as
/// for a row that does not exist. A missing row is the handler's to report.
pub async fn require_readable(
    app: &AppState,
    principal: &Principal,
    kind: taskstudio_storage::Owned,
    id: &str,
) -> Result<(), ApiError> {
    if principal.is_unrestricted() {
        return Ok(());
    }
    if let Some(project) = app.store.project_of(kind, id).await? {
        require_role(app, principal, &project, Role::Viewer)
            .await
            .map_err(|_| ApiError::not_found(format!("{id} not found")))?;
    }
    Ok(())
}
