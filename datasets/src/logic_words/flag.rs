//! The flag task (§3 of the paper): the robot holds a red, green or blue
//! flag in each hand (never the same colour) and waits with each arm UP or
//! DOWN; an instruction names an objective (one colour, or two joined by
//! "and" or "or"), a verb (up, down) and a truth value (true, false), and the
//! robot must raise or lower the arms it names.
//!
//! This module enumerates the situations and their correct postures; the
//! sequences the network is trained on are built from them.

use super::Colour;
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
}
