//! Accounts over HTTP: signing in and out (a session cookie), who am I, API
//! tokens, users (admins), and a project's members (owners change them).

use crate::auth::{self, Principal, SESSION_SECONDS, password};
use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::ApiJson;
use crate::state::AppState;
use axum::Json;
use axum::extract::{ConnectInfo, Path, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use std::net::SocketAddr;
use taskstudio_storage::{Member, Role, TokenInfo, User};
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(login))
        .routes(routes!(logout))
        .routes(routes!(me))
        .routes(routes!(list_tokens, create_token))
        .routes(routes!(delete_token))
        .routes(routes!(list_users, create_user))
        .routes(routes!(list_members))
        .routes(routes!(put_member, delete_member))
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Login {
    pub username: String,
    pub password: String,
}

/// Who is signed in (`user` is null in open single-user mode).
#[derive(Debug, Serialize, ToSchema)]
pub struct Me {
    pub accounts: bool,
    pub user: Option<User>,
}

fn me_of(principal: Option<&Principal>) -> Me {
    match principal {
        Some(Principal::User(u)) => Me {
            accounts: true,
            user: Some(u.clone()),
        },
        _ => Me {
            accounts: false,
            user: None,
        },
    }
}

fn signed_in(principal: &Option<axum::Extension<Principal>>) -> Option<&Principal> {
    principal.as_ref().map(|p| &p.0)
}

fn cookie(app: &AppState, value: &str, max_age: i64) -> HeaderValue {
    let text = format!(
        "{}={value}; HttpOnly; SameSite=Strict; Path=/; Max-Age={max_age}{}",
        auth::session_cookie_name(app),
        if auth::behind_https(app) {
            "; Secure"
        } else {
            ""
        }
    );
    HeaderValue::from_str(&text).expect("a cookie of hex and ASCII")
}

/// Sign in: sets an HttpOnly session cookie (SameSite=Strict) for 14 days.
/// Attempts are limited per user and address (429 past ten in ten minutes).
#[utoipa::path(post, path = "/auth/login", tag = "accounts", request_body = Login,
    responses((status = 200, body = Me, headers(("Set-Cookie" = String))),
        (status = 400, body = Problem), (status = 401, body = Problem), (status = 429, body = Problem)))]
async fn login(
    State(app): State<AppState>,
    connected: Option<axum::Extension<ConnectInfo<SocketAddr>>>,
    ApiJson(body): ApiJson<Login>,
) -> ApiResult<Response> {
    if !app.store.has_users().await? {
        return Err(ApiError::bad_request(
            "this studio has no accounts; create the first with `taskstudio user add NAME --admin --password-stdin`",
        ));
    }
    // Checked before anything is kept or hashed for the attempt.
    if body.username.chars().count() > 64 || body.password.len() > 1024 {
        return Err(ApiError::new(
            StatusCode::UNAUTHORIZED,
            "unauthorized",
            "wrong user name or password",
        ));
    }
    let from = connected.map(|c| c.0.0.ip());
    if let Err(wait) = app.login_throttle.attempt(&body.username, from) {
        let mut e = ApiError::new(
            StatusCode::TOO_MANY_REQUESTS,
            "too-many-attempts",
            format!(
                "too many sign-in attempts; try again in {} s",
                wait.as_secs() + 1
            ),
        )
        .into_response();
        e.headers_mut()
            .insert(header::RETRY_AFTER, HeaderValue::from(wait.as_secs() + 1));
        return Ok(e);
    }
    let found = app.store.user_with_hash(&body.username).await.ok();
    let (password_given, store) = (body.password.clone(), found.clone());
    // Each check holds 19 MiB for a while: a few at once, the rest wait.
    let _slot = password::SLOTS
        .acquire()
        .await
        .map_err(ApiError::internal)?;
    let user = tokio::task::spawn_blocking(move || match store {
        Some((user, hash)) => password::verify(&password_given, &hash).then_some(user),
        None => {
            password::verify(&password_given, password::decoy());
            None
        }
    })
    .await
    .map_err(ApiError::internal)?
    .ok_or_else(|| {
        ApiError::new(
            StatusCode::UNAUTHORIZED,
            "unauthorized",
            "wrong user name or password",
        )
    })?;
    app.login_throttle.succeeded(&body.username, from);
    let secret = auth::new_secret();
    app.store
        .create_session(&user.id, &secret, SESSION_SECONDS)
        .await?;
    let mut response = Json(me_of(Some(&Principal::User(user)))).into_response();
    response
        .headers_mut()
        .insert(header::SET_COOKIE, cookie(&app, &secret, SESSION_SECONDS));
    Ok(response)
}

