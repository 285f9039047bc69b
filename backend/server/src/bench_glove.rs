//! `taskstudio bench glove`: Table I of the tactile-glove paper on the
//! glove simulator — frame-wise accuracy of unsupervised segmentation and
//! labelling per bottle, for pose only, force only and pose + force (force
//! vectors), and pose + force refined by a T-AOG, with k = 5 and
//! n_max = 200, beside the paper's numbers.
//!
//! Per bottle (its demonstrations together), per feature set: frames are
//! averaged to 10 Hz (ACA's cost grows with n · n_max · n) and z-scored;
//! per demonstration, Ward's clusters cut to k seed ACA (DTAK bandwidth σ:
//! half the median distance between frames); the segments of all
//! demonstrations are then labelled together by kernel k-means on their
//! DTAK (§III-B). Accuracy matches the k labels to primitives one-to-one
//! so that the most frames agree (an optimal assignment, as the Hungarian
//! method finds). With the T-AOG: a grammar induced from the label strings,
//! a Gaussian per label, and annealing per demonstration (§IV).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;
use taskstudio_datasets::glove::{
    Bottle, FeatureSet, GloveConfig, GloveDemo, PRIMITIVES, simulate,
};
use taskstudio_learn::parse::EarleyGrammar;
use taskstudio_learn::taog::aca::{AcaConfig, aca};
use taskstudio_learn::taog::events::{SegmentRef, kernel_kmeans, segment_gram};
use taskstudio_learn::taog::induce::{InductionConfig, induce};
use taskstudio_learn::taog::infer::{AnnealConfig, LabelGaussians, anneal};
use taskstudio_learn::taog::ward::{cut, ward};

/// Table I: bottle × (pose, force, pose + force, with T-AOG).
const PAPER: [[f64; 4]; 3] = [
    [55.3, 67.5, 70.3, 78.6],
    [62.0, 70.9, 76.2, 82.5],
    [54.1, 71.1, 72.9, 78.5],
];

const K: usize = 5;
const N_MAX: usize = 200;
const RATE_HZ: f64 = 10.0;

/// A demonstration's frames at 10 Hz (window means) and the majority truth of each window.
fn downsample(demo: &GloveDemo, set: FeatureSet) -> (Vec<Vec<f64>>, Vec<usize>) {
    let frames = demo.features(set);
    let window = ((demo.fps / RATE_HZ).round() as usize).max(1);
    let mut out = Vec::new();
    let mut truth = Vec::new();
    for chunk in (0..frames.len()).collect::<Vec<_>>().chunks(window) {
        let dim = frames[0].len();
        let mean: Vec<f64> = (0..dim)
            .map(|d| chunk.iter().map(|&i| frames[i][d]).sum::<f64>() / chunk.len() as f64)
            .collect();
        let mut votes = [0usize; PRIMITIVES.len()];
        for &i in chunk {
            let p = PRIMITIVES
                .iter()
                .position(|x| *x == demo.truth[i])
                .unwrap_or(0);
            votes[p] += 1;
        }
        let majority = (0..votes.len()).max_by_key(|&p| votes[p]).unwrap_or(0);
        out.push(mean);
        truth.push(majority);
    }
    (out, truth)
}

