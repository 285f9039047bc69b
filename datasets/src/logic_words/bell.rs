//! The bell task (§4 of the paper): three bells, red, green and blue, stand
//! on the robot's left, centre and right; an instruction names a verb (hit,
//! point), an objective (one colour, two joined by "and" or "or", or "not"
//! and a colour) and an adverb (slowly, quickly). A side bell is acted on by
//! the nearer hand, the centre bell by either (§4.1).
//!
//! This module enumerates the situations and their correct actions, and
//! makes sequences of them with synthesised arm trajectories (ours: the
//! paper's were recorded on a real robot and are not public).

use super::{Colour, gaussian};
use std::collections::BTreeMap;

/// Where a bell stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Place {
    Left,
    Centre,
    Right,
}

/// A hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Hand {
    Left,
    Right,
}

/// The bells' colours at the left, centre and right (§4.1: 3! = 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Bells(pub [Colour; 3]);

impl Bells {
    pub fn all() -> Vec<Bells> {
        let mut out = Vec::new();
        for a in Colour::ALL {
            for b in Colour::ALL {
                for c in Colour::ALL {
                    if a != b && b != c && a != c {
                        out.push(Bells([a, b, c]));
                    }
                }
            }
        }
        out
    }

    pub fn place_of(self, colour: Colour) -> Place {
        match self.0.iter().position(|&c| c == colour) {
            Some(0) => Place::Left,
            Some(1) => Place::Centre,
            _ => Place::Right,
        }
    }

    /// Its name, `left-centre-right`, e.g. `red-green-blue`.
    pub fn name(self) -> String {
        self.0.map(|c| c.word()).join("-")
    }

    /// The arrangement whose vision vector is nearest `seen` (6 values).
    pub fn seen(seen: &[f32]) -> Option<Bells> {
        super::nearest(Bells::all(), |b| b.vision().to_vec(), seen)
    }

    /// The vision vector (§4.2): per place (left, centre, right) the sine and
    /// cosine of its colour's hue, R 0°, G 120°, B 240°.
    pub fn vision(self) -> [f64; 6] {
        let mut v = [0.0; 6];
        for (i, c) in self.0.iter().enumerate() {
            let hue = (c.index() as f64 * 120.0).to_radians();
            v[2 * i] = hue.sin();
            v[2 * i + 1] = hue.cos();
        }
        v
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Verb {
    Hit,
    Point,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Adverb {
    Slowly,
    Quickly,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Objective {
    One(Colour),
    And(Colour, Colour),
    Or(Colour, Colour),
    Not(Colour),
}

/// The vocabulary in the order of the word vector (§4.2).
pub const WORDS: [&str; 10] = [
    "hit", "point", "red", "green", "blue", "slowly", "quickly", "and", "or", "not",
];

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Instruction {
    pub verb: Verb,
    pub objective: Objective,
    pub adverb: Adverb,
}

impl Instruction {
    /// The words, one per time step: verb, objective, adverb (§4.1–4.2).
    pub fn words(&self) -> Vec<&'static str> {
        let mut w = vec![match self.verb {
            Verb::Hit => "hit",
            Verb::Point => "point",
        }];
        match self.objective {
            Objective::One(c) => w.push(c.word()),
            Objective::And(a, b) => w.extend([a.word(), "and", b.word()]),
            Objective::Or(a, b) => w.extend([a.word(), "or", b.word()]),
            Objective::Not(c) => w.extend(["not", c.word()]),
        }
        w.push(match self.adverb {
            Adverb::Slowly => "slowly",
            Adverb::Quickly => "quickly",
        });
        w
    }
}

/// Every instruction: 2 verbs × 18 objectives × 2 adverbs = 72 (§4.1).
pub fn instructions() -> Vec<Instruction> {
    let mut objectives: Vec<Objective> = Colour::ALL.iter().map(|&c| Objective::One(c)).collect();
    for a in Colour::ALL {
        for b in Colour::ALL {
            if a != b {
                objectives.push(Objective::And(a, b));
                objectives.push(Objective::Or(a, b));
            }
        }
    }
    objectives.extend(Colour::ALL.iter().map(|&c| Objective::Not(c)));
    let mut out = Vec::new();
    for verb in [Verb::Hit, Verb::Point] {
        for &objective in &objectives {
            for adverb in [Adverb::Slowly, Adverb::Quickly] {
                out.push(Instruction {
                    verb,
                    objective,
                    adverb,
                });
            }
        }
    }
    out
}

/// The paper's four types (§4.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SituationType {
    One,
    And,
    Or,
    Not,
}

impl SituationType {
    pub fn key(self) -> &'static str {
        match self {
            SituationType::One => "one",
            SituationType::And => "and",
            SituationType::Or => "or",
            SituationType::Not => "not",
        }
    }
}

/// One correct action: which hand goes to which bell (one or both hands).
pub type Action = Vec<(Hand, Place)>;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Situation {
    pub bells: Bells,
    pub instruction: Instruction,
}

/// The ways to act on one bell: the nearer hand, or either for the centre (§4.1).
fn one_bell(place: Place) -> Vec<Action> {
    match place {
        Place::Left => vec![vec![(Hand::Left, Place::Left)]],
        Place::Right => vec![vec![(Hand::Right, Place::Right)]],
        Place::Centre => vec![
            vec![(Hand::Left, Place::Centre)],
            vec![(Hand::Right, Place::Centre)],
        ],
    }
}

/// Two bells at once: the left hand takes the more leftward (§4.1, §4.4).
fn two_bells(a: Place, b: Place) -> Action {
    let (l, r) = if a < b { (a, b) } else { (b, a) };
    vec![(Hand::Left, l), (Hand::Right, r)]
}

impl Situation {
    pub fn kind(&self) -> SituationType {
        match self.instruction.objective {
            Objective::One(_) => SituationType::One,
            Objective::And(..) => SituationType::And,
            Objective::Or(..) => SituationType::Or,
            Objective::Not(_) => SituationType::Not,
        }
    }

