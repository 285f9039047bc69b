//! Learned models: list a project's (newest first, without bodies) and read
//! one, with, for an And-Or graph, its nodes and edges ready to draw.

use crate::error::{ApiError, ApiResult, Problem};
use crate::extract::{ApiQuery, Paging};
use crate::openapi::ModelPage;
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use serde::{Deserialize, Serialize};
use taskstudio_learn::aog::{AndOrGraph, NodeKind};
use taskstudio_storage::{Model, ModelSummary, Page};
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(list_models))
        .routes(routes!(get_model))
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
    pub start_state: Option<usize>,
    pub end_state: Option<usize>,
    /// The most frequent linguistic label (a verb frame's text), if any.
    pub label: Option<String>,
    /// Every label with its count.
    #[schema(value_type = Vec<Object>)]
    pub labels: serde_json::Value,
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
    pub order: Option<usize>,
    pub probability: Option<f64>,
}

#[derive(Debug, Serialize, ToSchema)]
pub struct GraphView {
    pub nodes: Vec<GraphNode>,
    pub edges: Vec<GraphEdge>,
}

/// A model with its body, and for an AoG the graph view.
#[derive(Debug, Serialize, ToSchema)]
pub struct ModelView {
    #[serde(flatten)]
    #[schema(inline)]
    pub model: ModelSummary,
    #[schema(value_type = Object)]
    pub body: serde_json::Value,
    pub nodes: Option<Vec<GraphNode>>,
    pub edges: Option<Vec<GraphEdge>>,
}

/// Nodes and edges of an And-Or graph.
pub fn graph_view(g: &AndOrGraph) -> GraphView {
    let mut edges = Vec::new();
    let nodes = g
        .nodes
        .iter()
        .map(|n| {
            let kind = match &n.kind {
                NodeKind::Terminal => "terminal",
                NodeKind::And { children } => {
                    edges.extend(children.iter().enumerate().map(|(i, &c)| GraphEdge {
                        from: n.id,
                        to: c,
                        order: Some(i),
                        probability: None,
                    }));
                    "and"
                }
                NodeKind::Or { branches } => {
                    edges.extend(branches.iter().map(|b| GraphEdge {
                        from: n.id,
                        to: b.child,
                        order: None,
                        probability: Some(b.probability),
                    }));
                    "or"
                }
            };
            GraphNode {
                id: n.id,
                kind: kind.into(),
                start_state: n.start,
                end_state: n.end,
                label: n.name().map(ToString::to_string),
                labels: serde_json::to_value(&n.labels).unwrap_or_default(),
                support: n.support,
                root: n.id == g.root,
            }
        })
        .collect();
    GraphView { nodes, edges }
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

/// One model: its config, training data, metrics and body; an AoG also as `nodes` and `edges`.
#[utoipa::path(get, path = "/models/{id}", tag = "models", params(("id" = String, Path)),
    responses((status = 200, body = ModelView), (status = 404, body = Problem)))]
async fn get_model(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Json<ModelView>> {
    let Model { summary, body } = app.store.model(&id).await?;
    let graph = if summary.kind == "aog" {
        let g: AndOrGraph = serde_json::from_value(body.clone()).map_err(|e| {
            ApiError::from(anyhow::anyhow!("model {id} has an unreadable body: {e}"))
        })?;
        Some(graph_view(&g))
    } else {
        None
    };
    let (nodes, edges) = match graph {
        Some(g) => (Some(g.nodes), Some(g.edges)),
        None => (None, None),
    };
    Ok(Json(ModelView {
        model: summary,
        body,
        nodes,
        edges,
    }))
}
