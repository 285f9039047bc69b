//! The learning methods, one folder each: what a method adds to the studio
//! (its routes, job kinds, model kind, CLI commands and studio glue) lives
//! in its folder, on top of the shared layers (`http`, `jobs`, `io`, `cli`,
//! `routes`). See `docs/architecture.md`.
//!
//! - [`aog`]: And-Or graphs of the cloth-folding paper, learned from
//!   demonstrations, parsing, and the correction dialogue;
//! - [`scfg`]: stochastic context-free action grammars of the box study,
//!   recognition from detector weights and EM re-estimation;
//! - [`taog`]: temporal And-Or graphs from tactile-glove data (segmenting,
//!   induction, annealing), and jAOG grammars.

pub mod aog;
pub mod scfg;
pub mod taog;

/// Every method's job kinds, in the order the API document lists them
/// (after the shared kinds of `jobs::kinds`). A new method adds its line.
pub(crate) fn job_kinds() -> [&'static [crate::jobs::kinds::JobKind]; 3] {
    [aog::JOB_KINDS, scfg::JOB_KINDS, taog::JOB_KINDS]
}

/// Every method's routes (under `/api/v1`, with the timed routes' limit and
/// body limit of `routes`). A new method adds its line.
pub(crate) fn routes() -> utoipa_axum::router::OpenApiRouter<crate::state::AppState> {
    utoipa_axum::router::OpenApiRouter::new()
        .merge(aog::routes::router())
        .merge(scfg::routes::router())
        .merge(taog::routes::router())
}

/// Every method's route rules (see `auth::policy`). A new method adds its line.
pub(crate) fn rules() -> [&'static [crate::auth::policy::Rule]; 3] {
    [aog::RULES, scfg::RULES, taog::RULES]
}

/// Every method's model kinds (see `routes::models`). A new method that
/// stores models adds its line.
pub(crate) fn model_kinds() -> [&'static crate::routes::models::ModelKind; 2] {
    [&aog::model::MODEL_KIND, &taog::model::MODEL_KIND]
}
