//! Jobs: queue one (`POST /jobs` → 202), list, read, cancel, and watch one's
//! progress as server-sent events (`GET /jobs/{id}/events`).

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::{ApiJson, ApiQuery};
use crate::jobs::kinds;
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::sse::{Event, KeepAlive, Sse};
use futures_util::stream::{self, Stream};
use serde::{Deserialize, Serialize};
use std::convert::Infallible;
use taskstudio_storage::{Job, JobFilter, JobStatus, NewJob};
use tokio::sync::broadcast::error::RecvError;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

/// The routes that answer at once (under the request timeout).
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_jobs, create_job))
        .routes(routes!(get_job))
        .routes(routes!(cancel_job))
}

/// The event stream, which lasts as long as the job.
pub fn streaming_router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(job_events))
}

/// A job to queue.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct JobRequest {
    /// `learn-aog` (needs `project_id`), or `detect-speech`, `recognise-speech`,
    /// `compute-peaks` (need `demonstration_id`).
    #[schema(schema_with = job_kinds)]
    pub kind: String,
    pub project_id: Option<String>,
    pub demonstration_id: Option<String>,
    /// Kind-specific settings (e.g. `{"margin_db": 12}` for detect-speech);
    /// absent or null is `{}`.
    #[serde(default)]
    #[schema(value_type = Option<Object>)]
    pub config: Option<serde_json::Map<String, serde_json::Value>>,
}

fn job_kinds() -> utoipa::openapi::schema::Object {
    let kinds: Vec<&str> = crate::jobs::kinds::all().map(|k| k.name).collect();
    crate::openapi::one_of(&kinds)
}

#[derive(Debug, Serialize, ToSchema)]
pub struct JobList {
    pub items: Vec<Job>,
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct JobQuery {
    status: Option<JobStatus>,
    project_id: Option<String>,
    demonstration_id: Option<String>,
    /// At most this many, newest first (1-500, default 50).
    #[serde(
        default,
        deserialize_with = "crate::http::extract::count_in::<_, 1, 500>"
    )]
    #[param(minimum = 1, maximum = 500)]
    limit: Option<u32>,
}

/// Queue a job; a worker picks it up in order.
#[utoipa::path(post, path = "/jobs", tag = "jobs", request_body = JobRequest,
    responses((status = 202, body = Job), (status = 400, body = Problem), (status = 404, body = Problem),
        (status = 429, body = Problem)))]
async fn create_job(
    State(app): State<AppState>,
    principal: crate::auth::Principal,
    ApiJson(request): ApiJson<JobRequest>,
) -> ApiResult<(StatusCode, Json<Job>)> {
    // A job's stored settings are always an object (the document says so).
    let config = serde_json::Value::Object(request.config.unwrap_or_default());
    // The project the job works on, as the body names it.
    let project = match (&request.project_id, &request.demonstration_id) {
        (_, Some(d)) => app
            .store
            .project_of(taskstudio_storage::Owned::Demonstration, d)
            .await?
            .ok_or_else(|| ApiError::not_found(format!("demonstration {d} not found")))?,
        (Some(p), None) => p.clone(),
        (None, None) => String::new(),
    };
    if !project.is_empty() {
        crate::auth::require_role(
            &app,
            &principal,
            &project,
            taskstudio_storage::Role::Teacher,
        )
        .await?;
    }
    // Settings that name other rows: the caller must be able to read them.
    use taskstudio_storage::Owned;
    for (key, kind) in [
        ("model_id", Owned::Model),
        ("parent_model_id", Owned::Model),
        ("similarity_project_id", Owned::Project),
    ] {
        if let Some(id) = config.get(key).and_then(|v| v.as_str()) {
            crate::auth::require_readable(&app, &principal, kind, id)
                .await
                .map_err(|e| e.with_field(format!("config.{key}")))?;
        }
    }
    // EM stores its estimate as the grammar's next version, in the grammar's
    // own project: the caller must be a teacher there too.
    if request.kind == "estimate-scfg"
        && let Some(id) = config.get("model_id").and_then(|v| v.as_str())
        && let Some(model_project) = app.store.project_of(Owned::Model, id).await?
    {
        crate::auth::require_role(
            &app,
            &principal,
            &model_project,
            taskstudio_storage::Role::Teacher,
        )
        .await?;
    }
    kinds::validate(
        &request.kind,
        request.project_id.as_deref(),
        request.demonstration_id.as_deref(),
        &config,
    )
    .map_err(|e| {
        let field = if e.starts_with("config") || e.starts_with("bad job config") {
            "config"
        } else {
            "kind"
        };
        ApiError::bad_request(e).with_field(field)
    })?;
    let queued = app.store.queued_job_count().await?;
    if queued >= crate::jobs::settings::MAX_QUEUED {
        return Err(ApiError::new(
            StatusCode::TOO_MANY_REQUESTS,
            "queue-full",
            format!("{queued} jobs are waiting already; wait for some to finish, or cancel some"),
        ));
    }
    let job = app
        .store
        .create_job(NewJob {
            kind: request.kind,
            project_id: request.project_id,
            demonstration_id: request.demonstration_id,
            config,
        })
        .await?;
    app.jobs.announce(&job);
    app.jobs.wake();
    Ok((StatusCode::ACCEPTED, Json(job)))
}

