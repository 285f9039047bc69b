//! Evaluation as in §6: primitive actions by normalised minimum edit distance,
//! complex actions by precision / recall / F over (label, span), and the
//! paper's memory-based baselines for both levels.
//!
//! Labels are compared as verb frames ([`frames_match`]): an annotator writes
//! the full frame (`FOLD [PART: right sleeve] [POSITION: middle]`) while a
//! teacher, and so a node's label, often says less ("fold the right sleeve").
//! A predicted frame matches when it has the same verb, names at least one
//! role, and every role it names has the annotated value.

use crate::VerbFrame;
use crate::aog::induce::TrainingSequence;
use crate::aog::model::{AndOrGraph, NodeKind, StateId};
use crate::parse::{ParseResult, ParseTree};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap, HashSet};

/// A labelled span of state indices.
pub type Labelled = (VerbFrame, (usize, usize));

/// Whether a predicted frame says the annotated one (see the module doc).
pub fn frames_match(truth: &VerbFrame, predicted: &VerbFrame) -> bool {
    truth.verb == predicted.verb
        && !predicted.args.is_empty()
        && predicted
            .args
            .iter()
            .all(|a| truth.arg(&a.role) == Some(a.value.as_str()))
}

/// Levenshtein distance under an equality: insertions, deletions and
/// substitutions of unequal items cost 1.
pub fn edit_distance_by<T, U>(a: &[T], b: &[U], equal: impl Fn(&T, &U) -> bool) -> usize {
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, x) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, y) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(!equal(x, y)))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

pub fn edit_distance<T: PartialEq>(a: &[T], b: &[T]) -> usize {
    edit_distance_by(a, b, |x, y| x == y)
}

/// The edit distance (frames compared by [`frames_match`]) divided by the
/// ground truth's length (0 when both are empty).
pub fn normalised_med(truth: &[VerbFrame], predicted: &[VerbFrame]) -> f64 {
    if truth.is_empty() {
        return if predicted.is_empty() { 0.0 } else { 1.0 };
    }
    edit_distance_by(truth, predicted, frames_match) as f64 / truth.len() as f64
}

/// Counts for precision, recall and F.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Prf {
    pub true_positives: usize,
    pub false_positives: usize,
    pub false_negatives: usize,
}

impl Prf {
    /// Adds one demonstration: a hit needs a matching frame over the same
    /// span; each annotation is hit at most once.
    pub fn add(&mut self, truth: &[Labelled], predicted: &[Labelled]) {
        let mut used = vec![false; truth.len()];
        let mut hits = 0;
        for (frame, span) in predicted {
            if let Some(t) = (0..truth.len())
                .find(|&t| !used[t] && truth[t].1 == *span && frames_match(&truth[t].0, frame))
            {
                used[t] = true;
                hits += 1;
            }
        }
        self.true_positives += hits;
        self.false_positives += predicted.len() - hits;
        self.false_negatives += truth.len() - hits;
    }

    pub fn precision(&self) -> f64 {
        ratio(
            self.true_positives,
            self.true_positives + self.false_positives,
        )
    }

    pub fn recall(&self) -> f64 {
        ratio(
            self.true_positives,
            self.true_positives + self.false_negatives,
        )
    }

    pub fn f(&self) -> f64 {
        let (p, r) = (self.precision(), self.recall());
        if p + r == 0.0 {
            0.0
        } else {
            2.0 * p * r / (p + r)
        }
    }
}

fn ratio(a: usize, b: usize) -> f64 {
    if b == 0 { 0.0 } else { a as f64 / b as f64 }
}

fn walk<'a>(t: &'a ParseTree, out: &mut Vec<&'a ParseTree>) {
    out.push(t);
    for c in &t.children {
        walk(c, out);
    }
}

/// The labels of the terminal nodes along a parse, in order (§6.1). Changes the
/// parse could not explain, and terminals without a label, say nothing.
pub fn primitive_labels(g: &AndOrGraph, parse: &ParseResult) -> Vec<VerbFrame> {
    let mut nodes = Vec::new();
    for t in &parse.trees {
        walk(t, &mut nodes);
    }
    nodes
        .into_iter()
        .filter(|t| t.children.is_empty())
        .filter_map(|t| t.node.and_then(|n| g.node(n).name().cloned()))
        .collect()
}

