//! Stochastic action grammars: check a draft (for the editor's live
//! errors), save one as a project's model, read a demonstration's
//! recognition, the project's confusion matrix and what the studio has
//! associated with each object. Recognition itself runs as the
//! `recognise-actions` job; re-estimating a grammar as `estimate-scfg`.

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::{Actor, ApiJson, ApiQuery};
use crate::methods::scfg::studio::{
    ACTION_TIER, Association, Confusion, SCFG_KIND, StoredRecognition, associations, confusion,
    save_grammar,
};
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use taskstudio_learn::grammar::{Diagnostic, ScfgOptions, ScfgReport, check_scfg};
use taskstudio_storage::ModelSummary;
use taskstudio_storage::Owned;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(check_grammar))
        .routes(routes!(create_grammar))
        .routes(routes!(get_recognition))
        .routes(routes!(get_confusion))
        .routes(routes!(get_associations))
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ScfgText {
    pub text: String,
    /// Normalise each left-hand side's probabilities (with a warning)
    /// instead of refusing sums other than 1.
    #[serde(default)]
    pub normalise: bool,
}

/// What checking a draft grammar found.
#[derive(Debug, Serialize, ToSchema)]
pub struct ScfgCheck {
    /// True when the grammar has no errors (it may have warnings).
    pub ok: bool,
    pub diagnostics: Vec<Diagnostic>,
    /// The grammar as the studio prints it (when ok).
    pub formatted: Option<String>,
    pub start: Option<String>,
    pub actions: Vec<String>,
    pub terminals: Vec<String>,
    pub rules: usize,
}

fn read(body_text: &str, normalise: bool) -> ScfgReport {
    check_scfg(body_text, ScfgOptions { normalise })
}

fn summary(report: ScfgReport) -> ScfgCheck {
    let g = report.grammar.as_ref();
    ScfgCheck {
        ok: g.is_some(),
        formatted: g.map(|g| g.to_text()),
        start: g.map(|g| g.start.clone()),
        actions: g.map_or_else(Vec::new, |g| {
            g.actions().iter().map(|s| s.to_string()).collect()
        }),
        terminals: g.map_or_else(Vec::new, |g| {
            g.terminals().iter().map(|s| s.to_string()).collect()
        }),
        rules: g.map_or(0, |g| g.rules.len()),
        diagnostics: report.diagnostics,
    }
}

/// Check a draft grammar: every error and warning with its line and column.
#[utoipa::path(post, path = "/scfg/check", tag = "scfg", request_body = ScfgText,
    responses((status = 200, body = ScfgCheck)))]
async fn check_grammar(ApiJson(body): ApiJson<ScfgText>) -> ApiResult<Json<ScfgCheck>> {
    let report =
        crate::http::blocking::off_runtime(move || Ok(summary(read(&body.text, body.normalise))))
            .await?;
    Ok(Json(report))
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewGrammar {
    pub text: String,
    #[serde(default)]
    pub normalise: bool,
    /// The grammar model this one revises.
    pub parent_id: Option<String>,
}

/// Save a grammar as the project's next `scfg` model (400 with the first
/// error's line and column, and every error in the detail, when it has errors).
#[utoipa::path(post, path = "/projects/{id}/grammars", tag = "scfg", params(("id" = String, Path)),
    request_body = NewGrammar,
    responses((status = 201, body = ModelSummary), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn create_grammar(
    State(app): State<AppState>,
    principal: crate::auth::Principal,
    Path(id): Path<String>,
    Actor(actor): Actor,
    ApiJson(body): ApiJson<NewGrammar>,
) -> ApiResult<(StatusCode, Json<ModelSummary>)> {
    if let Some(parent) = &body.parent_id {
        crate::auth::require_readable(&app, &principal, Owned::Model, parent).await?;
    }
    let model = save_grammar(
        &app.store,
        &actor,
        &id,
        &body.text,
        body.normalise,
        body.parent_id.as_deref(),
    )
    .await?;
    Ok((StatusCode::CREATED, Json(model)))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct ByModel {
    /// The grammar model (default: the newest recognition's).
    model_id: Option<String>,
}

/// A demonstration's newest recognition (by `model_id` when given): the
/// action, the parsed terminal path and its runs in ms, the Viterbi and
/// inside log probabilities, the tree, the detector rows it read and the
/// prefix probability of every action after each step.
#[utoipa::path(get, path = "/demonstrations/{id}/recognition", tag = "scfg",
    params(("id" = String, Path), ByModel),
    responses((status = 200, body = Recognition), (status = 404, body = Problem)))]
async fn get_recognition(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<ByModel>,
) -> ApiResult<Json<Recognition>> {
    app.store.demonstration(&id).await?;
    let parses = app.store.parses(&id, SCFG_KIND, 200).await?;
    let p = parses
        .into_iter()
        .find(|p| q.model_id.as_ref().is_none_or(|m| *m == p.model_id))
        .ok_or_else(|| {
            ApiError::not_found(format!(
                "demonstration {id} has no recognition{}: run the recognise-actions job",
                q.model_id
                    .as_ref()
                    .map(|m| format!(" by model {m}"))
                    .unwrap_or_default()
            ))
        })?;
    let recognition = serde_json::from_value(p.result)
        .map_err(|e| ApiError::internal(format!("recognition {} is unreadable: {e}", p.id)))?;
    Ok(Json(Recognition {
        parse_id: p.id,
        model_id: p.model_id,
        created_at: p.created_at,
        recognition,
    }))
}

/// A demonstration's recognition: the stored parse with its ids.
#[derive(Debug, Serialize, ToSchema)]
pub struct Recognition {
    pub parse_id: String,
    pub model_id: String,
    pub created_at: chrono::DateTime<chrono::Utc>,
    #[serde(flatten)]
    pub recognition: StoredRecognition,
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct ConfusionQuery {
    /// The grammar model whose recognitions are counted.
    model_id: String,
    /// The label tier with each demonstration's true action (default `action`).
    tier: Option<String>,
}

/// The confusion matrix of the newest recognition of each demonstration
/// against its true action, with the failure column X (Tables III/IV).
#[utoipa::path(get, path = "/projects/{id}/confusion", tag = "scfg",
    params(("id" = String, Path), ConfusionQuery),
    responses((status = 200, body = Confusion), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn get_confusion(
    State(app): State<AppState>,
    principal: crate::auth::Principal,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<ConfusionQuery>,
) -> ApiResult<Json<Confusion>> {
    crate::auth::require_readable(&app, &principal, Owned::Model, &q.model_id).await?;
    let tier = q.tier.as_deref().unwrap_or(ACTION_TIER);
    Ok(Json(confusion(&app.store, &id, &q.model_id, tier).await?))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct AssociationQuery {
    model_id: String,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct AssociationList {
    pub items: Vec<Association>,
}

/// What the studio has learned: each object colour with the action it is
/// most often recognised with, as a sentence.
#[utoipa::path(get, path = "/projects/{id}/associations", tag = "scfg",
    params(("id" = String, Path), AssociationQuery),
    responses((status = 200, body = AssociationList), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn get_associations(
    State(app): State<AppState>,
    principal: crate::auth::Principal,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<AssociationQuery>,
) -> ApiResult<Json<AssociationList>> {
    crate::auth::require_readable(&app, &principal, Owned::Model, &q.model_id).await?;
    Ok(Json(AssociationList {
        items: associations(&app.store, &id, &q.model_id).await?,
    }))
}