    /// The correct actions: one, two or three (§4.4's ambiguous cases).
    pub fn answers(&self) -> Vec<Action> {
        let at = |c| self.bells.place_of(c);
        match self.instruction.objective {
            Objective::One(c) => one_bell(at(c)),
            Objective::And(a, b) => vec![two_bells(at(a), at(b))],
            // NOT c: the two other bells, together (§4.1).
            Objective::Not(c) => {
                let others: Vec<Place> = Colour::ALL
                    .iter()
                    .filter(|&&x| x != c)
                    .map(|&x| at(x))
                    .collect();
                vec![two_bells(others[0], others[1])]
            }
            Objective::Or(a, b) => {
                let mut out = one_bell(at(a));
                for action in one_bell(at(b)) {
                    if !out.contains(&action) {
                        out.push(action);
                    }
                }
                out
            }
        }
    }
}

/// Every situation: 72 instructions × 6 arrangements = 432 (§4.1).
pub fn situations() -> Vec<Situation> {
    let mut out = Vec::new();
    for bells in Bells::all() {
        for instruction in instructions() {
            out.push(Situation { bells, instruction });
        }
    }
    out
}

pub fn count_by_type(situations: &[Situation]) -> BTreeMap<&'static str, usize> {
    let mut out = BTreeMap::new();
    for s in situations {
        *out.entry(s.kind().key()).or_default() += 1;
    }
    out
}

/// The length of a time step's vector (§4.2): 10 joints, 6 vision, 10 words.
pub const STEP_SIZE: usize = 26;

/// Joints per arm: shoulder pitch, shoulder roll, elbow roll, elbow yaw, wrist yaw (§4.2).
pub const ARM_JOINTS: usize = 5;

/// Steps an action takes (§4.2: "approximately 16" quickly, "approximately 25" slowly).
pub fn action_steps(adverb: Adverb) -> usize {
    match adverb {
        Adverb::Quickly => 16,
        Adverb::Slowly => 25,
    }
}

/// Where a hand goes for a bell: the joint offsets from home at the
/// action's apex. The paper's trajectories were recorded on a real robot
/// and are not public (design note §5); these are ours: the arm reaches
/// across for the far places, pitches down to hit and stays higher and
/// straighter to point, the wrist turning to strike.
fn apex(hand: Hand, place: Place, verb: Verb) -> [f64; ARM_JOINTS] {
    // Roll towards the bell: outwards for its own side, inwards across.
    let side = match (hand, place) {
        (Hand::Left, Place::Left) | (Hand::Right, Place::Right) => 0.35,
        (_, Place::Centre) => 0.0,
        _ => -0.35,
    };
    let mirror = if hand == Hand::Left { 1.0 } else { -1.0 };
    match verb {
        Verb::Hit => [0.55, mirror * side, mirror * -0.45, 0.2, mirror * 0.5],
        Verb::Point => [0.7, mirror * side, mirror * -0.1, 0.0, 0.0],
    }
}

