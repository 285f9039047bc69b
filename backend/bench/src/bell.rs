//! The logic-words paper's bell task (§4, Fig. 13, Table 2): an LSTM
//! trained on sequences of instructions and (synthesised) two-arm
//! trajectories, then run closed-loop on fresh sequences; an episode
//! succeeds when the RMSE per step per joint during the action is under
//! 0.04, and a situation is "appropriately learned" when it succeeds more
//! than 7 times in 10 (§4.3). Table 2: the choice made where several
//! actions are correct.
//!
//! The paper trains 512 fixed sequences of 8 episodes for 10,000 full-batch
//! updates at 100–700 units; its arm trajectories were recorded on a real
//! robot and are not public, so ours are cosine bumps (`datasets`), and the
//! numbers are not comparable (design note §5). `--quick` trains 100 units
//! for 3,000 updates of 32 fresh sequences of 6 episodes, joint noise 0.02.
//! With `--json`, Fig. 14's PCA plots of the largest model's memory cells
//! are written beside the report.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::path::Path;
use taskstudio_datasets::logic_words::Colour;
use taskstudio_datasets::logic_words::bell::{
    self, Adverb, Bells, Objective, SequenceConfig, Situation, Verb,
};
use taskstudio_datasets::logic_words::bell_score::{
    BellOutcome, action_name, cells_after_instructions, evaluate, summarise,
};
use taskstudio_datasets::logic_words::instruct::bell_training_batch;
use taskstudio_learn::rnn::{Adam, Cell, Lstm, train_step};

#[derive(Debug, Clone)]
pub struct BellOptions {
    pub hidden_sizes: Vec<usize>,
    pub cell: Cell,
    pub updates: usize,
    pub batch: usize,
    pub episodes_per_sequence: usize,
    pub lr: f32,
    pub beta1: f32,
    /// SD of the Gaussian noise on the training joints (the bell task's is
    /// not given; the flag task's is 0.02, §3.2, and without it the network
    /// learns to continue a motion it is shown rather than to start one).
    pub noise_sd: f64,
    pub seed: u64,
    pub trials: usize,
}

impl BellOptions {
    pub fn quick() -> BellOptions {
        BellOptions {
            hidden_sizes: vec![100],
            cell: Cell::Peephole,
            updates: 3_000,
            batch: 32,
            episodes_per_sequence: 6,
            lr: 3e-3,
            beta1: 0.95,
            noise_sd: 0.02,
            seed: 2017,
            trials: 10,
        }
    }
}

/// Trains one model; `progress(update, loss)` every 100 updates.
pub fn train(
    options: &BellOptions,
    hidden: usize,
    allowed: &[Situation],
    progress: &mut dyn FnMut(usize, f64),
) -> Lstm {
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed ^ ((hidden as u64) << 8));
    let outputs = 2 * bell::ARM_JOINTS;
    let mut model = Lstm::new(options.cell, bell::STEP_SIZE, hidden, outputs, &mut rng);
    let mut adam = Adam::new(options.lr);
    adam.beta1 = options.beta1;
    let config = SequenceConfig {
        episodes: options.episodes_per_sequence,
        noise_sd: options.noise_sd,
        ..SequenceConfig::default()
    };
    for update in 1..=options.updates {
        let b = bell_training_batch(&mut rng, &config, allowed, options.batch);
        let loss = train_step(&mut model, &mut adam, &b);
        if update % 100 == 0 || update == options.updates {
            progress(update, loss);
        }
    }
    model
}