/// (name, span) of every labelled non-terminal in a parse that covers more
/// than one change (§3: a complex action is "a sequence of multiple state
/// changes"; an Or-node that chose a single terminal is a primitive action,
/// and the baseline likewise only looks at segments of more than two states).
/// An Or-node and the branch it chose, named alike over the same span, count once.
pub fn complex_labels(g: &AndOrGraph, parse: &ParseResult) -> Vec<Labelled> {
    let mut nodes = Vec::new();
    for t in &parse.trees {
        walk(t, &mut nodes);
    }
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    for t in nodes {
        let Some(id) = t.node else { continue };
        let n = g.node(id);
        if matches!(n.kind, NodeKind::Terminal) || t.span.1 < t.span.0 + 2 {
            continue;
        }
        if let Some(frame) = n.name()
            && seen.insert((frame.to_string(), t.span))
        {
            out.push((frame.clone(), t.span));
        }
    }
    out
}

/// The memory-based baselines of §6.1 and §6.2: map each observation to its
/// nearest cluster, then look the changes (primitive) or segments of more than
/// two states (complex) up in the training data.
#[derive(Debug, Clone, Default)]
pub struct MemoryBaseline {
    changes: HashMap<(StateId, StateId), VerbFrame>,
    segments: HashMap<Vec<StateId>, VerbFrame>,
}

fn most_frequent(counts: BTreeMap<String, (VerbFrame, usize)>) -> Option<VerbFrame> {
    counts
        .into_values()
        .max_by(|a, b| {
            a.1.cmp(&b.1)
                .then_with(|| b.0.to_string().cmp(&a.0.to_string()))
        })
        .map(|(f, _)| f)
}

impl MemoryBaseline {
    pub fn fit(sequences: &[TrainingSequence]) -> MemoryBaseline {
        let mut changes: HashMap<(StateId, StateId), BTreeMap<String, (VerbFrame, usize)>> =
            HashMap::new();
        let mut segments: HashMap<Vec<StateId>, BTreeMap<String, (VerbFrame, usize)>> =
            HashMap::new();
        for seq in sequences {
            for u in &seq.utterances {
                let (i, j) = u.span;
                if j >= seq.states.len() || i >= j {
                    continue;
                }
                let slot = if j == i + 1 {
                    changes.entry((seq.states[i], seq.states[j])).or_default()
                } else {
                    segments.entry(seq.states[i..=j].to_vec()).or_default()
                };
                slot.entry(u.frame.to_string())
                    .or_insert_with(|| (u.frame.clone(), 0))
                    .1 += 1;
            }
        }
        MemoryBaseline {
            changes: changes
                .into_iter()
                .filter_map(|(k, v)| Some((k, most_frequent(v)?)))
                .collect(),
            segments: segments
                .into_iter()
                .filter_map(|(k, v)| Some((k, most_frequent(v)?)))
                .collect(),
        }
    }

    /// The label of each identical change seen in training.
    pub fn primitive(&self, symbols: &[StateId]) -> Vec<VerbFrame> {
        symbols
            .windows(2)
            .filter_map(|w| self.changes.get(&(w[0], w[1])).cloned())
            .collect()
    }

