//! `make bench`: parsing speed.
//!
//! 1. The AoG lattice parser at k = 20 on 50, 200 and 1,000 observations
//!    (test demonstrations of the simulated cloth-folding data, concatenated),
//!    against an AoG learned from 36 training demonstrations.
//! 2. The plain-string PCFG case side by side with NLTK's `ViterbiParser`
//!    (Python, in the virtualenv `make bench` creates): the learned AoG's PCFG
//!    export and sentences sampled from it, plus a textbook grammar; both
//!    parsers must agree on every best-parse probability.
//!
//! Prints tables; asserts nothing but the agreement it reports.

mod common;

use common::{Rng, nltk, same_logprob};
use std::time::Instant;
use taskstudio_bench::aog::{cloth_similarity, demo_input};
use taskstudio_datasets::cloth::{ClothConfig, simulate};
use taskstudio_learn::aog::{self, AndOrGraph, AogConfig, NodeKind};
use taskstudio_learn::grammar::Pcfg;
use taskstudio_learn::parse::viterbi::CompiledPcfg;
use taskstudio_learn::parse::{Lattice, ParseConfig, parse};

const TEXTBOOK: &str = "S -> NP VP [1.0]
NP -> Det N [0.5] | NP PP [0.2] | 'John' [0.15] | 'Mary' [0.15]
Det -> 'the' [0.6] | 'a' [0.4]
N -> 'dog' [0.3] | 'man' [0.3] | 'telescope' [0.2] | 'park' [0.2]
VP -> V NP [0.6] | VP PP [0.3] | 'ran' [0.1]
V -> 'saw' [0.5] | 'walked' [0.5]
PP -> P NP [1.0]
P -> 'with' [0.5] | 'in' [0.5]
";

/// A sentence of changes sampled from the AoG (Or-nodes by their probabilities).
fn sample(g: &AndOrGraph, node: usize, rng: &mut Rng, out: &mut Vec<String>, depth: usize) {
    let n = g.node(node);
    match &n.kind {
        NodeKind::Terminal => out.push(format!("{}>{}", n.start.unwrap_or(0), n.end.unwrap_or(0))),
        NodeKind::And { children } => {
            for c in children {
                sample(g, *c, rng, out, depth + 1);
            }
        }
        NodeKind::Or { branches } => {
            // Past a depth, take the first branch so recursion cannot run away.
            let mut u = if depth > 40 { 0.0 } else { rng.unit() };
            for b in branches {
                if u < b.probability {
                    return sample(g, b.child, rng, out, depth + 1);
                }
                u -= b.probability;
            }
            if let Some(b) = branches.last() {
                sample(g, b.child, rng, out, depth + 1);
            }
        }
    }
}

fn compare(name: &str, grammar_text: &str, sentences: &[Vec<String>]) {
    let g = Pcfg::parse(grammar_text).expect("a valid grammar");
    let compiled = CompiledPcfg::new(&g);
    let start = Instant::now();
    let ours: Vec<Option<f64>> = sentences
        .iter()
        .map(|s| {
            let refs: Vec<&str> = s.iter().map(String::as_str).collect();
            compiled.parse(&refs).map(|p| p.log_prob)
        })
        .collect();
    let our_secs = start.elapsed().as_secs_f64();
    let mean_len =
        sentences.iter().map(Vec::len).sum::<usize>() as f64 / sentences.len().max(1) as f64;
    match nltk(grammar_text, sentences) {
        Some(theirs) => {
            let their_secs: f64 = theirs.iter().map(|t| t.seconds).sum();
            let agree = ours
                .iter()
                .zip(&theirs)
                .all(|(a, b)| same_logprob(*a, b.logprob));
            println!(
                "| {name} | {} | {mean_len:.1} | {:.3} | {:.3} | {:.0}× | {} |",
                sentences.len(),
                1000.0 * our_secs,
                1000.0 * their_secs,
                their_secs / our_secs.max(1e-9),
                if agree { "yes" } else { "NO" }
            );
        }
        None => println!(
            "| {name} | {} | {mean_len:.1} | {:.3} | (nltk not available: run `make bench`) | | |",
            sentences.len(),
            1000.0 * our_secs
        ),
    }
}

fn main() {
    let data = simulate(&ClothConfig::default(), 2016);
    let similarity = cloth_similarity(&data.similarity_set);
    let train: Vec<aog::Demonstration> = data.demonstrations[9..].iter().map(demo_input).collect();
    let g = aog::fit(&train, &similarity, &AogConfig::default());
    let test: Vec<Vec<f32>> = data.demonstrations[..9]
        .iter()
        .flat_map(|d| (0..d.states.len()).map(move |i| d.states.row(i).to_vec()))
        .collect();

    println!("\n## Parsing speed (release build)\n");
    println!(
        "AoG: {} states, {} nodes, learned from 36 demonstrations.\n",
        g.states.len(),
        g.nodes.len()
    );
    println!("| observations | k | parses | ms per parse | partial |");
    println!("|---|---|---|---|---|");
    let config = ParseConfig {
        k: 20,
        ..ParseConfig::default()
    };
    for m in [50, 200, 1000] {
        let states: Vec<Vec<f32>> = test.iter().cycle().take(m).cloned().collect();
        let lattice = Lattice::from_states(&g.states, &states, config.k, config.temperature);
        let runs = if m >= 1000 { 3 } else { 10 };
        let start = Instant::now();
        let mut partial = false;
        for _ in 0..runs {
            partial = parse(&g, &lattice, &config).partial;
        }
        println!(
            "| {m} | {} | {runs} | {:.2} | {partial} |",
            config.k,
            1000.0 * start.elapsed().as_secs_f64() / runs as f64
        );
    }

    println!("\n### PCFG Viterbi: taskstudio vs NLTK's ViterbiParser, same grammars and strings\n");
    println!(
        "| grammar | sentences | mean tokens | taskstudio ms | NLTK ms | speed-up | same probabilities |"
    );
    println!("|---|---|---|---|---|---|---|");
    let mut rng = Rng(0x2016_1101);
    let aog_sentences: Vec<Vec<String>> = (0..20)
        .map(|_| {
            let mut s = Vec::new();
            sample(&g, g.root, &mut rng, &mut s, 0);
            s
        })
        .collect();
    compare("learned AoG (PCFG export)", &g.to_pcfg(), &aog_sentences);
    let words = [
        "John",
        "saw",
        "a",
        "man",
        "with",
        "the",
        "telescope",
        "in",
        "the",
        "park",
    ];
    let textbook: Vec<Vec<String>> = (4..=words.len())
        .map(|n| words[..n].iter().map(|w| w.to_string()).collect())
        .chain(std::iter::once(
            "Mary walked the dog in the park with a man"
                .split(' ')
                .map(String::from)
                .collect(),
        ))
        .collect();
    compare("textbook (PP attachment)", TEXTBOOK, &textbook);
}