/// The arms' joints at `k` of `steps` steps into `action`, from home (0):
/// each moving hand goes out and back along a cosine bump.
pub fn joints_at(action: &Action, verb: Verb, k: usize, steps: usize) -> [f64; 2 * ARM_JOINTS] {
    let mut j = [0.0; 2 * ARM_JOINTS];
    let phase = (1.0 - (2.0 * std::f64::consts::PI * k as f64 / steps.max(1) as f64).cos()) / 2.0;
    for &(hand, place) in action {
        let at = if hand == Hand::Left { 0 } else { ARM_JOINTS };
        for (n, a) in apex(hand, place, verb).iter().enumerate() {
            j[at + n] = a * phase;
        }
    }
    j
}

/// One time step's vector (§4.2): the joints, what the robot sees of the
/// bells and the word heard (0.8 at its place; none for a word not in
/// [`WORDS`]).
pub fn row(joints: &[f64; 2 * ARM_JOINTS], bells: Bells, word: Option<&str>) -> [f64; STEP_SIZE] {
    let mut r = [0.0; STEP_SIZE];
    r[..2 * ARM_JOINTS].copy_from_slice(joints);
    r[10..16].copy_from_slice(&bells.vision());
    if let Some(k) = word.and_then(|w| WORDS.iter().position(|x| *x == w)) {
        r[16 + k] = 0.8;
    }
    r
}

/// One episode of a bell sequence and the answer it acts out (for an
/// ambiguous instruction, one at random, §2.3).
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    pub situation: Situation,
    pub last_word_row: usize,
    pub answer: Action,
}

#[derive(Debug, Clone, PartialEq)]
pub struct BellSequence {
    pub rows: Vec<[f64; STEP_SIZE]>,
    pub episodes: Vec<Episode>,
}

/// How bell sequences are made (§4.3: 8 episodes; the waiting length,
/// noise and how often the bells move are not given, design note §5).
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceConfig {
    pub episodes: usize,
    pub wait_steps: (usize, usize),
    pub noise_sd: f64,
    pub bell_change: f64,
}

impl Default for SequenceConfig {
    fn default() -> Self {
        SequenceConfig {
            episodes: 8,
            wait_steps: (3, 5),
            noise_sd: 0.0,
            bell_change: 0.5,
        }
    }
}

impl BellSequence {
    /// The network's inputs (every row but the last) and targets (the next row's joints).
    pub fn inputs_and_targets(&self) -> (Vec<f32>, Vec<f32>) {
        let n = self.rows.len().saturating_sub(1);
        let xs = self.rows[..n]
            .iter()
            .flat_map(|r| r.iter().map(|&v| v as f32))
            .collect();
        let ys = self.rows[1..]
            .iter()
            .flat_map(|r| r[..2 * ARM_JOINTS].iter().map(|&v| v as f32))
            .collect();
        (xs, ys)
    }
}

