//! `taskstudio bench symbols`: the learned-symbols paper's measurements on
//! the corridor simulator (§IV-B), beside the paper's: how many skills and
//! symbols the pipeline finds (robot: 3 skills, 5 symbols), change-point F1
//! against the simulator's truth (±0.5 s), what each symbol's scans were in
//! truth, and the random baselines of exact-match translation.
//!
//! Then [`crate::grounding`]: the instructions translated to symbols
//! (exact match, cross-validated) and planned in the test maps, with the
//! paper's sigmoid classifiers and with Gaussian ones.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::time::Instant;
use taskstudio_datasets::corridor::{self, CorpusSize, Demonstration, Scanner, Skill, lidar};
use taskstudio_learn::seq2seq::TrainSettings;
use taskstudio_learn::symbols::pipeline::{
    Learned, PipelineSettings, Trajectory, learn, terminal_scans,
};
use taskstudio_learn::symbols::segments::{change_point_matches, scores};
use taskstudio_learn::symbols::{KernelKind, OneClassSvm, SvmSettings};

use crate::grounding::{self, GroundingOptions};

#[derive(Debug, Clone)]
pub struct SymbolsOptions {
    pub seed: u64,
    pub size: CorpusSize,
    pub sweeps: usize,
    /// Where to write the scans and actions the peers' script reads
    /// (`scripts/bench_symbols_peers.py`).
    pub peers: Option<std::path::PathBuf>,
    pub grounding: GroundingOptions,
}

impl SymbolsOptions {
    /// The paper's 75 demonstrations, 150 Gibbs sweeps.
    pub fn full() -> Self {
        Self {
            seed: 2020,
            size: CorpusSize::default(),
            sweeps: 150,
            peers: None,
            grounding: GroundingOptions {
                repeats: 5,
                folds: 5,
                train: TrainSettings::default(),
                instructions: 5,
            },
        }
    }

    /// 30 demonstrations, 60 sweeps: a couple of minutes here.
    pub fn quick() -> Self {
        Self {
            seed: 2020,
            size: CorpusSize {
                per_location: 6,
                sentences: 365,
            },
            sweeps: 60,
            peers: None,
            grounding: GroundingOptions {
                repeats: 1,
                folds: 5,
                train: TrainSettings {
                    updates: 2000,
                    ..TrainSettings::default()
                },
                instructions: 3,
            },
        }
    }
}

/// The paper's robot numbers (§IV-B).
const PAPER_SKILLS: usize = 3;
const PAPER_SYMBOLS: usize = 5;

/// The trajectories the pipeline reads: actions, and the front 90° of each scan.
pub fn trajectories(demos: &[Demonstration]) -> Vec<Trajectory> {
    let maps = corridor::training_maps();
    let scanner = Scanner::default();
    demos
        .iter()
        .map(|d| {
            let map = corridor::map_named(&maps, &d.location)
                .expect("a demonstration's map is a training map");
            let scans = corridor::scans(map, d, &scanner)
                .into_iter()
                .map(|(row, scan)| {
                    (
                        row,
                        lidar::front(&scan).iter().map(|&v| f64::from(v)).collect(),
                    )
                })
                .collect();
            Trajectory {
                actions: d.drive.actions.clone(),
                scans,
            }
        })
        .collect()
}

/// Where skills end but the last: the change points. (A skill's end rather
/// than the next one's start, as the two differ by the standing still
/// between them, which segmenting does not see.)
fn skill_ends(ends: impl Iterator<Item = usize>) -> Vec<usize> {
    let mut ends: Vec<usize> = ends.collect();
    ends.pop();
    ends
}

/// Change-point precision, recall and F1 over all demonstrations, within `tolerance` rows.
pub fn changepoint_scores(
    demos: &[Demonstration],
    learned: &Learned,
    tolerance: usize,
) -> (f64, f64, f64) {
    let (mut m, mut t, mut p) = (0, 0, 0);
    for (d, segs) in demos.iter().zip(&learned.segments) {
        let truth = skill_ends(d.drive.segments.iter().map(|s| s.end));
        let predicted = skill_ends(segs.iter().map(|s| s.end));
        let (a, b, c) = change_point_matches(&truth, &predicted, tolerance);
        m += a;
        t += b;
        p += c;
    }
    scores(m, t, p)
}

