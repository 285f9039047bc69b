//! The HTTP API under `/api/v1`: one module per resource, each with its own
//! `router()`, merged here together with the OpenAPI document they describe.
//! Any other path under `/api/` is a JSON 404, never the UI's index page.

mod annotations;
mod auth;
mod demonstrations;
mod events;
mod exports;
mod frame_grammar;
mod jobs;
mod media;
pub(crate) mod models;
mod parses;
mod projects;
mod proposals;
mod streams;
mod transcripts;
mod undo;

use crate::http::error::ApiError;
use crate::openapi::ApiDoc;
use crate::state::AppState;
use axum::Json;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::any;
use serde::Serialize;
use tower_http::timeout::TimeoutLayer;
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;

/// The API routes and the OpenAPI document generated from them.
pub fn api(state: &AppState) -> (axum::Router<AppState>, utoipa::openapi::OpenApi) {
    let timed = OpenApiRouter::new()
        .merge(auth::router())
        .merge(projects::router())
        .merge(demonstrations::router())
        .merge(streams::router())
        .merge(annotations::router())
        .merge(proposals::router())
        .merge(events::router())
        .merge(transcripts::router())
        .merge(jobs::router())
        .merge(undo::router())
        .merge(frame_grammar::router())
        .merge(models::router())
        .merge(parses::router())
        .merge(crate::meshcat::recording::router())
        .merge(crate::methods::routes())
        .layer(axum::extract::DefaultBodyLimit::max(
            state.config.max_body_bytes,
        ))
        .layer(TimeoutLayer::with_status_code(
            StatusCode::REQUEST_TIMEOUT,
            state.config.request_timeout,
        ));
    // Media transfers, exports and bundle uploads stream for as long as they
    // take and have their own size limit; a job's event stream lasts as long as the job,
    // a scene's WebSocket as long as its viewer.
    let v1 = OpenApiRouter::new()
        .merge(timed)
        .merge(media::router())
        .merge(exports::router())
        .merge(jobs::streaming_router())
        .merge(crate::meshcat::route::router());
    let (router, mut doc) = OpenApiRouter::with_openapi(ApiDoc::openapi())
        .nest("/api/v1", v1)
        .split_for_parts();
    crate::http::boundary::document(&mut doc);
    crate::jobs::document::document(&mut doc);
    crate::openapi::document_request_errors(&mut doc);
    crate::openapi::problems_as_problem_json(&mut doc);
    let router = router
        .route_layer(axum::middleware::from_fn_with_state(
            state.clone(),
            crate::auth::policy::authorize,
        ))
        .route("/api/{*rest}", any(api_not_found))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            crate::auth::authenticate,
        ));
    (router, doc)
}

async fn api_not_found() -> ApiError {
    ApiError::not_found("no such API path; GET /api/v1/openapi.json lists them")
}

/// A JSON response for a versioned resource, with its revision as the ETag.
pub(crate) fn versioned<T: Serialize>(status: StatusCode, revision: i64, body: T) -> Response {
    (
        status,
        [(header::ETAG, format!("\"{revision}\""))],
        Json(body),
    )
        .into_response()
}
