//! Correction dialogues: start a dialogue about a demonstration and a model,
//! read it back, and answer it turn by turn (the logic is in
//! `crate::methods::aog::dialogue`).

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::{Actor, ApiJson, ApiQuery};
use crate::methods::aog::dialogue::{self, DialogueView, TurnResult};
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use taskstudio_learn::dialogue::Granularity;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(create_dialogue, list_dialogues))
        .routes(routes!(get_dialogue))
        .routes(routes!(add_turn))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct ByDemonstration {
    demonstration_id: String,
    /// At most this many, newest first (1-200, default 20).
    #[serde(
        default,
        deserialize_with = "crate::http::extract::count_in::<_, 1, 200>"
    )]
    #[param(minimum = 1, maximum = 200)]
    limit: Option<u32>,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct DialogueList {
    pub items: Vec<DialogueView>,
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewDialogue {
    pub demonstration_id: String,
    pub model_id: String,
    /// `primitive`, `intermediate` (default) or `task`: how the studio narrates and counts steps.
    #[schema(schema_with = granularities)]
    pub granularity: Option<String>,
}

fn granularities() -> utoipa::openapi::schema::Object {
    crate::openapi::one_of(&["primitive", "intermediate", "task"])
}

/// Starts a dialogue: the studio parses the demonstration with the model
/// (under the corrections it already has), narrates it and asks its first question.
#[utoipa::path(post, path = "/dialogues", tag = "dialogues", request_body = NewDialogue,
    responses((status = 201, body = DialogueView), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn create_dialogue(
    State(app): State<AppState>,
    principal: crate::auth::Principal,
    Actor(actor): Actor,
    ApiJson(body): ApiJson<NewDialogue>,
) -> ApiResult<(StatusCode, Json<DialogueView>)> {
    let granularity = match body.granularity.as_deref() {
        None => Granularity::default(),
        Some(g) => Granularity::parse(g).ok_or_else(|| {
            ApiError::bad_request(format!(
                "unknown granularity {g:?}; use primitive, intermediate or task"
            ))
            .with_field("granularity")
        })?,
    };
    let project = app
        .store
        .project_of(
            taskstudio_storage::Owned::Demonstration,
            &body.demonstration_id,
        )
        .await?
        .ok_or_else(|| {
            ApiError::not_found(format!("demonstration {} not found", body.demonstration_id))
        })?;
    crate::auth::require_role(
        &app,
        &principal,
        &project,
        taskstudio_storage::Role::Reviewer,
    )
    .await?;
    crate::auth::require_readable(
        &app,
        &principal,
        taskstudio_storage::Owned::Model,
        &body.model_id,
    )
    .await?;
    let view = dialogue::start(
        &app.store,
        &actor,
        &body.demonstration_id,
        &body.model_id,
        granularity,
    )
    .await?;
    Ok((StatusCode::CREATED, Json(view)))
}

/// A demonstration's dialogues, newest first.
#[utoipa::path(get, path = "/dialogues", tag = "dialogues", params(ByDemonstration),
    responses((status = 200, body = DialogueList), (status = 404, body = Problem)))]
async fn list_dialogues(
    State(app): State<AppState>,
    ApiQuery(q): ApiQuery<ByDemonstration>,
) -> ApiResult<Json<DialogueList>> {
    app.store.demonstration(&q.demonstration_id).await?;
    let limit = q.limit.unwrap_or(20).clamp(1, 200) as i64;
    let mut items = Vec::new();
    for d in app.store.dialogues(&q.demonstration_id, limit).await? {
        items.push(dialogue::present(&app.store, d).await?);
    }
    Ok(Json(DialogueList { items }))
}

/// A dialogue with its turns, re-read under the demonstration's corrections as they are now.
#[utoipa::path(get, path = "/dialogues/{id}", tag = "dialogues", params(("id" = String, Path)),
    responses((status = 200, body = DialogueView), (status = 404, body = Problem)))]
async fn get_dialogue(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Json<DialogueView>> {
    Ok(Json(dialogue::get(&app.store, &id).await?))
}

#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewTurn {
    /// The teacher's answer in plain language.
    pub text: String,
}

/// The teacher's turn: the studio reads it (yes / no / "no, that was …" /
/// "that was two steps" / "those were one step" / "steps 2 and 3 together are
/// called …" / "undo" / "stop"), applies the edits it means as labels, and replies.
#[utoipa::path(post, path = "/dialogues/{id}/turns", tag = "dialogues", params(("id" = String, Path)),
    request_body = NewTurn,
    responses((status = 200, body = TurnResult), (status = 400, body = Problem),
        (status = 404, body = Problem), (status = 409, body = Problem)))]
async fn add_turn(
    State(app): State<AppState>,
    Actor(actor): Actor,
    Path(id): Path<String>,
    ApiJson(body): ApiJson<NewTurn>,
) -> ApiResult<Json<TurnResult>> {
    Ok(Json(
        dialogue::answer(&app.store, &actor, &id, &body.text).await?,
    ))
}
