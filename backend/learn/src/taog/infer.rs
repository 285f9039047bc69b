//! Inference with a T-AOG (§IV): the labelling A of a demonstration's
//! segments that maximises p(Γ | A) · p(A | G) (eq. 5) — a Gaussian per
//! label over the segment's frames (eq. 6) times the Viterbi probability of
//! the label string under the grammar — found by Gibbs sampling with
//! simulated annealing from the clustering's labels (eq. 7): each segment's
//! label is redrawn from the posterior raised to 1/T, T falls
//! geometrically, and the best labelling seen (the start included) is kept.

use crate::Interrupt;
use crate::parse::{EarleyGrammar, parse_tokens};
use rand::Rng;

/// A diagonal Gaussian per label, fitted to frames.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelGaussians {
    pub means: Vec<Vec<f64>>,
    pub variances: Vec<Vec<f64>>,
}

/// The smallest variance a dimension may have (keeps constant features finite).
const MIN_VARIANCE: f64 = 1e-6;

impl LabelGaussians {
    /// Fits one Gaussian per label 0..k to the frames carrying it; a label
    /// with no frames gets the mean and variance of all frames.
    pub fn fit(frames: &[Vec<f64>], labels: &[usize], k: usize) -> LabelGaussians {
        let dim = frames.first().map_or(0, Vec::len);
        let stats = |members: &[&Vec<f64>]| -> (Vec<f64>, Vec<f64>) {
            let n = members.len().max(1) as f64;
            let mean: Vec<f64> = (0..dim)
                .map(|d| members.iter().map(|f| f[d]).sum::<f64>() / n)
                .collect();
            let var = (0..dim)
                .map(|d| {
                    let v = members
                        .iter()
                        .map(|f| (f[d] - mean[d]).powi(2))
                        .sum::<f64>()
                        / n;
                    v.max(MIN_VARIANCE)
                })
                .collect();
            (mean, var)
        };
        let all: Vec<&Vec<f64>> = frames.iter().collect();
        let fallback = stats(&all);
        let (mut means, mut variances) = (Vec::with_capacity(k), Vec::with_capacity(k));
        for c in 0..k {
            let members: Vec<&Vec<f64>> = frames
                .iter()
                .zip(labels)
                .filter(|(_, l)| **l == c)
                .map(|(f, _)| f)
                .collect();
            let (m, v) = if members.is_empty() {
                fallback.clone()
            } else {
                stats(&members)
            };
            means.push(m);
            variances.push(v);
        }
        LabelGaussians { means, variances }
    }

    /// ln p(frames | label) for every label: the sum over frames of the diagonal Gaussian's log density.
    pub fn segment_loglik(&self, frames: &[Vec<f64>]) -> Vec<f64> {
        self.means
            .iter()
            .zip(&self.variances)
            .map(|(mean, var)| {
                frames
                    .iter()
                    .map(|f| {
                        f.iter()
                            .zip(mean.iter().zip(var))
                            .map(|(x, (m, v))| {
                                -0.5 * ((x - m).powi(2) / v + (2.0 * std::f64::consts::PI * v).ln())
                            })
                            .sum::<f64>()
                    })
                    .sum()
            })
            .collect()
    }
}

/// Settings of [`anneal`].
#[derive(Debug, Clone, PartialEq)]
pub struct AnnealConfig {
    /// Starting temperature (default 10).
    pub initial_temperature: f64,
    /// T ← T × this after each sweep over the segments (default 0.9).
    pub cooling: f64,
    /// At most this many sweeps (default 100)…
    pub sweeps: usize,
    /// … stopping early once T is below this and a sweep changed nothing (default 0.05).
    pub final_temperature: f64,
    /// Checked before every sweep; stopping keeps the best labelling seen.
    pub interrupt: Interrupt,
}

impl Default for AnnealConfig {
    fn default() -> Self {
        AnnealConfig {
            initial_temperature: 10.0,
            cooling: 0.9,
            sweeps: 100,
            final_temperature: 0.05,
            interrupt: Interrupt::never(),
        }
    }
}

/// A labelling of segments and its ln posterior (up to a constant).
#[derive(Debug, Clone, PartialEq)]
pub struct Labelling {
    pub labels: Vec<usize>,
    pub log_posterior: f64,
}

/// ln p(Γ | A) + ln p(A | G): the segments' likelihoods under their labels
/// and the Viterbi probability of the label string (−∞ when it has no parse).
pub fn log_posterior(
    loglik: &[Vec<f64>],
    names: &[String],
    grammar: &EarleyGrammar,
    labels: &[usize],
) -> f64 {
    let data: f64 = labels.iter().zip(loglik).map(|(&a, l)| l[a]).sum();
    let tokens: Vec<&str> = labels.iter().map(|&a| names[a].as_str()).collect();
    match parse_tokens(grammar, &tokens).viterbi_logprob {
        Some(g) => data + g,
        None => f64::NEG_INFINITY,
    }
}

