//! `POST /demonstrations/{id}/transcripts`: import a WebVTT, SRT, ELAN or
//! TextGrid file as utterances and label tiers (see [`crate::io::transcript_import`]).

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::{Actor, ApiQuery};
use crate::io::transcript_import::{ImportOptions, TranscriptImport, import};
use crate::state::AppState;
use axum::Json;
use axum::body::Bytes;
use axum::extract::{Path, State};
use serde::Deserialize;
use taskstudio_datasets::transcripts::Format;
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(import_transcript))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct TranscriptQuery {
    /// `auto` (default: from the content, then `file_name`), `vtt`, `srt`, `eaf` or `textgrid`.
    format: Option<String>,
    /// The uploaded file's name, for telling the format by its extension.
    file_name: Option<String>,
    /// The tier to take as utterances (default: one named like "utterances",
    /// "speech" or "transcript", else the first top-level tier).
    tier: Option<String>,
}

/// Import a transcript file (the request body) into a demonstration: one
/// transaction, so a malformed file (400, with its line) imports nothing.
#[utoipa::path(post, path = "/demonstrations/{id}/transcripts", tag = "utterances",
    params(("id" = String, Path), TranscriptQuery),
    request_body(content = String, content_type = "text/plain"),
    responses((status = 200, body = TranscriptImport), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn import_transcript(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<TranscriptQuery>,
    Actor(actor): Actor,
    body: Bytes,
) -> ApiResult<Json<TranscriptImport>> {
    let format = Format::from_name(q.format.as_deref().unwrap_or("auto"))
        .map_err(|e| ApiError::bad_request(e).with_field("format"))?;
    let options = ImportOptions {
        format,
        file_name: q.file_name,
        utterance_tier: q.tier,
    };
    Ok(Json(
        import(&app.store, &actor, &id, &body, &options).await?,
    ))
}
