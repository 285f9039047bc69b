//! A demonstration's parses, whichever method made them (`parse` jobs of
//! an AoG, `recognise-actions` of an action grammar): listed newest first,
//! and read one by one.

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::ApiQuery;
use crate::methods::ParseBody;
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use serde::{Deserialize, Serialize};
use taskstudio_storage::StoredParse;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_parses))
        .routes(routes!(get_parse))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct ByDemonstration {
    demonstration_id: String,
    /// At most this many, newest first (1-200, default 20).
    #[serde(
        default,
        deserialize_with = "crate::http::extract::count_in::<_, 1, 200>"
    )]
    #[param(minimum = 1, maximum = 200)]
    limit: Option<u32>,
    /// Parses by models of this kind: `aog` (default) or `scfg`.
    kind: Option<String>,
}

/// A parse: the stored description (trees, states, label sequences) with its ids.
#[derive(Debug, Serialize, ToSchema)]
pub struct ParseView {
    pub id: String,
    pub demonstration_id: String,
    pub model_id: String,
    pub job_id: Option<String>,
    pub created_at: chrono::DateTime<chrono::Utc>,
    #[serde(flatten)]
    pub result: ParseBody,
}

impl TryFrom<StoredParse> for ParseView {
    type Error = ApiError;
    fn try_from(p: StoredParse) -> Result<Self, ApiError> {
        let result = serde_json::from_value(p.result)
            .map_err(|e| ApiError::internal(format!("parse {} is unreadable: {e}", p.id)))?;
        Ok(ParseView {
            id: p.id,
            demonstration_id: p.demonstration_id,
            model_id: p.model_id,
            job_id: p.job_id,
            created_at: p.created_at,
            result,
        })
    }
}

#[derive(Debug, Serialize, ToSchema)]
pub struct ParseList {
    pub items: Vec<ParseView>,
}

/// A demonstration's parses, newest first.
#[utoipa::path(get, path = "/parses", tag = "dialogues", params(ByDemonstration),
    responses((status = 200, body = ParseList), (status = 404, body = Problem)))]
async fn list_parses(
    State(app): State<AppState>,
    ApiQuery(q): ApiQuery<ByDemonstration>,
) -> ApiResult<Json<ParseList>> {
    app.store.demonstration(&q.demonstration_id).await?;
    let limit = q.limit.unwrap_or(20).clamp(1, 200) as i64;
    let kind = q.kind.as_deref().unwrap_or("aog");
    let items = app.store.parses(&q.demonstration_id, kind, limit).await?;
    Ok(Json(ParseList {
        items: items
            .into_iter()
            .map(ParseView::try_from)
            .collect::<Result<_, _>>()?,
    }))
}

#[utoipa::path(get, path = "/parses/{id}", tag = "dialogues", params(("id" = String, Path)),
    responses((status = 200, body = ParseView), (status = 404, body = Problem)))]
async fn get_parse(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Json<ParseView>> {
    Ok(Json(app.store.parse(&id).await?.try_into()?))
}
