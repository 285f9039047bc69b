//! Downloads of a project or a demonstration in another tool's format, and
//! uploads (a bundle, a LeRobot dataset, a Label Studio export) that become
//! a new project. Exports are written to a
//! scratch folder (one demonstration in memory at a time) and streamed back
//! from disk: a project comes as one `.tar`, a demonstration as its file.

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::{Actor, ApiQuery};
use crate::io::bundle::{ImportFormat, ImportOptions, import_as};
use crate::io::export::{self, Format, Options, Refused};
use crate::state::AppState;
use axum::Json;
use axum::body::Body;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use futures_util::StreamExt;
use serde::{Deserialize, Serialize};
use taskstudio_datasets::export::slug;
use taskstudio_storage::{Project, StorageError};
use tokio::io::AsyncWriteExt;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(export_project))
        .routes(routes!(export_demonstration))
        .routes(routes!(recording))
        .routes(routes!(import_project))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct ExportQuery {
    /// bundle, lerobot, eaf, textgrid, vtt, srt, rrd, csv or jsonl (elan,
    /// praat, webvtt and rerun name the same formats).
    #[param(
        pattern = "^(bundle|lerobot|eaf|elan|textgrid|praat|vtt|webvtt|srt|rrd|rerun|csv|jsonl)$"
    )]
    format: String,
    /// vtt/srt: this label tier instead of the utterances.
    tier: Option<String>,
    /// lerobot: frames per second, above 0 and at most 1000 (default: the videos', else 30).
    #[param(exclusive_minimum = 0, maximum = 1000)]
    fps: Option<f64>,
    /// lerobot: the label tier whose labels are the subtasks.
    subtask_tier: Option<String>,
    /// A project export of these demonstrations only (ids, comma-separated).
    demonstrations: Option<String>,
}

/// A demonstration's export: a file of one of the per-demonstration formats.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct DemonstrationExportQuery {
    /// eaf, textgrid, vtt, srt or rrd (elan, praat, webvtt and rerun name
    /// the same formats).
    #[param(pattern = "^(eaf|elan|textgrid|praat|vtt|webvtt|srt|rrd|rerun)$")]
    format: String,
    /// vtt/srt: this label tier instead of the utterances.
    tier: Option<String>,
}

impl ExportQuery {
    fn parse(&self) -> ApiResult<(Format, Options)> {
        let format = Format::from_name(&self.format)
            .map_err(|e| ApiError::bad_request(e).with_field("format"))?;
        if self
            .fps
            .is_some_and(|f| !(f.is_finite() && f > 0.0 && f <= 1000.0))
        {
            return Err(ApiError::bad_request("fps must be in (0, 1000]").with_field("fps"));
        }
        Ok((
            format,
            Options {
                tier: self.tier.clone(),
                fps: self.fps,
                subtask_tier: self.subtask_tier.clone(),
                demonstrations: self.demonstrations.as_ref().map(|ids| {
                    ids.split(',')
                        .map(str::trim)
                        .filter(|id| !id.is_empty())
                        .map(str::to_owned)
                        .collect()
                }),
            },
        ))
    }
}

/// A failure of ours (500) while `doing` something.
fn internal<E: std::fmt::Display>(doing: &'static str) -> impl Fn(E) -> ApiError {
    move |e| ApiError::internal(anyhow::anyhow!("{doing}: {e}"))
}

/// An export's failure: the request's fault (400/404) or ours (500).
fn export_error(e: anyhow::Error) -> ApiError {
    let e = match e.downcast::<Refused>() {
        Ok(refused) => return ApiError::bad_request(refused.0),
        Err(e) => e,
    };
    let e = match e.downcast::<crate::io::recording::WriterMissing>() {
        Ok(missing) => return ApiError::unavailable(missing.to_string()),
        Err(e) => e,
    };
    match e.downcast::<StorageError>() {
        Ok(storage) => storage.into(),
        Err(e) => ApiError::internal(e),
    }
}

/// Streams `file` (kept alive with its scratch folder until sent) as an attachment.
async fn attachment(
    scratch: tempfile::TempDir,
    file: std::path::PathBuf,
    media_type: &str,
    name: &str,
) -> ApiResult<Response> {
    let opened = tokio::fs::File::open(&file)
        .await
        .map_err(internal("cannot read the export"))?;
    let size = opened.metadata().await.map(|m| m.len()).ok();
    let stream = tokio_util::io::ReaderStream::new(opened).map(move |chunk| {
        let _keep = &scratch;
        chunk
    });
    let mut response = Response::new(Body::from_stream(stream));
    let headers = response.headers_mut();
    headers.insert(
        header::CONTENT_TYPE,
        media_type.parse().expect("a valid media type"),
    );
    if let Ok(v) = format!("attachment; filename=\"{name}\"").parse() {
        headers.insert(header::CONTENT_DISPOSITION, v);
    }
    if let Some(size) = size
        && let Ok(v) = size.to_string().parse()
    {
        headers.insert(header::CONTENT_LENGTH, v);
    }
    Ok(response)
}

