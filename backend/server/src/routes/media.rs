//! `/demonstrations/{id}/media/{video|audio}`: raw uploads streamed into the
//! blob store under a size limit, and downloads that honour `Range` so the
//! browser's video element can seek.

use super::versioned;
use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::{Actor, OptionalIfMatch};
use crate::state::AppState;
use axum::body::Body;
use axum::extract::{Path, Request, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use futures_util::StreamExt;
use taskstudio_storage::{Demonstration, MediaKind};
use tower::ServiceExt;
use tower_http::services::ServeFile;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(put_media, get_media))
        .routes(routes!(get_peaks))
        .routes(routes!(get_thumbnail))
}

fn media_kind(kind: &str) -> ApiResult<MediaKind> {
    match kind {
        "video" => Ok(MediaKind::Video),
        "audio" => Ok(MediaKind::Audio),
        _ => Err(ApiError::not_found(format!(
            "no media slot {kind:?}; use video or audio"
        ))),
    }
}

/// An upload that sends nothing for this long is dropped with 408 (uploads
/// have no overall time limit: a large file on a slow link may take hours).
pub(super) const UPLOAD_IDLE: std::time::Duration = std::time::Duration::from_secs(60);

/// The next piece of an upload, or `None` at its end; 408 after
/// [`UPLOAD_IDLE`] without data, 400 when the client broke off.
pub(super) async fn next_chunk(
    stream: &mut axum::body::BodyDataStream,
) -> ApiResult<Option<bytes::Bytes>> {
    match tokio::time::timeout(UPLOAD_IDLE, stream.next()).await {
        Err(_) => Err(ApiError::new(
            StatusCode::REQUEST_TIMEOUT,
            "upload-stalled",
            format!("the upload sent nothing for {} s", UPLOAD_IDLE.as_secs()),
        )),
        Ok(None) => Ok(None),
        Ok(Some(Ok(chunk))) => Ok(Some(chunk)),
        Ok(Some(Err(e))) => Err(ApiError::bad_request(format!("the upload broke off: {e}"))),
    }
}

pub(super) fn too_large(limit: u64) -> ApiError {
    ApiError::new(
        StatusCode::PAYLOAD_TOO_LARGE,
        "too-large",
        format!("uploads are limited to {limit} bytes (set --max-upload-bytes to change it)"),
    )
}

/// Upload a demonstration's video or audio as the raw request body. The
/// file is probed before it is stored: one ffprobe cannot read, or with no
/// stream of the slot's kind, answers 415 and leaves nothing behind.
#[utoipa::path(put, path = "/demonstrations/{id}/media/{kind}", tag = "media",
    params(("id" = String, Path), ("kind" = String, Path, description = "video or audio"),
        ("If-Match" = Option<String>, Header, description = "the demonstration's ETag, to refuse a stale replace")),
    request_body(content = Vec<u8>, content_type = "video/webm", description = "the file, as is; its Content-Type is kept"),
    responses((status = 200, body = Demonstration, headers(("ETag" = String))), (status = 404, body = Problem),
        (status = 408, body = Problem), (status = 412, body = Problem), (status = 413, body = Problem),
        (status = 415, body = Problem)))]
async fn put_media(
    State(app): State<AppState>,
    Path((id, kind)): Path<(String, String)>,
    OptionalIfMatch(revision): OptionalIfMatch,
    Actor(actor): Actor,
    headers: HeaderMap,
    body: Body,
) -> ApiResult<Response> {
    let kind = media_kind(&kind)?;
    let media_type = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .map(|v| {
            v.split(';')
                .next()
                .unwrap_or("")
                .trim()
                .to_ascii_lowercase()
        })
        .unwrap_or_default();
    if !media_type.starts_with(&format!("{}/", kind.as_str())) {
        return Err(ApiError::new(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported-media-type",
            format!(
                "a {} upload needs Content-Type {}/…, not {media_type:?}",
                kind.as_str(),
                kind.as_str()
            ),
        ));
    }
    let current = app.store.demonstration(&id).await?.revision;
    // A stale replace is refused before the upload is read (and again, atomically, when it is attached).
    if let Some(expected) = revision
        && expected != current
    {
        return Err(taskstudio_storage::StorageError::StaleRevision {
            entity: "demonstration",
            id,
            expected,
            current,
        }
        .into());
    }
    let limit = app.config.max_upload_bytes;
    let declared = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<u64>().ok());
    if declared.is_some_and(|n| n > limit) {
        return Err(too_large(limit));
    }
    // Dropping the writer on any early return deletes the partial file.
    let mut writer = app.store.blobs().begin().await?;
    let mut stream = body.into_data_stream();
    while let Some(chunk) = next_chunk(&mut stream).await? {
        if writer.size() + chunk.len() as u64 > limit {
            return Err(too_large(limit));
        }
        writer.write(&chunk).await?;
    }
    // Checked before it is stored: a file ffprobe cannot read as this slot's
    // kind never gets a hash name (the probe also gives the editor the frame
    // rate and duration at once).
    let probe = crate::io::media_probe::check_staged(&mut writer, kind).await?;
    let blob = writer.finish().await?;
    let mut tx = app.store.write(&actor).await?;
    let d = tx
        .attach_media(&id, kind, &blob, &media_type, revision)
        .await?;
    tx.commit().await?;
    if let Some(probe) = &probe {
        crate::io::media_probe::store_probe(&app.store, &blob.sha256, probe).await;
    }
    // The waveform is decoded in the background.
    let d = app.store.demonstration(&d.id).await?;
    // With the queue full the editor still gets peaks, decoded on request.
    if app.store.queued_job_count().await? < crate::jobs::settings::MAX_QUEUED {
        let peaks_job = app
            .store
            .create_job(taskstudio_storage::NewJob {
                kind: "compute-peaks".into(),
                demonstration_id: Some(d.id.clone()),
                ..Default::default()
            })
            .await?;
        app.jobs.announce(&peaks_job);
        app.jobs.wake();
    }
    Ok(versioned(StatusCode::OK, d.revision, d))
}

