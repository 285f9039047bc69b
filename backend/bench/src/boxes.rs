//! `taskstudio bench boxes`: the box-handling study of the SCFG paper on
//! the simulator — every clip's detector probabilities parsed with the
//! three action grammars, the confusion matrix with the failure column X
//! printed beside the paper's Table IV, failures by clip length, the same
//! study with clips that end with the hand at rest, and the
//! paper's future work: rule probabilities re-estimated by EM on half of
//! the participants and tested on the other half.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;
use taskstudio_datasets::boxes::{
    BoxAction, Clip, GRAMMAR, StudyConfig, TERMINALS, simulate_study,
};
use taskstudio_learn::grammar::{Scfg, ScfgOptions, parse_scfg};
use taskstudio_learn::parse::{
    EarleyGrammar, EmConfig, Observations, RecognitionConfig, estimate, parse_weights,
};

/// The paper's Table IV (rows N, D, P; columns N, D, P, X).
const PAPER_TABLE_IV: [[f64; 4]; 3] = [
    [0.90, 0.07, 0.00, 0.02],
    [0.09, 0.81, 0.07, 0.03],
    [0.07, 0.23, 0.64, 0.05],
];

/// The order of the paper's tables.
const ORDER: [BoxAction; 3] = [BoxAction::NextBox, BoxAction::Drop, BoxAction::Place];

fn short(name: &str) -> &'static str {
    match name {
        "NEXTBOX" => "N",
        "DROP" => "D",
        "PLACE" => "P",
        _ => "X",
    }
}

/// A clip's detectors in the grammar's terminal order.
fn rows(g: &EarleyGrammar, clip: &Clip) -> Vec<Vec<f64>> {
    let columns: Vec<usize> = g
        .terminals()
        .iter()
        .map(|t| {
            TERMINALS
                .iter()
                .position(|c| c == t)
                .expect("a detector per terminal")
        })
        .collect();
    clip.detectors
        .iter()
        .map(|row| columns.iter().map(|&i| row[i]).collect())
        .collect()
}

/// What each clip was recognised as (`None`: X), and the seconds it took.
fn recognise(
    g: &Scfg,
    clips: &[&Clip],
    recognition: &RecognitionConfig,
) -> (Vec<Option<String>>, f64) {
    let compiled = EarleyGrammar::new(g, true).expect("the grammar compiles");
    let start = Instant::now();
    let seen = clips
        .iter()
        .map(|c| {
            let parse = parse_weights(&compiled, &rows(&compiled, c));
            parse
                .recognised(recognition)
                .then(|| parse.action.clone())
                .flatten()
        })
        .collect();
    (seen, start.elapsed().as_secs_f64())
}

/// counts[truth][seen] in the paper's order, X last.
fn matrix(clips: &[&Clip], seen: &[Option<String>]) -> [[u64; 4]; 3] {
    let mut m = [[0; 4]; 3];
    for (c, s) in clips.iter().zip(seen) {
        let row = ORDER
            .iter()
            .position(|a| *a == c.action)
            .expect("a known action");
        let col = s
            .as_deref()
            .and_then(|s| ORDER.iter().position(|a| a.name() == s))
            .unwrap_or(3);
        m[row][col] += 1;
    }
    m
}

fn accuracy(m: &[[u64; 4]; 3]) -> f64 {
    let right: u64 = (0..3).map(|i| m[i][i]).sum();
    let all: u64 = m.iter().flatten().sum();
    right as f64 / all.max(1) as f64
}

fn print_matrices(m: &[[u64; 4]; 3]) {
    println!("Counts (as Table III):\n");
    println!("| Gt \\ Ob | N | D | P | X | Sum |");
    println!("|---|---|---|---|---|---|");
    for (i, a) in ORDER.iter().enumerate() {
        let r = m[i];
        println!(
            "| {} | {} | {} | {} | {} | {} |",
            short(a.name()),
            r[0],
            r[1],
            r[2],
            r[3],
            r.iter().sum::<u64>()
        );
    }
    println!("\nFractions (as Table IV), ours | the paper's:\n");
    println!("| Gt \\ Ob | N | D | P | X |");
    println!("|---|---|---|---|---|");
    for (i, a) in ORDER.iter().enumerate() {
        let total = m[i].iter().sum::<u64>().max(1) as f64;
        let cells: Vec<String> = (0..4)
            .map(|j| {
                format!(
                    "{:.2} \\| {:.2}",
                    m[i][j] as f64 / total,
                    PAPER_TABLE_IV[i][j]
                )
            })
            .collect();
        println!("| {} | {} |", short(a.name()), cells.join(" | "));
    }
}

