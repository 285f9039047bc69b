//! Utterances, alignments and labels of a demonstration: listed and created
//! under `/demonstrations/{id}/…`, changed and deleted by their own id.

use super::versioned;
use crate::http::error::{ApiResult, Problem};
use crate::http::extract::{Actor, ApiJson, ApiQuery, IfMatch, Paging};
use crate::openapi::{AlignmentPage, LabelPage, UtterancePage};
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::Response;
use serde::Deserialize;
use taskstudio_storage::*;
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_utterances, create_utterance))
        .routes(routes!(update_utterance, delete_utterance))
        .routes(routes!(list_alignments, create_alignment))
        .routes(routes!(update_alignment, delete_alignment))
        .routes(routes!(list_labels, create_label))
        .routes(routes!(update_label, delete_label))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct UtteranceQuery {
    /// Only utterances that end at or after this time (ms).
    from_ms: Option<i64>,
    /// Only utterances that start at or before this time (ms).
    to_ms: Option<i64>,
    speaker: Option<String>,
}

/// A demonstration's utterances, by start time.
#[utoipa::path(get, path = "/demonstrations/{id}/utterances", tag = "utterances",
    params(("id" = String, Path), Paging, UtteranceQuery),
    responses((status = 200, body = UtterancePage), (status = 404, body = Problem)))]
async fn list_utterances(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(paging): ApiQuery<Paging>,
    ApiQuery(q): ApiQuery<UtteranceQuery>,
) -> ApiResult<Json<Page<Utterance>>> {
    let filter = UtteranceFilter {
        from_ms: q.from_ms,
        to_ms: q.to_ms,
        speaker: q.speaker,
    };
    Ok(Json(
        app.store
            .utterances(&id, &filter, &paging.request())
            .await?,
    ))
}

