//! Grammar induction, §5.2.2: from symbolic state sequences and aligned verb
//! frames to And-nodes, Or-nodes and Θ. This follows the precise reading in
//! `shared/design/aog.md`:
//!
//! - Every training sequence is kept as a row of contiguous **instances**
//!   (an occurrence of a node over a span of state indices), initially the
//!   terminal changes `(s_i, s_{i+1})` over `[i, i+1]`.
//! - **Step (1)**: a candidate is an ordered pair of node types (X, Y) that occur
//!   as adjacent instances. With n(X, Y) adjacent pairs, n(X) instances of X that
//!   have a right neighbour and n'(Y) instances of Y that have a left one:
//!   P_R = n(X,Y)/n(X), P_L = n(X,Y)/n'(Y), P_state = (P_R + P_L)/2, P_label =
//!   (pairs whose joint span equals an utterance's span)/n(X,Y), and
//!   h = (1−λ)·P_state + λ·P_label. Candidates need n(X, Y) ≥ `min_support`.
//!   Ties go to the larger count, then to the smaller (X, Y).
//! - **Rewriting**: each row is scanned left to right and every non-overlapping
//!   adjacent (X, Y) becomes one instance of the new And-node over the joint
//!   span (an And-node with the same children is reused, not duplicated).
//! - **Step (2)**: when the new And-node's endpoints (s_l, s_r) are shared by
//!   another node, both become branches of the Or-node (s_l → s_r) and their
//!   top-level instances become its instances, remembering the branch. Θ is the
//!   ML estimate: a branch's share of the instances so relabelled. (Instances a
//!   node had inside earlier And-nodes stay there, and are not counted; a node
//!   with no top-level instance left does not become a branch, as it would have
//!   probability 0.)
//! - **Stop** when the best h falls below `threshold` or no candidate reaches
//!   `min_support`. Beam search keeps the `beam_width` partial grammars with the
//!   largest summed h; width 1 is greedy.
//! - The **root** is an Or-node over the distinct rows that remain, each an
//!   And-node of its instances (or the single node itself), by frequency.
//! - **Labels**: every instance (at any depth) whose span equals an utterance's
//!   span counts that utterance's frame on its node; an Or-node instance also
//!   counts it on its branch (the wrapped instance). The most frequent frame
//!   names a node.

use crate::aog::model::{Branch, LabelCount, Node, NodeId, NodeKind, StateId};
use crate::{Interrupt, VerbFrame};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};

/// A verb frame and the span of states it describes (Δ): the change from
/// state `span.0` to state `span.1`, `span.0 < span.1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AlignedFrame {
    pub frame: VerbFrame,
    pub span: (usize, usize),
}

/// One training demonstration after clustering.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingSequence {
    pub states: Vec<StateId>,
    pub utterances: Vec<AlignedFrame>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InductionConfig {
    /// λ of h(A): 0.5 is "tight" language integration, 0 is "loose".
    pub lambda: f64,
    /// A candidate must occur at least this often.
    pub min_support: usize,
    /// θ: stop when the best h falls below it.
    pub threshold: f64,
    /// Partial grammars kept by the beam search (1 = greedy).
    pub beam_width: usize,
    /// A cap on And-nodes added, so a pathological input cannot run forever.
    pub max_and_nodes: usize,
    /// Checked before every step; when it says stop, the best grammar so far is finished.
    #[serde(skip)]
    pub interrupt: Interrupt,
}

impl Default for InductionConfig {
    fn default() -> Self {
        InductionConfig {
            lambda: 0.5,
            min_support: 2,
            threshold: 0.25,
            beam_width: 1,
            max_and_nodes: 10_000,
            interrupt: Interrupt::never(),
        }
    }
}

impl InductionConfig {
    pub fn tight() -> Self {
        Self::default()
    }