    /// Every segment of more than two states seen, labelled, in training.
    pub fn complex(&self, symbols: &[StateId]) -> Vec<Labelled> {
        let mut out = Vec::new();
        for i in 0..symbols.len() {
            for j in i + 2..symbols.len() {
                if let Some(f) = self.segments.get(&symbols[i..=j]) {
                    out.push((f.clone(), (i, j)));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aog::induce::AlignedFrame;

    fn f(s: &str) -> VerbFrame {
        VerbFrame::parse(s).unwrap()
    }

    #[test]
    fn edit_distance_and_its_normalisation() {
        assert_eq!(edit_distance(&[1, 2, 3], &[1, 3]), 1);
        assert_eq!(edit_distance(&[1, 2, 3], &[4, 5, 6, 7]), 4);
        assert_eq!(edit_distance::<u8>(&[], &[]), 0);
        let truth = [f("FOLD [PART: a] [POSITION: middle]"), f("FOLD [PART: b]")];
        assert_eq!(normalised_med(&truth, &[f("FOLD [PART: a]")]), 0.5);
        assert_eq!(normalised_med(&truth, &truth), 0.0);
        // Saying less matches; saying something else, or nothing, does not.
        assert!(frames_match(&truth[0], &f("FOLD [POSITION: middle]")));
        assert!(!frames_match(&truth[0], &f("FOLD [PART: b]")));
        assert!(!frames_match(&truth[0], &f("FOLD")));
        assert!(!frames_match(
            &truth[1],
            &f("FOLD [PART: b] [MANNER: twice]")
        ));
    }

    #[test]
    fn prf_counts_exact_label_and_span_hits() {
        let mut prf = Prf::default();
        let truth = vec![
            (f("FOLD [PART: sleeves]"), (0, 2)),
            (f("FOLD [MANNER: half]"), (2, 4)),
        ];
        let predicted = vec![
            (f("FOLD [PART: sleeves]"), (0, 2)),
            (f("FOLD [MANNER: half]"), (2, 3)),
        ];
        prf.add(&truth, &predicted);
        assert_eq!(
            (prf.true_positives, prf.false_positives, prf.false_negatives),
            (1, 1, 1)
        );
        assert_eq!((prf.precision(), prf.recall(), prf.f()), (0.5, 0.5, 0.5));
        assert_eq!(Prf::default().f(), 0.0);
    }

    #[test]
    fn complex_labels_come_from_non_terminals_over_several_changes() {
        use crate::aog::cluster::StateClusters;
        use crate::aog::model::{Branch, LabelCount, MODEL_VERSION, Node};
        use crate::aog::similarity::Similarity;
        let named = |text: &str| {
            vec![LabelCount {
                frame: f(text),
                count: 1,
            }]
        };
        let node = |id, kind, start, end, labels| Node {
            id,
            kind,
            start: Some(start),
            end: Some(end),
            labels,
            support: 1,
        };
        let g = AndOrGraph {
            version: MODEL_VERSION,
            nodes: vec![
                node(0, NodeKind::Terminal, 0, 1, named("FOLD [PART: right]")),
                node(1, NodeKind::Terminal, 1, 2, vec![]),
                // An Or-node that chose a single change: a primitive action.
                node(
                    2,
                    NodeKind::Or {
                        branches: vec![Branch {
                            child: 0,
                            probability: 1.0,
                            count: 1,
                        }],
                    },
                    0,
                    1,
                    named("FOLD [PART: right]"),
                ),
                node(
                    3,
                    NodeKind::And {
                        children: vec![2, 1],
                    },
                    0,
                    2,
                    named("FOLD [PART: sleeves]"),
                ),
            ],
            root: 3,
            states: StateClusters {
                similarity: Similarity::Distance {
                    mean: vec![],
                    std: vec![],
                    bandwidth: 1.0,
                },
                members: vec![vec![]; 3],
            },
        };
        let leaf = |n, span: (usize, usize)| ParseTree {
            node: Some(n),
            span,
            start_state: span.0,
            end_state: span.1,
            log_score: 0.0,
            confidence: 1.0,
            children: vec![],
        };
        let mut or = leaf(2, (0, 1));
        or.children.push(leaf(0, (0, 1)));
        let mut and = leaf(3, (0, 2));
        and.children = vec![or, leaf(1, (1, 2))];
        let parse = ParseResult {
            trees: vec![and],
            partial: false,
            states: vec![0, 1, 2],
            log_score: 0.0,
        };
        assert_eq!(
            complex_labels(&g, &parse),
            vec![(f("FOLD [PART: sleeves]"), (0, 2))]
        );
        assert_eq!(primitive_labels(&g, &parse), vec![f("FOLD [PART: right]")]);
    }

    #[test]
    fn the_baseline_remembers_changes_and_segments() {
        let seq = TrainingSequence {
            states: vec![0, 1, 2, 3],
            utterances: vec![
                AlignedFrame {
                    frame: f("FOLD [PART: right]"),
                    span: (0, 1),
                },
                AlignedFrame {
                    frame: f("FOLD [PART: sleeves]"),
                    span: (0, 2),
                },
            ],
        };
        let b = MemoryBaseline::fit(&[seq]);
        assert_eq!(b.primitive(&[5, 0, 1, 2]), vec![f("FOLD [PART: right]")]);
        assert_eq!(
            b.complex(&[5, 0, 1, 2]),
            vec![(f("FOLD [PART: sleeves]"), (1, 3))]
        );
    }
}