/// Download a project in a format, as a `.tar` (the LeRobot dataset or the
/// tables as a folder; one file per demonstration for eaf, textgrid, vtt,
/// srt and rrd; the native bundle).
#[utoipa::path(get, path = "/projects/{id}/export", tag = "export",
    params(("id" = String, Path), ExportQuery),
    responses((status = 200, description = "the export as a tar archive", content_type = "application/x-tar"),
        (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn export_project(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(query): ApiQuery<ExportQuery>,
) -> ApiResult<Response> {
    let (format, options) = query.parse()?;
    let project = app.store.project(&id).await?;
    let scratch = tempfile::tempdir().map_err(internal("no scratch folder"))?;
    let root_name = format!("{}-{}", slug(&project.name), format.name());
    let tar_path = scratch.path().join("export.tar");
    if format == Format::Bundle {
        export::export_project(&app.store, &id, format, &options, &tar_path, &|_, _| {})
            .await
            .map_err(export_error)?;
    } else {
        let dir = scratch.path().join(&root_name);
        export::export_project(&app.store, &id, format, &options, &dir, &|_, _| {})
            .await
            .map_err(export_error)?;
        let (dir, tar) = (dir.clone(), tar_path.clone());
        let name = root_name.clone();
        tokio::task::spawn_blocking(move || -> std::io::Result<()> {
            let mut builder = tar::Builder::new(std::fs::File::create(tar)?);
            builder.append_dir_all(&name, &dir)?;
            builder.into_inner()?.sync_all()
        })
        .await
        .map_err(internal("the tar writer crashed"))?
        .map_err(internal("cannot pack the export"))?;
    }
    attachment(
        scratch,
        tar_path,
        "application/x-tar",
        &format!("{root_name}.tar"),
    )
    .await
}

/// Download one demonstration as an EAF, TextGrid, WebVTT, SRT or Rerun
/// (`.rrd`, rerun 0.36.3) file.
#[utoipa::path(get, path = "/demonstrations/{id}/export", tag = "export",
    params(("id" = String, Path), DemonstrationExportQuery),
    responses((status = 200, description = "the file: EAF as XML, TextGrid as text, WebVTT, SRT, or a Rerun recording",
            content((Vec<u8> = "application/xml"), (Vec<u8> = "text/plain"), (Vec<u8> = "text/vtt"),
                (Vec<u8> = "application/x-subrip"), (Vec<u8> = "application/octet-stream"))),
        (status = 400, body = Problem), (status = 404, body = Problem),
        (status = 503, description = "An rrd export while the recording writer is not built yet", body = Problem)))]
async fn export_demonstration(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(query): ApiQuery<DemonstrationExportQuery>,
) -> ApiResult<Response> {
    let (format, options) = ExportQuery {
        format: query.format,
        tier: query.tier,
        fps: None,
        subtask_tier: None,
        demonstrations: None,
    }
    .parse()?;
    demonstration_file(&app, &id, format, &options).await
}

/// The demonstration's Rerun recording, as `export?format=rrd` gives it, at a
/// path ending in `.rrd`: the Rerun viewer opens a URL as a recording only then.
#[utoipa::path(get, path = "/demonstrations/{id}/recording.rrd", tag = "export",
    params(("id" = String, Path)),
    responses((status = 200, description = "the recording (rerun 0.36.3)", content_type = "application/octet-stream"),
        (status = 404, body = Problem),
        (status = 503, description = "The recording writer is not built yet", body = Problem)))]
async fn recording(State(app): State<AppState>, Path(id): Path<String>) -> ApiResult<Response> {
    demonstration_file(&app, &id, Format::Rrd, &Options::default()).await
}