/// Download a demonstration's video or audio; `Range` requests get 206.
#[utoipa::path(get, path = "/demonstrations/{id}/media/{kind}", tag = "media",
    params(("id" = String, Path), ("kind" = String, Path, description = "video or audio"),
        ("Range" = Option<String>, Header)),
    responses((status = 200, description = "the file", content_type = "application/octet-stream"),
        (status = 206, description = "part of the file"), (status = 404, body = Problem), (status = 416)))]
async fn get_media(
    State(app): State<AppState>,
    Path((id, kind)): Path<(String, String)>,
    request: Request,
) -> ApiResult<Response> {
    let media = app.store.media(&id, media_kind(&kind)?).await?;
    let path = app.store.blobs().path(&media.sha256)?;
    let mime: mime::Mime = media
        .media_type
        .parse()
        .unwrap_or(mime::APPLICATION_OCTET_STREAM);
    let response = ServeFile::new_with_mime(path, &mime)
        .oneshot(request)
        .await
        .unwrap_or_else(|never| match never {});
    let mut response = response.map(Body::new).into_response();
    // Content never changes under a hash, but the slot can be replaced: revalidate.
    let headers = response.headers_mut();
    headers.insert(
        header::CACHE_CONTROL,
        header::HeaderValue::from_static("no-cache"),
    );
    if let Ok(etag) = format!("\"{}\"", media.sha256).parse() {
        headers.insert(header::ETAG, etag);
    }
    Ok(response)
}

#[derive(Debug, serde::Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
struct PeaksQuery {
    /// Buckets per second (1–1000, default 100, the rate the upload's
    /// `compute-peaks` job caches; other rates are computed on first request).
    per_second: Option<u32>,
}

/// Waveform peaks of a medium's audio.
#[derive(Debug, serde::Serialize, utoipa::ToSchema)]
pub struct Peaks {
    pub per_second: u32,
    /// The loudest absolute sample (0..1) of each bucket, in time order.
    pub peaks: Vec<f32>,
    pub duration_ms: i64,
}

/// The waveform of a demonstration's video or audio: computed by the server
/// once per file (and cached), so the browser never decodes long media.
#[utoipa::path(get, path = "/demonstrations/{id}/media/{kind}/peaks", tag = "media",
    params(("id" = String, Path), ("kind" = String, Path, description = "video or audio"), PeaksQuery),
    responses((status = 200, body = Peaks), (status = 404, body = Problem), (status = 422, body = Problem)))]
async fn get_peaks(
    State(app): State<AppState>,
    Path((id, kind)): Path<(String, String)>,
    crate::http::extract::ApiQuery(q): crate::http::extract::ApiQuery<PeaksQuery>,
) -> ApiResult<axum::Json<Peaks>> {
    let per_second = q
        .per_second
        .unwrap_or(crate::io::media_probe::EDITOR_PEAKS_PER_SECOND)
        .clamp(1, 1000);
    let media = app.store.media(&id, media_kind(&kind)?).await?;
    let peaks = crate::io::media_probe::peaks(&app.store, &media.sha256, per_second).await?;
    let duration_ms = media
        .probe
        .and_then(|p| p.duration_ms)
        .unwrap_or(peaks.len() as i64 * 1000 / per_second as i64);
    Ok(axum::Json(Peaks {
        per_second,
        peaks,
        duration_ms,
    }))
}

#[derive(Debug, serde::Deserialize, utoipa::IntoParams)]
#[into_params(parameter_in = Query)]
struct ThumbnailQuery {
    /// The time of the frame, in ms.
    t_ms: i64,
    /// Width in px (16–640, default 96).
    width: Option<u32>,
}

/// A JPEG of the demonstration's video at a time (cached by the server): the
/// thumbnails the editor shows at key states.
#[utoipa::path(get, path = "/demonstrations/{id}/media/video/thumbnail", tag = "media",
    params(("id" = String, Path), ThumbnailQuery),
    responses((status = 200, content_type = "image/jpeg", body = Vec<u8>), (status = 404, body = Problem), (status = 422, body = Problem)))]
async fn get_thumbnail(
    State(app): State<AppState>,
    Path(id): Path<String>,
    crate::http::extract::ApiQuery(q): crate::http::extract::ApiQuery<ThumbnailQuery>,
) -> ApiResult<Response> {
    let media = app.store.media(&id, MediaKind::Video).await?;
    let width = q.width.unwrap_or(96).clamp(16, 640);
    let jpeg =
        crate::io::media_probe::thumbnail(&app.store, &media.sha256, q.t_ms.max(0), width).await?;
    Ok((
        [
            (header::CONTENT_TYPE, "image/jpeg"),
            // The slot's file can be replaced, so the browser asks again (the server's cache is cheap).
            (header::CACHE_CONTROL, "no-cache"),
        ],
        jpeg,
    )
        .into_response())
}
