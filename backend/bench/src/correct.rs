//! `taskstudio bench correct`: how much dialogue-style correction helps, on
//! simulated cloth folding with a simulated teacher answering from ground
//! truth.
//!
//! The main set is split into a training set (the model is learned from
//! it), a correction set (each demonstration is parsed and corrected in a
//! dialogue) and a test set (never corrected). Reported:
//! - on the correction set, complex-action F and primitive MED of the
//!   studio's reading after 0, 5, 10 and 20 answered questions per
//!   demonstration, with questions asked least-confident-first or in a
//!   random (seeded) order;
//! - on the test set, the model learned from the training set alone, from
//!   the training set plus the correction set's speech, and from both plus
//!   the corrections (each order's), so the corrections' own effect is
//!   separated from that of more data.
//!
//! The teacher's answers are text, read by the same act grammar as a real
//! teacher's (actions written as frames).

use crate::aog::{cloth_similarity, demo_input, truth_complex, truth_primitive};
use serde_json::{Value, json};
use std::path::Path;
use taskstudio_datasets::cloth::{ClothConfig, ClothDemonstration, simulate};
use taskstudio_learn::aog::evaluate::{Prf, complex_labels, normalised_med, primitive_labels};
use taskstudio_learn::aog::{
    self, AlignedFrame, AndOrGraph, AogConfig, InductionConfig, Similarity,
};
use taskstudio_learn::dialogue::{
    self, Correction, CorrectionKind, Granularity, Item, Outcome, Question, parse_act, teacher,
};
use taskstudio_learn::parse::{Lattice, ParseConfig, parse};

/// Answer counts the table reports.
pub const ANSWERS: [usize; 4] = [0, 5, 10, 20];

#[derive(Debug, Clone)]
pub struct CorrectOptions {
    pub seed: u64,
    pub train: usize,
    pub corrected: usize,
    /// 0: all remaining demonstrations.
    pub test: usize,
    pub parse: ParseConfig,
}

impl CorrectOptions {
    pub fn full() -> Self {
        CorrectOptions {
            seed: 2016,
            train: 20,
            corrected: 10,
            test: 0,
            parse: ParseConfig::default(),
        }
    }

    pub fn quick() -> Self {
        CorrectOptions {
            train: 10,
            corrected: 4,
            test: 4,
            ..CorrectOptions::full()
        }
    }
}

fn truth(d: &ClothDemonstration) -> teacher::Truth {
    teacher::Truth {
        actions: d
            .primitive_actions
            .iter()
            .chain(&d.complex_actions)
            .map(|a| (a.frame.clone(), a.span))
            .collect(),
    }
}

fn states(d: &ClothDemonstration) -> Vec<Vec<f32>> {
    (0..d.states.len())
        .map(|i| d.states.row(i).to_vec())
        .collect()
}

fn learn(demos: &[aog::Demonstration], similarity: &Similarity) -> AndOrGraph {
    let config = AogConfig {
        induction: InductionConfig::tight(),
        ..AogConfig::default()
    };
    aog::fit(demos, similarity, &config)
}

