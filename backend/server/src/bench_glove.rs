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
use taskstudio_learn::taog::induce::{InductionConfig, induce};
use taskstudio_learn::taog::infer::AnnealConfig;
use taskstudio_learn::taog::pipeline::{
    EventConfig, Events, label_strings, matched_accuracy, prepare, refine, segment_events,
};

/// Table I: bottle × (pose, force, pose + force, with T-AOG).
const PAPER: [[f64; 4]; 3] = [
    [55.3, 67.5, 70.3, 78.6],
    [62.0, 70.9, 76.2, 82.5],
    [54.1, 71.1, 72.9, 78.5],
];

const K: usize = 5;
const N_MAX: usize = 200;
const RATE_HZ: f64 = 10.0;

/// The majority truth of each window of `window` frames.
fn window_truth(demo: &GloveDemo, window: usize) -> Vec<usize> {
    demo.truth
        .chunks(window.max(1))
        .map(|chunk| {
            let mut votes = [0usize; PRIMITIVES.len()];
            for t in chunk {
                votes[PRIMITIVES.iter().position(|x| x == t).unwrap_or(0)] += 1;
            }
            (0..votes.len()).max_by_key(|&p| votes[p]).unwrap_or(0)
        })
        .collect()
}

struct Outcome {
    clustering: f64,
    with_taog: Option<f64>,
    /// Segments, and how many annealing relabelled.
    segments: usize,
    changed: usize,
    /// One-label changes of the start with no parse, of all of them.
    single_moves: (usize, usize),
}

fn pipeline(demos: &[&GloveDemo], set: FeatureSet, with_grammar: bool, seed: u64) -> Outcome {
    let windows: Vec<usize> = demos
        .iter()
        .map(|d| ((d.fps / RATE_HZ).round() as usize).max(1))
        .collect();
    let raw: Vec<Vec<Vec<f64>>> = demos.iter().map(|d| d.features(set)).collect();
    let sequences = prepare(&raw, &windows);
    let truth: Vec<Vec<usize>> = demos
        .iter()
        .zip(&windows)
        .map(|(d, &w)| window_truth(d, w))
        .collect();
    let lengths: Vec<usize> = sequences.iter().map(Vec::len).collect();
    let config = EventConfig {
        k: K,
        n_max: N_MAX,
        ..EventConfig::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let events = segment_events(&sequences, &windows, &config, &mut rng, &mut |_, _| true)
        .expect("never cancelled");
    let clustering = matched_accuracy(&events.frame_labels(&lengths), &truth, K, PRIMITIVES.len());
    let segments = events.segments.iter().map(Vec::len).sum();
    if !with_grammar {
        return Outcome {
            clustering,
            with_taog: None,
            segments,
            changed: 0,
            single_moves: (0, 0),
        };
    }
    let strings = label_strings(&events.segments);
    let grammar = induce(&strings, &InductionConfig::default(), &mut rng).to_scfg();
    let refined = refine(
        &sequences,
        &events.segments,
        K,
        &grammar,
        &AnnealConfig::default(),
        &mut rng,
    )
    .expect("an induced grammar compiles");
    let relabelled = Events {
        segments: refined.segments,
        ..events
    };
    Outcome {
        clustering,
        with_taog: Some(matched_accuracy(
            &relabelled.frame_labels(&lengths),
            &truth,
            K,
            PRIMITIVES.len(),
        )),
        segments,
        changed: refined.changed,
        single_moves: refined.single_moves,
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
    let mut notes = Vec::new();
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
        notes.push(format!(
            "bottle {}: annealing relabelled {} of {} segments; {} of the {} labellings \
             one label away from the clustering's have no parse under the T-AOG",
            bottle.number(),
            both.changed,
            both.segments,
            both.single_moves.0,
            both.single_moves.1,
        ));
        rows.push(serde_json::json!({
            "bottle": bottle.number(), "ours": ours, "paper": PAPER[b],
            "segments": both.segments, "relabelled": both.changed,
            "single_moves_without_parse": both.single_moves.0, "single_moves": both.single_moves.1,
        }));
    }
    println!();
    for n in &notes {
        println!("{n}");
    }
    let report = serde_json::json!({"seed": seed, "k": K, "n_max": N_MAX, "rows": rows});
    if let Some(path) = json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
        println!("\nwrote {}", path.display());
    }
    Ok(report)
}