/// Add an utterance. Without a `verb_frame`, the project's frame grammar
/// parses one from the text (none when it cannot).
#[utoipa::path(post, path = "/demonstrations/{id}/utterances", tag = "utterances",
    params(("id" = String, Path)), request_body = NewUtterance,
    responses((status = 201, body = Utterance, headers(("ETag" = String))), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn create_utterance(
    State(app): State<AppState>,
    Path(id): Path<String>,
    Actor(actor): Actor,
    ApiJson(mut new): ApiJson<NewUtterance>,
) -> ApiResult<Response> {
    // No frame given: the project's frame grammar reads one from the text.
    if new.verb_frame.is_none() && !new.text.trim().is_empty() {
        let grammar = crate::frame_grammar::demonstration_grammar(&app.store, &id).await?;
        new.verb_frame = crate::frame_grammar::frame_of(&grammar, &new.text);
    }
    let mut tx = app.store.write(&actor).await?;
    let u = tx.create_utterance(&id, new).await?;
    tx.commit().await?;
    Ok(versioned(StatusCode::CREATED, u.revision, u))
}

/// Change an utterance's times, text, speaker or verb frame. New text without
/// a `verb_frame` is parsed again with the project's frame grammar.
#[utoipa::path(patch, path = "/utterances/{id}", tag = "utterances", request_body = UtterancePatch,
    params(("id" = String, Path), ("If-Match" = String, Header)),
    responses((status = 200, body = Utterance), (status = 400, body = Problem), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn update_utterance(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
    ApiJson(mut patch): ApiJson<UtterancePatch>,
) -> ApiResult<Response> {
    // New text without a frame: read the frame again from the new text.
    if let (Some(text), None) = (&patch.text, &patch.verb_frame) {
        let current = app.store.utterance(&id).await?;
        let grammar =
            crate::frame_grammar::demonstration_grammar(&app.store, &current.demonstration_id)
                .await?;
        patch.verb_frame = Some(crate::frame_grammar::frame_of(&grammar, text));
    }
    let mut tx = app.store.write(&actor).await?;
    let u = tx.update_utterance(&id, revision, patch).await?;
    tx.commit().await?;
    Ok(versioned(StatusCode::OK, u.revision, u))
}

/// Delete an utterance and its alignments.
#[utoipa::path(delete, path = "/utterances/{id}", tag = "utterances",
    params(("id" = String, Path), ("If-Match" = String, Header)),
    responses((status = 204), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn delete_utterance(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
) -> ApiResult<StatusCode> {
    let mut tx = app.store.write(&actor).await?;
    tx.delete_utterance(&id, revision).await?;
    tx.commit().await?;
    Ok(StatusCode::NO_CONTENT)
}

/// A demonstration's alignments (utterance → span of states), by first state.
#[utoipa::path(get, path = "/demonstrations/{id}/alignments", tag = "alignments",
    params(("id" = String, Path), Paging),
    responses((status = 200, body = AlignmentPage), (status = 404, body = Problem)))]
async fn list_alignments(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(paging): ApiQuery<Paging>,
) -> ApiResult<Json<Page<Alignment>>> {
    Ok(Json(app.store.alignments(&id, &paging.request()).await?))
}

/// Align an utterance to a span of states.
#[utoipa::path(post, path = "/demonstrations/{id}/alignments", tag = "alignments",
    params(("id" = String, Path)), request_body = NewAlignment,
    responses((status = 201, body = Alignment, headers(("ETag" = String))), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn create_alignment(
    State(app): State<AppState>,
    Path(id): Path<String>,
    Actor(actor): Actor,
    ApiJson(new): ApiJson<NewAlignment>,
) -> ApiResult<Response> {
    let mut tx = app.store.write(&actor).await?;
    let a = tx.create_alignment(&id, new).await?;
    tx.commit().await?;
    Ok(versioned(StatusCode::CREATED, a.revision, a))
}

/// Move an alignment's span.
#[utoipa::path(patch, path = "/alignments/{id}", tag = "alignments", request_body = AlignmentPatch,
    params(("id" = String, Path), ("If-Match" = String, Header)),
    responses((status = 200, body = Alignment), (status = 400, body = Problem), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn update_alignment(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
    ApiJson(patch): ApiJson<AlignmentPatch>,
) -> ApiResult<Response> {
    let mut tx = app.store.write(&actor).await?;
    let a = tx.update_alignment(&id, revision, patch).await?;
    tx.commit().await?;
    Ok(versioned(StatusCode::OK, a.revision, a))
}

/// Delete an alignment.
#[utoipa::path(delete, path = "/alignments/{id}", tag = "alignments",
    params(("id" = String, Path), ("If-Match" = String, Header)),
    responses((status = 204), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn delete_alignment(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
) -> ApiResult<StatusCode> {
    let mut tx = app.store.write(&actor).await?;
    tx.delete_alignment(&id, revision).await?;
    tx.commit().await?;
    Ok(StatusCode::NO_CONTENT)
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct LabelQuery {
    /// Only this tier.
    tier: Option<String>,
}

/// A demonstration's labels, by tier then start.
#[utoipa::path(get, path = "/demonstrations/{id}/labels", tag = "labels",
    params(("id" = String, Path), Paging, LabelQuery),
    responses((status = 200, body = LabelPage), (status = 404, body = Problem)))]
async fn list_labels(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(paging): ApiQuery<Paging>,
    ApiQuery(q): ApiQuery<LabelQuery>,
) -> ApiResult<Json<Page<Label>>> {
    Ok(Json(
        app.store
            .labels(&id, q.tier.as_deref(), &paging.request())
            .await?,
    ))
}

/// Add a label to a tier.
#[utoipa::path(post, path = "/demonstrations/{id}/labels", tag = "labels",
    params(("id" = String, Path)), request_body = NewLabel,
    responses((status = 201, body = Label, headers(("ETag" = String))), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn create_label(
    State(app): State<AppState>,
    Path(id): Path<String>,
    Actor(actor): Actor,
    ApiJson(new): ApiJson<NewLabel>,
) -> ApiResult<Response> {
    let mut tx = app.store.write(&actor).await?;
    let l = tx.create_label(&id, new).await?;
    tx.commit().await?;
    Ok(versioned(StatusCode::CREATED, l.revision, l))
}

/// Change a label.
#[utoipa::path(patch, path = "/labels/{id}", tag = "labels", request_body = LabelPatch,
    params(("id" = String, Path), ("If-Match" = String, Header)),
    responses((status = 200, body = Label), (status = 400, body = Problem), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn update_label(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
    ApiJson(patch): ApiJson<LabelPatch>,
) -> ApiResult<Response> {
    let mut tx = app.store.write(&actor).await?;
    let l = tx.update_label(&id, revision, patch).await?;
    tx.commit().await?;
    Ok(versioned(StatusCode::OK, l.revision, l))
}

/// Delete a label.
#[utoipa::path(delete, path = "/labels/{id}", tag = "labels",
    params(("id" = String, Path), ("If-Match" = String, Header)),
    responses((status = 204), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn delete_label(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
) -> ApiResult<StatusCode> {
    let mut tx = app.store.write(&actor).await?;
    tx.delete_label(&id, revision).await?;
    tx.commit().await?;
    Ok(StatusCode::NO_CONTENT)
}
