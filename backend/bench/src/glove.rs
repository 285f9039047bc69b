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
    EventConfig, frame_labels, label_strings, matched_accuracy, prepare, refine, segment_events,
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

fn pipeline(
    demos: &[&GloveDemo],
    set: FeatureSet,
    z_score: bool,
    with_grammar: bool,
    seed: u64,
) -> Outcome {
    let windows: Vec<usize> = demos
        .iter()
        .map(|d| ((d.fps / RATE_HZ).round() as usize).max(1))
        .collect();
    let raw: Vec<Vec<Vec<f64>>> = demos.iter().map(|d| d.features(set)).collect();
    let sequences = prepare(&raw, &windows, z_score);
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
    let clustering = matched_accuracy(
        &frame_labels(&events.segments, &lengths),
        &truth,
        K,
        PRIMITIVES.len(),
    );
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
    Outcome {
        clustering,
        with_taog: Some(matched_accuracy(
            &frame_labels(&refined.segments, &lengths),
            &truth,
            K,
            PRIMITIVES.len(),
        )),
        segments,
        changed: refined.changed,
        single_moves: refined.single_moves,
    }
}

/// Mean and (population) standard deviation.
fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len().max(1) as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
    (mean, var.sqrt())
}

/// What the studies gave for one preprocessing: accuracy[bottle][column][study],
/// annealing's (relabelled, segments, one-label moves without a parse, moves)
/// per bottle, and the demonstrations per bottle.
struct Studies {
    accuracy: Vec<Vec<Vec<f64>>>,
    moves: Vec<[usize; 4]>,
    demonstrations: Vec<usize>,
}

fn studies(seed: u64, count: usize, z_score: bool) -> Studies {
    let config = GloveConfig::default();
    let bottles = Bottle::ALL.len();
    let mut out = Studies {
        accuracy: vec![vec![Vec::new(); 4]; bottles],
        moves: vec![[0; 4]; bottles],
        demonstrations: vec![0; bottles],
    };
    for study in 0..count as u64 {
        let s = seed + study;
        let demos = simulate(&config, s);
        for (b, bottle) in Bottle::ALL.iter().enumerate() {
            let mine: Vec<&GloveDemo> = demos.iter().filter(|d| d.bottle == *bottle).collect();
            out.demonstrations[b] = mine.len();
            let pose = pipeline(&mine, FeatureSet::Pose, z_score, false, s);
            let force = pipeline(&mine, FeatureSet::Force, z_score, false, s);
            let both = pipeline(&mine, FeatureSet::ForceVectors, z_score, true, s);
            let row = [
                pose.clustering,
                force.clustering,
                both.clustering,
                both.with_taog.unwrap_or(f64::NAN),
            ];
            for (c, v) in row.into_iter().enumerate() {
                out.accuracy[b][c].push(v);
            }
            let m = &mut out.moves[b];
            m[0] += both.changed;
            m[1] += both.segments;
            m[2] += both.single_moves.0;
            m[3] += both.single_moves.1;
        }
    }
    out
}

/// Prints one Table I (mean ± sd | the paper's) and returns its rows as JSON.
fn print_table(result: &Studies) -> Vec<serde_json::Value> {
    println!("| bottle | pose only | force only | pose and force | pose and force, with T-AOG |");
    println!("|---|---|---|---|---|");
    let mut rows = Vec::new();
    for (b, bottle) in Bottle::ALL.iter().enumerate() {
        let stats: Vec<(f64, f64)> = result.accuracy[b].iter().map(|xs| mean_sd(xs)).collect();
        let cells: Vec<String> = stats
            .iter()
            .zip(PAPER[b])
            .map(|((m, sd), p)| format!("{:.1} ± {:.1} % \\| {p:.1} %", 100.0 * m, 100.0 * sd))
            .collect();
        println!(
            "| {} ({} demonstrations) | {} |",
            bottle.number(),
            result.demonstrations[b],
            cells.join(" | ")
        );
        let m = result.moves[b];
        rows.push(serde_json::json!({
            "bottle": bottle.number(),
            "ours": stats.iter().map(|s| s.0).collect::<Vec<_>>(),
            "sd": stats.iter().map(|s| s.1).collect::<Vec<_>>(),
            "per_study": result.accuracy[b],
            "paper": PAPER[b],
            "relabelled": m[0], "segments": m[1],
            "single_moves_without_parse": m[2], "single_moves": m[3],
        }));
    }
    rows
}

/// Table I over `count` simulated studies (seeds `seed`, `seed + 1`, …):
/// per bottle and column the mean accuracy ± its sd across studies, on the
/// features as they are (the paper's reading) and, beside it, z-scored.
pub fn run(seed: u64, count: usize, json: Option<&Path>) -> anyhow::Result<serde_json::Value> {
    let count = count.max(1);
    println!(
        "\n## Table I on the glove simulator ({count} simulated studies, seeds {seed}…{}; k = {K}, n_max = {N_MAX} frames, frames averaged to {RATE_HZ} Hz)\n",
        seed + count as u64 - 1
    );
    println!("Frame-wise accuracy, ours (mean ± sd over the studies) | the paper's:\n");
    let plain = studies(seed, count, false);
    let rows = print_table(&plain);
    println!();
    for (b, m) in plain.moves.iter().enumerate() {
        println!(
            "bottle {}: annealing relabelled {} of {} segments; {} of the {} labellings one label \
             away from the clustering's have no parse under the T-AOG",
            b + 1,
            m[0],
            m[1],
            m[2],
            m[3]
        );
    }
    println!(
        "\nThe same with every feature dimension z-scored over the bottle's demonstrations:\n"
    );
    let z_rows = print_table(&studies(seed, count, true));
    let report = serde_json::json!({
        "seed": seed, "studies": count, "k": K, "n_max": N_MAX,
        "rows": rows, "z_scored_rows": z_rows,
    });
    if let Some(path) = json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
        println!("\nwrote {}", path.display());
    }
    Ok(report)
}
