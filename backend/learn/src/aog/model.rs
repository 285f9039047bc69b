//! The learned And-Or graph G = (S, Σ, N, R, Θ) of §4: terminal nodes (state
//! changes), And-nodes (sequential decompositions), Or-nodes (alternatives with
//! branch probabilities Θ), and the root S; plus the symbolic states (clusters)
//! the terminals are written in, so a model alone can parse a new demonstration.

use crate::VerbFrame;
use crate::aog::cluster::StateClusters;
use serde::{Deserialize, Serialize};

/// The serialised format's version; bump it when the JSON shape changes.
pub const MODEL_VERSION: u32 = 1;

/// A symbolic state: the id of a cluster of observed state vectors.
pub type StateId = usize;

/// Index of a node in [`AndOrGraph::nodes`].
pub type NodeId = usize;

/// How often a verb frame co-occurred with a node's instances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct LabelCount {
    pub frame: VerbFrame,
    pub count: usize,
}

/// One alternative of an Or-node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema), schema(as = AogBranch))]
pub struct Branch {
    pub child: NodeId,
    /// Θ: p(child | this Or-node), the branch's share of the node's instances.
    pub probability: f64,
    pub count: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema), schema(as = AogNodeKind))]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum NodeKind {
    /// A primitive action: the change `start → end`.
    Terminal,
    /// A complex action: its children in order (two for learned nodes; the
    /// root's branches may be longer sequences).
    And { children: Vec<NodeId> },
    /// Alternative ways from `start` to `end` (for the root, of the whole task).
    Or { branches: Vec<Branch> },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema), schema(as = AogNode))]
pub struct Node {
    pub id: NodeId,
    #[serde(flatten)]
    pub kind: NodeKind,
    /// The state the node's span starts in (`None` only for a root whose
    /// branches start in different states).
    pub start: Option<StateId>,
    pub end: Option<StateId>,
    /// Co-occurring linguistic labels, most frequent first.
    pub labels: Vec<LabelCount>,
    /// How many instances of the node the training data held.
    pub support: usize,
}

impl Node {
    /// The node's name: its most frequent verb frame, if it has any.
    pub fn name(&self) -> Option<&VerbFrame> {
        self.labels.first().map(|l| &l.frame)
    }

    pub fn is_terminal(&self) -> bool {
        matches!(self.kind, NodeKind::Terminal)
    }
}

/// A learned task model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AndOrGraph {
    pub version: u32,
    pub nodes: Vec<Node>,
    pub root: NodeId,
    /// The symbolic states: cluster members, for mapping new observations.
    pub states: StateClusters,
}

impl AndOrGraph {
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id]
    }

    /// The terminal node for the change `a → b`, if the data held one.
    pub fn terminal(&self, a: StateId, b: StateId) -> Option<NodeId> {
        self.nodes
            .iter()
            .find(|n| n.is_terminal() && n.start == Some(a) && n.end == Some(b))
            .map(|n| n.id)
    }

    /// Non-terminal nodes (And and Or, the root included).
    pub fn non_terminals(&self) -> impl Iterator<Item = &Node> {
        self.nodes.iter().filter(|n| !n.is_terminal())
    }

    /// One line about the graph: its states and nodes, and how many
    /// non-terminals have a label (what the CLI, the learning job and the
    /// AoG bench print).
    pub fn describe(&self) -> String {
        let count = |f: fn(&NodeKind) -> bool| self.nodes.iter().filter(|n| f(&n.kind)).count();
        let terminals = count(|k| matches!(k, NodeKind::Terminal));
        let ands = count(|k| matches!(k, NodeKind::And { .. }));
        let ors = count(|k| matches!(k, NodeKind::Or { .. }));
        let non_terminals: Vec<_> = self.non_terminals().collect();
        let labelled = non_terminals.iter().filter(|n| n.name().is_some()).count();
        format!(
            "{} states, {terminals} terminals, {ands} And-nodes, {ors} Or-nodes; {labelled} of {} non-terminals labelled",
            self.states.len(),
            non_terminals.len()
        )
    }

    /// Exports the graph as a PCFG in NLTK's text format (`A -> B C [1.0]`).
    /// Terminal nodes rewrite to their change written as a quoted token
    /// `'a>b'`, so a sequence of observed changes is a sentence of the grammar.
    pub fn to_pcfg(&self) -> String {
        let mut out = String::new();
        let mut order: Vec<NodeId> = vec![self.root];
        order.extend(
            self.nodes
                .iter()
                .map(|n| n.id)
                .filter(|&id| id != self.root),
        );
        for id in order {
            let n = &self.nodes[id];
            let lhs = symbol(n);
            match &n.kind {
                NodeKind::Terminal => out.push_str(&format!(
                    "{lhs} -> '{}>{}' [1.0]\n",
                    n.start.unwrap_or_default(),
                    n.end.unwrap_or_default()
                )),
                NodeKind::And { children } => {
                    let rhs: Vec<String> =
                        children.iter().map(|&c| symbol(&self.nodes[c])).collect();
                    out.push_str(&format!("{lhs} -> {} [1.0]\n", rhs.join(" ")));
                }
                NodeKind::Or { branches } => {
                    let alts: Vec<String> = branches
                        .iter()
                        .map(|b| format!("{} [{:?}]", symbol(&self.nodes[b.child]), b.probability))
                        .collect();
                    out.push_str(&format!("{lhs} -> {}\n", alts.join(" | ")));
                }
            }
        }
        out
    }

    /// Exports the graph as Graphviz DOT: And-nodes as boxes, Or-nodes as
    /// diamonds with probabilities on their edges, terminals as ellipses.
    pub fn to_dot(&self) -> String {
        let mut out = String::from("digraph aog {\n  rankdir=TB;\n");
        for n in &self.nodes {
            let shape = match n.kind {
                NodeKind::Terminal => "ellipse",
                NodeKind::And { .. } => "box",
                NodeKind::Or { .. } => "diamond",
            };
            let states = match (n.start, n.end) {
                (Some(a), Some(b)) => format!("s{a} → s{b}"),
                _ => "task".to_string(),
            };
            let label = match n.name() {
                Some(f) => format!("{}\\n{states}\\n{}", symbol(n), escape(&f.to_string())),
                None => format!("{}\\n{states}", symbol(n)),
            };
            out.push_str(&format!(
                "  n{} [shape={shape}, label=\"{label}\"];\n",
                n.id
            ));
        }
        for n in &self.nodes {
            match &n.kind {
                NodeKind::Terminal => {}
                NodeKind::And { children } => {
                    for (i, c) in children.iter().enumerate() {
                        out.push_str(&format!("  n{} -> n{c} [label=\"{}\"];\n", n.id, i + 1));
                    }
                }
                NodeKind::Or { branches } => {
                    for b in branches {
                        out.push_str(&format!(
                            "  n{} -> n{} [label=\"{:.3}\"];\n",
                            n.id, b.child, b.probability
                        ));
                    }
                }
            }
        }
        out.push_str("}\n");
        out
    }
}

/// A node's grammar symbol: `T`, `A`, `O` for terminal, And, Or, plus its id.
/// The PCFG lists the root's rule first, so it is the start symbol.
pub fn symbol(n: &Node) -> String {
    match n.kind {
        NodeKind::Terminal => format!("T{}", n.id),
        NodeKind::And { .. } => format!("A{}", n.id),
        NodeKind::Or { .. } => format!("O{}", n.id),
    }
}

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\").replace('"', "\\\"")
}