const TRUTH_SKILLS: [Skill; 4] = [Skill::Straight, Skill::Left, Skill::Right, Skill::Idle];

/// For each learned skill, how many of its segments' rows were each true skill.
fn skill_confusion(demos: &[Demonstration], learned: &Learned) -> BTreeMap<usize, [usize; 4]> {
    let mut out: BTreeMap<usize, [usize; 4]> = BTreeMap::new();
    for (d, segs) in demos.iter().zip(&learned.segments) {
        for s in segs {
            let row = out.entry(s.skill).or_default();
            for t in &d.drive.skills[s.start..s.end] {
                row[TRUTH_SKILLS.iter().position(|x| x == t).unwrap_or(3)] += 1;
            }
        }
    }
    out
}

/// For each symbol, the simulator's terminal types of the segments it labels.
fn symbol_truth(
    demos: &[Demonstration],
    learned: &Learned,
) -> BTreeMap<u32, BTreeMap<String, usize>> {
    let mut out: BTreeMap<u32, BTreeMap<String, usize>> = BTreeMap::new();
    for (d, segs) in demos.iter().zip(&learned.segments) {
        for s in segs {
            let Some(id) = s.symbol else { continue };
            // The true segment whose end is nearest this one's.
            let truth = d
                .drive
                .segments
                .iter()
                .min_by_key(|t| t.end.abs_diff(s.end))
                .map_or("none".to_string(), |t| t.terminal.clone());
            *out.entry(id).or_default().entry(truth).or_default() += 1;
        }
    }
    out
}

/// The paper's "permutation with repetition" (1/L)^n, and the chance of one
/// uniformly drawn string of the longest length, (1/n)^L (design note §4).
pub fn random_baselines(symbols: usize, longest: usize) -> (f64, f64) {
    let (l, n) = (longest.max(1) as f64, symbols.max(1) as f64);
    ((1.0 / l).powf(n), (1.0 / n).powf(l))
}

