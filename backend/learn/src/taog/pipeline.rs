//! The whole unsupervised pipeline of the tactile-glove paper over a set of
//! demonstrations (frame sequences of one feature set), as the studio's jobs
//! and the Table I bench both run it:
//!
//! 1. [`prepare`]: frames averaged over windows (ACA's cost grows with
//!    n · n_max · n), optionally z-scored over all demonstrations together;
//! 2. [`segment_events`]: per demonstration, Ward's clusters cut to k seed
//!    ACA (§III-A); then the segments of all demonstrations are labelled
//!    together by kernel k-means on their DTAK (§III-B), so a label names
//!    the same primitive everywhere;
//! 3. [`label_strings`] → [`super::induce::induce`] (§III-C);
//! 4. [`refine`]: a Gaussian per label fitted to the labelled frames and
//!    each demonstration's labels annealed under the grammar (§IV).

use super::aca::{AcaConfig, aca};
use super::events::{SegmentRef, kernel_kmeans, segment_gram};
use super::infer::{AnnealConfig, LabelGaussians, anneal};
use super::ward::{cut, ward};
use crate::Interrupt;
use crate::grammar::Scfg;
use crate::parse::EarleyGrammar;
use rand::Rng;

/// Settings of [`segment_events`] (the paper's k = 5, n_max = 200).
#[derive(Debug, Clone, PartialEq)]
pub struct EventConfig {
    pub k: usize,
    /// The longest segment, in frames of the recording (as the paper's
    /// n_max): a sequence averaged over windows of w frames gets
    /// ⌈n_max / w⌉ windows.
    pub n_max: usize,
    /// ACA's coordinate-descent rounds at most.
    pub aca_iterations: usize,
    /// Kernel k-means' Lloyd steps at most.
    pub kmeans_iterations: usize,
    /// Checked inside ACA and before the clustering; stopping gives `None`.
    pub interrupt: Interrupt,
}

impl Default for EventConfig {
    fn default() -> Self {
        EventConfig {
            k: 5,
            n_max: 200,
            aca_iterations: 10,
            kmeans_iterations: 100,
            interrupt: Interrupt::never(),
        }
    }
}

/// Window means of `frames`, `window` frames at a time (the last window may be shorter).
pub fn window_means(frames: &[Vec<f64>], window: usize) -> Vec<Vec<f64>> {
    let dim = frames.first().map_or(0, Vec::len);
    frames
        .chunks(window.max(1))
        .map(|chunk| {
            (0..dim)
                .map(|d| chunk.iter().map(|f| f[d]).sum::<f64>() / chunk.len() as f64)
                .collect()
        })
        .collect()
}

/// Z-scores every dimension over all the sequences together.
pub fn standardise(sequences: &mut [Vec<Vec<f64>>]) {
    let all: Vec<&Vec<f64>> = sequences.iter().flatten().collect();
    let dim = all.first().map_or(0, |f| f.len());
    let n = all.len().max(1) as f64;
    let mean: Vec<f64> = (0..dim)
        .map(|d| all.iter().map(|f| f[d]).sum::<f64>() / n)
        .collect();
    let sd: Vec<f64> = (0..dim)
        .map(|d| {
            (all.iter().map(|f| (f[d] - mean[d]).powi(2)).sum::<f64>() / n)
                .sqrt()
                .max(1e-9)
        })
        .collect();
    for f in sequences.iter_mut().flatten() {
        for d in 0..dim {
            f[d] = (f[d] - mean[d]) / sd[d];
        }
    }
}

/// The DTAK's bandwidth: half the median distance between frames, over a
/// fixed sample of pairs (so it is the same on every run).
pub fn bandwidth(sequences: &[Vec<Vec<f64>>]) -> f64 {
    let all: Vec<&Vec<f64>> = sequences.iter().flatten().collect();
    let n = all.len();
    if n == 0 {
        return 1.0;
    }
    let mut d: Vec<f64> = (0..n.min(4000))
        .map(|i| {
            let (a, b) = (all[(i * 7919) % n], all[(i * 104_729 + n / 2) % n]);
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y) * (x - y))
                .sum::<f64>()
                .sqrt()
        })
        .filter(|&x| x > 0.0)
        .collect();
    d.sort_by(f64::total_cmp);
    (0.5 * d.get(d.len() / 2).copied().unwrap_or(1.0)).max(1e-6)
}

/// Window-averages every sequence, and z-scores them together when
/// `z_score` is set. The paper does not standardise, and each of its feature
/// sets is in one unit (radians, normalised readings), so the studio and
/// the bench leave it off by default; per-dimension z-scores also distort
/// force vectors (each component of a vector scaled on its own) and raise
/// near-constant angles to the weight of the moving ones.
pub fn prepare(
    sequences: &[Vec<Vec<f64>>],
    windows: &[usize],
    z_score: bool,
) -> Vec<Vec<Vec<f64>>> {
    let mut out: Vec<Vec<Vec<f64>>> = sequences
        .iter()
        .zip(windows)
        .map(|(s, &w)| window_means(s, w))
        .collect();
    if z_score {
        standardise(&mut out);
    }
    out
}

