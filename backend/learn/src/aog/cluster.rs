//! Greedy clustering of observed states into symbolic states (§5.2.1), in the
//! manner of Ng & Cardie (2002): no number of clusters is fixed; states are
//! taken in order, and each joins the cluster of its most similar earlier state
//! when that similarity exceeds a threshold, else starts a new cluster. The
//! members are kept: inference maps a new observation to clusters by its
//! similarity to their members.

use crate::aog::model::StateId;
use crate::aog::similarity::Similarity;
use serde::{Deserialize, Serialize};

/// Symbolic states: the clusters of observed state vectors and the similarity
/// that formed them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct StateClusters {
    pub similarity: Similarity,
    /// `members[c]` holds the state vectors of cluster `c`.
    pub members: Vec<Vec<Vec<f32>>>,
}

/// The result of clustering a list of states.
#[derive(Debug, Clone, PartialEq)]
pub struct Clustering {
    /// The cluster of each input state, in input order.
    pub assignment: Vec<StateId>,
    pub clusters: StateClusters,
}

/// Clusters `states` (in order) with `similarity`: a state links to its most
/// similar earlier state if that similarity is above `threshold` (ties go to
/// the earliest), and takes that state's cluster.
pub fn greedy_cluster(states: &[&[f32]], similarity: &Similarity, threshold: f64) -> Clustering {
    let mut assignment: Vec<StateId> = Vec::with_capacity(states.len());
    let mut members: Vec<Vec<Vec<f32>>> = Vec::new();
    for (i, state) in states.iter().enumerate() {
        let mut best: Option<(f64, usize)> = None;
        for (j, earlier) in states[..i].iter().enumerate() {
            let s = similarity.between(state, earlier);
            if best.is_none_or(|(b, _)| s > b) {
                best = Some((s, j));
            }
        }
        let cluster = match best {
            Some((s, j)) if s > threshold => assignment[j],
            _ => {
                members.push(Vec::new());
                members.len() - 1
            }
        };
        members[cluster].push(state.to_vec());
        assignment.push(cluster);
    }
    Clustering {
        assignment,
        clusters: StateClusters {
            similarity: similarity.clone(),
            members,
        },
    }
}

impl StateClusters {
    pub fn len(&self) -> usize {
        self.members.len()
    }

    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Similarity of `v` to cluster `c`: to its most similar member.
    pub fn similarity_to(&self, v: &[f32], c: StateId) -> f64 {
        self.members[c]
            .iter()
            .map(|m| self.similarity.between(v, m))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The nearest cluster of `v` (the baselines' k = 1 mapping).
    pub fn nearest(&self, v: &[f32]) -> StateId {
        self.hypotheses(v, 1, 1.0).first().map_or(0, |h| h.0)
    }

    /// The top-`k` symbolic states of `v` with probabilities: a softmax of the
    /// similarities at `temperature`, renormalised over the `k` kept (§5.3).
    /// Sorted by probability, ties by state id.
    pub fn hypotheses(&self, v: &[f32], k: usize, temperature: f64) -> Vec<(StateId, f64)> {
        let mut scored: Vec<(StateId, f64)> = (0..self.len())
            .map(|c| (c, self.similarity_to(v, c)))
            .collect();
        scored.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        scored.truncate(k.max(1));
        let top = scored.first().map_or(0.0, |s| s.1);
        let weights: Vec<f64> = scored
            .iter()
            .map(|(_, s)| ((s - top) / temperature).exp())
            .collect();
        let total: f64 = weights.iter().sum();
        scored
            .iter()
            .zip(weights)
            .map(|((c, _), w)| (*c, w / total))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn well_separated_groups_are_recovered_exactly() {
        // Four groups far apart, visited in an interleaved order.
        let centres = [[0.0f32, 0.0], [10.0, 0.0], [0.0, 10.0], [10.0, 10.0]];
        let mut states = Vec::new();
        let mut truth = Vec::new();
        for i in 0..40 {
            let g = (i * 3 + i / 7) % 4;
            let jitter = ((i * 37) % 11) as f32 / 11.0 - 0.5;
            states.push(vec![
                centres[g][0] + jitter * 0.4,
                centres[g][1] - jitter * 0.3,
            ]);
            truth.push(g);
        }
        let refs: Vec<&[f32]> = states.iter().map(Vec::as_slice).collect();
        let sim = Similarity::fit_distance(&refs, 0.5);
        let c = greedy_cluster(&refs, &sim, 0.0);
        assert_eq!(c.clusters.len(), 4);
        for i in 0..40 {
            for j in 0..40 {
                assert_eq!(
                    c.assignment[i] == c.assignment[j],
                    truth[i] == truth[j],
                    "{i} {j}"
                );
            }
        }
        // Hypotheses: the own cluster first, probabilities summing to one.
        let h = c.clusters.hypotheses(&states[5], 3, 0.2);
        assert_eq!(h[0].0, c.assignment[5]);
        assert!((h.iter().map(|x| x.1).sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(c.clusters.nearest(&states[9]), c.assignment[9]);
    }

    #[test]
    fn a_high_threshold_makes_every_state_its_own_cluster() {
        let states: Vec<Vec<f32>> = (0..5).map(|i| vec![i as f32]).collect();
        let refs: Vec<&[f32]> = states.iter().map(Vec::as_slice).collect();
        let sim = Similarity::fit_distance(&refs, 1.0);
        assert_eq!(greedy_cluster(&refs, &sim, 1.0).clusters.len(), 5);
    }
}
