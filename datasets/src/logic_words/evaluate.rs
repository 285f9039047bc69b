//! Scoring a flag-task model as the paper does (§3.3): closed-loop runs on
//! fresh sequences, each situation tried up to `trials` times, counted
//! against the situation the network actually faced; a situation is
//! "appropriately learned" when it succeeds more than 7 times in 10; and the
//! arm moved for OR with two answers (§3.4). The bench and the studio's
//! training job both score this way.

use super::flag::{self, Outcome, SequenceConfig, Situation, SituationType};
use serde_json::json;
use std::collections::BTreeMap;
use taskstudio_learn::rnn::{Lstm, closed_loop};

/// Per situation (by name): its outcomes over up to `trials` closed-loop trials.
pub fn evaluate(
    model: &Lstm,
    trials: usize,
    all: &[Situation],
    rng: &mut impl rand::Rng,
) -> BTreeMap<String, (Situation, Vec<Outcome>)> {
    evaluate_until(model, trials, all, rng, &|| false)
}

/// [`evaluate`], stopping early (with what it has) once `stop` says so;
/// it asks between sequences.
pub fn evaluate_until(
    model: &Lstm,
    trials: usize,
    all: &[Situation],
    rng: &mut impl rand::Rng,
    stop: &dyn Fn() -> bool,
) -> BTreeMap<String, (Situation, Vec<Outcome>)> {
    let config = SequenceConfig {
        episodes: 10,
        noise_sd: 0.0,
        ..SequenceConfig::default()
    };
    let mut tally: BTreeMap<String, (Situation, Vec<Outcome>)> = BTreeMap::new();
    // Fresh random sequences until every situation has its trials (or a cap), as the authors tallied (design note §4).
    for _ in 0..20_000 {
        if stop() || (tally.len() == all.len() && tally.values().all(|(_, o)| o.len() >= trials)) {
            break;
        }
        let seq = flag::sequence(rng, &config, all);
        let (inputs, _) = seq.inputs_and_targets();
        let (joints, _) = closed_loop(model, &inputs, &[0, 1]);
        for e in &seq.episodes {
            // Counted against the situation the network actually faced (its own posture).
            let (faced, outcome) = flag::score(&joints, e);
            let entry = tally.entry(faced.name()).or_insert((faced, Vec::new()));
            if entry.1.len() < trials {
                entry.1.push(outcome);
            }
        }
    }
    tally
}

/// Situations learned (> 7 of 10 successes) per type, and trial success rates.
pub fn summarise(tally: &BTreeMap<String, (Situation, Vec<Outcome>)>) -> serde_json::Value {
    let mut learned: BTreeMap<&str, usize> = BTreeMap::new();
    let mut rate: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    let (mut left, mut right, mut neither) = (0usize, 0usize, 0usize);
    for (situation, outcomes) in tally.values() {
        let kind = situation.kind();
        let ok = outcomes
            .iter()
            .filter(|o| matches!(o, Outcome::Success { .. }))
            .count();
        *learned.entry(kind.key()).or_default() += usize::from(ok * 10 > 7 * outcomes.len());
        let r = rate.entry(kind.key()).or_default();
        r.0 += ok;
        r.1 += outcomes.len();
        if kind == SituationType::OrAmbiguous {
            for o in outcomes {
                match o {
                    Outcome::Success { moved: Some(0) } => left += 1,
                    Outcome::Success { moved: Some(1) } => right += 1,
                    _ => neither += 1,
                }
            }
        }
    }
    let n = (left + right + neither).max(1) as f64;
    json!({
        "appropriately_learned": learned,
        "trial_success": rate.iter().map(|(k, (ok, all))| (*k, *ok as f64 / (*all).max(1) as f64)).collect::<BTreeMap<_, _>>(),
        "or_choice": {"left": left as f64 / n, "right": right as f64 / n, "neither": neither as f64 / n},
    })
}

/// The memory cells after the last word of each episode of `sequences`
/// fresh noise-free closed-loop runs, with the situation the network faced
/// (its own posture when the sentence ended, as [`flag::score`] reads it),
/// for the PCA of Figs. 6–9.
pub fn cells_after_instructions(
    model: &Lstm,
    all: &[Situation],
    sequences: usize,
    rng: &mut impl rand::Rng,
) -> Vec<(Situation, Vec<f32>)> {
    let config = SequenceConfig {
        episodes: 10,
        noise_sd: 0.0,
        ..SequenceConfig::default()
    };
    let h = model.hidden_size;
    let mut out = Vec::new();
    for _ in 0..sequences {
        let seq = flag::sequence(rng, &config, all);
        let (inputs, _) = seq.inputs_and_targets();
        let (joints, cells) = closed_loop(model, &inputs, &[0, 1]);
        for e in &seq.episodes {
            if let Some(c) = cells.get(e.last_word_row * h..(e.last_word_row + 1) * h) {
                out.push((flag::score(&joints, e).0, c.to_vec()));
            }
        }
    }
    out
}
