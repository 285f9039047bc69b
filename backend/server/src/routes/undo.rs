//! Undo and redo of the requesting actor's (X-Actor) edits to a
//! demonstration's utterances, alignments and labels, from the history, so
//! they survive reloads. See `taskstudio_storage`'s `undo` module for the rules.

use crate::auth::Principal;
use crate::http::error::{ApiResult, Problem};
use crate::http::extract::Actor;
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use serde::Serialize;
use taskstudio_storage::{Role, UndoDirection, UndoReport};
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(undo))
        .routes(routes!(redo))
}

/// What happened: `done` is false when there was nothing to undo (or redo).
#[derive(Debug, Serialize, ToSchema)]
pub struct UndoResult {
    pub done: bool,
    pub report: Option<UndoReport>,
}

async fn step(
    app: AppState,
    principal: Principal,
    id: String,
    actor: String,
    direction: UndoDirection,
) -> ApiResult<Json<UndoResult>> {
    let project = app.store.demonstration(&id).await?.project_id;
    let mut tx = app.store.write(&actor).await?;
    let report = tx.undo(&id, direction).await?;
    // Undoing is making the change again, backwards: it needs the role the
    // change needs (a reviewer's own labels, a teacher's utterances and
    // alignments), so a user demoted to reviewer cannot reverse their
    // earlier teacher-level edits. Refused, the transaction rolls back.
    if let Some(r) = &report
        && r.entity != "label"
    {
        crate::auth::require_role(&app, &principal, &project, Role::Teacher).await?;
    }
    tx.commit().await?;
    Ok(Json(UndoResult {
        done: report.is_some(),
        report,
    }))
}

/// Undo your last edit here. 412 when someone else changed the item since;
/// 403 when reversing it needs a role you no longer have (a reviewer may
/// undo labels, a teacher anything).
#[utoipa::path(post, path = "/demonstrations/{id}/undo", tag = "history", params(("id" = String, Path)),
    responses((status = 200, body = UndoResult), (status = 404, body = Problem), (status = 412, body = Problem)))]
async fn undo(
    State(app): State<AppState>,
    principal: Principal,
    Path(id): Path<String>,
    Actor(actor): Actor,
) -> ApiResult<Json<UndoResult>> {
    step(app, principal, id, actor, UndoDirection::Undo).await
}

/// Redo what you last undid here (until you make a new edit).
#[utoipa::path(post, path = "/demonstrations/{id}/redo", tag = "history", params(("id" = String, Path)),
    responses((status = 200, body = UndoResult), (status = 404, body = Problem), (status = 412, body = Problem)))]
async fn redo(
    State(app): State<AppState>,
    principal: Principal,
    Path(id): Path<String>,
    Actor(actor): Actor,
) -> ApiResult<Json<UndoResult>> {
    step(app, principal, id, actor, UndoDirection::Redo).await
}
