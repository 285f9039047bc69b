//! Calibrating the simulator against the paper's observation (about 30
//! clusters from 18 statuses over 36 training demonstrations): the cluster
//! count of the learner's own similarity model and clustering, and a
//! z-scoring helper for looking at feature spreads. See the module doc of
//! [`super`] for the numbers.

use super::{ClothDataset, ClothDemonstration};
use taskstudio_learn::aog::{AogConfig, Similarity, SimilarityConfig, greedy_cluster};

/// Per-feature mean and standard deviation, for z-scoring.
#[derive(Debug, Clone, PartialEq)]
pub struct Standardizer {
    pub mean: Vec<f64>,
    pub sd: Vec<f64>,
}

impl Standardizer {
    /// Fitted on every state of `set`.
    pub fn fit(set: &[ClothDemonstration]) -> Standardizer {
        let dim = set.first().map_or(0, |d| d.states.dim);
        let rows: Vec<&[f32]> = set
            .iter()
            .flat_map(|d| (0..d.states.len()).map(move |i| d.states.row(i)))
            .collect();
        let n = rows.len().max(1) as f64;
        let mean: Vec<f64> = (0..dim)
            .map(|j| rows.iter().map(|r| r[j] as f64).sum::<f64>() / n)
            .collect();
        let sd = (0..dim)
            .map(|j| {
                let v = rows
                    .iter()
                    .map(|r| (r[j] as f64 - mean[j]).powi(2))
                    .sum::<f64>()
                    / n;
                v.sqrt().max(1e-9)
            })
            .collect();
        Standardizer { mean, sd }
    }

    pub fn apply(&self, row: &[f32]) -> Vec<f64> {
        row.iter()
            .enumerate()
            .map(|(j, &x)| (x as f64 - self.mean[j]) / self.sd[j])
            .collect()
    }
}

/// The learner's state-similarity model trained on the similarity set, as
/// the benchmark trains it: a logistic model of "same status?" over pairs of
/// real (not spurious) states.
pub fn learned_similarity(similarity_set: &[ClothDemonstration]) -> Similarity {
    let (states, status): (Vec<&[f32]>, Vec<usize>) = similarity_set
        .iter()
        .flat_map(|d| (0..d.states.len()).map(move |i| (d.states.row(i), d.true_status[i])))
        .filter(|(_, s)| *s != super::SPURIOUS)
        .unzip();
    Similarity::fit_learned(&states, &status, &SimilarityConfig::default())
}

/// The number of clusters the learner's own clustering (its learned
/// similarity and greedy clustering at the default threshold) makes over
/// the training demonstrations of each of `folds` folds (fold f tests the
/// f-th consecutive block of the main set).
pub fn fold_cluster_counts(data: &ClothDataset, folds: usize) -> Vec<usize> {
    let similarity = learned_similarity(&data.similarity_set);
    let threshold = AogConfig::default().cluster_threshold;
    let n = data.demonstrations.len();
    (0..folds)
        .map(|f| {
            let (lo, hi) = (f * n / folds, (f + 1) * n / folds);
            let states: Vec<&[f32]> = data
                .demonstrations
                .iter()
                .enumerate()
                .filter(|(i, _)| *i < lo || *i >= hi)
                .flat_map(|(_, d)| (0..d.states.len()).map(move |i| d.states.row(i)))
                .collect();
            greedy_cluster(&states, &similarity, threshold)
                .clusters
                .len()
        })
        .collect()
}
