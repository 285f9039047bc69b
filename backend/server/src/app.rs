//! Assembling the whole HTTP service: the API, `/healthz`, the OpenAPI
//! document, the built UI with a fallback to `index.html` for client-side
//! routes, tracing, and graceful shutdown.

use crate::openapi::document_json;
use crate::routes;
use crate::state::AppState;
use axum::http::header;
use axum::response::{Html, IntoResponse};
use axum::routing::get;
use axum::{Json, Router};
use std::net::SocketAddr;
use tower_http::services::{ServeDir, ServeFile};
use tower_http::trace::TraceLayer;

/// The full router for a state.
pub fn router(state: AppState) -> Router {
    let (api, doc) = routes::api(&state);
    let doc_json = document_json(&doc);
    let mut app = Router::new()
        .route("/healthz", get(healthz))
        .route(
            "/api/v1/openapi.json",
            get(move || async move { ([(header::CONTENT_TYPE, "application/json")], doc_json) }),
        )
        .merge(api);
    if let Some(dir) = &state.config.rerun_viewer_dir {
        app = app.nest_service("/rerun", ServeDir::new(dir));
    }
    app = app.route(
        "/rerun-embed.html",
        get(|| async { axum::response::Html(include_str!("rerun_embed.html")) }),
    );
    app = match state
        .config
        .web_dir
        .as_ref()
        .filter(|d| d.join("index.html").is_file())
    {
        Some(dir) => app
            .fallback_service(ServeDir::new(dir).fallback(ServeFile::new(dir.join("index.html")))),
        None => app.fallback(ui_missing),
    };
    app.layer(axum::middleware::from_fn_with_state(
        state.clone(),
        crate::boundary::guard,
    ))
    .layer(axum::middleware::from_fn(server_timing))
    .layer(TraceLayer::new_for_http())
    .with_state(state)
}

/// Adds `Server-Timing: app;dur=<ms>`: the time the server spent before the
/// response headers left (for a streamed download, before the body).
async fn server_timing(
    request: axum::extract::Request,
    next: axum::middleware::Next,
) -> axum::response::Response {
    let started = std::time::Instant::now();
    let mut response = next.run(request).await;
    let ms = started.elapsed().as_secs_f64() * 1000.0;
    if let Ok(v) = format!("app;dur={ms:.3}").parse() {
        response.headers_mut().insert("server-timing", v);
    }
    response
}

/// The OpenAPI document, for the snapshot test and tools.
pub fn openapi_json(state: &AppState) -> String {
    document_json(&routes::api(state).1)
}

async fn healthz() -> impl IntoResponse {
    Json(serde_json::json!({"status": "ok"}))
}

async fn ui_missing() -> impl IntoResponse {
    (
        axum::http::StatusCode::NOT_FOUND,
        Html(
            "<!doctype html><title>taskstudio</title><p>The web UI is not built. Run <code>make run</code>, \
              or pass <code>--web-dir</code> pointing at <code>web/dist</code>. The API is at \
              <a href=\"/api/v1/openapi.json\">/api/v1/openapi.json</a>.</p>",
        ),
    )
}

/// Serves until ctrl-c or SIGTERM, then finishes the requests in flight.
pub async fn serve(listener: tokio::net::TcpListener, state: AppState) -> std::io::Result<()> {
    let app = router(state).into_make_service_with_connect_info::<SocketAddr>();
    axum::serve(listener, app)
        .with_graceful_shutdown(shutdown_signal())
        .await
}

async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = terminate => {},
    }
    tracing::info!("shutting down: finishing requests in flight");
}
