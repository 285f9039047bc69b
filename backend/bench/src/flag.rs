//! The logic-words paper's flag task (§3, Fig. 4): an LSTM trained on
//! sequences of instructions and arm motion, then run closed-loop on fresh
//! sequences, each situation scored on up to 10 trials; a situation is
//! "appropriately learned" when it succeeds more than 7 times in 10 (§3.3).
//! Also the arm chosen for OR with two answers (§3.4: left 45.4 %, right
//! 52.5 %, neither 2.1 % at 300 units).
//!
//! The paper trains 2,048 fixed sequences for 10,000 full-batch updates
//! (about a day per run here, design note §7); `--quick` is the design
//! note's reduced configuration: 64 fresh sequences of 6 episodes per
//! update, lr 3e-3, 5,000 updates at 64 units.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::path::Path;
use taskstudio_datasets::logic_words::evaluate::{cells_after_instructions, evaluate, summarise};
use taskstudio_datasets::logic_words::flag::{self, SequenceConfig, Situation};
use taskstudio_datasets::logic_words::instruct::training_batch;
use taskstudio_datasets::logic_words::split::{Removed, held_out, split};
use taskstudio_learn::rnn::{Adam, Cell, Lstm, train_step};

/// What one run trains.
#[derive(Debug, Clone)]
pub struct FlagOptions {
    pub hidden_sizes: Vec<usize>,
    pub cell: Cell,
    pub updates: usize,
    pub batch: usize,
    pub episodes_per_sequence: usize,
    pub lr: f32,
    pub beta1: f32,
    pub noise_sd: f64,
    pub seed: u64,
    /// Trials per situation at evaluation.
    pub trials: usize,
}

impl FlagOptions {
    /// The design note's reduced configuration (§7): minutes, not days.
    pub fn quick() -> FlagOptions {
        FlagOptions {
            hidden_sizes: vec![64],
            cell: Cell::Peephole,
            updates: 5_000,
            batch: 64,
            episodes_per_sequence: 6,
            lr: 3e-3,
            beta1: 0.95,
            noise_sd: 0.02,
            seed: 2017,
            trials: 10,
        }
    }
}

/// Trains one model; `progress(update, loss)` after every 100 updates.
pub fn train(
    options: &FlagOptions,
    hidden: usize,
    allowed: &[Situation],
    progress: &mut dyn FnMut(usize, f64),
) -> Lstm {
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed ^ hidden as u64);
    let mut model = Lstm::new(options.cell, flag::STEP_SIZE, hidden, 2, &mut rng);
    let mut adam = Adam::new(options.lr);
    adam.beta1 = options.beta1;
    let config = SequenceConfig {
        episodes: options.episodes_per_sequence,
        noise_sd: options.noise_sd,
        ..SequenceConfig::default()
    };
    for update in 1..=options.updates {
        let batch = training_batch(&mut rng, &config, allowed, options.batch);
        let loss = train_step(&mut model, &mut adam, &batch);
        if update % 100 == 0 || update == options.updates {
            progress(update, loss);
        }
    }
    model
}

/// Trains and evaluates each hidden size; prints Fig. 4's table beside the paper's.
pub fn run(options: &FlagOptions, json_out: Option<&Path>) -> anyhow::Result<serde_json::Value> {
    let started = std::time::Instant::now();
    let all = flag::situations();
    let totals = flag::count_by_type(&all);
    let mut by_size = serde_json::Map::new();
    let mut or_choice = json!(null);
    println!(
        "\n## The flag task (Fig. 4): situations appropriately learned (> 7 of 10 trials), {:?} cell, {} updates of {} sequences, joint noise {}\n",
        options.cell, options.updates, options.batch, options.noise_sd
    );
    println!(
        "| hidden | one (of 192) | and (of 192) | or, one answer (of 144) | or, two answers (of 48) | final loss | train s |"
    );
    println!("|---|---|---|---|---|---|---|");
    let mut train_seconds = 0.0;
    let mut last_model = None;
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
        let l = &summary["appropriately_learned"];
        let n = |k: &str| l[k].as_u64().unwrap_or(0);
        println!(
            "| {h} | {} | {} | {} | {} | {last:.4} | {seconds:.0} |",
            n("one"),
            n("and"),
            n("or_unique"),
            n("or_ambiguous")
        );
        or_choice = summary["or_choice"].clone();
        by_size.insert(h.to_string(), summary);
        last_model = Some(model);
    }
    println!(
        "\nThe paper (Fig. 4, 10 seeds, 2,048 sequences × 10,000 updates): types 1–3 \"mostly\" learned at every size; type 4 rises with size; no numbers in the text."
    );
    println!(
        "OR with two answers, arm moved (largest size here): left {:.1} %, right {:.1} %, neither {:.1} % (paper at 300 units: 45.4 / 52.5 / 2.1 %).",
        or_choice["left"].as_f64().unwrap_or(0.0) * 100.0,
        or_choice["right"].as_f64().unwrap_or(0.0) * 100.0,
        or_choice["neither"].as_f64().unwrap_or(0.0) * 100.0
    );
    let report = json!({
        "hidden_sizes": options.hidden_sizes,
        "totals": totals,
        "appropriately_learned": by_size.iter().map(|(h, s)| (h.clone(), s["appropriately_learned"].clone())).collect::<serde_json::Map<_, _>>(),
        "trial_success": by_size.iter().map(|(h, s)| (h.clone(), s["trial_success"].clone())).collect::<serde_json::Map<_, _>>(),
        "or_choice": or_choice,
        "train_seconds": train_seconds,
        "seconds": started.elapsed().as_secs_f64(),
    });
    if let Some(path) = json_out {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
        if let Some(model) = &last_model {
            for plot in pca_plots(model, options.seed, path)? {
                println!("wrote {}", plot.display());
            }
        }
    }
    Ok(report)
}

