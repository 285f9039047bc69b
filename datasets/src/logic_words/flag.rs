//! The flag task (§3 of the paper): the robot holds a red, green or blue
//! flag in each hand (never the same colour) and waits with each arm UP or
//! DOWN; an instruction names an objective (one colour, or two joined by
//! "and" or "or"), a verb (up, down) and a truth value (true, false), and the
//! robot must raise or lower the arms it names.
//!
//! This module enumerates the situations and their correct postures; the
//! sequences the network is trained on are built from them.

use super::{Colour, gaussian};
use std::collections::BTreeMap;

/// An arm's posture; its joint value is ±0.8 (§3.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Posture {
    Up,
    Down,
}

impl Posture {
    /// The shoulder pitch, scaled to [-1, 1] (§3.2: UP 0.8, DOWN −0.8).
    pub fn joint(self) -> f64 {
        match self {
            Posture::Up => 0.8,
            Posture::Down => -0.8,
        }
    }

    pub fn initial(self) -> char {
        match self {
            Posture::Up => 'U',
            Posture::Down => 'D',
        }
    }

    fn opposite(self) -> Posture {
        match self {
            Posture::Up => Posture::Down,
            Posture::Down => Posture::Up,
        }
    }
}

/// The two arms' postures, left then right.
pub type Postures = [Posture; 2];

/// The flags in the left and the right hand (§3.1: never the same colour).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Flags {
    pub left: Colour,
    pub right: Colour,
}

impl Flags {
    /// The six arrangements.
    pub fn all() -> Vec<Flags> {
        let mut out = Vec::new();
        for left in Colour::ALL {
            for right in Colour::ALL {
                if left != right {
                    out.push(Flags { left, right });
                }
            }
        }
        out
    }

    /// Its name, `left-right`, e.g. `red-blue`.
    pub fn name(self) -> String {
        format!("{}-{}", self.left.word(), self.right.word())
    }

    /// The arrangement whose vision vector is nearest `seen` (3 values).
    pub fn seen(seen: &[f32]) -> Option<Flags> {
        super::nearest(Flags::all(), |f| f.vision().to_vec(), seen)
    }

    /// The vision vector (§3.2): per colour, +0.8 in the left hand, −0.8 in
    /// the right, 0 when not held.
    pub fn vision(self) -> [f64; 3] {
        let mut v = [0.0; 3];
        v[self.left.index()] = 0.8;
        v[self.right.index()] = -0.8;
        v
    }
}

/// What the instruction names (§3.1): one colour, or two joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Objective {
    One(Colour),
    And(Colour, Colour),
    Or(Colour, Colour),
}

/// The verb (§3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Verb {
    Up,
    Down,
}

/// One instruction: objective, verb, truth value, said in that order (§3.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Instruction {
    pub objective: Objective,
    pub verb: Verb,
    pub truth: bool,
}

/// The vocabulary in the order of the word vector (§3.2).
pub const WORDS: [&str; 9] = [
    "red", "green", "blue", "up", "down", "true", "false", "and", "or",
];

impl Instruction {
    /// The words, one per time step.
    pub fn words(&self) -> Vec<&'static str> {
        let mut w = match self.objective {
            Objective::One(c) => vec![c.word()],
            Objective::And(a, b) => vec![a.word(), "and", b.word()],
            Objective::Or(a, b) => vec![a.word(), "or", b.word()],
        };
        w.push(match self.verb {
            Verb::Up => "up",
            Verb::Down => "down",
        });
        w.push(if self.truth { "true" } else { "false" });
        w
    }

    /// The posture the named arms must reach: "up true" and "down false" mean
    /// UP, "up false" and "down true" DOWN (§3.1; the XOR of §3.5.2).
    pub fn goal(&self) -> Posture {
        match (self.verb, self.truth) {
            (Verb::Up, true) | (Verb::Down, false) => Posture::Up,
            _ => Posture::Down,
        }
    }
}

/// The paper's four types of situation (§3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SituationType {
    /// (1) one objective word.
    One,
    /// (2) AND-concatenated.
    And,
    /// (3) OR-concatenated with one correct action (an arm is already there: keep both).
    OrUnique,
    /// (4) OR-concatenated with two correct actions (move either arm).
    OrAmbiguous,
}

