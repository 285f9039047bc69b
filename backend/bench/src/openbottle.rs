//! `taskstudio bench openbottle`: T-AOG induction on the real OpenBottle
//! corpus (65 bottle-opening sequences) beside the grammar Tu et al.'s own
//! learner (jAOG) induced from them: the corpus log-likelihood (inside
//! probability, natural log), And/Or nodes and right-hand-side symbols of
//! both, and for ours the 5-fold held-out coverage (the share of unseen
//! sequences that parse) and held-out log-likelihood.

use std::path::Path;
use taskstudio_datasets::openbottle::{CORPUS, JAOG_GRAMMAR};
use taskstudio_learn::parse::{CorpusScore, score_corpus};
use taskstudio_learn::taog::induce::{InductionConfig, induce};
use taskstudio_learn::taog::jaog::{JaogCorpus, JaogGrammar};

fn row(name: &str, s: &CorpusScore) {
    println!(
        "| {name} | {:.2} | {} of {} | {} | {} | {} |",
        s.loglik, s.parsed, s.total, s.and_nodes, s.or_nodes, s.rhs_symbols
    );
}

pub fn run(seed: u64, json: Option<&Path>) -> anyhow::Result<serde_json::Value> {
    use rand::SeedableRng;
    let corpus = JaogCorpus::parse(CORPUS)?.sequences();
    let jaog = JaogGrammar::parse(JAOG_GRAMMAR)?.to_scfg(&|p| p.to_string());
    let config = InductionConfig::default();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let start = std::time::Instant::now();
    let ours = induce(&corpus, &config, &mut rng).to_scfg();
    let seconds = start.elapsed().as_secs_f64();
    let theirs_score = score_corpus(&jaog, &corpus).map_err(anyhow::Error::msg)?;
    let ours_score = score_corpus(&ours, &corpus).map_err(anyhow::Error::msg)?;
    println!("\n## T-AOG induction on OpenBottle (65 real sequences; seed {seed})\n");
    println!("| grammar | corpus log-likelihood | parsed | And-nodes | Or-nodes | rhs symbols |");
    println!("|---|---|---|---|---|---|");
    row("jAOG's (grammar.txt)", &theirs_score);
    row("ours (learn::taog::induce)", &ours_score);
    println!(
        "\nOurs learned in {:.2} s with jAOG's defaults (α 0.5, dl1 2, dl2 3, context 5).",
        seconds
    );

    // 5-fold held-out: sequence i is in fold i mod 5.
    println!("\n5-fold held-out, ours:\n");
    println!("| fold | train | test | parsed | held-out log-likelihood |");
    println!("|---|---|---|---|---|");
    let (mut parsed, mut total, mut loglik) = (0, 0, 0.0);
    let mut folds = Vec::new();
    for fold in 0..5 {
        let train: Vec<Vec<String>> = corpus
            .iter()
            .enumerate()
            .filter(|(i, _)| i % 5 != fold)
            .map(|(_, s)| s.clone())
            .collect();
        let test: Vec<Vec<String>> = corpus
            .iter()
            .enumerate()
            .filter(|(i, _)| i % 5 == fold)
            .map(|(_, s)| s.clone())
            .collect();
        let g = induce(&train, &config, &mut rng).to_scfg();
        let s = score_corpus(&g, &test).map_err(anyhow::Error::msg)?;
        println!(
            "| {} | {} | {} | {} | {:.2} |",
            fold + 1,
            train.len(),
            test.len(),
            s.parsed,
            s.loglik
        );
        parsed += s.parsed;
        total += s.total;
        loglik += s.loglik;
        folds.push(serde_json::json!({"parsed": s.parsed, "total": s.total, "loglik": s.loglik}));
    }
    println!(
        "\nHeld-out coverage {parsed} of {total} ({:.1} %); log-likelihood of the held-out sequences that parse {loglik:.2}.",
        100.0 * parsed as f64 / total.max(1) as f64
    );
    let report = serde_json::json!({
        "seed": seed,
        "jaog": theirs_score,
        "ours": ours_score,
        "held_out": {"parsed": parsed, "total": total, "loglik": loglik, "folds": folds},
        "grammar": ours.to_text(),
    });
    if let Some(path) = json {
        std::fs::write(path, serde_json::to_string_pretty(&report)?)?;
        println!("\nwrote {}", path.display());
    }
    Ok(report)
}
