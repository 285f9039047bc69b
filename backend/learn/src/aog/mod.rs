//! And-Or graph learning from demonstrations and language, after Liu et al.
//! (2016), "Jointly Learning Grounded Task Structures from Language
//! Instruction and Visual Demonstration" (`shared/papers/aog-joint-language-vision-liu2016.md`).
//!
//! 1. [`similarity`]: how alike two state vectors are (§5.2.1).
//! 2. [`cluster`]: greedy clustering into symbolic states (§5.2.1).
//! 3. [`induce`](mod@induce): And-nodes by h(A), Or-nodes and Θ (§5.2.2).
//! 4. [`model`]: the learned graph, serialisable, exportable as PCFG and DOT.
//! 5. [`evaluate`]: normalised MED, P/R/F and the memory-based baselines (§6).
//!
//! [`fit`] runs 2–3 on a set of demonstrations. Parsing new demonstrations
//! with a learned graph is `crate::parse::lattice`.

pub mod cluster;
pub mod diff;
pub mod evaluate;
pub mod induce;
pub mod model;
pub mod similarity;

pub use cluster::{Clustering, StateClusters, greedy_cluster};
pub use induce::{AlignedFrame, InductionConfig, TrainingSequence, induce};
pub use model::{AndOrGraph, Branch, LabelCount, MODEL_VERSION, Node, NodeId, NodeKind, StateId};
pub use similarity::{Similarity, SimilarityConfig, SimilarityKind};

use serde::{Deserialize, Serialize};

/// A demonstration as the learner reads it: its key state vectors in order and
/// the verb frames aligned to spans of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstration {
    pub states: Vec<Vec<f32>>,
    pub utterances: Vec<AlignedFrame>,
}

/// Everything [`fit`] needs besides the data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AogConfig {
    /// A state joins its most similar earlier state's cluster above this similarity.
    pub cluster_threshold: f64,
    pub induction: InductionConfig,
}

impl Default for AogConfig {
    fn default() -> Self {
        AogConfig {
            cluster_threshold: 0.0,
            induction: InductionConfig::default(),
        }
    }
}

/// Clusters the demonstrations' states (all of them, demonstration by
/// demonstration, in order) with `similarity`: the training sequences of
/// symbolic states, and the clusters they refer to.
pub fn cluster_demonstrations(
    demonstrations: &[Demonstration],
    similarity: &Similarity,
    threshold: f64,
) -> (Vec<TrainingSequence>, StateClusters) {
    let all: Vec<&[f32]> = demonstrations
        .iter()
        .flat_map(|d| d.states.iter().map(Vec::as_slice))
        .collect();
    let clustering = greedy_cluster(&all, similarity, threshold);
    let mut offset = 0;
    let sequences = demonstrations
        .iter()
        .map(|d| {
            let states = clustering.assignment[offset..offset + d.states.len()].to_vec();
            offset += d.states.len();
            TrainingSequence {
                states,
                utterances: d.utterances.clone(),
            }
        })
        .collect();
    (sequences, clustering.clusters)
}

/// Induces the graph over already clustered sequences.
pub fn fit_clustered(
    sequences: &[TrainingSequence],
    states: StateClusters,
    induction: &InductionConfig,
) -> AndOrGraph {
    let (nodes, root) = induce(sequences, induction);
    AndOrGraph {
        version: MODEL_VERSION,
        nodes,
        root,
        states,
    }
}

/// Clusters the demonstrations' states, then induces the graph.
pub fn fit(
    demonstrations: &[Demonstration],
    similarity: &Similarity,
    config: &AogConfig,
) -> AndOrGraph {
    let (sequences, states) =
        cluster_demonstrations(demonstrations, similarity, config.cluster_threshold);
    fit_clustered(&sequences, states, &config.induction)
}
