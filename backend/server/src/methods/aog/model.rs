//! An AoG model as the studio shows and exports it: the graph view of its
//! nodes and edges, and its text formats (its JSON body, NLTK's PCFG, DOT).

use crate::http::error::{ApiError, ApiResult};
use crate::methods::aog::learning::aog_of;
use crate::routes::models::{GraphEdge, GraphNode, GraphView, ModelExport, ModelKind};
use taskstudio_learn::aog::{AndOrGraph, NodeKind};
use taskstudio_storage::Model;

/// The model kind of an And-Or graph.
pub const MODEL_KIND: ModelKind = ModelKind {
    name: "aog",
    graph: Some(|model| Ok(graph_view(&aog_of(model)?))),
    export,
};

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
                labels: n.labels.clone(),
                support: n.support,
                root: n.id == g.root,
            }
        })
        .collect();
    GraphView { nodes, edges }
}

/// The model as `json` (its body), `pcfg` (NLTK's text) or `dot` (Graphviz).
pub fn export(model: &Model, format: &str) -> ApiResult<ModelExport> {
    let (text, media_type, ext) = match format {
        "json" => (
            serde_json::to_string_pretty(&model.body).map_err(ApiError::internal)?,
            "application/json",
            "json",
        ),
        "pcfg" => (
            aog_of(model)?.to_pcfg(),
            "text/plain; charset=utf-8",
            "pcfg",
        ),
        "dot" => (
            aog_of(model)?.to_dot(),
            "text/vnd.graphviz; charset=utf-8",
            "dot",
        ),
        other => {
            return Err(ApiError::bad_request(format!(
                "unknown export format {other:?}; use json, pcfg or dot"
            ))
            .with_field("format"));
        }
    };
    Ok(ModelExport {
        text,
        media_type,
        file_name: format!("aog-v{}.{ext}", model.summary.version),
    })
}
