//! The second half of `taskstudio bench symbols`: instructions translated
//! to learned symbols (§III-B, 5-fold exact match, repeated, beside the
//! paper's 75.71 ± 0.37 %), and the translations planned in maps never
//! seen in training (§III-C): success when the planned path ends within
//! 0.5 m and 20° of where the simulator's own driver ends the instructed
//! behaviour in that map (design note §8).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::{BTreeMap, HashMap};
use taskstudio_datasets::corridor::plan::{Lattice, Node, PlanError, plan_symbols};
use taskstudio_datasets::corridor::{
    self, Behaviour, Demonstration, Driver, Scanner, drive, instructions, keep,
};
use taskstudio_learn::seq2seq::{
    Pair, TrainSettings, Translator, cross_validate, train, vocabularies,
};
use taskstudio_learn::symbols::OneClassSvm;
use taskstudio_learn::symbols::pipeline::Learned;

#[derive(Debug, Clone)]
pub struct GroundingOptions {
    pub repeats: usize,
    pub folds: usize,
    pub train: TrainSettings,
    /// Instructions drawn per behaviour and test map.
    pub instructions: usize,
}

/// The sentences the cleaning keeps, each with its demonstration's symbols;
/// and how many were dropped, and how many off-task ones were kept.
pub fn pairs(demos: &[Demonstration], learned: &Learned) -> (Vec<Pair>, usize, usize) {
    let (mut out, mut dropped, mut off_kept) = (Vec::new(), 0, 0);
    for (d, sequence) in demos.iter().zip(&learned.sequences) {
        let target: Vec<String> = sequence.iter().map(u32::to_string).collect();
        for i in &d.instructions {
            if keep(&i.text) {
                off_kept += usize::from(!i.on_task);
                out.push(Pair {
                    source: i.text.clone(),
                    target: target.clone(),
                });
            } else {
                dropped += 1;
            }
        }
    }
    (out, dropped, off_kept)
}

/// Mean and population standard deviation, in per cent.
pub fn mean_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len().max(1) as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    (mean * 100.0, var.sqrt() * 100.0)
}

/// Exact match of `repeats` runs of k-fold cross-validation.
pub fn exact_match(pairs: &[Pair], options: &GroundingOptions, seed: u64) -> Vec<f64> {
    (0..options.repeats)
        .map(|r| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed + r as u64);
            let started = std::time::Instant::now();
            let accuracy = cross_validate(
                pairs,
                options.folds,
                &options.train,
                None,
                &mut rng,
                &mut |f, n| {
                    eprintln!(
                        "  translation: repeat {}, fold {f} of {n} ({:.0} s)",
                        r + 1,
                        started.elapsed().as_secs_f64()
                    );
                },
            );
            eprintln!(
                "  translation: repeat {} exact match {:.1} %",
                r + 1,
                accuracy * 100.0
            );
            accuracy
        })
        .collect()
}

/// The translator trained on every pair, the one planning uses.
pub fn final_translator(pairs: &[Pair], options: &GroundingOptions, seed: u64) -> Translator {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    train(
        pairs,
        &vocabularies(pairs),
        &options.train,
        None,
        &mut rng,
        &mut |_, _| {},
    )
}

/// What became of one instruction type's tries.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outcome {
    pub tries: usize,
    pub successes: usize,
    /// Translations to nothing.
    pub no_symbols: usize,
    /// A symbol no reachable pose satisfies.
    pub unsatisfiable: usize,
    /// Plans that ended away from the goal, and their mean distance from it.
    pub elsewhere: usize,
    pub elsewhere_metres: f64,
}

/// Planning outcomes per behaviour, with `classifiers` standing for the
/// learned symbols (by id).
pub fn planning(
    translator: &Translator,
    classifiers: &HashMap<u32, OneClassSvm>,
    options: &GroundingOptions,
    seed: u64,
) -> BTreeMap<&'static str, Outcome> {
    let lattice = Lattice::default();
    let scanner = Scanner::default();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out: BTreeMap<&'static str, Outcome> = BTreeMap::new();
    for map in corridor::test_maps() {
        // Scans and decisions computed once per lattice pose and symbol.
        let mut scans: HashMap<Node, Vec<f64>> = HashMap::new();
        let mut decisions: HashMap<(u32, Node), bool> = HashMap::new();
        for behaviour in Behaviour::ALL.into_iter().filter(|b| b.fits(&map)) {
            let drive_seed = rng.random();
            let goal = *drive(
                &map,
                behaviour,
                &Driver::default(),
                &mut ChaCha8Rng::seed_from_u64(drive_seed),
            )
            .poses
            .last()
            .expect("a drive has poses");
            let sentences: Vec<String> =
                instructions(behaviour, options.instructions * 3, &mut rng)
                    .into_iter()
                    .filter(|i| i.on_task && keep(&i.text))
                    .map(|i| i.text)
                    .take(options.instructions)
                    .collect();
            for text in sentences {
                let entry = out.entry(behaviour.key()).or_default();
                entry.tries += 1;
                // A token that is no symbol (an unknown-word or start token) spoils the translation.
                let ids: Vec<u32> = translator
                    .translate(&text)
                    .0
                    .iter()
                    .map(|s| s.parse().ok())
                    .collect::<Option<Vec<u32>>>()
                    .unwrap_or_default();
                if ids.is_empty() || ids.iter().any(|id| !classifiers.contains_key(id)) {
                    entry.no_symbols += 1;
                    continue;
                }
                let mut accepts = |k: usize, node: Node| {
                    let id = ids[k];
                    *decisions.entry((id, node)).or_insert_with(|| {
                        let scan = scans.entry(node).or_insert_with(|| {
                            lattice
                                .scan(&map.grid, &scanner, node)
                                .iter()
                                .map(|&v| f64::from(v))
                                .collect()
                        });
                        classifiers[&id].accepts(scan)
                    })
                };
                let legs =
                    match plan_symbols(&map.grid, &lattice, map.start, ids.len(), &mut accepts) {
                        Ok(legs) => legs,
                        Err(PlanError::Unsatisfiable { .. }) => {
                            entry.unsatisfiable += 1;
                            continue;
                        }
                        Err(PlanError::StartBlocked) => {
                            panic!("the start of test map {} is not free", map.layout.name)
                        }
                    };
                let end = legs
                    .last()
                    .and_then(|l| l.path.last().copied())
                    .unwrap_or_else(|| lattice.node(map.start));
                let p = lattice.pose(end);
                let heading = (p.theta - goal.theta + std::f64::consts::PI)
                    .rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
                let distance = (p.x - goal.x).hypot(p.y - goal.y);
                if distance <= 0.5 && heading.abs() <= 20f64.to_radians() {
                    entry.successes += 1;
                } else {
                    entry.elsewhere_metres = (entry.elsewhere_metres * entry.elsewhere as f64
                        + distance)
                        / (entry.elsewhere + 1) as f64;
                    entry.elsewhere += 1;
                }
            }
        }
    }
    out
}
