//! `/projects/{id}/demonstrations` and `/demonstrations/{id}`.

use super::versioned;
use crate::http::error::{ApiResult, Problem};
use crate::http::extract::{Actor, ApiJson, ApiQuery, IfMatch, Paging};
use crate::openapi::DemonstrationPage;
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::Response;
use serde::Deserialize;
use taskstudio_storage::{
    Demonstration, DemonstrationFilter, DemonstrationPatch, NewDemonstration, Page,
};
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_demonstrations, create_demonstration))
        .routes(routes!(
            get_demonstration,
            update_demonstration,
            delete_demonstration
        ))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct DemonstrationQuery {
    /// Only this teacher's demonstrations.
    teacher: Option<String>,
    /// Case-insensitive substring of the name.
    q: Option<String>,
}

/// A project's demonstrations, oldest first.
#[utoipa::path(get, path = "/projects/{id}/demonstrations", tag = "demonstrations",
    params(("id" = String, Path), Paging, DemonstrationQuery),
    responses((status = 200, body = DemonstrationPage), (status = 404, body = Problem)))]
async fn list_demonstrations(
    State(app): State<AppState>,
    Path(project_id): Path<String>,
    ApiQuery(paging): ApiQuery<Paging>,
    ApiQuery(query): ApiQuery<DemonstrationQuery>,
) -> ApiResult<Json<Page<Demonstration>>> {
    let filter = DemonstrationFilter {
        teacher: query.teacher,
        q: query.q,
    };
    Ok(Json(
        app.store
            .demonstrations(&project_id, &filter, &paging.request())
            .await?,
    ))
}

/// Add a demonstration to a project (media and streams are uploaded after).
#[utoipa::path(post, path = "/projects/{id}/demonstrations", tag = "demonstrations",
    params(("id" = String, Path)), request_body = NewDemonstration,
    responses((status = 201, body = Demonstration, headers(("ETag" = String))), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn create_demonstration(
    State(app): State<AppState>,
    Path(project_id): Path<String>,
    Actor(actor): Actor,
    ApiJson(new): ApiJson<NewDemonstration>,
) -> ApiResult<Response> {
    let mut tx = app.store.write(&actor).await?;
    let d = tx.create_demonstration(&project_id, new).await?;
    tx.commit().await?;
    Ok(versioned(StatusCode::CREATED, d.revision, d))
}

/// One demonstration, with its media and stream summaries.
#[utoipa::path(get, path = "/demonstrations/{id}", tag = "demonstrations", params(("id" = String, Path)),
    responses((status = 200, body = Demonstration, headers(("ETag" = String))), (status = 404, body = Problem)))]
async fn get_demonstration(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Response> {
    let d = app.store.demonstration(&id).await?;
    Ok(versioned(StatusCode::OK, d.revision, d))
}

/// Change a demonstration's name, teacher or notes.
#[utoipa::path(patch, path = "/demonstrations/{id}", tag = "demonstrations", request_body = DemonstrationPatch,
    params(("id" = String, Path), ("If-Match" = String, Header)),
    responses((status = 200, body = Demonstration), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn update_demonstration(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
    ApiJson(patch): ApiJson<DemonstrationPatch>,
) -> ApiResult<Response> {
    let mut tx = app.store.write(&actor).await?;
    let d = tx.update_demonstration(&id, revision, patch).await?;
    tx.commit().await?;
    Ok(versioned(StatusCode::OK, d.revision, d))
}

/// Delete a demonstration; the history keeps it.
#[utoipa::path(delete, path = "/demonstrations/{id}", tag = "demonstrations",
    params(("id" = String, Path), ("If-Match" = String, Header)),
    responses((status = 204), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn delete_demonstration(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
) -> ApiResult<StatusCode> {
    let mut tx = app.store.write(&actor).await?;
    tx.delete_demonstration(&id, revision).await?;
    tx.commit().await?;
    Ok(StatusCode::NO_CONTENT)
}