/// Labelled segments of every demonstration, labels shared across them.
#[derive(Debug, Clone, PartialEq)]
pub struct Events {
    /// `segments[s]`: sequence s's segments in order, `(start, end, label)` in frames.
    pub segments: Vec<Vec<(usize, usize, usize)>>,
    /// The DTAK bandwidth used.
    pub sigma: f64,
    pub k: usize,
}

/// Per frame the label, sequence by sequence, from each sequence's
/// `(start, end, label)` segments and its length (frames no segment covers
/// get label 0).
pub fn frame_labels(segments: &[Vec<(usize, usize, usize)>], lengths: &[usize]) -> Vec<Vec<usize>> {
    segments
        .iter()
        .zip(lengths)
        .map(|(segs, &n)| {
            let mut out = vec![0; n];
            for &(a, b, l) in segs {
                for x in &mut out[a.min(n)..b.min(n)] {
                    *x = l;
                }
            }
            out
        })
        .collect()
}

/// Step 2 of the pipeline: ACA per sequence (seeded by Ward), then one
/// kernel k-means over all the segments; `windows[s]` is how many frames
/// of the recording a frame of sequence s averages ([`prepare`]).
/// `progress(done, total)` is called
/// after each sequence's ACA and returns false to stop (then `None`).
pub fn segment_events(
    sequences: &[Vec<Vec<f64>>],
    windows: &[usize],
    config: &EventConfig,
    rng: &mut impl Rng,
    progress: &mut dyn FnMut(usize, usize) -> bool,
) -> Option<Events> {
    let sigma = bandwidth(sequences);
    let mut refs = Vec::new();
    for (s, frames) in sequences.iter().enumerate() {
        let window = windows.get(s).copied().unwrap_or(1).max(1);
        let aca_config = AcaConfig {
            k: config.k,
            n_max: config.n_max.div_ceil(window).max(1),
            sigma,
            iterations: config.aca_iterations,
            interrupt: config.interrupt.clone(),
        };
        if !frames.is_empty() {
            let initial = cut(&ward(frames), frames.len(), config.k);
            let (segments, _) = aca(frames, &initial, &aca_config);
            refs.extend(segments.iter().map(|g| SegmentRef {
                sequence: s,
                start: g.start,
                end: g.end,
            }));
        }
        if !progress(s + 1, sequences.len()) || config.interrupt.stop() {
            return None;
        }
    }
    let gram = segment_gram(sequences, &refs, sigma);
    let labels = kernel_kmeans(&gram, config.k, config.kmeans_iterations, rng);
    let mut segments = vec![Vec::new(); sequences.len()];
    for (r, &l) in refs.iter().zip(&labels) {
        segments[r.sequence].push((r.start, r.end, l));
    }
    Some(Events {
        segments,
        sigma,
        k: config.k,
    })
}

/// The terminal of label `l`: `e0`, `e1`, ….
pub fn event_name(l: usize) -> String {
    format!("e{l}")
}

/// Each sequence's label string, as grammar terminals ([`event_name`]).
pub fn label_strings(segments: &[Vec<(usize, usize, usize)>]) -> Vec<Vec<String>> {
    segments
        .iter()
        .map(|segs| segs.iter().map(|&(_, _, l)| event_name(l)).collect())
        .collect()
}

/// What [`refine`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// The segments with their annealed labels.
    pub segments: Vec<Vec<(usize, usize, usize)>>,
    /// Segments whose label changed.
    pub changed: usize,
    /// Per sequence: ln posterior of the start and of the result.
    pub log_posteriors: Vec<(f64, f64)>,
    /// Of the labellings one label away from the start, how many have no
    /// parse under the grammar, and how many there are: why a Gibbs move
    /// is rare when the grammar was induced from these very strings.
    pub single_moves: (usize, usize),
}