/// Sign out: the session ends and its cookie is cleared.
#[utoipa::path(post, path = "/auth/logout", tag = "accounts",
    responses((status = 204, headers(("Set-Cookie" = String))), (status = 401, body = Problem)))]
async fn logout(State(app): State<AppState>, headers: HeaderMap) -> ApiResult<Response> {
    if let Some(secret) = auth::session_secret(&headers, auth::session_cookie_name(&app)) {
        app.store.delete_session(&secret).await?;
    }
    let mut response = StatusCode::NO_CONTENT.into_response();
    response
        .headers_mut()
        .insert(header::SET_COOKIE, cookie(&app, "", 0));
    Ok(response)
}

/// Who is signed in.
#[utoipa::path(get, path = "/auth/me", tag = "accounts",
    responses((status = 200, body = Me), (status = 401, body = Problem)))]
async fn me(principal: Option<axum::Extension<Principal>>) -> Json<Me> {
    Json(me_of(signed_in(&principal)))
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewToken {
    pub name: String,
    /// Days until the token is refused: 1-365, default 90.
    #[serde(
        default,
        deserialize_with = "crate::http::extract::count_in::<_, 1, 365>"
    )]
    #[schema(minimum = 1, maximum = 365)]
    pub expires_in_days: Option<u32>,
}

/// The token, shown this once (the studio keeps only its hash).
#[derive(Debug, Serialize, ToSchema)]
pub struct IssuedToken {
    pub id: String,
    pub name: String,
    pub token: String,
    /// After this the token answers 401; make a new one before.
    pub expires_at: Option<chrono::DateTime<chrono::Utc>>,
}

/// Make an API token for the signed-in user, sent as `Authorization: Bearer`.
#[utoipa::path(post, path = "/auth/tokens", tag = "accounts", request_body = NewToken,
    responses((status = 201, body = IssuedToken), (status = 400, body = Problem), (status = 401, body = Problem)))]
async fn create_token(
    State(app): State<AppState>,
    principal: Option<axum::Extension<Principal>>,
    ApiJson(body): ApiJson<NewToken>,
) -> ApiResult<(StatusCode, Json<IssuedToken>)> {
    let Some(Principal::User(user)) = signed_in(&principal) else {
        return Err(ApiError::bad_request(
            "this studio has no accounts, so tokens are not needed",
        ));
    };
    let secret = auth::new_secret();
    let days = body
        .expires_in_days
        .unwrap_or(taskstudio_storage::DEFAULT_TOKEN_DAYS);
    let made = app
        .store
        .create_token(&user.id, &body.name, &secret, days)
        .await?;
    Ok((
        StatusCode::CREATED,
        Json(IssuedToken {
            id: made.id,
            name: made.name,
            token: secret,
            expires_at: made.expires_at,
        }),
    ))
}

#[derive(Debug, Serialize, ToSchema)]
pub struct TokenList {
    pub items: Vec<TokenInfo>,
}

/// The signed-in user's API tokens (names and dates; the secrets were shown once).
#[utoipa::path(get, path = "/auth/tokens", tag = "accounts",
    responses((status = 200, body = TokenList), (status = 401, body = Problem)))]
async fn list_tokens(
    State(app): State<AppState>,
    principal: Option<axum::Extension<Principal>>,
) -> ApiResult<Json<TokenList>> {
    let items = match signed_in(&principal) {
        Some(Principal::User(user)) => app.store.tokens(&user.id).await?,
        _ => Vec::new(),
    };
    Ok(Json(TokenList { items }))
}

/// Revoke one of the signed-in user's API tokens.
#[utoipa::path(delete, path = "/auth/tokens/{id}", tag = "accounts", params(("id" = String, Path)),
    responses((status = 204), (status = 401, body = Problem), (status = 404, body = Problem)))]
