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
//!   induction, annealing), and jAOG grammars;
//! - [`rnn`]: the logic-words paper's LSTM for the flag and bell tasks, its
//!   training job and the robot page's routes;
//! - [`symbols`]: learned symbols and language grounding (in progress: the
//!   clustering and classifier commands).

use utoipa::openapi::{RefOr, Schema};

pub mod aog;
pub mod grammar_graph;
pub mod rnn;
pub mod scfg;
pub mod symbols;
pub mod taog;

/// Every method's job kinds, in the order the API document lists them
/// (after the shared kinds of `jobs::kinds`). A new method adds its line.
pub(crate) fn job_kinds() -> [&'static [crate::jobs::kinds::JobKind]; 4] {
    [
        aog::JOB_KINDS,
        scfg::JOB_KINDS,
        taog::JOB_KINDS,
        rnn::JOB_KINDS,
    ]
}

/// Every method's routes (under `/api/v1`, with the timed routes' limit and
/// body limit of `routes`). A new method adds its line.
pub(crate) fn routes() -> utoipa_axum::router::OpenApiRouter<crate::state::AppState> {
    utoipa_axum::router::OpenApiRouter::new()
        .merge(aog::routes::router())
        .merge(aog::diff_route::router())
        .merge(scfg::routes::router())
        .merge(taog::routes::router())
        .merge(rnn::routes::router())
        .merge(rnn::replay::router())
}

/// Every method's route rules (see `auth::policy`). A new method adds its line.
pub(crate) fn rules() -> [&'static [crate::auth::policy::Rule]; 4] {
    [aog::RULES, scfg::RULES, taog::RULES, rnn::RULES]
}

/// The body of a stored model, by its kind: the schema of `ModelView.body`
/// (the body itself passes through as stored). A new method that stores
/// models adds its type to [`model_bodies`].
#[derive(Debug)]
pub struct ModelBody;

/// Adds each model kind's body schema to `out`; returns their names.
fn model_bodies(out: &mut Vec<(String, RefOr<Schema>)>) -> Vec<String> {
    use crate::jobs::kinds::schema;
    vec![
        schema::<taskstudio_learn::aog::AndOrGraph>(out),
        schema::<scfg::studio::GrammarBody>(out),
        schema::<taog::studio::TaogBody>(out),
        schema::<rnn::studio::RnnBody>(out),
    ]
}

impl utoipa::PartialSchema for ModelBody {
    // anyOf, not oneOf: a grammar's body is also a T-AOG's without its corpus.
    fn schema() -> RefOr<Schema> {
        let mut any = utoipa::openapi::schema::AnyOfBuilder::new()
            .description(Some("The model's body, as its kind stores it."));
        for name in model_bodies(&mut Vec::new()) {
            any = any.item(utoipa::openapi::Ref::from_schema_name(name));
        }
        any.into()
    }
}

impl utoipa::ToSchema for ModelBody {
    fn schemas(out: &mut Vec<(String, RefOr<Schema>)>) {
        model_bodies(out);
    }
}

/// A stored parse's body, by the method that made it: what `GET /parses`
/// returns. A new method that stores parses adds its variant.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize, utoipa::ToSchema)]
#[serde(untagged)]
pub enum ParseBody {
    Recognition(Box<scfg::studio::StoredRecognition>),
    Aog(aog::parse_body::AogParse),
}

/// Every method's model kinds (see `routes::models`). A new method that
/// stores models adds its line.
pub(crate) fn model_kinds() -> [&'static crate::routes::models::ModelKind; 4] {
    [
        &aog::model::MODEL_KIND,
        &scfg::model::MODEL_KIND,
        &taog::model::MODEL_KIND,
        &rnn::model::MODEL_KIND,
    ]
}
