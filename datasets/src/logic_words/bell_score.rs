//! Scoring a bell-task model as the paper does (§4.3): an episode succeeds
//! when the root-mean-square error between the generated joints and a
//! correct action's, over every step of the action and every joint, is
//! under 0.04 (any correct action counts where there are several); a
//! situation is "appropriately learned" when it succeeds more than 7 times
//! in 10. Also the choice made where there are several answers, in Table
//! 2's three kinds: (a) one colour on the centre bell (choice 1: the left
//! hand, 2: the right), (b) OR of the left and right bells (1: the left
//! bell, 2: the right), (c) OR of the centre and a side bell (1: the centre
//! with the left hand, 2: with the right, 3: the side bell with its hand).

use super::bell::{
    self, ARM_JOINTS, Action, Episode, Hand, Objective, Place, SequenceConfig, Situation,
    action_steps, joints_at,
};
use serde_json::json;
use std::collections::BTreeMap;
use taskstudio_learn::rnn::{Lstm, closed_loop};

/// How close a run must follow a correct action (§4.3).
pub const SUCCESS_RMSE: f64 = 0.04;

/// How one episode went: the answer followed (its index in
/// `Situation::answers`), or none.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BellOutcome {
    Success {
        answer: usize,
    },
    /// Missed: the RMSE to the closest correct action.
    Failure {
        rmse_milli: u32,
    },
}

/// The RMSE of the generated joints (`joints`: predictions, 10 per step,
/// step t predicting row t + 1) against `action` over the episode's action.
pub fn rmse(joints: &[f32], episode: &Episode, action: &Action) -> f64 {
    let instruction = episode.situation.instruction;
    let steps = action_steps(instruction.adverb);
    let n = 2 * ARM_JOINTS;
    let (mut sum, mut count) = (0.0, 0usize);
    for k in 1..=steps {
        let row = episode.last_word_row + k;
        let want = joints_at(action, instruction.verb, k, steps);
        for (j, w) in want.iter().enumerate() {
            // A run cut short counts as missing every joint by 1.
            let got = joints
                .get((row - 1) * n + j)
                .map_or(w + 1.0, |&g| f64::from(g));
            sum += (got - w).powi(2);
            count += 1;
        }
    }
    (sum / count.max(1) as f64).sqrt()
}