    pub fn loose() -> Self {
        InductionConfig {
            lambda: 0.0,
            ..Self::default()
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Instance {
    node: NodeId,
    span: (usize, usize),
    children: Vec<Instance>,
}

#[derive(Debug, Clone, PartialEq)]
struct WorkNode {
    kind: NodeKind,
    start: Option<StateId>,
    end: Option<StateId>,
}

/// A partial grammar: the nodes so far and the rewritten rows.
#[derive(Debug, Clone)]
struct Grammar {
    nodes: Vec<WorkNode>,
    rows: Vec<Vec<Instance>>,
    /// The Or-node of each pair of endpoints, once there is one.
    or_by_endpoints: HashMap<(StateId, StateId), NodeId>,
    and_nodes: usize,
    score: f64,
}

/// One scored And-node candidate (exposed for inspection and tests).
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub left: NodeId,
    pub right: NodeId,
    pub count: usize,
    pub p_state: f64,
    pub p_label: f64,
    pub h: f64,
}

impl Grammar {
    fn new(sequences: &[TrainingSequence]) -> Grammar {
        let mut nodes = Vec::new();
        let mut terminal_of: HashMap<(StateId, StateId), NodeId> = HashMap::new();
        let rows = sequences
            .iter()
            .map(|seq| {
                seq.states
                    .windows(2)
                    .enumerate()
                    .map(|(i, w)| {
                        let node = *terminal_of.entry((w[0], w[1])).or_insert_with(|| {
                            nodes.push(WorkNode {
                                kind: NodeKind::Terminal,
                                start: Some(w[0]),
                                end: Some(w[1]),
                            });
                            nodes.len() - 1
                        });
                        Instance {
                            node,
                            span: (i, i + 1),
                            children: Vec::new(),
                        }
                    })
                    .collect()
            })
            .collect();
        Grammar {
            nodes,
            rows,
            or_by_endpoints: HashMap::new(),
            and_nodes: 0,
            score: 0.0,
        }
    }

    /// Step (1): every candidate with its h, best first.
    fn candidates(&self, sequences: &[TrainingSequence], lambda: f64) -> Vec<Candidate> {
        let mut pairs: BTreeMap<(NodeId, NodeId), (usize, usize)> = BTreeMap::new();
        let mut with_right: HashMap<NodeId, usize> = HashMap::new();
        let mut with_left: HashMap<NodeId, usize> = HashMap::new();
        for (row, seq) in self.rows.iter().zip(sequences) {
            for w in row.windows(2) {
                let (x, y) = (&w[0], &w[1]);
                *with_right.entry(x.node).or_default() += 1;
                *with_left.entry(y.node).or_default() += 1;
                let joint = (x.span.0, y.span.1);
                let labelled = seq.utterances.iter().any(|u| u.span == joint);
                let e = pairs.entry((x.node, y.node)).or_default();
                e.0 += 1;
                e.1 += labelled as usize;
            }
        }
        let mut out: Vec<Candidate> = pairs
            .into_iter()
            .map(|((left, right), (count, labelled))| {
                let p_r = count as f64 / with_right[&left] as f64;
                let p_l = count as f64 / with_left[&right] as f64;
                let p_state = (p_r + p_l) / 2.0;
                let p_label = labelled as f64 / count as f64;
                Candidate {
                    left,
                    right,
                    count,
                    p_state,
                    p_label,
                    h: (1.0 - lambda) * p_state + lambda * p_label,
                }
            })
            .collect();
        out.sort_by(|a, b| {
            b.h.total_cmp(&a.h)
                .then(b.count.cmp(&a.count))
                .then((a.left, a.right).cmp(&(b.left, b.right)))
        });
        out
    }

    /// Adds (or reuses) the And-node of `c`, rewrites the rows, then Step (2).
    fn apply(&mut self, c: &Candidate) {
        let children = vec![c.left, c.right];
        let and = match self
            .nodes
            .iter()
            .position(|n| matches!(&n.kind, NodeKind::And { children: ch } if *ch == children))
        {
            Some(existing) => existing,
            None => {
                self.nodes.push(WorkNode {
                    kind: NodeKind::And { children },
                    start: self.nodes[c.left].start,
                    end: self.nodes[c.right].end,
                });
                self.and_nodes += 1;
                self.nodes.len() - 1
            }
        };
        for row in &mut self.rows {
            let mut out = Vec::with_capacity(row.len());
            let mut it = std::mem::take(row).into_iter().peekable();
            while let Some(x) = it.next() {
                if x.node == c.left && it.peek().is_some_and(|y| y.node == c.right) {
                    let y = it.next().expect("peeked");
                    out.push(Instance {
                        node: and,
                        span: (x.span.0, y.span.1),
                        children: vec![x, y],
                    });
                } else {
                    out.push(x);
                }
            }
            *row = out;
        }
        self.merge_alternatives(and);
    }

    /// Step (2): makes `and` a branch of the Or-node of its endpoints.
    fn merge_alternatives(&mut self, and: NodeId) {
        let (Some(l), Some(r)) = (self.nodes[and].start, self.nodes[and].end) else {
            return;
        };
        let or = match self.or_by_endpoints.get(&(l, r)) {
            Some(&or) => or,
            None => {
                // The other way from s_l to s_r: the node with those endpoints that
                // has the most top-level instances (a node whose instances all sit
                // inside other nodes would be a branch of probability 0).
                let mut top_level: HashMap<NodeId, usize> = HashMap::new();
                for inst in self.rows.iter().flatten() {
                    *top_level.entry(inst.node).or_default() += 1;
                }
                let Some(other) = (0..self.nodes.len())
                    .filter(|&n| {
                        n != and && self.nodes[n].start == Some(l) && self.nodes[n].end == Some(r)
                    })
                    .filter(|n| top_level.get(n).is_some_and(|&c| c > 0))
                    .max_by(|a, b| top_level[a].cmp(&top_level[b]).then(b.cmp(a)))
                else {
                    return;
                };
                self.nodes.push(WorkNode {
                    kind: NodeKind::Or {
                        branches: Vec::new(),
                    },
                    start: Some(l),
                    end: Some(r),
                });
                let or = self.nodes.len() - 1;
                self.or_by_endpoints.insert((l, r), or);
                self.add_branch(or, other);
                or
            }
        };
        self.add_branch(or, and);
    }

    /// Adds `child` as a branch (if new) and moves its top-level instances under `or`.
    fn add_branch(&mut self, or: NodeId, child: NodeId) {
        let mut moved = 0;
        for row in &mut self.rows {
            for inst in row.iter_mut().filter(|i| i.node == child) {
                let inner = std::mem::replace(
                    inst,
                    Instance {
                        node: or,
                        span: inst.span,
                        children: Vec::new(),
                    },
                );
                inst.children.push(inner);
                moved += 1;
            }
        }
        if let NodeKind::Or { branches } = &mut self.nodes[or].kind {
            match branches.iter_mut().find(|b| b.child == child) {
                Some(b) => b.count += moved,
                None => branches.push(Branch {
                    child,
                    probability: 0.0,
                    count: moved,
                }),
            }
        }
    }
}

/// Scores the first round of candidates (for inspection and tests).
pub fn initial_candidates(sequences: &[TrainingSequence], lambda: f64) -> Vec<Candidate> {
    Grammar::new(sequences).candidates(sequences, lambda)
}

/// Learns N, R and Θ from the sequences; returns the nodes and the root's id.
pub fn induce(sequences: &[TrainingSequence], config: &InductionConfig) -> (Vec<Node>, NodeId) {
    let width = config.beam_width.max(1);
    let mut beam = vec![Grammar::new(sequences)];
    let mut finished: Vec<Grammar> = Vec::new();
    while !beam.is_empty() {
        if config.interrupt.stop() {
            finished.append(&mut beam);
            break;
        }
        let mut next: Vec<Grammar> = Vec::new();
        for g in beam {
            let usable: Vec<Candidate> = g
                .candidates(sequences, config.lambda)
                .into_iter()
                .filter(|c| c.count >= config.min_support && c.h >= config.threshold)
                .take(width)
                .collect();
            if usable.is_empty() || g.and_nodes >= config.max_and_nodes {
                finished.push(g);
                continue;
            }
            for c in &usable {
                let mut child = g.clone();
                child.apply(c);
                child.score += c.h;
                next.push(child);
            }
        }
        // Stable sort: among equal scores the earlier (better-ranked) expansion wins.
        next.sort_by(|a, b| b.score.total_cmp(&a.score));
        next.truncate(width);
        beam = next;
    }
    let best = finished
        .into_iter()
        .reduce(|a, b| if b.score > a.score { b } else { a })
        .expect("the beam starts with one grammar");
    finish(best, sequences)
}

/// Adds the root, counts labels and support, and turns counts into Θ.
fn finish(mut g: Grammar, sequences: &[TrainingSequence]) -> (Vec<Node>, NodeId) {
    let mut root_branches: Vec<(NodeId, usize)> = Vec::new();
    let mut tops: Vec<Option<NodeId>> = Vec::with_capacity(g.rows.len());
    for row in &g.rows {
        let top = match row.as_slice() {
            [] => None,
            [one] => Some(one.node),
            many => {
                let children: Vec<NodeId> = many.iter().map(|i| i.node).collect();
                let existing = g.nodes.iter().position(
                    |n| matches!(&n.kind, NodeKind::And { children: ch } if *ch == children),
                );
                Some(existing.unwrap_or_else(|| {
                    g.nodes.push(WorkNode {
                        kind: NodeKind::And { children },
                        start: g.nodes[many[0].node].start,
                        end: g.nodes[many[many.len() - 1].node].end,
                    });
                    g.nodes.len() - 1
                }))
            }
        };
        if let Some(t) = top {
            match root_branches.iter_mut().find(|(n, _)| *n == t) {
                Some(b) => b.1 += 1,
                None => root_branches.push((t, 1)),
            }
        }
        tops.push(top);
    }
    let root = g.nodes.len();
    let same = |f: fn(&WorkNode) -> Option<StateId>| {
        let mut it = root_branches.iter().map(|(n, _)| f(&g.nodes[*n]));
        let first = it.next().flatten();
        if it.all(|s| s == first) { first } else { None }
    };
    let (start, end) = (same(|n| n.start), same(|n| n.end));
    g.nodes.push(WorkNode {
        kind: NodeKind::Or {
            branches: root_branches
                .iter()
                .map(|&(child, count)| Branch {
                    child,
                    probability: 0.0,
                    count,
                })
                .collect(),
        },
        start,
        end,
    });

    // Labels and support, over every instance tree, with the root's on top.
    let mut labels: Vec<BTreeMap<String, (VerbFrame, usize)>> =
        vec![BTreeMap::new(); g.nodes.len()];
    let mut support = vec![0usize; g.nodes.len()];
    for ((row, seq), top) in g.rows.iter().zip(sequences).zip(&tops) {
        let Some(top) = top else { continue };
        let span = (row[0].span.0, row[row.len() - 1].span.1);
        let mut children = row.clone();
        if row.len() > 1 {
            children = vec![Instance {
                node: *top,
                span,
                children,
            }];
        }
        let tree = Instance {
            node: root,
            span,
            children,
        };
        count_labels(&tree, seq, &mut labels, &mut support);
    }
    let nodes = g
        .nodes
        .into_iter()
        .enumerate()
        .map(|(id, n)| {
            let mut kind = n.kind;
            if let NodeKind::Or { branches } = &mut kind {
                // Branches are only added together with their instances, so the
                // total is positive for every learned node.
                let total = branches.iter().map(|b| b.count).sum::<usize>().max(1);
                for b in branches.iter_mut() {
                    b.probability = b.count as f64 / total as f64;
                }
            }
            let mut counts: Vec<LabelCount> = std::mem::take(&mut labels[id])
                .into_values()
                .map(|(frame, count)| LabelCount { frame, count })
                .collect();
            counts.sort_by(|a, b| {
                b.count
                    .cmp(&a.count)
                    .then_with(|| a.frame.to_string().cmp(&b.frame.to_string()))
            });
            Node {
                id,
                kind,
                start: n.start,
                end: n.end,
                labels: counts,
                support: support[id],
            }
        })
        .collect();
    (nodes, root)
}

fn count_labels(
    inst: &Instance,
    seq: &TrainingSequence,
    labels: &mut [BTreeMap<String, (VerbFrame, usize)>],
    support: &mut [usize],
) {
    support[inst.node] += 1;
    for u in seq.utterances.iter().filter(|u| u.span == inst.span) {
        labels[inst.node]
            .entry(u.frame.to_string())
            .or_insert_with(|| (u.frame.clone(), 0))
            .1 += 1;
    }
    for c in &inst.children {
        count_labels(c, seq, labels, support);
    }
}