/// A seeded order for the random baseline: a hash of the span.
fn scramble(seed: u64, demo: usize, span: (usize, usize)) -> u64 {
    let mut x = seed ^ ((demo as u64) << 40) ^ ((span.0 as u64) << 20) ^ span.1 as u64;
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// (F, MED) sums per answer count, and the corrections made.
struct Session {
    prf: Vec<Prf>,
    med: Vec<f64>,
    corrections: Vec<Vec<Correction>>,
    answered: usize,
    /// Answers that named a missing action unasked.
    volunteered: usize,
}

/// Corrects every demonstration of `set` in a simulated dialogue.
fn correct_all(
    g: &AndOrGraph,
    set: &[&ClothDemonstration],
    options: &CorrectOptions,
    random: bool,
) -> Session {
    let mut s = Session {
        prf: vec![Prf::default(); ANSWERS.len()],
        med: vec![0.0; ANSWERS.len()],
        corrections: Vec::new(),
        answered: 0,
        volunteered: 0,
    };
    for (di, d) in set.iter().enumerate() {
        let (obs, truth) = (states(d), truth(d));
        let (truth_primitive, truth_complex) = (truth_primitive(d), truth_complex(d));
        let mut corrections: Vec<Correction> = Vec::new();
        let mut skipped: Vec<(usize, usize)> = Vec::new();
        let (_, mut reading) = dialogue::reparse(g, &obs, &options.parse, &corrections);
        let key = |i: &Item| scramble(options.seed, di, i.span);
        let order: Option<&dyn Fn(&Item) -> u64> = if random { Some(&key) } else { None };
        // Scores the reading for every answer count it stands for.
        let mut slot = 0;
        let mut score_until = |s: &mut Session, answers: usize, reading: &dialogue::Reading| {
            while slot < ANSWERS.len() && ANSWERS[slot] <= answers {
                s.prf[slot].add(&truth_complex, &reading.complex_labels());
                s.med[slot] += normalised_med(&truth_primitive, &reading.primitive_labels());
                slot += 1;
            }
        };
        for answers in 0..ANSWERS[ANSWERS.len() - 1] {
            score_until(&mut s, answers, &reading);
            // Ask everything (threshold above any confidence); when the studio
            // has nothing left to ask, the teacher names a missing complex
            // action over the steps it spans; when neither, the dialogue ends.
            let question = reading
                .next_question(&skipped, f64::INFINITY, order)
                .map(Question::of);
            let steps = reading.steps(Granularity::Primitive);
            let text = match &question {
                Some(q) => truth.answer(q),
                None => match truth.volunteer(&steps, &reading.complex_labels()) {
                    Some(text) => {
                        s.volunteered += 1;
                        text
                    }
                    None => break,
                },
            };
            match dialogue::interpret(&parse_act(&text, &|_| None), question.as_ref(), &steps) {
                Outcome::Correct(list) => corrections.extend(list.into_iter().map(|(c, _)| c)),
                other => match &question {
                    Some(q) => skipped.push(q.span),
                    None => panic!(
                        "the act grammar did not read the simulated teacher's {text:?}: {other:?}"
                    ),
                },
            }
            s.answered += 1;
            reading = dialogue::reparse(g, &obs, &options.parse, &corrections).1;
        }
        // Counts past the end of the dialogue see its last reading.
        score_until(&mut s, usize::MAX, &reading);
        s.corrections.push(corrections);
    }
    s
}

/// F and MED of a model on demonstrations it never saw corrected.
fn evaluate(g: &AndOrGraph, test: &[&ClothDemonstration], config: &ParseConfig) -> Value {
    let (mut prf, mut med) = (Prf::default(), 0.0);
    for d in test {
        let lattice = Lattice::from_states(&g.states, &states(d), config.k, config.temperature);
        let p = parse(g, &lattice, config);
        prf.add(&truth_complex(d), &complex_labels(g, &p));
        med += normalised_med(&truth_primitive(d), &primitive_labels(g, &p));
    }
    json!({"f": prf.f(), "p": prf.precision(), "r": prf.recall(), "med": med / test.len().max(1) as f64})
}

/// The correction set as training data: its speech, plus the teacher's
/// `action` corrections as aligned frames.
fn with_corrections(
    set: &[&ClothDemonstration],
    corrections: Option<&[Vec<Correction>]>,
) -> Vec<aog::Demonstration> {
    set.iter()
        .enumerate()
        .map(|(i, d)| {
            let mut demo = demo_input(d);
            if let Some(all) = corrections {
                demo.utterances.extend(
                    all[i]
                        .iter()
                        .filter(|c| c.kind == CorrectionKind::Action && c.span.0 < c.span.1)
                        .filter_map(|c| {
                            Some(AlignedFrame {
                                frame: c.frame.clone()?,
                                span: c.span,
                            })
                        }),
                );
            }
            demo
        })
        .collect()
}

pub fn run(options: &CorrectOptions, json_out: Option<&Path>) -> anyhow::Result<Value> {
    let data = simulate(&ClothConfig::default(), options.seed);
    let n = data.demonstrations.len();
    let (a, b) = (options.train, options.train + options.corrected);
    anyhow::ensure!(
        b < n,
        "the simulator made {n} demonstrations; train + corrected must leave a test set"
    );
    let c = if options.test == 0 {
        n
    } else {
        (b + options.test).min(n)
    };
    let similarity = cloth_similarity(&data.similarity_set);
    let train: Vec<aog::Demonstration> = data.demonstrations[..a].iter().map(demo_input).collect();
    let corrected: Vec<&ClothDemonstration> = data.demonstrations[a..b].iter().collect();
    let test: Vec<&ClothDemonstration> = data.demonstrations[b..c].iter().collect();
    let g = learn(&train, &similarity);

    let mut by_order = serde_json::Map::new();
    let mut relearn = serde_json::Map::new();
    relearn.insert("train only".into(), evaluate(&g, &test, &options.parse));
    let mut speech = train.clone();
    speech.extend(with_corrections(&corrected, None));
    relearn.insert(
        "train + corrected set's speech".into(),
        evaluate(&learn(&speech, &similarity), &test, &options.parse),
    );
    for (name, random) in [("least-confident", false), ("random", true)] {
        let s = correct_all(&g, &corrected, options, random);
        let rows: Vec<Value> = ANSWERS
            .iter()
            .enumerate()
            .map(|(i, &answers)| {
                json!({"answers": answers, "f": s.prf[i].f(), "med": s.med[i] / corrected.len().max(1) as f64})
            })
            .collect();
        by_order.insert(
            name.into(),
            json!({"rows": rows, "answers": s.answered, "volunteered": s.volunteered}),
        );
        let mut more = train.clone();
        more.extend(with_corrections(&corrected, Some(&s.corrections)));
        relearn.insert(
            format!("train + speech + corrections ({name})"),
            evaluate(&learn(&more, &similarity), &test, &options.parse),
        );
    }
    let report = json!({
        "seed": options.seed,
        "train": a, "corrected": b - a, "test": c - b, "k": options.parse.k,
        "correction_set": by_order,
        "relearn_on_test": relearn,
    });
    print_tables(&report);
    if let Some(path) = json_out {
        std::fs::write(path, serde_json::to_vec_pretty(&report)?)?;
        println!("\nwrote {}", path.display());
    }
    Ok(report)
}

fn print_tables(r: &Value) {
    println!(
        "\nDialogue correction on simulated cloth folding (seed {}; {} training, {} corrected, {} test demonstrations; k = {})",
        r["seed"], r["train"], r["corrected"], r["test"], r["k"]
    );
    println!("\nOn the corrected demonstrations, after N answered questions each:");
    println!(
        "{:>8} | {:>18} {:>8} | {:>18} {:>8}",
        "answers", "least-confident F", "MED", "random F", "MED"
    );
    for i in 0..ANSWERS.len() {
        let lc = &r["correction_set"]["least-confident"]["rows"][i];
        let rd = &r["correction_set"]["random"]["rows"][i];
        println!(
            "{:>8} | {:>18.3} {:>8.3} | {:>18.3} {:>8.3}",
            lc["answers"].as_u64().unwrap_or(0),
            lc["f"].as_f64().unwrap_or(0.0),
            lc["med"].as_f64().unwrap_or(0.0),
            rd["f"].as_f64().unwrap_or(0.0),
            rd["med"].as_f64().unwrap_or(0.0)
        );
    }
    for name in ["least-confident", "random"] {
        let o = &r["correction_set"][name];
        println!(
            "{name}: {} answers in all, {} of them naming a missing action unasked",
            o["answers"], o["volunteered"]
        );
    }
    println!("\nRelearning, evaluated on test demonstrations that were never corrected:");
    println!("{:<46} | {:>7} {:>7}", "model", "F", "MED");
    if let Some(rows) = r["relearn_on_test"].as_object() {
        for (name, v) in rows {
            println!(
                "{:<46} | {:>7.3} {:>7.3}",
                name,
                v["f"].as_f64().unwrap_or(0.0),
                v["med"].as_f64().unwrap_or(0.0)
            );
        }
    }
}