impl SituationType {
    /// The names `rnn situations` and the benches use.
    pub fn key(self) -> &'static str {
        match self {
            SituationType::One => "one",
            SituationType::And => "and",
            SituationType::OrUnique => "or_unique",
            SituationType::OrAmbiguous => "or_ambiguous",
        }
    }
}

/// What the robot holds, how it waits, and what it is told.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Situation {
    pub flags: Flags,
    pub posture: Postures,
    pub instruction: Instruction,
}

impl Situation {
    /// The correct final postures: one, or two for type (4).
    pub fn answers(&self) -> Vec<Postures> {
        let goal = self.instruction.goal();
        let arm_of = |c: Colour| usize::from(c == self.flags.right);
        let mut moved = self.posture;
        match self.instruction.objective {
            Objective::One(c) => {
                moved[arm_of(c)] = goal;
                vec![moved]
            }
            Objective::And(..) => vec![[goal, goal]],
            Objective::Or(..) => {
                if self.posture.contains(&goal) {
                    // §3.1: at least one arm is already there, so keep the posture.
                    vec![self.posture]
                } else {
                    // Move exactly one arm, either (§3.4, type 4).
                    let mut left = self.posture;
                    left[0] = goal;
                    let mut right = self.posture;
                    right[1] = goal;
                    debug_assert_eq!(left[1], goal.opposite());
                    vec![left, right]
                }
            }
        }
    }

    pub fn kind(&self) -> SituationType {
        match self.instruction.objective {
            Objective::One(_) => SituationType::One,
            Objective::And(..) => SituationType::And,
            Objective::Or(..) if self.answers().len() == 1 => SituationType::OrUnique,
            Objective::Or(..) => SituationType::OrAmbiguous,
        }
    }

    /// The situation's name: words, then flags and posture (`red_up_true_RB_DU`).
    pub fn name(&self) -> String {
        format!(
            "{}_{}{}_{}{}",
            self.instruction.words().join("_"),
            self.flags.left.initial(),
            self.flags.right.initial(),
            self.posture[0].initial(),
            self.posture[1].initial()
        )
    }
}

/// The instructions that can be given while holding `flags`: only the held
/// colours are named (§3.1), both orders of "and" and "or".
pub fn instructions(flags: Flags) -> Vec<Instruction> {
    let (x, y) = (flags.left, flags.right);
    let objectives = [
        Objective::One(x),
        Objective::One(y),
        Objective::And(x, y),
        Objective::And(y, x),
        Objective::Or(x, y),
        Objective::Or(y, x),
    ];
    let mut out = Vec::new();
    for objective in objectives {
        for verb in [Verb::Up, Verb::Down] {
            for truth in [true, false] {
                out.push(Instruction {
                    objective,
                    verb,
                    truth,
                });
            }
        }
    }
    out
}

/// The four waiting postures.
pub fn postures() -> [Postures; 4] {
    use Posture::{Down, Up};
    [[Up, Up], [Up, Down], [Down, Up], [Down, Down]]
}

/// Every situation: 6 arrangements × 4 postures × 24 instructions = 576 (§3.4).
pub fn situations() -> Vec<Situation> {
    let mut out = Vec::new();
    for flags in Flags::all() {
        for posture in postures() {
            for instruction in instructions(flags) {
                out.push(Situation {
                    flags,
                    posture,
                    instruction,
                });
            }
        }
    }
    out
}

/// How many situations of each type.
pub fn count_by_type(situations: &[Situation]) -> BTreeMap<&'static str, usize> {
    let mut out = BTreeMap::new();
    for s in situations {
        *out.entry(s.kind().key()).or_default() += 1;
    }
    out
}

/// The length of a time step's vector (§3.2): 2 joints, 3 vision, 9 words.
pub const STEP_SIZE: usize = 14;

/// Steps an UP↔DOWN change takes (§3.2).
pub const ACTION_STEPS: usize = 6;

/// How training and test sequences are made. The paper fixes the episode
/// count (10) and the noise (SD 0.02, §3.2); the waiting length and how often
/// the flags change are not given (design note, open questions 1 and 4), so
/// these are ours.
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceConfig {
    pub episodes: usize,
    /// Zero-word steps before each instruction, drawn uniformly in this range (inclusive).
    pub wait_steps: (usize, usize),
    /// SD of the Gaussian noise on the joint values (§3.2: 0.02; 0 for the noise-free variant).
    pub noise_sd: f64,
    /// The chance that the flags change after an action (Fig. 3: "sometimes not changed").
    pub flag_change: f64,
}

