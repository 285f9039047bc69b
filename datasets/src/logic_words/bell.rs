//! The bell task (§4 of the paper): three bells, red, green and blue, stand
//! on the robot's left, centre and right; an instruction names a verb (hit,
//! point), an objective (one colour, two joined by "and" or "or", or "not"
//! and a colour) and an adverb (slowly, quickly). A side bell is acted on by
//! the nearer hand, the centre bell by either (§4.1).
//!
//! This module enumerates the situations and their correct actions.

use super::Colour;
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
}