/// Z-scores every dimension over all the sequences.
fn standardise(sequences: &mut [Vec<Vec<f64>>]) {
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

/// Half the median distance between frames, over a fixed sample of pairs.
fn bandwidth(sequences: &[Vec<Vec<f64>>]) -> f64 {
    let all: Vec<&Vec<f64>> = sequences.iter().flatten().collect();
    let n = all.len();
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

/// The share of frames that agree with the truth under the best one-to-one
/// map from labels (0..k) to primitives (DP over subsets of primitives).
fn accuracy(labels: &[Vec<usize>], truth: &[Vec<usize>], k: usize) -> f64 {
    let p = PRIMITIVES.len();
    let mut counts = vec![vec![0usize; p]; k];
    let mut total = 0;
    for (l, t) in labels.iter().zip(truth) {
        for (&a, &b) in l.iter().zip(t) {
            counts[a][b] += 1;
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

/// Per-frame labels from labelled segments.
fn frame_labels(len: usize, segments: &[(SegmentRef, usize)]) -> Vec<usize> {
    let mut out = vec![0; len];
    for (s, l) in segments {
        for x in &mut out[s.start..s.end] {
            *x = *l;
        }
    }
    out
}

struct Outcome {
    clustering: f64,
    with_taog: Option<f64>,
}

fn pipeline(demos: &[&GloveDemo], set: FeatureSet, with_grammar: bool, seed: u64) -> Outcome {
    let (mut sequences, truth): (Vec<_>, Vec<_>) = demos.iter().map(|d| downsample(d, set)).unzip();
    standardise(&mut sequences);
    let sigma = bandwidth(&sequences);
    let config = AcaConfig {
        k: K,
        n_max: N_MAX,
        sigma,
        iterations: 10,
    };
    let mut refs = Vec::new();
    for (s, frames) in sequences.iter().enumerate() {
        let initial = cut(&ward(frames), frames.len(), K);
        let (segments, _) = aca(frames, &initial, &config);
        refs.extend(segments.iter().map(|g| SegmentRef {
            sequence: s,
            start: g.start,
            end: g.end,
        }));
    }
    let gram = segment_gram(&sequences, &refs, sigma);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let global = kernel_kmeans(&gram, K, 100, &mut rng);
    let per_sequence = |labels: &[usize]| -> Vec<Vec<usize>> {
        (0..sequences.len())
            .map(|s| {
                let mine: Vec<(SegmentRef, usize)> = refs
                    .iter()
                    .zip(labels)
                    .filter(|(r, _)| r.sequence == s)
                    .map(|(r, &l)| (*r, l))
                    .collect();
                frame_labels(sequences[s].len(), &mine)
            })
            .collect()
    };
    let labels = per_sequence(&global);
    let clustering = accuracy(&labels, &truth, K);
    if !with_grammar {
        return Outcome {
            clustering,
            with_taog: None,
        };
    }
    // The T-AOG over each demonstration's segment label string.
    let names: Vec<String> = (0..K).map(|c| format!("e{c}")).collect();
    let strings: Vec<Vec<String>> = (0..sequences.len())
        .map(|s| {
            refs.iter()
                .zip(&global)
                .filter(|(r, _)| r.sequence == s)
                .map(|(_, &l)| names[l].clone())
                .collect()
        })
        .collect();
    let grammar = induce(&strings, &InductionConfig::default(), &mut rng).to_scfg();
    let compiled = EarleyGrammar::new(&grammar, false).expect("an induced grammar compiles");
    let all_frames: Vec<Vec<f64>> = sequences.iter().flatten().cloned().collect();
    let all_labels: Vec<usize> = labels.iter().flatten().copied().collect();
    let gaussians = LabelGaussians::fit(&all_frames, &all_labels, K);
    let mut refined = global.clone();
    for (s, frames) in sequences.iter().enumerate() {
        let mine: Vec<usize> = (0..refs.len()).filter(|&i| refs[i].sequence == s).collect();
        let loglik: Vec<Vec<f64>> = mine
            .iter()
            .map(|&i| gaussians.segment_loglik(&frames[refs[i].start..refs[i].end]))
            .collect();
        let start: Vec<usize> = mine.iter().map(|&i| global[i]).collect();
        let best = anneal(
            &loglik,
            &names,
            &compiled,
            &start,
            &AnnealConfig::default(),
            &mut rng,
        );
        for (j, &i) in mine.iter().enumerate() {
            refined[i] = best.labels[j];
        }
    }
    Outcome {
        clustering,
        with_taog: Some(accuracy(&per_sequence(&refined), &truth, K)),
    }
}

pub fn run(seed: u64, json: Option<&Path>) -> anyhow::Result<serde_json::Value> {
    let config = GloveConfig::default();
    let demos = simulate(&config, seed);
    println!(
        "\n## Table I on the glove simulator (seed {seed}; k = {K}, n_max = {N_MAX}, frames at {RATE_HZ} Hz)\n"
    );
    println!("Frame-wise accuracy, ours | the paper's:\n");
    println!("| bottle | pose only | force only | pose and force | pose and force, with T-AOG |");
    println!("|---|---|---|---|---|");
    let mut rows = Vec::new();
    for (b, bottle) in Bottle::ALL.iter().enumerate() {
        let mine: Vec<&GloveDemo> = demos.iter().filter(|d| d.bottle == *bottle).collect();
        let pose = pipeline(&mine, FeatureSet::Pose, false, seed);
        let force = pipeline(&mine, FeatureSet::Force, false, seed);
        let both = pipeline(&mine, FeatureSet::ForceVectors, true, seed);
        let ours = [
            pose.clustering,
            force.clustering,
            both.clustering,
            both.with_taog.unwrap_or(f64::NAN),
        ];
        let cells: Vec<String> = ours
            .iter()
            .zip(PAPER[b])
            .map(|(o, p)| format!("{:.1} % \\| {p:.1} %", 100.0 * o))
            .collect();
        println!(
            "| {} ({} demonstrations) | {} |",
            bottle.number(),
            mine.len(),
            cells.join(" | ")
        );
        rows.push(serde_json::json!({"bottle": bottle.number(), "ours": ours, "paper": PAPER[b]}));
    }
    let report = serde_json::json!({"seed": seed, "k": K, "n_max": N_MAX, "rows": rows});
    if let Some(path) = json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
        println!("\nwrote {}", path.display());
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::accuracy;

    #[test]
    fn accuracy_matches_labels_to_primitives_one_to_one() {
        // Label 0 is mostly primitive 2, label 1 mostly primitive 2 too (it
        // cannot have it: one-to-one), label 2 is primitive 5.
        let labels = vec![vec![0, 0, 0, 1, 1, 2, 2]];
        let truth = vec![vec![2, 2, 1, 2, 2, 5, 5]];
        // Best map: 0→2 (2 frames), 1→? (1→2 taken; 0 frames … or 1→2 and 0→1),
        // 2→5 (2): max(2 + 0 + 2, 1 + 2 + 2) = 5 of 7.
        assert!((accuracy(&labels, &truth, 3) - 5.0 / 7.0).abs() < 1e-12);
        assert_eq!(accuracy(&[vec![0, 1]], &[vec![3, 4]], 2), 1.0);
    }
}