/// What a PCA plot colours its points by.
type Grouping = fn(&Situation) -> String;

/// The PCA of the memory cells after each instruction (Figs. 6–9), as two
/// SVG scatters beside `json_path`: coloured by verb and truth value, and by
/// the instruction's type.
fn pca_plots(model: &Lstm, seed: u64, json_path: &Path) -> anyhow::Result<Vec<std::path::PathBuf>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_add(2));
    let states = cells_after_instructions(model, &flag::situations(), 100, &mut rng);
    let rows: Vec<Vec<f32>> = states.iter().map(|(_, c)| c.clone()).collect();
    let pcs = taskstudio_learn::rnn::pca::components(&rows);
    let mut written = Vec::new();
    let plots: [(&str, &str, Grouping); 2] = [
        (
            "pca-verb",
            "Memory cells after the instruction, by verb and truth value",
            |s| {
                let w = s.instruction.words();
                w[w.len() - 2..].join(" ")
            },
        ),
        (
            "pca-type",
            "Memory cells after the instruction, by its type",
            |s| s.kind().key().to_string(),
        ),
    ];
    for (suffix, title, group) in plots {
        let points: Vec<([f64; 2], String)> = states
            .iter()
            .map(|(s, c)| (pcs.project(c), group(s)))
            .collect();
        let path = json_path.with_extension(format!("{suffix}.svg"));
        std::fs::write(&path, crate::pca::scatter_svg(title, &points))?;
        written.push(path);
    }
    Ok(written)
}

/// Fig. 10 (§3.6): trained without Table 1's held-out situations, how many
/// of those unseen situations each size handles (> 7 of 10 trials), per type.
pub fn generalisation(
    options: &FlagOptions,
    removed: Removed,
    json_out: Option<&Path>,
) -> anyhow::Result<serde_json::Value> {
    let (train_on, held) = split(removed);
    let unseen_totals = flag::count_by_type(&held);
    let n_of = |k: &str| unseen_totals.get(k).copied().unwrap_or(0);
    println!(
        "\n## Generalisation (Fig. 10): {} % of the situations held out ({}), unseen situations appropriately learned\n",
        removed.percent(),
        if removed == Removed::Quarter {
            "Table 1's cells"
        } else {
            "Table 1's and one more per group, ours"
        }
    );
    println!(
        "| hidden | one (of {}) | and (of {}) | or, one answer (of {}) | or, two answers (of {}) | train s |",
        n_of("one"),
        n_of("and"),
        n_of("or_unique"),
        n_of("or_ambiguous")
    );
    println!("|---|---|---|---|---|---|");
    let all = flag::situations();
    let mut by_size = serde_json::Map::new();
    for &h in &options.hidden_sizes {
        let t0 = std::time::Instant::now();
        let model = train(options, h, &train_on, &mut |_, _| {});
        let seconds = t0.elapsed().as_secs_f64();
        let mut rng = ChaCha8Rng::seed_from_u64(options.seed.wrapping_add(1));
        let mut tally = evaluate(&model, options.trials, &all, &mut rng);
        tally.retain(|_, (s, _)| held_out(s, removed));
        let summary = summarise(&tally);
        let n = |k: &str| summary["appropriately_learned"][k].as_u64().unwrap_or(0);
        println!(
            "| {h} | {} | {} | {} | {} | {seconds:.0} |",
            n("one"),
            n("and"),
            n("or_unique"),
            n("or_ambiguous")
        );
        by_size.insert(h.to_string(), summary["appropriately_learned"].clone());
    }
    println!(
        "\nThe paper (§3.6, 100–300 units): at 50 % removed, types 2–4 handled for many unseen situations and type 1 for about a third (chance); at 25 %, over 80 % of unseen type-1 situations."
    );
    let report = json!({
        "removed_percent": removed.percent(),
        "hidden_sizes": options.hidden_sizes,
        "unseen_totals": unseen_totals,
        "unseen_learned": by_size,
    });
    if let Some(path) = json_out {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use taskstudio_datasets::logic_words::flag::{Outcome, SituationType};

    /// The test-sized run: one-objective instructions only, a small
    /// network, three episodes a sequence; 3,000 updates take about 15 s
    /// optimised (the dev profile optimises the learner for this).
    #[test]
    fn a_test_sized_run_learns_the_one_objective_instructions() {
        let one: Vec<Situation> = flag::situations()
            .into_iter()
            .filter(|s| s.kind() == SituationType::One)
            .collect();
        let options = FlagOptions {
            hidden_sizes: vec![48],
            updates: 3_000,
            batch: 32,
            episodes_per_sequence: 3,
            lr: 0.02,
            beta1: 0.9,
            seed: 1,
            ..FlagOptions::quick()
        };
        let model = train(&options, 48, &one, &mut |_, _| {});
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let tally = evaluate(&model, options.trials, &one, &mut rng);
        let outcomes: Vec<&Outcome> = tally.values().flat_map(|(_, o)| o).collect();
        let ok = outcomes
            .iter()
            .filter(|o| matches!(o, Outcome::Success { .. }))
            .count();
        // Every one-objective situation was tried, 10 times each.
        assert_eq!(tally.len(), 192);
        assert_eq!(outcomes.len(), 1920);
        let rate = ok as f64 / outcomes.len() as f64;
        assert!(rate >= 0.95, "one-objective success {ok}/1920 = {rate:.3}");
        let learned = summarise(&tally)["appropriately_learned"]["one"].as_u64();
        assert!(
            learned >= Some(182),
            "{learned:?} of 192 appropriately learned"
        );
    }
}
