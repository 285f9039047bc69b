//! `/demonstrations/{id}/events`: the history of a demonstration.

use crate::http::error::{ApiResult, Problem};
use crate::http::extract::{ApiQuery, Paging};
use crate::openapi::EventPage;
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use serde::Deserialize;
use taskstudio_storage::{Event, Page};
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(list_events))
}

#[derive(Debug, Default, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
enum Order {
    #[default]
    Asc,
    Desc,
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct EventQuery {
    /// `asc` (oldest first, the default) or `desc`.
    #[serde(default)]
    #[param(inline)]
    order: Order,
}

/// Every change to a demonstration and its parts, with before and after.
#[utoipa::path(get, path = "/demonstrations/{id}/events", tag = "history",
    params(("id" = String, Path), Paging, EventQuery),
    responses((status = 200, body = EventPage), (status = 404, body = Problem)))]
async fn list_events(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(paging): ApiQuery<Paging>,
    ApiQuery(query): ApiQuery<EventQuery>,
) -> ApiResult<Json<Page<Event>>> {
    app.store.demonstration(&id).await?;
    let newest_first = matches!(query.order, Order::Desc);
    Ok(Json(
        app.store
            .demonstration_events(&id, newest_first, &paging.request())
            .await?,
    ))
}