pub fn run(seed: u64, json: Option<&Path>) -> anyhow::Result<serde_json::Value> {
    let config = StudyConfig::default();
    let study = simulate_study(&config, seed);
    let (grammar, _) = parse_scfg(GRAMMAR, ScfgOptions::default())
        .map_err(|e| anyhow::anyhow!("the box grammar: {e:?}"))?;
    let recognition = RecognitionConfig::default();
    let clips: Vec<&Clip> = study.clips.iter().collect();
    let steps: usize = clips.iter().map(|c| c.detectors.len()).sum();
    println!("\n## The box-handling study (simulated; seed {seed})\n");
    println!(
        "{} participants × {} sets × 3 actions = {} clips, {steps} time steps of {} ms; \
         recognition threshold: mean ln probability per step ≥ {}.\n",
        config.participants,
        config.sets_per_participant,
        clips.len(),
        taskstudio_datasets::boxes::STEP_MS,
        recognition.min_logprob_per_step
    );
    let (seen, secs) = recognise(&grammar, &clips, &recognition);
    let m = matrix(&clips, &seen);
    print_matrices(&m);
    println!(
        "\nAccuracy {:.1} % (the paper: {:.1} %, 221 of 282); parsing {:.0} steps/s.",
        100.0 * accuracy(&m),
        100.0 * 221.0 / 282.0,
        steps as f64 / secs.max(1e-9)
    );

    // X by length: the paper sees more failures on lengthy demonstrations.
    let mut by_length: BTreeMap<usize, (u64, u64)> = BTreeMap::new();
    let mut lengths: Vec<usize> = clips.iter().map(|c| c.detectors.len()).collect();
    lengths.sort_unstable();
    let quartile = |q: usize| lengths[(lengths.len() - 1) * q / 4];
    let bounds = [quartile(1), quartile(2), quartile(3), usize::MAX];
    for (c, s) in clips.iter().zip(&seen) {
        let band = bounds
            .iter()
            .position(|&b| c.detectors.len() <= b)
            .unwrap_or(3);
        let e = by_length.entry(band).or_default();
        e.1 += 1;
        if s.is_none() {
            e.0 += 1;
        }
    }
    println!("\nFailures (X) by clip length:\n");
    println!("| steps | clips | X | X share |");
    println!("|---|---|---|---|");
    let mut low = lengths[0];
    for (band, (x, n)) in &by_length {
        let high = if *band == 3 {
            *lengths.last().unwrap_or(&0)
        } else {
            bounds[*band]
        };
        println!(
            "| {low}–{high} | {n} | {x} | {:.2} |",
            *x as f64 / (*n).max(1) as f64
        );
        low = high + 1;
    }

    // EM on participants 1–5, tested on 6–10.
    let half = config.participants / 2;
    let (train, test): (Vec<&Clip>, Vec<&Clip>) = clips.iter().partition(|c| c.participant < half);
    let untracked = EarleyGrammar::new(&grammar, false).expect("the grammar compiles");
    let inputs: Vec<Observations> = train
        .iter()
        .map(|c| Observations::Weights(rows(&untracked, c)))
        .collect();
    let em = estimate(&grammar, &inputs, &EmConfig::default(), &mut |_, _| true)
        .map_err(anyhow::Error::msg)?;
    let (before, _) = recognise(&grammar, &test, &recognition);
    let (after, _) = recognise(&em.grammar, &test, &recognition);
    let (m_before, m_after) = (matrix(&test, &before), matrix(&test, &after));
    println!(
        "\nEM on participants 1–{half} ({} clips, {} iterations: log-likelihood {:.1} → {:.1}); \
         tested on participants {}–{} ({} clips):\n",
        train.len(),
        em.log_likelihoods.len() - 1,
        em.log_likelihoods.first().copied().unwrap_or_default(),
        em.log_likelihoods.last().copied().unwrap_or_default(),
        half + 1,
        config.participants,
        test.len()
    );
    println!("| grammar | accuracy | X |");
    println!("|---|---|---|");
    for (name, m) in [("as written", &m_before), ("EM-estimated", &m_after)] {
        let x: u64 = m.iter().map(|r| r[3]).sum();
        println!("| {name} | {:.1} % | {x} |", 100.0 * accuracy(m));
    }
    // How much the matrix turns on where the clips end.
    let resting = StudyConfig {
        rest_after_ms: (300.0, 1000.0),
        ..StudyConfig::default()
    };
    let rest_study = simulate_study(&resting, seed);
    let rest_clips: Vec<&Clip> = rest_study.clips.iter().collect();
    let (rest_seen, _) = recognise(&grammar, &rest_clips, &recognition);
    let m_rest = matrix(&rest_clips, &rest_seen);
    println!(
        "\nThe same study with the hand at rest for 300–1000 ms before each clip ends \
         (the motion detectors die down, as in Table II's last rows):\n"
    );
    print_matrices(&m_rest);
    println!("\nAccuracy {:.1} %.", 100.0 * accuracy(&m_rest));
    let report = serde_json::json!({
        "seed": seed,
        "clips": clips.len(),
        "steps": steps,
        "order": ORDER.iter().map(|a| a.name()).collect::<Vec<_>>(),
        "counts": m,
        "accuracy": accuracy(&m),
        "paper_table_iv": PAPER_TABLE_IV,
        "ending_at_rest": {"counts": m_rest, "accuracy": accuracy(&m_rest)},
        "steps_per_second": steps as f64 / secs.max(1e-9),
        "em": {
            "log_likelihoods": em.log_likelihoods,
            "test_accuracy_before": accuracy(&m_before),
            "test_accuracy_after": accuracy(&m_after),
            "grammar": em.grammar.to_text(),
        },
    });
    if let Some(path) = json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
        println!("\nwrote {}", path.display());
    }
    Ok(report)
}
