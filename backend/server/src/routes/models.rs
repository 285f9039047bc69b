//! Learned models: list a project's (newest first, without bodies) and read
//! one, with its nodes and edges ready to draw where its method draws it
//! (`ModelKind`, registered in `methods::model_kinds`).

use crate::http::error::{ApiResult, Problem};
use crate::http::extract::Actor;
use crate::http::extract::{ApiQuery, Paging};
use crate::openapi::ModelPage;
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use taskstudio_learn::aog::LabelCount;
use taskstudio_storage::{Model, ModelSummary, Page};
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_models))
        .routes(routes!(get_model, delete_model))
        .routes(routes!(export_model))
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct ModelQuery {
    project_id: String,
}

/// A node of the graph view.
#[derive(Debug, Serialize, ToSchema)]
pub struct GraphNode {
    pub id: usize,
    /// `terminal`, `and` or `or`.
    pub kind: String,
    /// The state change it covers, s_l → s_r.
    #[schema(required)]
    pub start_state: Option<usize>,
    #[schema(required)]
    pub end_state: Option<usize>,
    /// The most frequent linguistic label (a verb frame's text), if any.
    #[schema(required)]
    pub label: Option<String>,
    /// Every label with its count (a T-AOG's: its symbol, as a frame without arguments).
    pub labels: Vec<LabelCount>,
    pub support: usize,
    pub root: bool,
}

/// An edge of the graph view: an And-node's child, or an Or-node's branch
/// with its probability.
#[derive(Debug, Serialize, ToSchema)]
pub struct GraphEdge {
    pub from: usize,
    pub to: usize,
    /// The child's place among an And-node's children (0-based).
    #[schema(required)]
    pub order: Option<usize>,
    #[schema(required)]
    pub probability: Option<f64>,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct GraphView {
    pub nodes: Vec<GraphNode>,
    pub edges: Vec<GraphEdge>,
}

/// A model with its body, and for a kind its method draws, the graph view.
#[derive(Debug, Serialize, ToSchema)]
pub struct ModelView {
    #[serde(flatten)]
    #[schema(inline)]
    pub model: ModelSummary,
    /// As its kind stores it.
    #[schema(value_type = crate::methods::ModelBody)]
    pub body: serde_json::Value,
    pub nodes: Option<Vec<GraphNode>>,
    pub edges: Option<Vec<GraphEdge>>,
    /// Where each node occurs in the training data (an AoG's; empty for other kinds).
    #[schema(value_type = Vec<crate::methods::aog::parse_body::Occurrence>)]
    pub occurrences: serde_json::Value,
}

/// What a method says about its models (`methods::<m>::MODEL_KINDS`): how
/// one is drawn and how it is exported.
#[derive(Debug)]
pub struct ModelKind {
    /// The model's `kind` as stored.
    pub name: &'static str,
    /// Its nodes and edges, for the graph view (`None`: it has no graph).
    pub graph: Option<fn(&Model) -> ApiResult<GraphView>>,
    /// The model in an export format of the kind's.
    pub export: fn(&Model, &str) -> ApiResult<ModelExport>,
}

/// A model as text: the body of `GET /models/{id}/export`.
#[derive(Debug)]
pub struct ModelExport {
    pub text: String,
    pub media_type: &'static str,
    /// Without its folder: `aog-v3.pcfg`.
    pub file_name: String,
}

/// The registered kind of `model`, if its method registered one.
fn kind_of(model: &Model) -> Option<&'static ModelKind> {
    crate::methods::model_kinds()
        .into_iter()
        .find(|k| k.name == model.summary.kind)
}

/// A project's models, newest first, without their bodies.
#[utoipa::path(get, path = "/models", tag = "models", params(ModelQuery, Paging),
    responses((status = 200, body = ModelPage), (status = 404, body = Problem)))]
async fn list_models(
    State(app): State<AppState>,
    ApiQuery(q): ApiQuery<ModelQuery>,
    ApiQuery(paging): ApiQuery<Paging>,
) -> ApiResult<Json<Page<ModelSummary>>> {
    Ok(Json(
        app.store.models(&q.project_id, &paging.request()).await?,
    ))
}

/// One model: its config, training data, metrics and body; an AoG, an action grammar or a T-AOG also as `nodes` and `edges`.
#[utoipa::path(get, path = "/models/{id}", tag = "models", params(("id" = String, Path)),
    responses((status = 200, body = ModelView), (status = 404, body = Problem)))]
async fn get_model(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Json<ModelView>> {
    let model = app.store.model(&id).await?;
    let graph = match kind_of(&model) {
        Some(ModelKind {
            graph: Some(graph), ..
        }) => Some(graph(&model)?),
        _ => None,
    };
    let Model {
        summary,
        body,
        occurrences,
    } = model;
    let (nodes, edges) = match graph {
        Some(g) => (Some(g.nodes), Some(g.edges)),
        None => (None, None),
    };
    Ok(Json(ModelView {
        model: summary,
        body,
        nodes,
        edges,
        // Grammars stored before this was typed have `{}` here.
        occurrences: if occurrences.is_array() {
            occurrences
        } else {
            serde_json::json!([])
        },
    }))
}

/// Soft-deletes a model: it leaves the listings; what refers to it stays.
#[utoipa::path(delete, path = "/models/{id}", tag = "models", params(("id" = String, Path)),
    responses((status = 204), (status = 404, body = Problem)))]
async fn delete_model(
    State(app): State<AppState>,
    Actor(actor): Actor,
    Path(id): Path<String>,
) -> ApiResult<StatusCode> {
    let mut tx = app.store.write(&actor).await?;
    tx.delete_model(&id).await?;
    tx.commit().await?;
    Ok(StatusCode::NO_CONTENT)
}

#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
struct ExportQuery {
    /// `json` (the model's body), `pcfg` (NLTK's text format) or `dot`
    /// (Graphviz); for an action grammar or a T-AOG `json`, `pcfg` or `scfg`.
    #[param(pattern = "^(json|pcfg|dot|scfg)$")]
    format: String,
}

/// A model exported as JSON, PCFG text, DOT (an AoG) or SCFG text (a grammar).
#[utoipa::path(get, path = "/models/{id}/export", tag = "models",
    params(("id" = String, Path), ExportQuery),
    responses((status = 200, description = "The model in that format", content(
            (String = "text/plain"), (String = "text/vnd.graphviz"),
            (crate::methods::ModelBody = "application/json"))),
        (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn export_model(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiQuery(q): ApiQuery<ExportQuery>,
) -> ApiResult<Response> {
    let model = app.store.model(&id).await?;
    // A kind no method registered exports as an AoG does: `json` is its
    // body, and `pcfg`/`dot` say it is no AoG.
    let export = kind_of(&model).map_or(
        crate::methods::aog::model::export as fn(&Model, &str) -> ApiResult<ModelExport>,
        |k| k.export,
    );
    let out = export(&model, &q.format)?;
    Ok((
        [
            (header::CONTENT_TYPE, out.media_type.to_string()),
            (
                header::CONTENT_DISPOSITION,
                format!("inline; filename=\"{}\"", out.file_name),
            ),
        ],
        out.text,
    )
        .into_response())
}