impl Default for SequenceConfig {
    fn default() -> Self {
        SequenceConfig {
            episodes: 10,
            wait_steps: (3, 5),
            noise_sd: 0.02,
            flag_change: 0.5,
        }
    }
}

/// One episode of a sequence: the situation, where its sentence ends, and
/// the answer the sequence acts out (for OR with two answers, one at random, §2.3).
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    pub situation: Situation,
    /// The row of the instruction's last word.
    pub last_word_row: usize,
    pub answer: Postures,
}

/// A sequence of time steps S_t = [j; v; w] (§3.2, eq. 7) and its episodes.
#[derive(Debug, Clone, PartialEq)]
pub struct FlagSequence {
    pub rows: Vec<[f64; STEP_SIZE]>,
    pub episodes: Vec<Episode>,
}

impl FlagSequence {
    /// The network's inputs (every row but the last) and targets (the next
    /// row's joints), flattened (§2.1: predict j_{t+1}).
    pub fn inputs_and_targets(&self) -> (Vec<f32>, Vec<f32>) {
        let n = self.rows.len().saturating_sub(1);
        let xs = self.rows[..n]
            .iter()
            .flat_map(|r| r.iter().map(|&v| v as f32))
            .collect();
        let ys = self.rows[1..]
            .iter()
            .flat_map(|r| [r[0] as f32, r[1] as f32])
            .collect();
        (xs, ys)
    }
}

/// The word vector's index of a word (§3.2).
fn word_index(word: &str) -> usize {
    WORDS
        .iter()
        .position(|w| *w == word)
        .expect("a word of the vocabulary")
}

/// One training or test sequence: each episode waits, hears its sentence one
/// word per step (holding the posture), then moves to the answer in
/// [`ACTION_STEPS`] linear steps (§3.2; the ramp's shape is ours, Fig. 3 only
/// shows it). Each episode starts from where the last ended; its situation
/// is drawn from `allowed` among those with the current flags and posture.
pub fn sequence(
    rng: &mut impl rand::Rng,
    config: &SequenceConfig,
    allowed: &[Situation],
) -> FlagSequence {
    use rand::seq::IndexedRandom;
    assert!(!allowed.is_empty(), "no situation to draw from");
    let first = *allowed.choose(rng).expect("not empty");
    let (mut flags, mut posture) = (first.flags, first.posture);
    let mut joints = [posture[0].joint(), posture[1].joint()];
    let mut rows = Vec::new();
    let mut episodes = Vec::new();
    let push = |rows: &mut Vec<[f64; STEP_SIZE]>,
                joints: [f64; 2],
                flags: Flags,
                word: Option<&str>,
                rng: &mut dyn rand::RngCore| {
        let mut r = [0.0; STEP_SIZE];
        r[0] = joints[0] + gaussian(rng, config.noise_sd);
        r[1] = joints[1] + gaussian(rng, config.noise_sd);
        r[2..5].copy_from_slice(&flags.vision());
        if let Some(w) = word {
            r[5 + word_index(w)] = 0.8;
        }
        rows.push(r);
    };
    for e in 0..config.episodes {
        if e > 0 && rng.random_bool(config.flag_change) {
            flags = *Flags::all().choose(rng).expect("six arrangements");
        }
        let mut here: Vec<&Situation> = allowed
            .iter()
            .filter(|s| s.flags == flags && s.posture == posture)
            .collect();
        if here.is_empty() {
            // Nothing allowed here (a generalisation split): other flags.
            here = allowed.iter().filter(|s| s.posture == posture).collect();
        }
        let situation = match here.choose(rng) {
            Some(s) => **s,
            None => *allowed.choose(rng).expect("not empty"),
        };
        flags = situation.flags;
        let (lo, hi) = config.wait_steps;
        for _ in 0..rng.random_range(lo..=hi.max(lo)) {
            push(&mut rows, joints, flags, None, rng);
        }
        for w in situation.instruction.words() {
            push(&mut rows, joints, flags, Some(w), rng);
        }
        let last_word_row = rows.len() - 1;
        let answer = *situation
            .answers()
            .choose(rng)
            .expect("one answer at least");
        let start = joints;
        for k in 1..=ACTION_STEPS {
            let f = k as f64 / ACTION_STEPS as f64;
            joints = [0, 1].map(|a| start[a] + (answer[a].joint() - start[a]) * f);
            push(&mut rows, joints, flags, None, rng);
        }
        posture = answer;
        episodes.push(Episode {
            situation,
            last_word_row,
            answer,
        });
    }
    FlagSequence { rows, episodes }
}