/// Scores one episode of a closed-loop run: the closest correct action, if
/// it is within [`SUCCESS_RMSE`].
pub fn score(joints: &[f32], episode: &Episode) -> BellOutcome {
    let answers = episode.situation.answers();
    let best = answers
        .iter()
        .enumerate()
        .map(|(k, a)| (k, rmse(joints, episode, a)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    match best {
        Some((answer, e)) if e < SUCCESS_RMSE => BellOutcome::Success { answer },
        Some((_, e)) => BellOutcome::Failure {
            rmse_milli: (e * 1000.0).round().min(f64::from(u32::MAX)) as u32,
        },
        None => BellOutcome::Failure {
            rmse_milli: u32::MAX,
        },
    }
}

/// Table 2's kind of an ambiguous situation, and the choice number (1-based)
/// of each of its answers; `None` for a situation with one answer.
pub fn ambiguity(situation: &Situation) -> Option<(&'static str, Vec<usize>)> {
    let answers = situation.answers();
    if answers.len() < 2 {
        return None;
    }
    let choice = |a: &Action| -> usize {
        match a.as_slice() {
            [(Hand::Left, Place::Centre)] => 1,
            [(Hand::Right, Place::Centre)] => 2,
            [(Hand::Left, Place::Left)] => 1,
            [(Hand::Right, Place::Right)] => 2,
            _ => 0,
        }
    };
    match situation.instruction.objective {
        Objective::One(_) => Some(("a", answers.iter().map(choice).collect())),
        Objective::Or(..) if answers.len() == 2 => {
            Some(("b", answers.iter().map(choice).collect()))
        }
        // Centre with either hand, or the side bell with its own: choice 3.
        Objective::Or(..) => Some((
            "c",
            answers
                .iter()
                .map(|a| match a.as_slice() {
                    [(_, Place::Centre)] => choice(a),
                    _ => 3,
                })
                .collect(),
        )),
        _ => None,
    }
}

/// Per situation: its outcomes over up to `trials` closed-loop trials on
/// fresh noise-free sequences.
pub fn evaluate(
    model: &Lstm,
    trials: usize,
    all: &[Situation],
    rng: &mut impl rand::Rng,
) -> BTreeMap<Situation, Vec<BellOutcome>> {
    evaluate_until(model, trials, all, rng, &|| false)
}

/// [`evaluate`], giving up with what it has once `stop()` says so (a
/// cancelled job); `stop` is asked before each sequence.
pub fn evaluate_until(
    model: &Lstm,
    trials: usize,
    all: &[Situation],
    rng: &mut impl rand::Rng,
    stop: &dyn Fn() -> bool,
) -> BTreeMap<Situation, Vec<BellOutcome>> {
    let config = SequenceConfig::default();
    let joints: Vec<usize> = (0..2 * ARM_JOINTS).collect();
    let mut tally: BTreeMap<Situation, Vec<BellOutcome>> = BTreeMap::new();
    for _ in 0..20_000 {
        if stop() || (tally.len() == all.len() && tally.values().all(|o| o.len() >= trials)) {
            break;
        }
        let seq = bell::sequence(rng, &config, all);
        let (inputs, _) = seq.inputs_and_targets();
        let (generated, _) = closed_loop(model, &inputs, &joints);
        for e in &seq.episodes {
            let outcomes = tally.entry(e.situation).or_default();
            if outcomes.len() < trials {
                outcomes.push(score(&generated, e));
            }
        }
    }
    tally
}

/// The memory cells after an episode's last word, the situation heard and
/// how the run then went.
#[derive(Debug, Clone)]
pub struct CellState {
    pub situation: Situation,
    pub cells: Vec<f32>,
    pub outcome: BellOutcome,
}

/// The states after the instructions of `sequences` fresh noise-free
/// closed-loop runs over `all`, of the episodes `keep` wants, for the PCA
/// of Fig. 14.
pub fn cells_after_instructions(
    model: &Lstm,
    all: &[Situation],
    sequences: usize,
    rng: &mut impl rand::Rng,
    keep: &dyn Fn(&Situation) -> bool,
) -> Vec<CellState> {
    let config = SequenceConfig::default();
    let joints: Vec<usize> = (0..2 * ARM_JOINTS).collect();
    let h = model.hidden_size;
    let mut out = Vec::new();
    for _ in 0..sequences {
        let seq = bell::sequence(rng, &config, all);
        let (inputs, _) = seq.inputs_and_targets();
        let (generated, cells) = closed_loop(model, &inputs, &joints);
        for e in seq.episodes.iter().filter(|e| keep(&e.situation)) {
            if let Some(c) = cells.get(e.last_word_row * h..(e.last_word_row + 1) * h) {
                out.push(CellState {
                    situation: e.situation,
                    cells: c.to_vec(),
                    outcome: score(&generated, e),
                });
            }
        }
    }
    out
}

/// An action in words, e.g. `left hand → left bell`.
pub fn action_name(action: &Action) -> String {
    action
        .iter()
        .map(|(hand, place)| {
            let hand = if *hand == Hand::Left { "left" } else { "right" };
            let place = match place {
                Place::Left => "left",
                Place::Centre => "centre",
                Place::Right => "right",
            };
            format!("{hand} hand → {place} bell")
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Situations learned (> 7 of 10) per type, trial success per type, and
/// Table 2's shares of each choice (and of failures) per ambiguous kind.
pub fn summarise(tally: &BTreeMap<Situation, Vec<BellOutcome>>) -> serde_json::Value {
    let mut learned: BTreeMap<&str, usize> = BTreeMap::new();
    let mut rate: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    let mut choices: BTreeMap<&str, BTreeMap<String, usize>> = BTreeMap::new();
    let mut missed: BTreeMap<&str, Vec<u32>> = BTreeMap::new();
    for (situation, outcomes) in tally {
        for o in outcomes {
            if let BellOutcome::Failure { rmse_milli } = o {
                missed
                    .entry(situation.kind().key())
                    .or_default()
                    .push(*rmse_milli);
            }
        }
        let kind = situation.kind().key();
        let ok = outcomes
            .iter()
            .filter(|o| matches!(o, BellOutcome::Success { .. }))
            .count();
        *learned.entry(kind).or_default() += usize::from(ok * 10 > 7 * outcomes.len());
        let r = rate.entry(kind).or_default();
        r.0 += ok;
        r.1 += outcomes.len();
        if let Some((table_kind, numbers)) = ambiguity(situation) {
            let counts = choices.entry(table_kind).or_default();
            for o in outcomes {
                let key = match o {
                    BellOutcome::Success { answer } => format!("choice_{}", numbers[*answer]),
                    BellOutcome::Failure { .. } => "failure".into(),
                };
                *counts.entry(key).or_default() += 1;
            }
        }
    }
    let shares: BTreeMap<&str, BTreeMap<String, f64>> = choices
        .into_iter()
        .map(|(k, counts)| {
            let n = counts.values().sum::<usize>().max(1) as f64;
            (
                k,
                counts.into_iter().map(|(c, v)| (c, v as f64 / n)).collect(),
            )
        })
        .collect();
    // How far the misses were: the median RMSE to the closest answer, per type.
    let median_miss: BTreeMap<&str, f64> = missed
        .into_iter()
        .map(|(k, mut v)| {
            v.sort_unstable();
            (k, f64::from(v[v.len() / 2]) / 1000.0)
        })
        .collect();
    json!({
        "median_miss_rmse": median_miss,
        "appropriately_learned": learned,
        "trial_success": rate.iter().map(|(k, (ok, all))| (*k, *ok as f64 / (*all).max(1) as f64)).collect::<BTreeMap<_, _>>(),
        "ambiguous_choice": shares,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_ambiguous_kinds_are_counted_as_table_2_counts_them() {
        let mut n: BTreeMap<&str, usize> = BTreeMap::new();
        for s in bell::situations() {
            if let Some((kind, numbers)) = ambiguity(&s) {
                *n.entry(kind).or_default() += 1;
                // Each answer has its own choice number.
                let mut sorted = numbers.clone();
                sorted.sort();
                sorted.dedup();
                assert_eq!(sorted.len(), numbers.len(), "{s:?}");
                assert!(numbers.iter().all(|&c| (1..=3).contains(&c)));
            }
        }
        assert_eq!(n, BTreeMap::from([("a", 24), ("b", 48), ("c", 96)]));
    }

    #[test]
    fn the_cells_are_read_after_each_episodes_last_word_and_a_stop_ends_scoring() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let model = Lstm::new(
            taskstudio_learn::rnn::Cell::Peephole,
            bell::STEP_SIZE,
            6,
            2 * ARM_JOINTS,
            &mut rng,
        );
        let all = bell::situations();
        let states = cells_after_instructions(&model, &all, 2, &mut rng, &|_| true);
        // Two default sequences of 8 episodes, one state of 6 cells each.
        assert_eq!(states.len(), 16);
        assert!(
            states
                .iter()
                .all(|s| s.cells.len() == 6 && all.contains(&s.situation))
        );
        // An untrained network misses.
        assert!(
            states
                .iter()
                .all(|s| matches!(s.outcome, BellOutcome::Failure { .. }))
        );
        let hits = |s: &Situation| s.instruction.verb == bell::Verb::Hit;
        let kept = cells_after_instructions(&model, &all, 2, &mut rng, &hits);
        assert!(kept.len() < 16 && kept.iter().all(|s| hits(&s.situation)));
        assert_eq!(
            action_name(&vec![
                (Hand::Left, Place::Left),
                (Hand::Right, Place::Centre)
            ]),
            "left hand → left bell, right hand → centre bell"
        );
        assert!(evaluate_until(&model, 10, &all, &mut rng, &|| true).is_empty());
        assert!(!evaluate_until(&model, 1, &all[..4], &mut rng, &|| false).is_empty());
    }

    #[test]
    fn an_episode_succeeds_only_along_a_correct_action() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let seq = bell::sequence(&mut rng, &SequenceConfig::default(), &bell::situations());
        // The recorded joints themselves, as predictions (row t + 1 at step t).
        let perfect: Vec<f32> = seq.rows[1..]
            .iter()
            .flat_map(|r| r[..10].iter().map(|&v| v as f32))
            .collect();
        for e in &seq.episodes {
            let want = e
                .situation
                .answers()
                .iter()
                .position(|a| *a == e.answer)
                .unwrap();
            assert_eq!(score(&perfect, e), BellOutcome::Success { answer: want });
        }
        // Arms that never leave home fail every episode.
        let still = vec![0.0f32; perfect.len()];
        assert!(
            seq.episodes
                .iter()
                .all(|e| matches!(score(&still, e), BellOutcome::Failure { .. }))
        );
    }
}
