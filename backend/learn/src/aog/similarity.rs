//! State similarity, §5.2.1: how alike two observed state vectors are, in
//! (−1, 1], positive meaning "the same status of the T-shirt".
//!
//! Two models, selectable:
//! - [`Similarity::Distance`]: `2·exp(−d²/2σ²) − 1` over z-scored features;
//! - [`Similarity::Learned`]: a "same status?" classifier trained on pairs of
//!   states from a separate set of demonstrations, read as the paper reads its
//!   SVM: class (±1) × confidence. We use logistic regression on the per-feature
//!   absolute and squared differences, so class × confidence is `2·P(same) − 1`.

use serde::{Deserialize, Serialize};

/// Which similarity to fit, and how.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimilarityConfig {
    pub kind: SimilarityKind,
    /// σ of the distance similarity, in standard deviations of the features.
    pub bandwidth: f64,
    /// L2 penalty of the classifier's weights.
    pub l2: f64,
    /// Gradient steps of the classifier (full batch, so fitting is deterministic).
    pub iterations: usize,
    /// Weight the two classes equally. Off by default: greedy clustering links
    /// a state to another when the classifier says "same", and that decision
    /// should reflect how rare same-status pairs are, as a classifier trained
    /// on the plain pair distribution (like the paper's SVM) does.
    pub balance_classes: bool,
    pub learning_rate: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SimilarityKind {
    Distance,
    Learned,
}

impl Default for SimilarityConfig {
    fn default() -> Self {
        SimilarityConfig {
            kind: SimilarityKind::Learned,
            bandwidth: 1.0,
            l2: 1e-3,
            iterations: 400,
            learning_rate: 0.5,
            balance_classes: false,
        }
    }
}

/// A fitted similarity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema), schema(as = StateSimilarity))]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Similarity {
    Distance {
        mean: Vec<f64>,
        std: Vec<f64>,
        bandwidth: f64,
    },
    Learned {
        mean: Vec<f64>,
        std: Vec<f64>,
        /// Weights of |Δz| (first `dim`) and Δz² (next `dim`).
        weights: Vec<f64>,
        bias: f64,
    },
}

fn standardiser(states: &[&[f32]]) -> (Vec<f64>, Vec<f64>) {
    let dim = states.first().map_or(0, |s| s.len());
    let n = states.len().max(1) as f64;
    let mut mean = vec![0.0; dim];
    for s in states {
        for (m, v) in mean.iter_mut().zip(s.iter()) {
            *m += *v as f64 / n;
        }
    }
    let mut std = vec![0.0; dim];
    for s in states {
        for ((sd, v), m) in std.iter_mut().zip(s.iter()).zip(&mean) {
            *sd += (*v as f64 - m).powi(2) / n;
        }
    }
    // A constant feature carries no information; keep it from dividing by zero.
    let std = std
        .into_iter()
        .map(|v| if v > 1e-12 { v.sqrt() } else { 1.0 })
        .collect();
    (mean, std)
}

fn pair_features(a: &[f32], b: &[f32], std: &[f64], out: &mut Vec<f64>) {
    out.clear();
    let dz: Vec<f64> = a
        .iter()
        .zip(b)
        .zip(std)
        .map(|((x, y), s)| (*x as f64 - *y as f64) / s)
        .collect();
    out.extend(dz.iter().map(|d| d.abs()));
    out.extend(dz.iter().map(|d| d * d));
}