/// Trains and scores each hidden size; prints Fig. 13's and Table 2's tables beside the paper's.
pub fn run(options: &BellOptions, json_out: Option<&Path>) -> anyhow::Result<serde_json::Value> {
    let started = std::time::Instant::now();
    let all = bell::situations();
    println!(
        "\n## The bell task (Fig. 13): situations appropriately learned (> 7 of 10 trials, RMSE < 0.04), {:?} cell, {} updates of {} sequences\n",
        options.cell, options.updates, options.batch
    );
    println!(
        "| hidden | one (of 72) | and (of 144) | or (of 144) | not (of 72) | median RMSE of a miss | final loss | train s |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let mut by_size = serde_json::Map::new();
    let mut last_summary = json!(null);
    let mut train_seconds = 0.0;
    let largest = options.hidden_sizes.iter().copied().max().unwrap_or(0);
    let mut largest_model = None;
    for &h in &options.hidden_sizes {
        let t0 = std::time::Instant::now();
        let mut last = f64::NAN;
        let model = train(options, h, &all, &mut |u, loss| {
            last = loss;
            if u % 1000 == 0 {
                eprintln!("  H={h}: update {u}, loss {loss:.4}");
            }
        });
        let seconds = t0.elapsed().as_secs_f64();
        train_seconds += seconds;
        let mut rng = ChaCha8Rng::seed_from_u64(options.seed.wrapping_add(1));
        let summary = summarise(&evaluate(&model, options.trials, &all, &mut rng));
        let n = |k: &str| summary["appropriately_learned"][k].as_u64().unwrap_or(0);
        let miss = summary["median_miss_rmse"]
            .as_object()
            .map(|m| {
                m.iter()
                    .map(|(k, v)| format!("{k} {:.3}", v.as_f64().unwrap_or(f64::NAN)))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_default();
        println!(
            "| {h} | {} | {} | {} | {} | {miss} | {last:.4} | {seconds:.0} |",
            n("one"),
            n("and"),
            n("or"),
            n("not")
        );
        if h == largest {
            last_summary = summary.clone();
            largest_model = Some(model);
        }
        by_size.insert(h.to_string(), summary);
    }
    println!(
        "\nThe paper (Fig. 13, 10 seeds, 512 recorded sequences × 10,000 updates): learning improves with size, 500 and 700 units alike; no numbers in the text. Our trajectories are synthesised: not comparable."
    );
    println!(
        "\n## Table 2: the choice made where several actions are correct (largest size here)\n"
    );
    println!("| kind | choice 1 | choice 2 | choice 3 | failure | paper |");
    println!("|---|---|---|---|---|---|");
    let paper = [
        ("a", "49.2 / 42.9 / – / 7.9"),
        ("b", "50.0 / 44.4 / – / 5.6"),
        ("c", "29.1 / 29.4 / 36.6 / 5.0"),
    ];
    for (kind, theirs) in paper {
        let row = &last_summary["ambiguous_choice"][kind];
        let pct = |k: &str| match row[k].as_f64() {
            Some(v) => format!("{:.1} %", v * 100.0),
            None if k == "choice_3" && kind != "c" => "–".into(),
            None => "0.0 %".into(),
        };
        println!(
            "| ({kind}) | {} | {} | {} | {} | {theirs} |",
            pct("choice_1"),
            pct("choice_2"),
            pct("choice_3"),
            pct("failure")
        );
    }
    let report = json!({
        "hidden_sizes": options.hidden_sizes,
        "totals": bell::count_by_type(&all),
        "appropriately_learned": by_size.iter().map(|(h, s)| (h.clone(), s["appropriately_learned"].clone())).collect::<serde_json::Map<_, _>>(),
        "trial_success": by_size.iter().map(|(h, s)| (h.clone(), s["trial_success"].clone())).collect::<serde_json::Map<_, _>>(),
        "ambiguous_choice": last_summary["ambiguous_choice"],
        // The interface names this `or_choice`, as the flag bench does.
        "or_choice": last_summary["ambiguous_choice"],
        "train_seconds": train_seconds,
        "seconds": started.elapsed().as_secs_f64(),
    });
    if let Some(path) = json_out {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
        if let Some(model) = &largest_model {
            for plot in pca_plots(model, options.seed, path)? {
                println!("wrote {}", plot.display());
            }
        }
    }
    Ok(report)
}

/// The bells red, green, blue from left to right (Fig. 14's right panel).
const RGB: Bells = Bells([Colour::Red, Colour::Green, Colour::Blue]);

/// Fig. 14 as two SVG scatters beside `json_path`, the bells RGB: the
/// memory cells after "hit (one colour, or two joined by or) slowly",
/// coloured by the objective; and after "hit red or blue slowly" in many
/// contexts, coloured by the action the robot then took (the paper's arch,
/// HIT-L / HIT-R, unstable at the top).
fn pca_plots(model: &Lstm, seed: u64, json_path: &Path) -> anyhow::Result<Vec<std::path::PathBuf>> {
    let rgb: Vec<Situation> = bell::situations()
        .into_iter()
        .filter(|s| s.bells == RGB)
        .collect();
    let hit_slowly = |s: &Situation| {
        s.instruction.verb == Verb::Hit
            && s.instruction.adverb == Adverb::Slowly
            && matches!(
                s.instruction.objective,
                Objective::One(_) | Objective::Or(..)
            )
    };
    let objective: Vec<Situation> = rgb.iter().copied().filter(hit_slowly).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_add(2));
    let left = cells_after_instructions(model, &objective, 40, &mut rng, &|_| true);
    let or_red_blue = |s: &Situation| {
        hit_slowly(s) && s.instruction.objective == Objective::Or(Colour::Red, Colour::Blue)
    };
    // One episode in 72 is the instruction: some 1,000 runs give ~100 contexts.
    let right = cells_after_instructions(model, &rgb, 1_000, &mut rng, &or_red_blue);
    let mut written = Vec::new();
    for (suffix, title, states, by_action) in [
        (
            "pca-objective",
            "Cells after \"hit (objective) slowly\", bells RGB, by objective",
            &left,
            false,
        ),
        (
            "pca-or",
            "Cells after \"hit red or blue slowly\" in many contexts, by the action taken",
            &right,
            true,
        ),
    ] {
        let rows: Vec<Vec<f32>> = states.iter().map(|s| s.cells.clone()).collect();
        if rows.len() < 2 {
            continue;
        }
        let pcs = taskstudio_learn::rnn::pca::components(&rows);
        let points: Vec<([f64; 2], String)> = states
            .iter()
            .map(|s| {
                let group = if by_action {
                    match s.outcome {
                        BellOutcome::Success { answer } => {
                            action_name(&s.situation.answers()[answer])
                        }
                        BellOutcome::Failure { .. } => "unstable (missed)".to_string(),
                    }
                } else {
                    let w = s.situation.instruction.words();
                    w[1..w.len() - 1].join(" ")
                };
                (pcs.project(&s.cells), group)
            })
            .collect();
        let path = json_path.with_extension(format!("{suffix}.svg"));
        std::fs::write(&path, crate::pca::scatter_svg(title, &points))?;
        written.push(path);
    }
    Ok(written)
}
