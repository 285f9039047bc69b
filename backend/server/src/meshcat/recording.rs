//! `/projects/{id}/scene/recording`: start, look at and stop recording a
//! project's scene into one of its demonstrations (see [`super::record`]).
//! Starting one also makes meshcat clients draw into this project.

use super::record::POSES_KIND;
use super::scene::RecordingState;
use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::{Actor, ApiJson};
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use taskstudio_storage::StreamSummary;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(start_recording, get_recording, stop_recording))
}

/// What to record into.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RecordingRequest {
    /// A demonstration of this project.
    #[schema(min_length = 1, max_length = 100)]
    demonstration_id: String,
    /// The stream's name (default `meshcat`); a stream of that name is replaced when the recording stops.
    #[schema(min_length = 1, max_length = 100, pattern = "^[A-Za-z0-9_.-]+$")]
    stream: Option<String>,
}

/// A recording under way.
#[derive(Debug, Serialize, ToSchema)]
pub struct RecordingView {
    demonstration_id: String,
    stream: String,
    started_at: chrono::DateTime<chrono::Utc>,
    /// Milliseconds since it started: the time a transform coming now is stored at.
    elapsed_ms: i64,
    /// Transforms kept so far.
    transforms: usize,
    /// Transforms not kept: past the limits (256 paths, 200,000 transforms,
    /// 8 million stored values) or with a matrix unreadable or not finite.
    dropped: usize,
}

impl From<RecordingState> for RecordingView {
    fn from(s: RecordingState) -> Self {
        RecordingView {
            demonstration_id: s.demonstration_id,
            stream: s.stream,
            started_at: s.started_at,
            elapsed_ms: s.elapsed_ms,
            transforms: s.transforms,
            dropped: s.dropped,
        }
    }
}

fn valid_stream_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 100
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
}

/// Starts recording the project's scene into a demonstration: every
/// transform from now on is kept, timed from now. 409 while one runs.
#[utoipa::path(post, path = "/projects/{id}/scene/recording", tag = "rnn", params(("id" = String, Path)),
    request_body = RecordingRequest,
    responses((status = 201, body = RecordingView), (status = 400, body = Problem), (status = 404, body = Problem),
        (status = 409, body = Problem), (status = 415, body = Problem)))]
async fn start_recording(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiJson(request): ApiJson<RecordingRequest>,
) -> ApiResult<(StatusCode, Json<RecordingView>)> {
    app.store.project(&id).await?;
    let stream = request.stream.unwrap_or_else(|| "meshcat".to_string());
    if !valid_stream_name(&stream) {
        return Err(
            ApiError::bad_request("a stream name is 1-100 of A-Z a-z 0-9 _ - .")
                .with_field("stream"),
        );
    }
    let demo = app.store.demonstration(&request.demonstration_id).await?;
    if demo.project_id != id {
        return Err(ApiError::bad_request(format!(
            "demonstration {} is not in this project",
            request.demonstration_id
        ))
        .with_field("demonstration_id"));
    }
    let scene = app.meshcat.scene(&id);
    let state = scene.start_recording(&demo.id, &stream).map_err(|busy| {
        ApiError::conflict(format!(
            "the scene is already recording into demonstration {} (stream {}); stop that first",
            busy.demonstration_id, busy.stream
        ))
    })?;
    app.meshcat.viewed(&id);
    Ok((StatusCode::CREATED, Json(state.into())))
}

/// The recording under way in the project's scene; 404 when none is.
#[utoipa::path(get, path = "/projects/{id}/scene/recording", tag = "rnn", params(("id" = String, Path)),
    responses((status = 200, body = RecordingView), (status = 404, body = Problem)))]
async fn get_recording(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Json<RecordingView>> {
    app.store.project(&id).await?;
    let state = app.meshcat.scene(&id).recording();
    state
        .map(|s| Json(s.into()))
        .ok_or_else(|| ApiError::not_found("the scene is not recording"))
}

/// Stops the recording and stores it: a stream of kind `meshcat_poses`
/// (16 matrix values per moved path per sample) with the scene's objects.
/// 404 when none runs; 400 (the recording dropped) when nothing moved.
#[utoipa::path(delete, path = "/projects/{id}/scene/recording", tag = "rnn", params(("id" = String, Path)),
    responses((status = 200, body = StreamSummary), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn stop_recording(
    State(app): State<AppState>,
    Path(id): Path<String>,
    Actor(actor): Actor,
) -> ApiResult<Json<StreamSummary>> {
    app.store.project(&id).await?;
    let scene = app.meshcat.scene(&id);
    let running = scene
        .recording()
        .ok_or_else(|| ApiError::not_found("the scene is not recording"))?;
    // A demonstration deleted meanwhile can hold nothing: say so, and end the recording.
    if let Err(e) = app.store.demonstration(&running.demonstration_id).await {
        let e = ApiError::from(e);
        if e.status() == StatusCode::NOT_FOUND {
            scene.stop_recording(running.started_at);
            return Err(ApiError::not_found(format!(
                "demonstration {} is gone, so the recording was dropped",
                running.demonstration_id
            )));
        }
        return Err(e);
    }
    // Another request may have stopped it (and started another) meanwhile.
    let (recorder, commands) = scene
        .stop_recording(running.started_at)
        .ok_or_else(|| ApiError::not_found("the scene is not recording"))?;
    let (demo, stream) = (recorder.demonstration_id.clone(), recorder.stream.clone());
    let recorded = crate::http::blocking::off_runtime(move || Ok(recorder.finish(&commands)))
        .await?
        .ok_or_else(|| {
            ApiError::bad_request(
                "nothing moved while recording (no set_transform came), so nothing was stored",
            )
        })?;
    let mut tx = app.store.write(&actor).await?;
    let summary = tx
        .put_stream(
            &demo,
            &stream,
            POSES_KIND,
            Some(recorded.schema),
            &recorded.samples,
            None,
        )
        .await?;
    tx.put_stream_scene(&demo, &stream, &recorded.scene).await?;
    tx.commit().await?;
    Ok(Json(summary))
}