async fn demonstration_file(
    app: &AppState,
    id: &str,
    format: Format,
    options: &Options,
) -> ApiResult<Response> {
    let demo = app.store.demonstration(id).await?;
    if !format.per_demonstration() {
        return Err(ApiError::bad_request(format!(
            "{} is a project format; a demonstration exports as eaf, textgrid, vtt, srt or rrd",
            format.name()
        ))
        .with_field("format"));
    }
    // A subtitle file of a tier the demonstration does not have names
    // something that is not there: 404, as for an unknown id.
    if let (Format::Vtt | Format::Srt, Some(tier)) = (format, &options.tier) {
        let one = taskstudio_storage::PageRequest {
            cursor: None,
            limit: Some(1),
        };
        if app
            .store
            .labels(id, Some(tier.as_str()), &one)
            .await?
            .items
            .is_empty()
        {
            return Err(ApiError::not_found(format!(
                "demonstration {:?} has no label tier {tier:?}",
                demo.name
            )));
        }
    }
    let scratch = tempfile::tempdir().map_err(internal("no scratch folder"))?;
    let name = format!("{}.{}", slug(&demo.name), format.extension());
    let file = scratch.path().join(&name);
    export::export_demonstration(&app.store, id, format, options, &file)
        .await
        .map_err(export_error)?;
    attachment(scratch, file, format.media_type(), &name).await
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct ImportQuery {
    /// `bundle` (a `.tar` of our bundle), `lerobot` (a `.tar` of a LeRobot
    /// v3.0 dataset) or `labelstudio` (a Label Studio JSON export).
    #[param(pattern = "^(bundle|lerobot|labelstudio|label-studio)$")]
    format: String,
    /// The new project's name (default: the dataset's or export's own).
    name: Option<String>,
    /// labelstudio: the frame rate of its video frame ranges, above 0 and
    /// at most 1000 (default 24).
    #[param(exclusive_minimum = 0, maximum = 1000)]
    fps: Option<f64>,
}

/// What an import made.
#[derive(Debug, Serialize, ToSchema)]
pub struct ProjectImport {
    pub project: Project,
    pub demonstrations: usize,
    pub utterances: usize,
    pub media_files: usize,
    /// What the import left out, and why.
    pub notes: Vec<String>,
}

/// Upload a bundle or a LeRobot dataset (`.tar`), or a Label Studio export
/// (JSON), as a new project. Checked whole before anything is created, then
/// created in one transaction.
#[utoipa::path(post, path = "/projects/import", tag = "export", params(ImportQuery),
    request_body(content = Vec<u8>, content_type = "application/x-tar", description = "the bundle or dataset as a tar archive, or the Label Studio JSON"),
    responses((status = 201, body = ProjectImport), (status = 400, body = Problem), (status = 408, body = Problem),
        (status = 413, body = Problem)))]
async fn import_project(
    State(app): State<AppState>,
    principal: crate::auth::Principal,
    ApiQuery(query): ApiQuery<ImportQuery>,
    Actor(actor): Actor,
    headers: HeaderMap,
    body: Body,
) -> ApiResult<Response> {
    let format = ImportFormat::from_name(&query.format)
        .map_err(|e| ApiError::bad_request(e).with_field("format"))?;
    if query
        .fps
        .is_some_and(|f| !(f.is_finite() && f > 0.0 && f <= 1000.0))
    {
        return Err(ApiError::bad_request("fps must be in (0, 1000]").with_field("fps"));
    }
    let limit = app.config.max_upload_bytes;
    let declared = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<u64>().ok());
    if declared.is_some_and(|n| n > limit) {
        return Err(super::media::too_large(limit));
    }
    let scratch = tempfile::tempdir().map_err(internal("no scratch folder"))?;
    let path = scratch.path().join(match format {
        ImportFormat::LabelStudio => "upload.json",
        _ => "upload.tar",
    });
    let mut file = tokio::fs::File::create(&path)
        .await
        .map_err(internal("cannot store the upload"))?;
    let (mut size, mut stream) = (0u64, body.into_data_stream());
    while let Some(chunk) = super::media::next_chunk(&mut stream).await? {
        size += chunk.len() as u64;
        if size > limit {
            return Err(super::media::too_large(limit));
        }
        file.write_all(&chunk)
            .await
            .map_err(internal("cannot store the upload"))?;
    }
    file.flush()
        .await
        .map_err(internal("cannot store the upload"))?;
    let options = ImportOptions {
        name: query.name.filter(|n| !n.trim().is_empty()),
        fps: query.fps,
    };
    let (report, notes) = import_as(&app.store, format, &path, &actor, &options).await?;
    crate::auth::own(&app, &principal, &report.project.id).await?;
    Ok((
        StatusCode::CREATED,
        Json(ProjectImport {
            project: report.project,
            demonstrations: report.demonstrations,
            utterances: report.utterances,
            media_files: report.media_files,
            notes,
        }),
    )
        .into_response())
}
