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
    if let Some(dir) = &state.config.meshcat_viewer_dir {
        app = app.nest_service("/meshcat", ServeDir::new(dir));
    }
    app = app
        .route(
            "/rerun-embed.html",
            get(|| async { axum::response::Html(include_str!("rerun_embed.html")) }),
        )
        .route(
            "/meshcat-embed.html",
            get(|| async { axum::response::Html(include_str!("meshcat_embed.html")) }),
        )
        .route(
            "/meshcat-embed.js",
            get(|| async {
                (
                    [(header::CONTENT_TYPE, "text/javascript; charset=utf-8")],
                    include_str!("meshcat_embed.js"),
                )
            }),
        )
        .route(
            "/rerun-embed.js",
            get(|| async {
                (
                    [(header::CONTENT_TYPE, "text/javascript; charset=utf-8")],
                    include_str!("rerun_embed.js"),
                )
            }),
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
        crate::http::boundary::guard,
    ))
    .layer(axum::middleware::from_fn(server_timing))
    .layer(axum::middleware::from_fn(security_headers))
    .layer(TraceLayer::new_for_http())
    .with_state(state)
}

/// What every page may load: its own scripts (and WebAssembly, for the Rerun
/// viewer), styles (inline ones too: the viewers and React set them), images,
/// media and workers from blobs it made, connections to itself; and no other
/// site may frame it.
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; \
    style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; media-src 'self' blob:; \
    worker-src 'self' blob:; connect-src 'self'; object-src 'none'; base-uri 'self'; \
    form-action 'self'; frame-ancestors 'self'";

/// The security headers of every response (a handler's own win).
async fn security_headers(
    request: axum::extract::Request,
    next: axum::middleware::Next,
) -> axum::response::Response {
    let mut response = next.run(request).await;
    let h = response.headers_mut();
    for (name, value) in [
        ("content-security-policy", CONTENT_SECURITY_POLICY),
        ("x-content-type-options", "nosniff"),
        ("referrer-policy", "same-origin"),
        ("x-frame-options", "SAMEORIGIN"),
        ("cross-origin-opener-policy", "same-origin"),
    ] {
        if !h.contains_key(name) {
            h.insert(name, axum::http::HeaderValue::from_static(value));
        }
    }
    response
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

/// Serves until ctrl-c or SIGTERM, then finishes the requests in flight
/// (for at most [`SHUTDOWN_GRACE`]). At most `max_connections` are served
/// at once, and a connection that sends no complete request headers within
/// `header_read_timeout` (from its start, or from its last response) is
/// closed: thousands of idle sockets once used up every file descriptor.
pub async fn serve(listener: tokio::net::TcpListener, state: AppState) -> std::io::Result<()> {
    serve_until(listener, state, shutdown_signal()).await
}

/// How long a shutdown waits for open connections (event streams last as long as their job).
pub const SHUTDOWN_GRACE: std::time::Duration = std::time::Duration::from_secs(10);

/// [`serve`], stopping when `stop` completes.
pub async fn serve_until(
    listener: tokio::net::TcpListener,
    state: AppState,
    stop: impl std::future::Future<Output = ()>,
) -> std::io::Result<()> {
    use hyper_util::rt::{TokioExecutor, TokioIo, TokioTimer};
    let (timeout, max) = (
        state.config.header_read_timeout,
        state.config.max_connections.max(1),
    );
    let app = router(state);
    let slots = std::sync::Arc::new(tokio::sync::Semaphore::new(max));
    let graceful = hyper_util::server::graceful::GracefulShutdown::new();
    let mut stop = std::pin::pin!(stop);
    loop {
        let slot = tokio::select! {
            s = slots.clone().acquire_owned() => s.expect("the semaphore is never closed"),
            _ = &mut stop => break,
        };
        let (stream, peer) = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok(a) => a,
                Err(e) => {
                    // Out of descriptors or a connection reset before accept: wait, go on.
                    tracing::warn!("cannot accept a connection: {e}");
                    tokio::time::sleep(std::time::Duration::from_millis(100)).await;
                    continue;
                }
            },
            _ = &mut stop => break,
        };
        let service = hyper_util::service::TowerToHyperService::new(
            app.clone()
                .layer(axum::Extension(axum::extract::ConnectInfo(peer))),
        );
        let watcher = graceful.watcher();
        tokio::spawn(async move {
            // HTTP/1 only: browsers speak HTTP/2 only over TLS (a proxy's job
            // here), and h2c connections would escape the header timeout.
            let mut builder =
                hyper_util::server::conn::auto::Builder::new(TokioExecutor::new()).http1_only();
            builder
                .http1()
                .timer(TokioTimer::new())
                .header_read_timeout(timeout);
            let conn = builder.serve_connection_with_upgrades(TokioIo::new(stream), service);
            if let Err(e) = watcher.watch(conn).await {
                tracing::debug!("connection from {peer}: {e}");
            }
            drop(slot);
        });
    }
    drop(listener);
    tokio::select! {
        _ = graceful.shutdown() => {}
        _ = tokio::time::sleep(SHUTDOWN_GRACE) => {
            tracing::info!("stopping with connections still open");
        }
    }
    Ok(())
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