/// Gibbs sampling with simulated annealing from `start`; `loglik[k][a]` is
/// ln p(Γ_k | a) for segment k and label a, `names[a]` the grammar's terminal for label a.
pub fn anneal(
    loglik: &[Vec<f64>],
    names: &[String],
    grammar: &EarleyGrammar,
    start: &[usize],
    config: &AnnealConfig,
    rng: &mut impl Rng,
) -> Labelling {
    let mut labels = start.to_vec();
    let mut current = log_posterior(loglik, names, grammar, &labels);
    let mut best = Labelling {
        labels: labels.clone(),
        log_posterior: current,
    };
    let mut t = config.initial_temperature.max(1e-9);
    for _ in 0..config.sweeps {
        if config.interrupt.stop() {
            break;
        }
        let mut changed = false;
        for k in 0..labels.len() {
            let scores: Vec<f64> = (0..names.len())
                .map(|a| {
                    let mut trial = labels.clone();
                    trial[k] = a;
                    log_posterior(loglik, names, grammar, &trial)
                })
                .collect();
            let top = scores.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if top == f64::NEG_INFINITY {
                continue; // no label makes the string parse: leave it
            }
            let weights: Vec<f64> = scores.iter().map(|s| ((s - top) / t).exp()).collect();
            let total: f64 = weights.iter().sum();
            let mut u = rng.random::<f64>() * total;
            let mut pick = labels[k];
            for (a, w) in weights.iter().enumerate() {
                if u < *w {
                    pick = a;
                    break;
                }
                u -= w;
            }
            if pick != labels[k] {
                labels[k] = pick;
                changed = true;
            }
            current = scores[labels[k]];
            if current > best.log_posterior {
                best = Labelling {
                    labels: labels.clone(),
                    log_posterior: current,
                };
            }
        }
        t *= config.cooling;
        if !changed && t < config.final_temperature {
            break;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grammar::{ScfgOptions, parse_scfg};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn grammar(text: &str) -> EarleyGrammar {
        EarleyGrammar::new(&parse_scfg(text, ScfgOptions::default()).unwrap().0, false).unwrap()
    }

    #[test]
    fn the_grammar_corrects_a_label_the_clustering_got_wrong() {
        // Open a bottle: grasp, then twist one or more times, then pull.
        let g = grammar("S -> grasp T pull [1.0]\nT -> T twist [0.4] | twist [0.6]");
        let names: Vec<String> = ["grasp", "twist", "pull"].map(String::from).to_vec();
        // Segment 2 looks a little more like a pull than a twist.
        let loglik = vec![
            vec![0.0, -8.0, -8.0],
            vec![-8.0, 0.0, -8.0],
            vec![-8.0, -1.2, -1.0],
            vec![-8.0, -8.0, 0.0],
        ];
        let start = [0, 1, 2, 2];
        assert_eq!(
            log_posterior(&loglik, &names, &g, &start),
            f64::NEG_INFINITY
        );
        let best = anneal(
            &loglik,
            &names,
            &g,
            &start,
            &AnnealConfig::default(),
            &mut ChaCha8Rng::seed_from_u64(3),
        );
        assert_eq!(best.labels, [0, 1, 1, 2]);
        let expected = -1.2 + (0.4f64 * 0.6).ln();
        assert!(
            (best.log_posterior - expected).abs() < 1e-9,
            "{}",
            best.log_posterior
        );
    }

    #[test]
    fn annealing_never_ends_below_its_start() {
        let g = grammar(
            "S -> A B [0.7] | B A [0.3]\nA -> A a [0.3] | a [0.5] | b [0.2]\nB -> B b [0.4] | b [0.6]",
        );
        let names: Vec<String> = ["a", "b"].map(String::from).to_vec();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for case in 0..20 {
            let n = rng.random_range(2..7);
            let loglik: Vec<Vec<f64>> = (0..n)
                .map(|_| vec![rng.random_range(-5.0..0.0), rng.random_range(-5.0..0.0)])
                .collect();
            let start: Vec<usize> = (0..n).map(|_| rng.random_range(0..2)).collect();
            let before = log_posterior(&loglik, &names, &g, &start);
            let config = AnnealConfig {
                sweeps: 5 + case,
                ..AnnealConfig::default()
            };
            let after = anneal(&loglik, &names, &g, &start, &config, &mut rng);
            assert!(
                after.log_posterior >= before,
                "case {case}: {} < {before}",
                after.log_posterior
            );
            let recomputed = log_posterior(&loglik, &names, &g, &after.labels);
            assert!(
                (recomputed - after.log_posterior).abs() < 1e-9
                    || recomputed == after.log_posterior
            );
        }
    }

    #[test]
    fn gaussians_fit_their_labels() {
        let frames = vec![
            vec![0.0, 1.0],
            vec![0.2, 1.0],
            vec![5.0, 0.0],
            vec![5.4, 0.0],
        ];
        let g = LabelGaussians::fit(&frames, &[0, 0, 1, 1], 3);
        assert!((g.means[0][0] - 0.1).abs() < 1e-12 && (g.means[1][0] - 5.2).abs() < 1e-12);
        assert_eq!(g.variances[0][1], MIN_VARIANCE);
        let l = g.segment_loglik(&frames[..2]);
        assert!(l[0] > l[1], "{l:?}");
        // An empty label falls back to all frames.
        assert!((g.means[2][0] - 2.65).abs() < 1e-12 && (g.means[2][1] - 0.5).abs() < 1e-12);
    }
}
