//! `make bench`: the Earley–Stolcke parser's throughput (time steps per
//! second).
//!
//! 1. Token strings, side by side with NLTK's `ViterbiParser` (Python, in
//!    the virtualenv `make bench` creates) on the same grammars and
//!    strings: the box study's three action grammars and a generated
//!    200-rule action grammar. NLTK has no wildcard, so for this table both
//!    parsers get the grammars with their `SKIP` alternatives removed and
//!    each left-hand side renormalised. Both must agree on every best-parse
//!    probability (the table says whether they do).
//! 2. Uncertain input: the simulated box study's detector probabilities
//!    (seven per step) with the full grammars, SKIP included, with and
//!    without per-action prefix probabilities. NLTK cannot parse this input.
//!
//! Prints tables; asserts nothing but the agreement it reports.

mod common;

use common::{Rng, nltk, same_logprob};
use std::time::Instant;
use taskstudio_datasets::boxes::{GRAMMAR, StudyConfig, TERMINALS, simulate_study};
use taskstudio_learn::grammar::{Scfg, ScfgOptions, ScfgSymbol, parse_scfg};
use taskstudio_learn::parse::{EarleyGrammar, parse_tokens, parse_weights};

fn grammar(text: &str) -> Scfg {
    parse_scfg(text, ScfgOptions::default())
        .unwrap_or_else(|e| panic!("{e:?}"))
        .0
}

/// The grammar without SKIP alternatives, each left-hand side renormalised.
fn without_skip(g: &Scfg) -> Scfg {
    let mut rules: Vec<_> = g
        .rules
        .iter()
        .filter(|r| !r.rhs.contains(&ScfgSymbol::Skip))
        .cloned()
        .collect();
    for lhs in g.nonterminals() {
        let sum: f64 = rules
            .iter()
            .filter(|r| r.lhs == lhs)
            .map(|r| r.probability)
            .sum();
        for r in rules.iter_mut().filter(|r| r.lhs == lhs) {
            r.probability /= sum;
        }
    }
    Scfg {
        start: g.start.clone(),
        rules,
    }
}

/// The grammar with every left-recursive rule (`P -> P t`) at `p` and the
/// other alternatives of its left-hand side sharing the rest.
fn stretched(g: &Scfg, p: f64) -> Scfg {
    let mut out = g.clone();
    for lhs in g.nonterminals() {
        let recursive = |r: &taskstudio_learn::grammar::ScfgRule| {
            r.lhs == lhs && r.rhs.first().map(ScfgSymbol::name) == Some(lhs)
        };
        let (rec, rest): (f64, f64) =
            g.rules
                .iter()
                .filter(|r| r.lhs == lhs)
                .fold((0.0, 0.0), |(a, b), r| {
                    if recursive(r) {
                        (a + r.probability, b)
                    } else {
                        (a, b + r.probability)
                    }
                });
        if rec == 0.0 || rest == 0.0 {
            continue;
        }
        for r in out.rules.iter_mut().filter(|r| r.lhs == lhs) {
            r.probability = if recursive(r) {
                r.probability / rec * p
            } else {
                r.probability / rest * (1.0 - p)
            };
        }
    }
    out
}

/// A string sampled from the grammar, expanding left to right; past a
/// depth the last (non-recursive) alternative keeps it finite.
fn sample(g: &Scfg, symbol: &str, rng: &mut Rng, out: &mut Vec<String>, depth: usize) {
    let rules: Vec<_> = g.rules.iter().filter(|r| r.lhs == symbol).collect();
    let mut u = rng.unit();
    let mut chosen = rules[rules.len() - 1];
    if depth < 60 {
        for r in &rules {
            if u < r.probability {
                chosen = r;
                break;
            }
            u -= r.probability;
        }
    }
    for s in &chosen.rhs {
        match s {
            ScfgSymbol::Nonterminal(n) => sample(g, n, rng, out, depth + 1),
            other => out.push(other.name().to_string()),
        }
    }
}

/// A 200-rule action grammar of the paper's shape: 40 detector terminals,
/// 40 phases (runs of one detector, left-recursive, with a noise
/// alternative), 24 actions of 3–6 phases done in two or three ways, and
/// the start choosing among the actions.
fn generated_grammar() -> String {
    let mut rng = Rng(0x5cf6_2011);
    let mut text = String::new();
    let actions = 24;
    let start: Vec<String> = (0..actions)
        .map(|a| format!("ACT{a} [1/{actions}]"))
        .collect();
    text.push_str(&format!("BEGIN -> {}\n", start.join(" | ")));
    for a in 0..actions {
        // Eight actions have a third way of being done: 200 rules in all.
        let ways = if a < 8 { 3 } else { 2 };
        let mut variants: Vec<String> = Vec::new();
        for _ in 0..ways {
            let len = 3 + rng.below(4);
            let phases: Vec<String> = (0..len).map(|_| format!("P{}", rng.below(40))).collect();
            variants.push(phases.join(" "));
        }
        for i in 1..variants.len() {
            while variants[..i].contains(&variants[i]) {
                variants[i].push_str(" P0");
            }
        }
        let weights: &[&str] = if ways == 3 {
            &["0.5", "0.3", "0.2"]
        } else {
            &["0.6", "0.4"]
        };
        let alternatives: Vec<String> = variants
            .iter()
            .zip(weights)
            .map(|(v, w)| format!("{v} [{w}]"))
            .collect();
        text.push_str(&format!("ACT{a} -> {}\n", alternatives.join(" | ")));
    }
    for p in 0..40 {
        let noise = (p + 1 + rng.below(39)) % 40;
        text.push_str(&format!(
            "P{p} -> P{p} t{p} [0.5] | t{p} [0.4] | t{noise} t{p} [0.1]\n"
        ));
    }
    text
}