/// One sequence: each episode waits at home, hears its sentence one word a
/// step, then acts (both hands at once for AND and NOT) and is home again.
pub fn sequence(
    rng: &mut impl rand::Rng,
    config: &SequenceConfig,
    allowed: &[Situation],
) -> BellSequence {
    use rand::seq::IndexedRandom;
    assert!(!allowed.is_empty(), "no situation to draw from");
    let mut bells = allowed.choose(rng).expect("not empty").bells;
    let (mut rows, mut episodes) = (Vec::new(), Vec::new());
    let push = |rows: &mut Vec<[f64; STEP_SIZE]>,
                joints: [f64; 2 * ARM_JOINTS],
                bells: Bells,
                word: Option<&str>,
                rng: &mut dyn rand::RngCore| {
        let noisy = joints.map(|j| j + gaussian(rng, config.noise_sd));
        rows.push(row(&noisy, bells, word));
    };
    for e in 0..config.episodes {
        if e > 0 && rng.random_bool(config.bell_change) {
            bells = *Bells::all().choose(rng).expect("six arrangements");
        }
        let here: Vec<&Situation> = allowed.iter().filter(|s| s.bells == bells).collect();
        let situation = match here.choose(rng) {
            Some(s) => **s,
            None => *allowed.choose(rng).expect("not empty"),
        };
        bells = situation.bells;
        let (lo, hi) = config.wait_steps;
        for _ in 0..rng.random_range(lo..=hi.max(lo)) {
            push(&mut rows, [0.0; 10], bells, None, rng);
        }
        for w in situation.instruction.words() {
            push(&mut rows, [0.0; 10], bells, Some(w), rng);
        }
        let last_word_row = rows.len() - 1;
        let answer = situation
            .answers()
            .choose(rng)
            .expect("one answer at least")
            .clone();
        let steps = action_steps(situation.instruction.adverb);
        for k in 1..=steps {
            push(
                &mut rows,
                joints_at(&answer, situation.instruction.verb, k, steps),
                bells,
                None,
                rng,
            );
        }
        episodes.push(Episode {
            situation,
            last_word_row,
            answer,
        });
    }
    BellSequence { rows, episodes }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn there_are_432_distinct_situations_in_the_papers_four_types() {
        let all = situations();
        assert_eq!(all.len(), 432);
        assert_eq!(all.iter().collect::<HashSet<_>>().len(), 432);
        let by = count_by_type(&all);
        assert_eq!(
            (by["one"], by["and"], by["or"], by["not"]),
            (72, 144, 144, 72)
        );
    }

    #[test]
    fn the_ambiguous_cases_have_the_papers_counts() {
        // §4.4: (a) a single centre bell, 2 answers, 24 situations; (b) OR of
        // the side bells, 2 answers, 48; (c) OR of the centre and a side
        // bell, 3 answers, 96.
        let all = situations();
        let count = |kind: SituationType, answers: usize| {
            all.iter()
                .filter(|s| s.kind() == kind && s.answers().len() == answers)
                .count()
        };
        assert_eq!(count(SituationType::One, 2), 24);
        assert_eq!(count(SituationType::Or, 2), 48);
        assert_eq!(count(SituationType::Or, 3), 96);
        assert!(
            all.iter()
                .filter(|s| matches!(s.kind(), SituationType::And | SituationType::Not))
                .all(|s| s.answers().len() == 1)
        );
    }

    #[test]
    fn words_and_vision_follow_the_paper() {
        let bells = Bells([Colour::Green, Colour::Red, Colour::Blue]);
        let v = bells.vision();
        assert!((v[0] - 0.866).abs() < 1e-3 && (v[1] + 0.5).abs() < 1e-9);
        assert!(v[2].abs() < 1e-12 && (v[3] - 1.0).abs() < 1e-12);
        let s = Situation {
            bells,
            instruction: Instruction {
                verb: Verb::Hit,
                objective: Objective::Not(Colour::Red),
                adverb: Adverb::Quickly,
            },
        };
        assert_eq!(s.instruction.words(), ["hit", "not", "red", "quickly"]);
        // Not red: green (left) and blue (right), one hand each.
        assert_eq!(
            s.answers(),
            [vec![(Hand::Left, Place::Left), (Hand::Right, Place::Right)]]
        );
    }

    #[test]
    fn a_sequence_acts_each_answer_out_and_back_home() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2017);
        let seq = sequence(&mut rng, &SequenceConfig::default(), &situations());
        assert_eq!(seq.episodes.len(), 8);
        for e in &seq.episodes {
            let steps = action_steps(e.situation.instruction.adverb);
            let words = e.situation.instruction.words();
            let first = e.last_word_row + 1 - words.len();
            for (j, w) in words.iter().enumerate() {
                let row = &seq.rows[first + j];
                assert_eq!(row[16 + WORDS.iter().position(|x| x == w).unwrap()], 0.8);
                assert!(
                    row[..10].iter().all(|&v| v == 0.0),
                    "home while the sentence is said"
                );
                assert_eq!(&row[10..16], &e.situation.bells.vision());
            }
            // Halfway through, each acting hand is away from home and an idle one is home; at the end both are home.
            let mid = &seq.rows[e.last_word_row + steps / 2];
            for hand in [Hand::Left, Hand::Right] {
                let at = if hand == Hand::Left { 0 } else { ARM_JOINTS };
                let moving = e.answer.iter().any(|(h, _)| *h == hand);
                let away = mid[at..at + ARM_JOINTS].iter().any(|v| v.abs() > 0.2);
                assert_eq!(away, moving, "{:?} {hand:?}", e.situation);
            }
            assert!(
                seq.rows[e.last_word_row + steps][..10]
                    .iter()
                    .all(|v| v.abs() < 1e-9)
            );
            assert!(e.situation.answers().contains(&e.answer));
        }
        let (xs, ys) = seq.inputs_and_targets();
        assert_eq!(xs.len(), (seq.rows.len() - 1) * STEP_SIZE);
        assert_eq!(ys.len(), (seq.rows.len() - 1) * 10);
        // Quick actions are shorter than slow ones, and hitting differs from pointing.
        assert!(action_steps(Adverb::Quickly) < action_steps(Adverb::Slowly));
        let to_left = vec![(Hand::Left, Place::Left)];
        assert_ne!(
            joints_at(&to_left, Verb::Hit, 8, 16),
            joints_at(&to_left, Verb::Point, 8, 16)
        );
        // A hand reaching for the centre differs from one at its own side.
        assert_ne!(
            joints_at(&vec![(Hand::Left, Place::Centre)], Verb::Hit, 8, 16),
            joints_at(&to_left, Verb::Hit, 8, 16)
        );
    }
}
