//! `/projects`: task domains.

use super::versioned;
use crate::auth::Principal;
use crate::http::error::{ApiResult, Problem};
use crate::http::extract::{Actor, ApiJson, ApiQuery, IfMatch, Paging};
use crate::openapi::ProjectPage;
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use axum::response::Response;
use serde::Deserialize;
use taskstudio_storage::{NewProject, Page, Project, ProjectPatch};
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_projects, create_project))
        .routes(routes!(get_project, update_project, delete_project))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct ProjectQuery {
    /// Case-insensitive substring of the name.
    q: Option<String>,
}

/// List projects, oldest first.
#[utoipa::path(get, path = "/projects", tag = "projects", params(Paging, ProjectQuery),
    responses((status = 200, body = ProjectPage), (status = 400, body = Problem)))]
async fn list_projects(
    State(app): State<AppState>,
    principal: Principal,
    ApiQuery(paging): ApiQuery<Paging>,
    ApiQuery(query): ApiQuery<ProjectQuery>,
) -> ApiResult<Json<Page<Project>>> {
    let mut page = app
        .store
        .projects(query.q.as_deref(), &paging.request())
        .await?;
    // A user sees the projects they are a member of (a page may come out short).
    if let Some(visible) = crate::auth::visible_projects(&app, &principal).await? {
        page.items.retain(|p| visible.contains(&p.id));
    }
    Ok(Json(page))
}

/// Create a project.
#[utoipa::path(post, path = "/projects", tag = "projects", request_body = NewProject,
    responses((status = 201, body = Project, headers(("ETag" = String))), (status = 400, body = Problem)))]
async fn create_project(
    State(app): State<AppState>,
    principal: Principal,
    Actor(actor): Actor,
    ApiJson(new): ApiJson<NewProject>,
) -> ApiResult<Response> {
    let mut tx = app.store.write(&actor).await?;
    let project = tx.create_project(new).await?;
    tx.commit().await?;
    crate::auth::own(&app, &principal, &project.id).await?;
    Ok(versioned(StatusCode::CREATED, project.revision, project))
}

/// One project.
#[utoipa::path(get, path = "/projects/{id}", tag = "projects", params(("id" = String, Path)),
    responses((status = 200, body = Project, headers(("ETag" = String))), (status = 404, body = Problem)))]
async fn get_project(State(app): State<AppState>, Path(id): Path<String>) -> ApiResult<Response> {
    let project = app.store.project(&id).await?;
    Ok(versioned(StatusCode::OK, project.revision, project))
}

/// Change a project's name or description.
#[utoipa::path(patch, path = "/projects/{id}", tag = "projects", request_body = ProjectPatch,
    params(("id" = String, Path), ("If-Match" = String, Header, description = "the ETag you read")),
    responses((status = 200, body = Project), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn update_project(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
    ApiJson(patch): ApiJson<ProjectPatch>,
) -> ApiResult<Response> {
    let mut tx = app.store.write(&actor).await?;
    let project = tx.update_project(&id, revision, patch).await?;
    tx.commit().await?;
    Ok(versioned(StatusCode::OK, project.revision, project))
}

/// Delete a project (and hide its demonstrations); the history keeps it.
#[utoipa::path(delete, path = "/projects/{id}", tag = "projects",
    params(("id" = String, Path), ("If-Match" = String, Header)),
    responses((status = 204), (status = 412, body = Problem), (status = 428, body = Problem)))]
async fn delete_project(
    State(app): State<AppState>,
    Path(id): Path<String>,
    IfMatch(revision): IfMatch,
    Actor(actor): Actor,
) -> ApiResult<StatusCode> {
    let mut tx = app.store.write(&actor).await?;
    tx.delete_project(&id, revision).await?;
    tx.commit().await?;
    Ok(StatusCode::NO_CONTENT)
}