async fn delete_token(
    State(app): State<AppState>,
    principal: Option<axum::Extension<Principal>>,
    Path(id): Path<String>,
) -> ApiResult<StatusCode> {
    let Some(Principal::User(user)) = signed_in(&principal) else {
        return Err(ApiError::not_found(format!("token {id} not found")));
    };
    app.store.delete_token(&user.id, &id).await?;
    Ok(StatusCode::NO_CONTENT)
}

#[derive(Debug, Serialize, ToSchema)]
pub struct UserList {
    pub items: Vec<User>,
}

/// Every user (administrators).
#[utoipa::path(get, path = "/users", tag = "accounts",
    responses((status = 200, body = UserList), (status = 401, body = Problem), (status = 403, body = Problem)))]
async fn list_users(State(app): State<AppState>) -> ApiResult<Json<UserList>> {
    Ok(Json(UserList {
        items: app.store.users().await?,
    }))
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewUser {
    /// 1-64 characters, no spaces or control characters.
    #[schema(pattern = "^[^\\s\\u0000-\\u001F\\u007F-\\u009F]{1,64}$")]
    pub username: String,
    /// At least 8 characters.
    #[schema(min_length = 8)]
    pub password: String,
    #[serde(default)]
    pub is_admin: bool,
}

/// Add a user (administrators).
#[utoipa::path(post, path = "/users", tag = "accounts", request_body = NewUser,
    responses((status = 201, body = User), (status = 400, body = Problem), (status = 401, body = Problem),
        (status = 403, body = Problem)))]
async fn create_user(
    State(app): State<AppState>,
    ApiJson(body): ApiJson<NewUser>,
) -> ApiResult<(StatusCode, Json<User>)> {
    let given = body.password.clone();
    let hash = tokio::task::spawn_blocking(move || password::hash(&given))
        .await
        .map_err(ApiError::internal)?
        .map_err(|e| ApiError::bad_request(e).with_field("password"))?;
    let user = app
        .store
        .create_user(&body.username, &hash, body.is_admin)
        .await?;
    Ok((StatusCode::CREATED, Json(user)))
}

#[derive(Debug, Serialize, ToSchema)]
pub struct MemberList {
    pub items: Vec<Member>,
}

/// A project's members and their roles.
#[utoipa::path(get, path = "/projects/{id}/members", tag = "accounts", params(("id" = String, Path)),
    responses((status = 200, body = MemberList), (status = 401, body = Problem), (status = 404, body = Problem)))]
async fn list_members(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Json<MemberList>> {
    app.store.project(&id).await?;
    Ok(Json(MemberList {
        items: app.store.members(&id).await?,
    }))
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct MemberRole {
    pub role: Role,
}

/// Give a user a role in the project (owners).
#[utoipa::path(put, path = "/projects/{id}/members/{username}", tag = "accounts",
    params(("id" = String, Path), ("username" = String, Path)), request_body = MemberRole,
    responses((status = 200, body = MemberList), (status = 400, body = Problem), (status = 401, body = Problem),
        (status = 403, body = Problem), (status = 404, body = Problem)))]
async fn put_member(
    State(app): State<AppState>,
    Path((id, username)): Path<(String, String)>,
    ApiJson(body): ApiJson<MemberRole>,
) -> ApiResult<Json<MemberList>> {
    app.store.set_member(&id, &username, body.role).await?;
    Ok(Json(MemberList {
        items: app.store.members(&id).await?,
    }))
}

/// Take a user's role in the project away (owners).
#[utoipa::path(delete, path = "/projects/{id}/members/{username}", tag = "accounts",
    params(("id" = String, Path), ("username" = String, Path)),
    responses((status = 200, body = MemberList), (status = 401, body = Problem), (status = 403, body = Problem),
        (status = 404, body = Problem)))]
async fn delete_member(
    State(app): State<AppState>,
    Path((id, username)): Path<(String, String)>,
) -> ApiResult<Json<MemberList>> {
    app.store.remove_member(&id, &username).await?;
    Ok(Json(MemberList {
        items: app.store.members(&id).await?,
    }))
}