/// Jobs, newest first.
#[utoipa::path(get, path = "/jobs", tag = "jobs", params(JobQuery),
    responses((status = 200, body = JobList)))]
async fn list_jobs(
    State(app): State<AppState>,
    principal: crate::auth::Principal,
    ApiQuery(q): ApiQuery<JobQuery>,
) -> ApiResult<Json<JobList>> {
    let filter = JobFilter {
        status: q.status,
        project_id: q.project_id,
        demonstration_id: q.demonstration_id,
    };
    let mut items = app.store.jobs(&filter, q.limit.unwrap_or(50)).await?;
    if let Some(visible) = crate::auth::visible_projects(&app, &principal).await? {
        items.retain(|j| j.project_id.as_ref().is_some_and(|p| visible.contains(p)));
    }
    Ok(Json(JobList { items }))
}

/// One job: status, progress, message, log, result.
#[utoipa::path(get, path = "/jobs/{id}", tag = "jobs", params(("id" = String, Path)),
    responses((status = 200, body = Job), (status = 404, body = Problem)))]
async fn get_job(State(app): State<AppState>, Path(id): Path<String>) -> ApiResult<Json<Job>> {
    Ok(Json(app.store.job(&id).await?))
}

/// Cancel a job: a queued one at once, a running one at its next check.
/// Cancelling a finished job changes nothing.
#[utoipa::path(post, path = "/jobs/{id}/cancel", tag = "jobs", params(("id" = String, Path)),
    responses((status = 200, body = Job), (status = 404, body = Problem)))]
async fn cancel_job(State(app): State<AppState>, Path(id): Path<String>) -> ApiResult<Json<Job>> {
    let job = app.store.cancel_queued_job(&id).await?;
    if job.status == JobStatus::Running {
        app.jobs.cancel_running(&id);
    } else {
        app.jobs.announce(&job);
        app.jobs.announce_queue().await;
    }
    Ok(Json(job))
}

/// One server-sent event of `GET /jobs/{id}/events`, as the stream's
/// fields: `event: job`, and `data:` the job as JSON.
#[derive(Debug, Serialize, ToSchema)]
pub struct JobEvent {
    /// Always `job`.
    pub event: String,
    /// The job, as `GET /jobs/{id}` returns it, serialised as JSON.
    pub data: String,
}

/// Server-sent events: `job` events carrying the job (as `GET /jobs/{id}`
/// returns it), first its state now, then every change, ending after it finishes.
#[utoipa::path(get, path = "/jobs/{id}/events", tag = "jobs", params(("id" = String, Path)),
    responses((status = 200, content_type = "text/event-stream", body = JobEvent), (status = 404, body = Problem)))]
async fn job_events(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Sse<impl Stream<Item = Result<Event, Infallible>>>> {
    // Subscribe before reading, so no change falls between the two.
    let rx = app.jobs.subscribe();
    let now = app.store.job(&id).await?;
    let store = app.store.clone();
    let event = |job: &Job| {
        Event::default()
            .event("job")
            .json_data(job)
            .unwrap_or_else(|_| Event::default().comment("unserialisable"))
    };
    let first = event(&now);
    let finished = now.status.is_finished();
    let updates = stream::unfold((rx, finished), move |(mut rx, done)| {
        let id = id.clone();
        let store = store.clone();
        async move {
            if done {
                return None;
            }
            loop {
                match rx.recv().await {
                    Ok(job) if job.id == id => {
                        let finished = job.status.is_finished();
                        return Some((Ok(event(&job)), (rx, finished)));
                    }
                    Ok(_) => {}
                    // Fell behind: send the state as stored now.
                    Err(RecvError::Lagged(_)) => {
                        let job = store.job(&id).await.ok()?;
                        let finished = job.status.is_finished();
                        return Some((Ok(event(&job)), (rx, finished)));
                    }
                    Err(RecvError::Closed) => return None,
                }
            }
        }
    });
    let stream = stream::StreamExt::chain(stream::once(async move { Ok(first) }), updates);
    Ok(Sse::new(stream).keep_alive(KeepAlive::default()))
}
