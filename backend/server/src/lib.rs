//! The taskstudio server: the HTTP API (axum), the CLI, and the glue between
//! storage, datasets and the learners. `docs/architecture.md` is the map.
//!
//! Shared layers:
//! - [`app`]: the router (API under `/api/v1`, `/healthz`, the OpenAPI
//!   document, the built UI) and graceful serving; [`state`]: its state and
//!   configuration; [`openapi`]: the API document.
//! - [`http`]: the error type (problem+json), extractors, whole-list reads,
//!   blocking work, and the Host/Origin boundary every request passes first.
//! - [`auth`]: accounts, sessions and tokens, and each route's role.
//! - [`routes`]: the resources every method shares (projects,
//!   demonstrations, annotations, media, streams, exports, jobs, models, …).
//! - [`jobs`]: the job queue's workers, budgets and settings' ranges, the
//!   registry of job kinds, and the jobs no method owns (speech, peaks).
//! - [`io`]: bundles, other tools' formats, the samples, media probing,
//!   transcript import, housekeeping.
//! - [`cli`]: `taskstudio serve | import | export | transcript | stream |
//!   learn | model | grammar | parse | job | simulate | bench | user | migrate`
//!   (`bench` runs the `taskstudio-bench` crate's paper benchmarks).
//! - [`meshcat`]: live 3D scenes in meshcat's protocol (the WebSocket its
//!   viewer opens, and the ZeroMQ endpoint its clients send to).
//! - [`frame_grammar`]: a project's verb-frame grammar; [`failpoint`]: crash-test hooks.
//!
//! The methods, one folder each ([`methods`]): `aog` (And-Or graphs and the
//! correction dialogue), `scfg` (stochastic action grammars), `taog`
//! (temporal And-Or graphs from glove data).

pub mod app;
pub mod auth;
pub mod cli;
pub mod failpoint;
pub mod frame_grammar;
pub mod http;
pub mod io;
pub mod jobs;
pub mod meshcat;
pub mod methods;
pub mod openapi;
pub mod routes;
pub mod state;

pub use state::{AppState, ServerConfig};

/// The text a serde enum serialises to (`typed`, `ms`, `vtt`, …).
pub(crate) fn enum_text<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_default()
}
