//! The two tasks of the logic-words paper (Yamada, Murata, Arie & Ogata,
//! "Representation Learning of Logic Words by an RNN", Front. Neurorobot.
//! 2017): instructions with referential words ("red", "up", "hit",
//! "slowly") and logic words ("true", "false", "and", "or", "not") that a
//! robot turns into arm motion, given what it sees and its posture.
//!
//! - [`flag`]: the simulated flag task (§3): two flags, two shoulder joints,
//!   576 situations in four types.
//! - [`split`]: the generalisation splits of Table 1 (25 % and 50 % held out).
//! - [`instruct`]: a typed instruction checked and laid out for a run, and
//!   training batches of fresh sequences of either task.
//! - [`evaluate`]: a flag model scored as §3.3 scores it; [`bell_score`]: a
//!   bell model scored as §4.3 does, with Table 2's choices.
//! - [`bell`]: the bell task (§4): three bells, two five-joint arms, 432
//!   situations in four types. The paper's trajectories come from a real
//!   robot and are not public; ours are synthesised (see the module).
//!
//! Each rule cites its section of the paper; `../shared/design/lstm.md`
//! reads the paper against the authors' code.

pub mod bell;
pub mod bell_score;
pub mod evaluate;
pub mod flag;
pub mod instruct;
pub mod split;

/// The paper's two tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Task {
    Flag,
    Bell,
}

impl Task {
    pub const ALL: [Task; 2] = [Task::Flag, Task::Bell];

    /// Its name in settings and model bodies: `flag`, `bell`.
    pub fn key(self) -> &'static str {
        match self {
            Task::Flag => "flag",
            Task::Bell => "bell",
        }
    }

    pub fn from_key(key: &str) -> Option<Task> {
        Task::ALL.into_iter().find(|t| t.key() == key)
    }

    /// Its vocabulary, in the order of the word vector (§3.2, §4.2).
    pub fn words(self) -> &'static [&'static str] {
        match self {
            Task::Flag => &flag::WORDS,
            Task::Bell => &bell::WORDS,
        }
    }

    /// The length of a time step's vector.
    pub fn step_size(self) -> usize {
        match self {
            Task::Flag => flag::STEP_SIZE,
            Task::Bell => bell::STEP_SIZE,
        }
    }

    /// The joints, the network's outputs: 2 shoulders, or two arms of five.
    pub fn joints(self) -> usize {
        match self {
            Task::Flag => 2,
            Task::Bell => 2 * bell::ARM_JOINTS,
        }
    }
}

/// Red, green and blue, in the order the paper's vectors use them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Colour {
    Red,
    Green,
    Blue,
}

impl Colour {
    pub const ALL: [Colour; 3] = [Colour::Red, Colour::Green, Colour::Blue];

    pub fn word(self) -> &'static str {
        match self {
            Colour::Red => "red",
            Colour::Green => "green",
            Colour::Blue => "blue",
        }
    }

    /// The index in the paper's vectors (R, G, B).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The initial the paper's tables use (R, G, B).
    pub fn initial(self) -> char {
        match self {
            Colour::Red => 'R',
            Colour::Green => 'G',
            Colour::Blue => 'B',
        }
    }
}

/// Of `all`, the arrangement whose vision vector is nearest `seen` (squared
/// distance); none when `seen` has another length.
pub(crate) fn nearest<T: Copy>(
    all: Vec<T>,
    vision: impl Fn(T) -> Vec<f64>,
    seen: &[f32],
) -> Option<T> {
    let distance = |t: T| -> f64 {
        let v = vision(t);
        v.iter()
            .zip(seen)
            .map(|(a, &b)| (a - f64::from(b)).powi(2))
            .sum()
    };
    if all.first().is_some_and(|&t| vision(t).len() != seen.len()) {
        return None;
    }
    all.into_iter()
        .min_by(|&a, &b| distance(a).total_cmp(&distance(b)))
}

/// A sample of N(0, sd²) (Box–Muller), for the joint noise; 0 when `sd` is 0.
pub(crate) fn gaussian(rng: &mut (impl rand::Rng + ?Sized), sd: f64) -> f64 {
    if sd == 0.0 {
        return 0.0;
    }
    let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos() * sd
}
