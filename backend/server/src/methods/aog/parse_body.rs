//! An AoG parse as the studio stores and sends it: the trees over the
//! demonstration's key states, the chosen states and the label sequences
//! (§6). `parse` jobs store it, `GET /parses` returns it and a dialogue
//! carries the parse under its corrections in the same shape.

use serde::{Deserialize, Serialize};
use taskstudio_learn::aog::{AndOrGraph, NodeKind, evaluate};
use taskstudio_learn::parse::{ParseResult, ParseTree};
use utoipa::ToSchema;

/// A parse of one demonstration with an And-Or graph.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct AogParse {
    /// True when the model does not cover the whole demonstration (the trees are fragments).
    pub partial: bool,
    /// ln of the parse's score.
    pub log_score: f64,
    /// The graph's state chosen for each key state.
    pub states: Vec<usize>,
    /// One tree rooted at S for a full parse; the fragments otherwise.
    pub trees: Vec<ParseNode>,
    /// The primitive label of each key-state change, in order.
    pub primitive: Vec<String>,
    /// The complex actions (labelled non-terminals) with their state spans.
    pub complex: Vec<ComplexLabel>,
}

/// What a node of the graph is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum ParseNodeKind {
    Terminal,
    And,
    Or,
    /// A stretch no node of the model explains.
    Unknown,
}

/// One node of a parse tree.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ParseNode {
    /// The model's node id (none for an unexplained stretch).
    #[schema(minimum = 0, required)]
    pub node: Option<usize>,
    pub kind: ParseNodeKind,
    /// The node's name: its most frequent verb frame.
    #[schema(required)]
    pub name: Option<String>,
    /// Every verb frame the node carries, with its count.
    #[schema(required)]
    pub labels: Option<Vec<FrameCount>>,
    /// The key-state indices `[i, j]` it spans.
    pub state_span: (usize, usize),
    /// The times of those key states (ms), where the stream has them.
    pub time_span_ms: (Option<i64>, Option<i64>),
    /// The graph's states at its two ends.
    pub states: (usize, usize),
    /// exp(log score / span length), in (0, 1].
    pub confidence: f64,
    #[schema(no_recursion)]
    pub children: Vec<ParseNode>,
}

/// A verb frame with how often it labels a node.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct FrameCount {
    pub frame: String,
    #[schema(minimum = 0)]
    pub count: u64,
}

/// A complex action of the parse.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct ComplexLabel {
    pub frame: String,
    pub state_span: (usize, usize),
}

/// Where a node of a model occurs when its training demonstrations are parsed.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct Occurrence {
    #[schema(minimum = 0)]
    pub node: usize,
    pub demonstration_id: String,
    /// The key-state indices `[i, j]` it spans.
    pub state_span: (usize, usize),
    /// The times of those key states (ms), where the stream has them.
    pub time_span_ms: (Option<i64>, Option<i64>),
}

/// Describes a parse: node kinds, names and labels from the graph, time spans
/// from the stream's sample times.
pub fn describe_parse(g: &AndOrGraph, result: &ParseResult, t_ms: &[i64]) -> AogParse {
    fn tree(g: &AndOrGraph, t: &ParseTree, t_ms: &[i64]) -> ParseNode {
        let node = t.node.map(|n| g.node(n));
        let kind = match node.map(|n| &n.kind) {
            None => ParseNodeKind::Unknown,
            Some(NodeKind::Terminal) => ParseNodeKind::Terminal,
            Some(NodeKind::And { .. }) => ParseNodeKind::And,
            Some(NodeKind::Or { .. }) => ParseNodeKind::Or,
        };
        let time = |i: usize| t_ms.get(i).copied();
        ParseNode {
            node: t.node,
            kind,
            name: node.and_then(|n| n.name()).map(|f| f.to_string()),
            labels: node.map(|n| {
                n.labels
                    .iter()
                    .map(|l| FrameCount {
                        frame: l.frame.to_string(),
                        count: l.count as u64,
                    })
                    .collect()
            }),
            state_span: t.span,
            time_span_ms: (time(t.span.0), time(t.span.1)),
            states: (t.start_state, t.end_state),
            confidence: t.confidence,
            children: t.children.iter().map(|c| tree(g, c, t_ms)).collect(),
        }
    }
    AogParse {
        partial: result.partial,
        log_score: result.log_score,
        states: result.states.clone(),
        trees: result.trees.iter().map(|t| tree(g, t, t_ms)).collect(),
        primitive: evaluate::primitive_labels(g, result)
            .iter()
            .map(ToString::to_string)
            .collect(),
        complex: evaluate::complex_labels(g, result)
            .iter()
            .map(|(f, span)| ComplexLabel {
                frame: f.to_string(),
                state_span: *span,
            })
            .collect(),
    }
}