pub fn run(options: &SymbolsOptions, json: Option<&Path>) -> anyhow::Result<serde_json::Value> {
    let started = Instant::now();
    let demos = corridor::corpus(options.size, options.seed);
    let trajectories = trajectories(&demos);
    let mut settings = PipelineSettings::default();
    settings.hmm.sweeps = options.sweeps;
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let learned = learn(&trajectories, &settings, &mut rng)?;
    let learn_seconds = started.elapsed().as_secs_f64();
    let tolerance = (0.5 * settings.rate_hz).round() as usize;
    let (precision, recall, f1) = changepoint_scores(&demos, &learned, tolerance);
    let longest = learned.sequences.iter().map(Vec::len).max().unwrap_or(0);
    let (paper_baseline, chance) = random_baselines(learned.symbols.len(), longest);
    let truth = symbol_truth(&demos, &learned);
    let (pairs, dropped, off_kept) = grounding::pairs(&demos, &learned);
    let accuracies = grounding::exact_match(&pairs, &options.grounding, options.seed);
    let exact = grounding::mean_sd(&accuracies);
    let translator = grounding::final_translator(&pairs, &options.grounding, options.seed);
    let sigmoid: HashMap<u32, OneClassSvm> = learned
        .symbols
        .iter()
        .map(|s| (s.id, s.classifier.clone()))
        .collect();
    let gaussian = SvmSettings {
        kernel: KernelKind::Rbf,
        ..settings.svm
    };
    let rbf: HashMap<u32, OneClassSvm> = learned
        .symbols
        .iter()
        .map(|s| Ok((s.id, gaussian.fit(&s.points)?)))
        .collect::<Result<_, taskstudio_learn::symbols::SvmError>>()?;
    let planned_sigmoid =
        grounding::planning(&translator, &sigmoid, &options.grounding, options.seed);
    let planned_rbf = grounding::planning(&translator, &rbf, &options.grounding, options.seed);
    let success = |t: &BTreeMap<&str, grounding::Outcome>| -> BTreeMap<String, f64> {
        t.iter()
            .map(|(k, o)| (k.to_string(), o.successes as f64 / o.tries.max(1) as f64))
            .collect()
    };
    println!(
        "\n## Learned symbols on the corridor simulator ({} demonstrations at {} locations, seed {}; {} Gibbs sweeps, L = {})\n",
        demos.len(),
        corridor::training_maps().len(),
        options.seed,
        options.sweeps,
        settings.hmm.states
    );
    println!("| measure | ours | the paper's (robot, §IV-B) |");
    println!("|---|---|---|");
    println!("| skills | {} | {PAPER_SKILLS} |", learned.skills.len());
    println!(
        "| symbols (DBSCAN ε = {}, support {}, merged at {:.0} %) | {} | {PAPER_SYMBOLS} |",
        settings.eps,
        settings.min_samples,
        settings.merge_at * 100.0,
        learned.symbols.len()
    );
    println!(
        "| change-point F1 (±{tolerance} rows = 0.5 s) | {f1:.3} (precision {precision:.3}, recall {recall:.3}) | – |"
    );
    println!("| longest symbol sequence | {longest} | 3 |");
    println!(
        "| random baseline, the paper's (1/L)^n | {:.3} % | 0.41 % |",
        paper_baseline * 100.0
    );
    println!(
        "| random baseline, one string of length L, (1/n)^L | {:.3} % | – |",
        chance * 100.0
    );
    let g = &options.grounding;
    println!(
        "| instructions kept by the cleaning | {} of {} ({} off-task kept) | 270 of 300 (NPS) |",
        pairs.len(),
        pairs.len() + dropped,
        off_kept
    );
    println!(
        "| exact-match translation, {} × {}-fold ({} updates, hidden {}, learned embeddings: no GloVe here) | {:.2} ± {:.2} % | 75.71 ± 0.37 % |",
        g.repeats, g.folds, g.train.updates, g.train.hidden, exact.0, exact.1
    );
    let kernels = [
        ("sigmoid (the paper's)", &planned_sigmoid),
        ("Gaussian", &planned_rbf),
    ];
    for (kernel, table) in kernels {
        let (ok, tries) = table
            .values()
            .fold((0, 0), |(a, b), o| (a + o.successes, b + o.tries));
        println!(
            "| planning success in unseen maps, {kernel} classifiers | {ok} of {tries} | 3 of 3 commands |"
        );
    }
    for (kernel, table) in kernels {
        println!("\nPlanning in the test maps per instruction type, {kernel} classifiers:\n");
        println!(
            "| instruction type | tries | reached the goal | translated to no known symbol | a symbol no pose satisfies | ended elsewhere (mean metres off) |"
        );
        println!("|---|---|---|---|---|---|");
        for (behaviour, o) in table {
            println!(
                "| {behaviour} | {} | {} | {} | {} | {} ({:.1}) |",
                o.tries,
                o.successes,
                o.no_symbols,
                o.unsatisfiable,
                o.elsewhere,
                o.elsewhere_metres
            );
        }
    }
    println!("\nRows of each learned skill (after the 0.5 s rule) by the simulator's truth:\n");
    let confusion = skill_confusion(&demos, &learned);
    println!(
        "| skill | {} |",
        TRUTH_SKILLS
            .iter()
            .map(|s| s.key())
            .collect::<Vec<_>>()
            .join(" | ")
    );
    println!("|---|{}", "---|".repeat(TRUTH_SKILLS.len()));
    for (skill, counts) in &confusion {
        println!(
            "| {skill} | {} |",
            counts
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    println!(
        "\nEach symbol's segments by the simulator's truth of what the robot faced at their end:\n"
    );
    println!(
        "| symbol | skill | scans | its classifier accepts of its scans | segments by truth |"
    );
    println!("|---|---|---|---|---|");
    let mut symbol_rows = Vec::new();
    for s in &learned.symbols {
        let by = truth.get(&s.id).cloned().unwrap_or_default();
        let text: Vec<String> = by.iter().map(|(k, v)| format!("{k} {v}")).collect();
        let own = s.classifier.acceptance(&s.points);
        println!(
            "| {} | {} | {} | {:.0} % | {} |",
            s.id,
            s.skill,
            s.points.len(),
            own * 100.0,
            text.join(", ")
        );
        symbol_rows.push(json!({"id": s.id, "skill": s.skill, "scans": s.points.len(), "accepts_own": own, "truth": by}));
    }
    println!(
        "\n({learn_seconds:.1} s to learn, {:.1} s in all)",
        started.elapsed().as_secs_f64()
    );
    if let Some(dir) = &options.peers {
        write_peers(
            dir,
            &demos,
            &trajectories,
            &learned,
            &settings,
            (precision, recall, f1, learn_seconds),
        )?;
        println!("(the peers' inputs are in {})", dir.display());
    }
    let report = json!({
        "seed": options.seed,
        "demonstrations": demos.len(),
        "skills": learned.skills.len(),
        "symbols": learned.symbols.len(),
        "symbol_table": symbol_rows,
        "changepoint_f1": f1,
        "changepoint": {"precision": precision, "recall": recall, "f1": f1, "tolerance_rows": tolerance},
        "random_baseline": paper_baseline,
        "random_baseline_chance": chance,
        "exact_match": {"mean": exact.0, "sd": exact.1, "repeats": accuracies},
        "planning_success": success(&planned_sigmoid),
        "planning_success_gaussian": success(&planned_rbf),
        "instructions": {"kept": pairs.len(), "dropped": dropped, "off_task_kept": off_kept},
        "paper": {"skills": PAPER_SKILLS, "symbols": PAPER_SYMBOLS, "exact_match": {"mean": 75.71, "sd": 0.37}, "random_baseline": 0.0041},
    });
    if let Some(path) = json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
    }
    Ok(report)
}

/// The inputs of `scripts/bench_symbols_peers.py`: each skill's terminal
/// scans as `skill-K.csv`, the DBSCAN settings in `meta.json`, and every
/// demonstration's actions and true change points in `changepoints.json`.
fn write_peers(
    dir: &Path,
    demos: &[Demonstration],
    trajectories: &[Trajectory],
    learned: &Learned,
    settings: &PipelineSettings,
    (precision, recall, f1, seconds): (f64, f64, f64, f64),
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    // Files of an earlier run's skills would be read as this run's.
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with("skill-") && n.ends_with(".csv"))
        {
            std::fs::remove_file(path)?;
        }
    }
    let mut skills = Vec::new();
    for &skill in &learned.skills {
        let mut text = String::new();
        for (t, segs) in trajectories.iter().zip(&learned.segments) {
            for s in segs.iter().filter(|s| s.skill == skill) {
                for scan in terminal_scans(t, s.end, settings.window) {
                    let row: Vec<String> = scan.iter().map(|v| format!("{v}")).collect();
                    text.push_str(&row.join(","));
                    text.push('\n');
                }
            }
        }
        if !text.is_empty() {
            std::fs::write(dir.join(format!("skill-{skill}.csv")), text)?;
            skills.push(skill);
        }
    }
    std::fs::write(
        dir.join("meta.json"),
        serde_json::to_string(
            &json!({"eps": settings.eps, "min_samples": settings.min_samples, "skills": skills}),
        )?,
    )?;
    let tolerance = (0.5 * settings.rate_hz).round() as usize;
    let demonstrations: Vec<serde_json::Value> = demos
        .iter()
        .map(|d| json!({"actions": d.drive.actions, "truth": skill_ends(d.drive.segments.iter().map(|s| s.end))}))
        .collect();
    std::fs::write(
        dir.join("changepoints.json"),
        serde_json::to_string(&json!({
            "tolerance_rows": tolerance,
            "demonstrations": demonstrations,
            "ours": {"precision": precision, "recall": recall, "f1": f1, "seconds": seconds},
        }))?,
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_baselines() {
        // NPS: 3 tokens, length 2: (1/2)^3 = 12.5 %; Movo: 5 tokens, length 3: (1/3)^5 = 0.41 %.
        let (paper, chance) = random_baselines(3, 2);
        assert!((paper - 0.125).abs() < 1e-12 && (chance - 1.0 / 9.0).abs() < 1e-12);
        assert!((random_baselines(5, 3).0 - 0.004115).abs() < 1e-6);
    }
}
