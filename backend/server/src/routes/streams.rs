//! `/demonstrations/{id}/streams/{name}`: numeric streams, uploaded and read
//! as CSV or JSON.

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::{Actor, ApiQuery, OptionalIfMatch};
use crate::openapi::StreamData;
use crate::state::AppState;
use axum::Json;
use axum::body::Bytes;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use taskstudio_datasets::streams::{parse_csv, parse_json, write_csv};
use taskstudio_storage::StreamSummary;
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(put_stream, get_stream))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct PutStreamQuery {
    /// What the stream holds (`states`, `joints`, `glove_force`, …); defaults to the JSON
    /// body's `kind`, else the stream's name.
    kind: Option<String>,
}

/// Create or replace a stream from CSV (`t_ms,<dims…>` header) or JSON.
#[utoipa::path(put, path = "/demonstrations/{id}/streams/{name}", tag = "streams",
    params(("id" = String, Path), ("name" = String, Path), PutStreamQuery,
        ("If-Match" = Option<String>, Header, description = "the demonstration's ETag")),
    request_body(content((String = "text/csv"), (StreamData = "application/json"))),
    responses((status = 200, body = StreamSummary), (status = 400, body = Problem), (status = 404, body = Problem),
        (status = 412, body = Problem), (status = 415, body = Problem)))]
async fn put_stream(
    State(app): State<AppState>,
    Path((id, name)): Path<(String, String)>,
    ApiQuery(query): ApiQuery<PutStreamQuery>,
    OptionalIfMatch(revision): OptionalIfMatch,
    Actor(actor): Actor,
    headers: HeaderMap,
    body: Bytes,
) -> ApiResult<Json<StreamSummary>> {
    let content_type = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_ascii_lowercase();
    let parsed = if content_type.starts_with("text/csv") {
        crate::http::blocking::off_runtime(move || parse_csv(&body).map_err(ApiError::from)).await?
    } else if content_type.starts_with("application/json") {
        crate::http::blocking::off_runtime(move || parse_json(&body).map_err(ApiError::from))
            .await?
    } else {
        return Err(ApiError::new(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            "unsupported-media-type",
            "send a stream as text/csv or application/json",
        ));
    };
    let kind = query.kind.or(parsed.kind).unwrap_or_default();
    let mut tx = app.store.write(&actor).await?;
    let summary = tx
        .put_stream(&id, &name, &kind, parsed.schema, &parsed.samples, revision)
        .await?;
    tx.commit().await?;
    Ok(Json(summary))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct GetStreamQuery {
    /// `json` (default) or `csv`.
    #[param(pattern = "^(json|csv)$")]
    format: Option<String>,
}

/// A stream's samples, as JSON or (`?format=csv`) CSV.
#[utoipa::path(get, path = "/demonstrations/{id}/streams/{name}", tag = "streams",
    params(("id" = String, Path), ("name" = String, Path), GetStreamQuery),
    responses((status = 200, content((StreamData = "application/json"), (String = "text/csv"))), (status = 404, body = Problem)))]
async fn get_stream(
    State(app): State<AppState>,
    Path((id, name)): Path<(String, String)>,
    ApiQuery(query): ApiQuery<GetStreamQuery>,
) -> ApiResult<Response> {
    let (summary, samples) = app.store.stream(&id, &name).await?;
    match query.format.as_deref() {
        Some("csv") => Ok((
            [(header::CONTENT_TYPE, "text/csv; charset=utf-8")],
            write_csv(summary.schema.as_deref(), &samples),
        )
            .into_response()),
        None | Some("json") => Ok(Json(StreamData {
            name: summary.name,
            kind: summary.kind,
            dim: summary.dim,
            schema: summary.schema,
            t_ms: samples.t_ms.clone(),
            values: samples.iter().map(|(_, row)| row.to_vec()).collect(),
        })
        .into_response()),
        Some(other) => Err(
            ApiError::bad_request(format!("format {other:?}: use json or csv"))
                .with_field("format"),
        ),
    }
}