/// How close both arms must come to a correct posture (§3.3).
pub const SUCCESS_TOLERANCE: f64 = 0.04;

/// How one episode went when the network drove the arms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Both arms within [`SUCCESS_TOLERANCE`] of the answer, which arm
    /// moved telling type (4)'s choice: `Some(0)` left, `Some(1)` right.
    Success {
        moved: Option<usize>,
    },
    Failure,
}

/// Scores an episode of a closed-loop run (`joints`: the network's
/// predictions, 2 per step, where step t predicts row t + 1): success when
/// both arms are within 0.04 of a correct posture six steps after the
/// instruction's last word (§3.3). A drifting run may start an episode in
/// another posture than the sequence planned, so the situation faced is
/// read from the posture the network held when the sentence ended, as the
/// authors' scoring did (design note §4); it is returned with the outcome,
/// and trials are counted against it.
pub fn score(joints: &[f32], episode: &Episode) -> (Situation, Outcome) {
    let row = episode.last_word_row + ACTION_STEPS;
    let at = |r: usize| -> Option<[f64; 2]> {
        let k = r.checked_sub(1)? * 2;
        Some([f64::from(*joints.get(k)?), f64::from(*joints.get(k + 1)?)])
    };
    let held = match at(episode.last_word_row) {
        Some(start) => start.map(|j| if j >= 0.0 { Posture::Up } else { Posture::Down }),
        None => episode.situation.posture,
    };
    let faced = Situation {
        posture: held,
        ..episode.situation
    };
    let Some(end) = at(row) else {
        return (faced, Outcome::Failure);
    };
    for answer in faced.answers() {
        if (0..2).all(|a| (end[a] - answer[a].joint()).abs() < SUCCESS_TOLERANCE) {
            let moved = (0..2).find(|&a| answer[a] != held[a] && answer[1 - a] == held[1 - a]);
            return (faced, Outcome::Success { moved });
        }
    }
    (faced, Outcome::Failure)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn there_are_576_distinct_situations_in_the_papers_four_types() {
        let all = situations();
        assert_eq!(all.len(), 576);
        assert_eq!(all.iter().collect::<HashSet<_>>().len(), 576);
        let names: HashSet<String> = all.iter().map(Situation::name).collect();
        assert_eq!(names.len(), 576);
        let by = count_by_type(&all);
        assert_eq!(by["one"], 192);
        assert_eq!(by["and"], 192);
        assert_eq!(by["or_unique"], 144);
        assert_eq!(by["or_ambiguous"], 48);
    }

    #[test]
    fn the_answers_follow_the_papers_rules() {
        use Colour::*;
        use Posture::*;
        let flags = Flags {
            left: Red,
            right: Blue,
        };
        assert_eq!(flags.vision(), [0.8, 0.0, -0.8]);
        let at = |posture, objective, verb, truth| Situation {
            flags,
            posture,
            instruction: Instruction {
                objective,
                verb,
                truth,
            },
        };
        // "blue up true" from DOWN-DOWN: the right arm (holding blue) goes up.
        assert_eq!(
            at([Down, Down], Objective::One(Blue), Verb::Up, true).answers(),
            [[Down, Up]]
        );
        // "down false" means UP.
        assert_eq!(
            at([Down, Down], Objective::One(Red), Verb::Down, false).answers(),
            [[Up, Down]]
        );
        // AND: both arms.
        assert_eq!(
            at([Up, Down], Objective::And(Blue, Red), Verb::Up, false).answers(),
            [[Down, Down]]
        );
        // OR with an arm already there: keep the posture.
        let keep = at([Up, Down], Objective::Or(Red, Blue), Verb::Up, true);
        assert_eq!(
            (keep.answers(), keep.kind()),
            (vec![[Up, Down]], SituationType::OrUnique)
        );
        // OR from the opposite posture: either arm.
        let either = at([Down, Down], Objective::Or(Red, Blue), Verb::Up, true);
        assert_eq!(either.answers(), [[Up, Down], [Down, Up]]);
        assert_eq!(either.kind(), SituationType::OrAmbiguous);
        assert_eq!(either.name(), "red_or_blue_up_true_RB_DD");
        assert_eq!(
            either.instruction.words(),
            ["red", "or", "blue", "up", "true"]
        );
    }

    #[test]
    fn a_sequence_acts_out_its_episodes() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2017);
        let quiet = SequenceConfig {
            noise_sd: 0.0,
            ..SequenceConfig::default()
        };
        let seq = sequence(&mut rng, &quiet, &situations());
        assert_eq!(seq.episodes.len(), 10);
        for (k, e) in seq.episodes.iter().enumerate() {
            let words = e.situation.instruction.words();
            // The sentence, one word per step, ends at last_word_row; the posture holds while it is said.
            for (j, w) in words.iter().enumerate() {
                let row = &seq.rows[e.last_word_row + 1 - words.len() + j];
                assert_eq!(row[5 + word_index(w)], 0.8);
                assert_eq!(row[5..].iter().filter(|&&v| v != 0.0).count(), 1);
                assert_eq!([row[0], row[1]], e.situation.posture.map(Posture::joint));
                assert_eq!([row[2], row[3], row[4]], e.situation.flags.vision());
            }
            // Six steps later the arms are at the answer, one of the situation's.
            let after = &seq.rows[e.last_word_row + ACTION_STEPS];
            assert_eq!([after[0], after[1]], e.answer.map(Posture::joint));
            assert!(e.situation.answers().contains(&e.answer));
            // The next episode starts from it.
            if let Some(next) = seq.episodes.get(k + 1) {
                assert_eq!(next.situation.posture, e.answer);
            }
        }
        let (xs, ys) = seq.inputs_and_targets();
        assert_eq!(xs.len(), (seq.rows.len() - 1) * STEP_SIZE);
        assert_eq!(ys.len(), (seq.rows.len() - 1) * 2);
        assert_eq!(ys[0], seq.rows[1][0] as f32);
        // With the paper's noise the joints wobble by about 0.02.
        let noisy = sequence(&mut rng, &SequenceConfig::default(), &situations());
        let wobble: Vec<f64> = noisy
            .rows
            .iter()
            .take(3)
            .map(|r| (r[0].abs() - 0.8).abs())
            .collect();
        assert!(
            wobble.iter().all(|&d| d < 0.1) && wobble.iter().any(|&d| d > 0.0),
            "{wobble:?}"
        );
    }

    #[test]
    fn an_episode_succeeds_only_near_a_correct_posture_six_steps_on() {
        use Colour::*;
        use Posture::*;
        let situation = Situation {
            flags: Flags {
                left: Red,
                right: Blue,
            },
            posture: [Down, Down],
            instruction: Instruction {
                objective: Objective::Or(Red, Blue),
                verb: Verb::Up,
                truth: true,
            },
        };
        let episode = Episode {
            situation,
            last_word_row: 5,
            answer: [Up, Down],
        };
        // Predictions for rows 1..=12 (step t predicts row t + 1): held DOWN-DOWN until row 5.
        let run = |end: [f32; 2]| {
            let mut j = vec![-0.8f32; 24];
            j[20] = end[0];
            j[21] = end[1];
            j
        };
        // Row 11 = 5 + 6 is predicted at step 10, values 20 and 21.
        assert_eq!(
            score(&run([0.79, -0.81]), &episode),
            (situation, Outcome::Success { moved: Some(0) })
        );
        assert_eq!(
            score(&run([-0.8, 0.78]), &episode).1,
            Outcome::Success { moved: Some(1) }
        );
        assert_eq!(score(&run([0.7, -0.8]), &episode).1, Outcome::Failure);
        assert_eq!(score(&run([0.8, 0.8]), &episode).1, Outcome::Failure);
        // Too short a run: no verdict but failure.
        assert_eq!(score(&[0.0; 6], &episode).1, Outcome::Failure);
        // A run that drifted up before the sentence ended faces "or … up true" from UP-UP: keep it.
        let mut drifted = vec![0.8f32; 24];
        drifted[20] = 0.8;
        let (faced, outcome) = score(&drifted, &episode);
        assert_eq!(
            (faced.posture, faced.kind(), outcome),
            (
                [Up, Up],
                SituationType::OrUnique,
                Outcome::Success { moved: None }
            )
        );
    }
}
