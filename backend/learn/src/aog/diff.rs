//! The differences between two learned graphs (the inspector's side-by-side
//! view): nodes added, removed, relabelled, and Or-branch probabilities
//! changed.
//!
//! Nodes are matched by structure, not id: a terminal by its change
//! (s_l → s_r), an Or-node by its start and end states (and whether it is
//! the root), an And-node by its children's matches in order. State ids are
//! compared as they are, which holds for graphs learned over the same
//! clustering (tight vs loose, before vs after corrections); graphs over
//! different clusterings mostly differ everywhere.

use crate::aog::{AndOrGraph, NodeId, NodeKind};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Relabelled {
    pub node: NodeId,
    pub other_node: NodeId,
    /// The other graph's label.
    #[cfg_attr(feature = "openapi", schema(required))]
    pub before: Option<String>,
    #[cfg_attr(feature = "openapi", schema(required))]
    pub after: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ProbabilityChange {
    /// The Or-node, in this graph and in the other.
    pub node: NodeId,
    pub other_node: NodeId,
    /// The branch's child in this graph (None: the branch is only in the other).
    #[cfg_attr(feature = "openapi", schema(required))]
    pub child: Option<NodeId>,
    #[cfg_attr(feature = "openapi", schema(required))]
    pub other_child: Option<NodeId>,
    #[cfg_attr(feature = "openapi", schema(required))]
    pub before: Option<f64>,
    #[cfg_attr(feature = "openapi", schema(required))]
    pub after: Option<f64>,
}

/// How `this` differs from `other` ("before" is the other's value).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GraphDiff {
    /// Nodes of `this` with no match in `other`.
    pub added: Vec<NodeId>,
    /// Nodes of `other` with no match in `this`.
    pub removed: Vec<NodeId>,
    pub relabelled: Vec<Relabelled>,
    pub probability_changed: Vec<ProbabilityChange>,
    /// (node of this, node of other).
    pub matched: Vec<(NodeId, NodeId)>,
}

/// Probabilities closer than this count as unchanged.
const EPSILON: f64 = 1e-3;

fn signatures(g: &AndOrGraph) -> Vec<String> {
    fn sig(g: &AndOrGraph, id: NodeId, memo: &mut HashMap<NodeId, String>, depth: usize) -> String {
        if let Some(s) = memo.get(&id) {
            return s.clone();
        }
        let n = g.node(id);
        let states = format!("{:?}>{:?}", n.start, n.end);
        let s = match &n.kind {
            NodeKind::Terminal => format!("T{states}"),
            NodeKind::Or { .. } => format!("O{states}{}", if id == g.root { "root" } else { "" }),
            // Graphs are acyclic through And-nodes' children except via Or-nodes,
            // whose signatures do not recurse, so this terminates; the depth
            // guard is for malformed input.
            NodeKind::And { children } if depth < 64 => {
                let inner: Vec<String> = children
                    .iter()
                    .map(|&c| sig(g, c, memo, depth + 1))
                    .collect();
                format!("A({})", inner.join(","))
            }
            NodeKind::And { .. } => format!("A#{id}"),
        };
        memo.insert(id, s.clone());
        s
    }
    let mut memo = HashMap::new();
    (0..g.nodes.len())
        .map(|id| sig(g, id, &mut memo, 0))
        .collect()
}

/// Compares two graphs.
pub fn diff(this: &AndOrGraph, other: &AndOrGraph) -> GraphDiff {
    let mine = signatures(this);
    let theirs = signatures(other);
    let index: HashMap<&str, NodeId> = theirs
        .iter()
        .enumerate()
        .map(|(i, s)| (s.as_str(), i))
        .collect();
    let mut out = GraphDiff::default();
    let mut counterpart: HashMap<NodeId, NodeId> = HashMap::new();
    for (id, s) in mine.iter().enumerate() {
        match index.get(s.as_str()) {
            Some(&o) => {
                out.matched.push((id, o));
                counterpart.insert(id, o);
            }
            None => out.added.push(id),
        }
    }
    let matched_other: std::collections::HashSet<NodeId> = counterpart.values().copied().collect();
    out.removed = (0..other.nodes.len())
        .filter(|o| !matched_other.contains(o))
        .collect();
    for &(id, o) in &out.matched {
        let (a, b) = (this.node(id), other.node(o));
        let (after, before) = (
            a.name().map(ToString::to_string),
            b.name().map(ToString::to_string),
        );
        if after != before {
            out.relabelled.push(Relabelled {
                node: id,
                other_node: o,
                before,
                after,
            });
        }
        let (NodeKind::Or { branches: mine }, NodeKind::Or { branches: theirs }) =
            (&a.kind, &b.kind)
        else {
            continue;
        };
        for br in mine {
            let twin = counterpart
                .get(&br.child)
                .and_then(|oc| theirs.iter().find(|t| t.child == *oc));
            let before = twin.map(|t| t.probability);
            if before.is_none_or(|p| (p - br.probability).abs() > EPSILON) {
                out.probability_changed.push(ProbabilityChange {
                    node: id,
                    other_node: o,
                    child: Some(br.child),
                    other_child: twin.map(|t| t.child),
                    before,
                    after: Some(br.probability),
                });
            }
        }
        for t in theirs {
            let kept = mine
                .iter()
                .any(|br| counterpart.get(&br.child) == Some(&t.child));
            if !kept {
                out.probability_changed.push(ProbabilityChange {
                    node: id,
                    other_node: o,
                    child: None,
                    other_child: Some(t.child),
                    before: Some(t.probability),
                    after: None,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::VerbFrame;
    use crate::aog::{AlignedFrame, AogConfig, Demonstration, InductionConfig, Similarity, fit};

    fn graph() -> AndOrGraph {
        let frame = VerbFrame::parse("FOLD [PART: right sleeve]").unwrap();
        let demos: Vec<Demonstration> = (0..4)
            .map(|r| Demonstration {
                states: vec![vec![0.0], vec![10.0 + 10.0 * (r % 2) as f32], vec![30.0]],
                utterances: vec![AlignedFrame {
                    frame: frame.clone(),
                    span: (0, 1),
                }],
            })
            .collect();
        let states: Vec<&[f32]> = demos
            .iter()
            .flat_map(|d| d.states.iter().map(Vec::as_slice))
            .collect();
        let config = AogConfig {
            cluster_threshold: 0.5,
            induction: InductionConfig {
                min_support: 1,
                ..InductionConfig::default()
            },
        };
        fit(&demos, &Similarity::fit_distance(&states, 1.0), &config)
    }

    #[test]
    fn a_graph_equals_itself_and_edits_show() {
        let g = graph();
        let same = diff(&g, &g);
        assert!(same.added.is_empty() && same.removed.is_empty());
        assert!(same.relabelled.is_empty() && same.probability_changed.is_empty());
        assert_eq!(same.matched.len(), g.nodes.len());

        let mut h = g.clone();
        let t = h.nodes.iter().position(|n| n.name().is_some()).unwrap();
        h.nodes[t].labels.clear();
        let root = h.root;
        if let NodeKind::Or { branches } = &mut h.nodes[root].kind {
            branches[0].probability = 0.9;
        }
        let d = diff(&h, &g);
        assert_eq!(d.relabelled.len(), 1);
        assert_eq!(d.relabelled[0].node, t);
        assert_eq!(d.relabelled[0].after, None);
        assert!(
            d.probability_changed
                .iter()
                .any(|p| p.node == root && p.after == Some(0.9))
        );
    }
}