/// Step 4: a Gaussian per label fitted to the frames under `segments`'
/// labels, then each sequence's labels annealed under `grammar` (§IV).
pub fn refine(
    sequences: &[Vec<Vec<f64>>],
    segments: &[Vec<(usize, usize, usize)>],
    k: usize,
    grammar: &Scfg,
    config: &AnnealConfig,
    rng: &mut impl Rng,
) -> Result<Refined, String> {
    let compiled = EarleyGrammar::new(grammar, false).map_err(|e| e.to_string())?;
    let names: Vec<String> = (0..k).map(event_name).collect();
    let mut frames = Vec::new();
    let mut labels = Vec::new();
    for (seq, segs) in sequences.iter().zip(segments) {
        for &(a, b, l) in segs {
            frames.extend(seq[a..b].iter().cloned());
            labels.extend(std::iter::repeat_n(l, b - a));
        }
    }
    let gaussians = LabelGaussians::fit(&frames, &labels, k);
    let mut out = Vec::with_capacity(segments.len());
    let mut changed = 0;
    let mut log_posteriors = Vec::new();
    let (mut moves, mut outside) = (0, 0);
    for (seq, segs) in sequences.iter().zip(segments) {
        let loglik: Vec<Vec<f64>> = segs
            .iter()
            .map(|&(a, b, _)| gaussians.segment_loglik(&seq[a..b]))
            .collect();
        let start: Vec<usize> = segs.iter().map(|s| s.2).collect();
        let first = super::infer::log_posterior(&loglik, &names, &compiled, &start);
        for j in 0..start.len() {
            for a in (0..k).filter(|&a| a != start[j]) {
                let mut trial = start.clone();
                trial[j] = a;
                moves += 1;
                if super::infer::log_posterior(&loglik, &names, &compiled, &trial)
                    == f64::NEG_INFINITY
                {
                    outside += 1;
                }
            }
        }
        let best = anneal(&loglik, &names, &compiled, &start, config, rng);
        changed += start
            .iter()
            .zip(&best.labels)
            .filter(|(a, b)| a != b)
            .count();
        log_posteriors.push((first, best.log_posterior));
        out.push(
            segs.iter()
                .zip(&best.labels)
                .map(|(&(a, b, _), &l)| (a, b, l))
                .collect(),
        );
    }
    Ok(Refined {
        segments: out,
        changed,
        log_posteriors,
        single_moves: (outside, moves),
    })
}

/// The share of frames that agree with the truth under the best one-to-one
/// map from labels (0..k) to true classes (0..classes), as the Hungarian
/// method finds it (here: DP over subsets of classes; at most 20 classes).
pub fn matched_accuracy(
    labels: &[Vec<usize>],
    truth: &[Vec<usize>],
    k: usize,
    classes: usize,
) -> f64 {
    let p = classes.min(20);
    let mut counts = vec![vec![0usize; p]; k];
    let mut total = 0;
    for (l, t) in labels.iter().zip(truth) {
        for (&a, &b) in l.iter().zip(t) {
            if a < k && b < p {
                counts[a][b] += 1;
            }
            total += 1;
        }
    }
    // best[mask] after assigning labels 0..i to the primitives in mask (or none).
    let mut best = vec![None::<usize>; 1 << p];
    best[0] = Some(0);
    for row in &counts {
        let mut next = best.clone(); // a label may map to no primitive
        for (mask, value) in best.iter().enumerate() {
            let Some(v) = *value else { continue };
            for (q, &c) in row.iter().enumerate() {
                if mask & (1 << q) == 0 {
                    let m = mask | (1 << q);
                    if next[m].is_none_or(|x| x < v + c) {
                        next[m] = Some(v + c);
                    }
                }
            }
        }
        best = next;
    }
    best.into_iter().flatten().max().unwrap_or(0) as f64 / total.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accuracy_matches_labels_to_classes_one_to_one() {
        // Label 0 is mostly class 2, label 1 mostly class 2 too (it cannot
        // have it: one-to-one), label 2 is class 5. Best: 0→1, 1→2, 2→5.
        let labels = vec![vec![0, 0, 0, 1, 1, 2, 2]];
        let truth = vec![vec![2, 2, 1, 2, 2, 5, 5]];
        assert!((matched_accuracy(&labels, &truth, 3, 7) - 5.0 / 7.0).abs() < 1e-12);
        assert_eq!(matched_accuracy(&[vec![0, 1]], &[vec![3, 4]], 2, 7), 1.0);
    }

    #[test]
    fn window_means_average_and_keep_the_tail() {
        let frames = vec![vec![0.0, 2.0], vec![2.0, 4.0], vec![4.0, 6.0]];
        assert_eq!(
            window_means(&frames, 2),
            vec![vec![1.0, 3.0], vec![4.0, 6.0]]
        );
    }

    #[test]
    fn standardised_dimensions_have_mean_zero_and_unit_variance() {
        let mut s = vec![
            vec![vec![1.0, 10.0], vec![3.0, 10.0]],
            vec![vec![5.0, 10.0]],
        ];
        standardise(&mut s);
        let xs: Vec<f64> = s.iter().flatten().map(|f| f[0]).collect();
        let mean = xs.iter().sum::<f64>() / 3.0;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 3.0;
        assert!(mean.abs() < 1e-12 && (var - 1.0).abs() < 1e-12);
        // A constant dimension becomes 0, not NaN.
        assert!(s.iter().flatten().all(|f| f[1] == 0.0));
    }
}