fn sigmoid(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

impl Similarity {
    /// The distance similarity, z-scoring with the statistics of `states`.
    pub fn fit_distance(states: &[&[f32]], bandwidth: f64) -> Similarity {
        let (mean, std) = standardiser(states);
        Similarity::Distance {
            mean,
            std,
            bandwidth,
        }
    }

    /// Trains the "same status?" classifier on every pair of `states`, whose
    /// true statuses are `status` (classes weighted equally if configured).
    pub fn fit_learned(
        states: &[&[f32]],
        status: &[usize],
        config: &SimilarityConfig,
    ) -> Similarity {
        assert_eq!(states.len(), status.len(), "one status per state");
        let (mean, std) = standardiser(states);
        let dim = mean.len();
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        let mut f = Vec::new();
        for i in 0..states.len() {
            for j in i + 1..states.len() {
                pair_features(states[i], states[j], &std, &mut f);
                xs.push(f.clone());
                ys.push(if status[i] == status[j] { 1.0 } else { 0.0 });
            }
        }
        let positives = ys.iter().filter(|&&y| y > 0.5).count().max(1) as f64;
        let negatives = (ys.len() as f64 - positives).max(1.0);
        let n = ys.len().max(1) as f64;
        let (wp, wn) = if config.balance_classes {
            (n / (2.0 * positives), n / (2.0 * negatives))
        } else {
            (1.0, 1.0)
        };
        let mut weights = vec![0.0; 2 * dim];
        let mut bias = 0.0;
        let mut grad = vec![0.0; 2 * dim];
        for _ in 0..config.iterations {
            grad.iter_mut().for_each(|g| *g = 0.0);
            let mut grad_b = 0.0;
            for (x, &y) in xs.iter().zip(&ys) {
                let p = sigmoid(bias + weights.iter().zip(x).map(|(w, v)| w * v).sum::<f64>());
                let w = if y > 0.5 { wp } else { wn };
                let e = w * (p - y);
                for (g, v) in grad.iter_mut().zip(x) {
                    *g += e * v;
                }
                grad_b += e;
            }
            for (w, g) in weights.iter_mut().zip(&grad) {
                *w -= config.learning_rate * (g / n + config.l2 * *w);
            }
            bias -= config.learning_rate * grad_b / n;
        }
        Similarity::Learned {
            mean,
            std,
            weights,
            bias,
        }
    }

    /// Fits the configured kind; the distance similarity ignores `status`.
    pub fn fit(states: &[&[f32]], status: &[usize], config: &SimilarityConfig) -> Similarity {
        match config.kind {
            SimilarityKind::Distance => Self::fit_distance(states, config.bandwidth),
            SimilarityKind::Learned => Self::fit_learned(states, status, config),
        }
    }

    /// Similarity of two state vectors, in (−1, 1].
    pub fn between(&self, a: &[f32], b: &[f32]) -> f64 {
        match self {
            Similarity::Distance { std, bandwidth, .. } => {
                let d2: f64 = a
                    .iter()
                    .zip(b)
                    .zip(std)
                    .map(|((x, y), s)| ((*x as f64 - *y as f64) / s).powi(2))
                    .sum();
                2.0 * (-d2 / (2.0 * bandwidth * bandwidth)).exp() - 1.0
            }
            Similarity::Learned {
                std, weights, bias, ..
            } => {
                let mut f = Vec::with_capacity(weights.len());
                pair_features(a, b, std, &mut f);
                2.0 * sigmoid(bias + weights.iter().zip(&f).map(|(w, v)| w * v).sum::<f64>()) - 1.0
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_similarity_is_one_for_equal_states_and_falls_with_distance() {
        let states: Vec<Vec<f32>> = vec![vec![0.0, 10.0], vec![1.0, 20.0], vec![2.0, 30.0]];
        let refs: Vec<&[f32]> = states.iter().map(Vec::as_slice).collect();
        let sim = Similarity::fit_distance(&refs, 1.0);
        assert!((sim.between(&states[0], &states[0]) - 1.0).abs() < 1e-12);
        let near = sim.between(&states[0], &states[1]);
        let far = sim.between(&states[0], &states[2]);
        assert!(near > far && far > -1.0, "{near} {far}");
    }

    #[test]
    fn the_learned_classifier_separates_statuses() {
        // Two statuses apart on the first feature; the second feature is noise.
        let mut states = Vec::new();
        let mut status = Vec::new();
        for i in 0..20 {
            let noise = ((i * 7919) % 13) as f32 / 13.0;
            states.push(vec![(i % 2) as f32 * 5.0 + noise * 0.3, noise * 4.0]);
            status.push(i % 2);
        }
        let refs: Vec<&[f32]> = states.iter().map(Vec::as_slice).collect();
        let sim = Similarity::fit_learned(&refs, &status, &SimilarityConfig::default());
        for i in 0..20 {
            for j in 0..20 {
                let s = sim.between(&states[i], &states[j]);
                assert_eq!(s > 0.0, status[i] == status[j], "{i} {j}: {s}");
            }
        }
    }
}
