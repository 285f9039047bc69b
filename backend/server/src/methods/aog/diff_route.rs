//! `GET /models/{id}/diff`: how one And-Or graph differs from another. Both
//! must be AoGs; another kind of model is a conflict with what it is (409).

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::ApiQuery;
use crate::methods::aog::learning::aog_of;
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use serde::Deserialize;
use taskstudio_learn::aog::AndOrGraph;
use taskstudio_learn::aog::diff::{GraphDiff, diff};
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(diff_models))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct DiffQuery {
    /// The model to compare with (its values are the "before").
    against: String,
}

/// The AoG of model `id`; a model of another kind is a conflict.
async fn graph(app: &AppState, id: &str) -> ApiResult<AndOrGraph> {
    let model = app.store.model(id).await?;
    if model.summary.kind != super::model::MODEL_KIND.name {
        return Err(ApiError::conflict(format!(
            "model {id} is a {} model; only And-Or graphs (aog) have a diff",
            model.summary.kind
        )));
    }
    aog_of(&model)
}

/// How one AoG differs from another: nodes added, removed, relabelled, and
/// Or-branch probabilities changed (nodes matched by structure).
#[utoipa::path(get, path = "/models/{id}/diff", tag = "models",
    params(("id" = String, Path), DiffQuery),
    responses((status = 200, body = GraphDiff), (status = 404, body = Problem),
        (status = 409, description = "One of the two models is no And-Or graph", body = Problem)))]
async fn diff_models(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<DiffQuery>,
) -> ApiResult<Json<GraphDiff>> {
    let this = graph(&app, &id).await?;
    let other = graph(&app, &q.against).await?;
    Ok(Json(diff(&this, &other)))
}
