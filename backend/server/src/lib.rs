//! The taskstudio server: the HTTP API (axum), the CLI, and the glue between
//! storage, datasets and the learners.
//!
//! - [`app`]: the router (API under `/api/v1`, `/healthz`, the OpenAPI document,
//!   the built UI) and graceful serving; [`boundary`]: the Host and Origin
//!   checks every request passes first (DNS rebinding, other sites' pages);
//!   [`auth`]: accounts, sessions and tokens, and each route's role.
//! - [`routes`]: one module per resource; handlers extract, call storage, map.
//! - [`error`]: the one error type, rendered as `application/problem+json`.
//! - [`extract`]: JSON, query, `If-Match` and actor extractors.
//! - [`bundle_io`]: bundle import and export; [`export`]: exports in other
//!   tools' formats (LeRobot, EAF, TextGrid, WebVTT, SRT, Rerun, CSV/JSONL);
//!   [`sample`]: the first-start samples (cloth, box study, glove).
//! - [`housekeeping`]: the sweeps of unfinished uploads, unreferenced blobs
//!   and stale scratch folders.
//! - [`jobs`]: the job queue's workers, their settings' ranges and budgets, and the kinds of job (speech, learning,
//!   parsing, cross-validation, action recognition and EM, glove segmentation
//!   and T-AOG learning); [`transcript_import`]: transcripts into a demonstration.
//! - [`scfg`], [`scfg_studio`]: action grammars (read, check, parse detector
//!   streams) and what the studio keeps of them (grammar models,
//!   recognitions, the confusion matrix, object associations).
//! - [`taog_studio`]: glove recordings from their streams, the glove view,
//!   label tiers, T-AOG models as And-Or graphs, jAOG import.
//! - [`grammar_cli`]: `taskstudio grammar score | check` on files.
//! - [`learning`]: demonstrations → the learners' inputs; [`commands`]: the
//!   learning commands; [`dialogue`]: correction dialogues (parse under the
//!   teacher's corrections, read an answer, store its labels, reply).
//! - `taskstudio bench` runs the paper benchmarks of the `taskstudio-bench`
//!   crate (`backend/bench`).
//! - [`cli`]: `taskstudio serve | import | export | transcript | stream | learn | model | grammar | parse | job | simulate | bench | migrate`;
//!   [`job_cli`]: `job run | watch | cancel` against a running server;
//!   [`user_cli`]: `user add | list | remove | passwd`.

pub mod app;
pub mod auth;
pub mod cli;
pub mod commands;
pub mod dialogue;
pub mod failpoint;
pub mod frame_grammar;
pub mod http;
pub mod io;
pub mod jobs;
pub mod learning;
pub mod openapi;
pub mod routes;
pub mod scfg;
pub mod scfg_studio;
pub mod state;
pub mod taog_studio;

pub use state::{AppState, ServerConfig};

/// The text a serde enum serialises to (`typed`, `ms`, `vtt`, …).
pub(crate) fn enum_text<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_default()
}