fn compare_tokens(name: &str, g: &Scfg, sentences: &[Vec<String>]) {
    let compiled = EarleyGrammar::new(g, false).expect("the grammar compiles");
    let steps: usize = sentences.iter().map(Vec::len).sum();
    let start = Instant::now();
    let ours: Vec<Option<f64>> = sentences
        .iter()
        .map(|s| {
            let refs: Vec<&str> = s.iter().map(String::as_str).collect();
            parse_tokens(&compiled, &refs).viterbi_logprob
        })
        .collect();
    let our_secs = start.elapsed().as_secs_f64().max(1e-9);
    let mean = steps as f64 / sentences.len() as f64;
    let ours_rate = steps as f64 / our_secs;
    match nltk(&g.to_nltk(), sentences) {
        Some(theirs) => {
            // Speeds over the strings NLTK finished; the ones it gave up on are counted.
            let (mut their_secs, mut their_steps, mut gave_up) = (0.0, 0usize, 0usize);
            let mut agree = true;
            for ((s, ours), theirs) in sentences.iter().zip(&ours).zip(&theirs) {
                if theirs.timeout {
                    gave_up += 1;
                    continue;
                }
                their_secs += theirs.seconds;
                their_steps += s.len();
                agree &= same_logprob(*ours, theirs.logprob);
            }
            let theirs_rate = their_steps as f64 / f64::max(their_secs, 1e-9);
            let note = if gave_up > 0 {
                format!(
                    " (NLTK gave up on {gave_up} of {} after 5 s)",
                    sentences.len()
                )
            } else {
                String::new()
            };
            println!(
                "| {name} | {} | {} | {mean:.1} | {ours_rate:.0} | {theirs_rate:.0}{note} | {:.0}× | {} |",
                g.rules.len(),
                sentences.len(),
                ours_rate / theirs_rate.max(1e-9),
                if agree { "yes" } else { "NO" }
            );
        }
        None => println!(
            "| {name} | {} | {} | {mean:.1} | {ours_rate:.0} | (nltk not available: run `make bench`) | | |",
            g.rules.len(),
            sentences.len()
        ),
    }
}

fn main() {
    let boxes = grammar(GRAMMAR);
    let generated = grammar(&generated_grammar());
    println!("\n## Earley–Stolcke parser throughput (release build)\n");
    println!(
        "### Token strings: taskstudio vs NLTK's ViterbiParser, same grammars (SKIP removed) and strings\n"
    );
    println!(
        "| grammar | rules | strings | mean steps | taskstudio steps/s | NLTK steps/s | speed-up | same Viterbi probabilities |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let mut rng = Rng(0x01ca_b0c5);
    for (name, g) in [
        ("box study (3 actions)", without_skip(&boxes)),
        ("generated (200 rules)", without_skip(&generated)),
    ] {
        let sentences: Vec<Vec<String>> = (0..30)
            .map(|_| {
                let mut s = Vec::new();
                sample(&g, &g.start, &mut rng, &mut s, 0);
                s
            })
            .collect();
        compare_tokens(name, &g, &sentences);
        // Longer demonstrations (slower performers): strings sampled from a
        // copy whose runs continue with probability 0.9, parsed with the grammar.
        let slow = stretched(&g, 0.9);
        let long: Vec<Vec<String>> = (0..6)
            .map(|_| {
                let mut s = Vec::new();
                sample(&slow, &slow.start, &mut rng, &mut s, 0);
                s
            })
            .collect();
        compare_tokens(&format!("{name}, long runs"), &g, &long);
    }

    println!(
        "\n### Uncertain input: the simulated box study's detector probabilities (SKIP included)\n"
    );
    println!("| grammar | clips | mean steps | per-action prefixes | steps/s | ms per clip |");
    println!("|---|---|---|---|---|---|");
    let study = simulate_study(&StudyConfig::default(), 2011);
    for track in [false, true] {
        let compiled = EarleyGrammar::new(&boxes, track).expect("the grammar compiles");
        let columns: Vec<usize> = compiled
            .terminals()
            .iter()
            .map(|t| {
                TERMINALS
                    .iter()
                    .position(|c| c == t)
                    .expect("a detector per terminal")
            })
            .collect();
        let inputs: Vec<Vec<Vec<f64>>> = study
            .clips
            .iter()
            .map(|c| {
                c.detectors
                    .iter()
                    .map(|row| columns.iter().map(|&i| row[i]).collect())
                    .collect()
            })
            .collect();
        let steps: usize = inputs.iter().map(Vec::len).sum();
        let start = Instant::now();
        for rows in &inputs {
            std::hint::black_box(parse_weights(&compiled, rows));
        }
        let secs = start.elapsed().as_secs_f64().max(1e-9);
        println!(
            "| box study | {} | {:.1} | {} | {:.0} | {:.2} |",
            inputs.len(),
            steps as f64 / inputs.len() as f64,
            if track { "yes" } else { "no" },
            steps as f64 / secs,
            1000.0 * secs / inputs.len() as f64
        );
    }
}
