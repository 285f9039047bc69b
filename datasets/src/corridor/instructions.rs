//! Crowd-style instructions for the corridor behaviours, as the paper's
//! annotators wrote them after watching a demonstration's video (§IV-B: 913
//! sentences for 5 behaviours): many phrasings of each behaviour, typos,
//! and now and then a sentence that does not describe it at all, which the
//! cleaning step removes (§IV-A removed 30 of 300 by hand).
//!
//! The phrasings are ours: a small grammar per behaviour whose slots are
//! filled at random.

use rand::Rng;
use rand::seq::IndexedRandom;
use serde::{Deserialize, Serialize};

use super::drive::Behaviour;

/// One annotator's sentence for a demonstration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Instruction {
    pub text: String,
    /// Whether it describes the behaviour (the simulator's truth; the
    /// cleaning step does not see it).
    pub on_task: bool,
}

/// Share of sentences that describe something else.
pub const OFF_TASK: f64 = 0.1;
/// Share of sentences with a typo or two.
pub const TYPOS: f64 = 0.15;

const GO: &[&str] = &[
    "go", "drive", "move", "head", "proceed", "travel", "roll", "continue",
];
const STRAIGHT: &[&str] = &[
    "straight",
    "forward",
    "ahead",
    "straight ahead",
    "forwards",
    "down the hall",
];
const TAKE: &[&str] = &["take", "make", "hang"];
const TURN: &[&str] = &["turn", "go", "head", "veer", "swing", "bear"];
const AT_JUNCTION: &[&str] = &[
    "at the intersection",
    "at the junction",
    "at the end of the hallway",
    "at the end of the hall",
    "at the next intersection",
    "at the t",
    "where the hallway ends",
    "at the corner",
    "at the end of the corridor",
];
const UNTIL: &[&str] = &[
    "until",
    "till",
    "up to",
    "until you reach",
    "until you get to",
    "as far as",
];
const JUNCTION: &[&str] = &[
    "the intersection",
    "the junction",
    "the end of the hallway",
    "the crossing",
    "the t junction",
    "the next intersection",
];
const ALONG: &[&str] = &["down", "along", "through", "up"];
const HALL: &[&str] = &[
    "the hallway",
    "the hall",
    "the corridor",
    "this corridor",
    "the passage",
    "this hallway",
];
const IN_PLACE: &[&str] = &[
    "in place",
    "on the spot",
    "without moving forward",
    "where you are",
    "just there",
];
const ROTATE: &[&str] = &["rotate", "spin", "pivot", "turn"];
const PREFIX: &[&str] = &[
    "",
    "",
    "",
    "please ",
    "robot, ",
    "now ",
    "ok ",
    "can you ",
    "i want you to ",
];
const SUFFIX: &[&str] = &[
    "",
    "",
    "",
    " please",
    " and stop",
    " then stop",
    ".",
    " and wait",
];
const OFF: &[&str] = &[
    "the robot is moving",
    "i dont know what it is doing",
    "nice robot",
    "it is going really slow",
    "this is a hallway in an office",
    "the video is too dark to see",
    "nothing happens",
    "hello",
    "good job",
    "what am i supposed to write here",
    "the camera is shaking a lot",
    "it looks like a university building",
    "there is a door on the side",
    "i cant tell",
    "the robot has a camera",
    "video did not load",
    "somebody walked by",
    "there is a poster on the left wall",
    "the hallway at the end looks empty",
];

fn pick<'a>(rng: &mut impl Rng, words: &[&'a str]) -> &'a str {
    words.choose(rng).copied().unwrap_or_default()
}

/// One sentence describing `behaviour`, before typos.
fn phrase(behaviour: Behaviour, rng: &mut impl Rng) -> String {
    let side = match behaviour {
        Behaviour::StraightLeft | Behaviour::InPlaceLeft => "left",
        _ => "right",
    };
    let s = match behaviour {
        Behaviour::StraightLeft | Behaviour::StraightRight => match rng.random_range(0..7) {
            0 => format!(
                "{} {} and {} a {side} {}",
                pick(rng, GO),
                pick(rng, STRAIGHT),
                pick(rng, TAKE),
                pick(rng, AT_JUNCTION)
            ),
            1 => format!("{} a {side} {}", pick(rng, TAKE), pick(rng, AT_JUNCTION)),
            2 => format!("{side} {}", pick(rng, AT_JUNCTION)),
            3 => format!(
                "{} {} {} {} then {} {side}",
                pick(rng, GO),
                pick(rng, STRAIGHT),
                pick(rng, UNTIL),
                pick(rng, JUNCTION),
                pick(rng, TURN)
            ),
            4 => format!("{} {side} {}", pick(rng, TURN), pick(rng, AT_JUNCTION)),
            5 => format!(
                "{} {} {} and {} {side} at the end",
                pick(rng, GO),
                pick(rng, ALONG),
                pick(rng, HALL),
                pick(rng, TURN)
            ),
            _ => format!(
                "{} to {} and {} {side}",
                pick(rng, GO),
                pick(rng, JUNCTION),
                pick(rng, TURN)
            ),
        },
        Behaviour::InPlaceLeft | Behaviour::InPlaceRight => match rng.random_range(0..6) {
            0 => format!("{} {side} {}", pick(rng, TURN), pick(rng, IN_PLACE)),
            1 => format!("{} to the {side}", pick(rng, ROTATE)),
            2 => format!("{} {side} {}", pick(rng, ROTATE), pick(rng, IN_PLACE)),
            3 => format!("face the wall on your {side}"),
            4 => format!("turn ninety degrees to the {side}"),
            _ => format!("{} {side} without going anywhere", pick(rng, ROTATE)),
        },
        Behaviour::ToIntersection => match rng.random_range(0..5) {
            0 => format!(
                "{} {} {} {}",
                pick(rng, GO),
                pick(rng, STRAIGHT),
                pick(rng, UNTIL),
                pick(rng, JUNCTION)
            ),
            1 => format!("{} to {}", pick(rng, GO), pick(rng, JUNCTION)),
            2 => format!(
                "{} {} {} and stop {}",
                pick(rng, GO),
                pick(rng, ALONG),
                pick(rng, HALL),
                pick(rng, AT_JUNCTION)
            ),
            3 => format!("stop {}", pick(rng, AT_JUNCTION)),
            _ => format!(
                "{} {} and wait {}",
                pick(rng, GO),
                pick(rng, STRAIGHT),
                pick(rng, AT_JUNCTION)
            ),
        },
        Behaviour::ToEnd => match rng.random_range(0..5) {
            0 => format!("{} to the end of {}", pick(rng, GO), pick(rng, HALL)),
            1 => format!(
                "{} {} until you reach the wall",
                pick(rng, GO),
                pick(rng, STRAIGHT)
            ),
            2 => format!(
                "{} {} {} {} the end",
                pick(rng, GO),
                pick(rng, ALONG),
                pick(rng, HALL),
                pick(rng, UNTIL)
            ),
            3 => format!("{} all the way to the end", pick(rng, GO)),
            _ => format!(
                "{} {} and stop before the wall",
                pick(rng, GO),
                pick(rng, STRAIGHT)
            ),
        },
    };
    format!("{}{s}{}", pick(rng, PREFIX), pick(rng, SUFFIX))
}

/// A typing slip: a letter dropped, doubled, or two swapped.
fn typo(text: &str, rng: &mut impl Rng) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    let letters: Vec<usize> = (0..chars.len())
        .filter(|&i| chars[i].is_ascii_alphabetic())
        .collect();
    let Some(&at) = letters.choose(rng) else {
        return text.to_string();
    };
    match rng.random_range(0..3) {
        0 => {
            chars.remove(at);
        }
        1 => chars.insert(at, chars[at]),
        _ => {
            if at + 1 < chars.len() {
                chars.swap(at, at + 1);
            }
        }
    }
    chars.into_iter().collect()
}

/// `count` annotators' sentences for one demonstration of `behaviour`.
pub fn instructions(behaviour: Behaviour, count: usize, rng: &mut impl Rng) -> Vec<Instruction> {
    (0..count)
        .map(|_| {
            if rng.random::<f64>() < OFF_TASK {
                return Instruction {
                    text: pick(rng, OFF).to_string(),
                    on_task: false,
                };
            }
            let mut text = phrase(behaviour, rng);
            if rng.random::<f64>() < TYPOS {
                for _ in 0..rng.random_range(1..=2) {
                    text = typo(&text, rng);
                }
            }
            Instruction {
                text,
                on_task: true,
            }
        })
        .collect()
}

/// Words that say where to go or how to turn: a sentence with none of them
/// is dropped as not describing a behaviour (our rule for the paper's hand
/// cleaning).
const DIRECTION_WORDS: &[&str] = &[
    "left",
    "right",
    "straight",
    "forward",
    "forwards",
    "ahead",
    "intersection",
    "junction",
    "end",
    "turn",
    "rotate",
    "spin",
    "pivot",
    "corner",
    "wall",
    "crossing",
];

/// Whether the cleaning step keeps `text`.
pub fn keep(text: &str) -> bool {
    text.split(|c: char| !c.is_ascii_alphabetic())
        .any(|w| DIRECTION_WORDS.contains(&w.to_ascii_lowercase().as_str()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use std::collections::BTreeSet;

    #[test]
    fn sentences_vary_and_say_their_side() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let left = instructions(Behaviour::StraightLeft, 300, &mut rng);
        let distinct: BTreeSet<&str> = left.iter().map(|i| i.text.as_str()).collect();
        assert!(distinct.len() > 150, "{}", distinct.len());
        let off = left.iter().filter(|i| !i.on_task).count();
        assert!((15..=50).contains(&off), "{off}");
        // Without typos, an on-task left sentence says left and never right.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        for _ in 0..200 {
            let s = phrase(Behaviour::InPlaceLeft, &mut rng);
            assert!(s.contains("left") && !s.contains("right"), "{s}");
        }
    }

    #[test]
    fn cleaning_drops_what_names_no_direction() {
        assert!(keep("Please go straight and take a left at the t."));
        assert!(!keep("the robot is moving"));
        assert!(!keep("nice robot"));
        // A typo can hide every direction word: such a sentence goes too.
        assert!(!keep("go ot the intersectoin"));
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let all: Vec<Instruction> = Behaviour::ALL
            .iter()
            .flat_map(|&b| instructions(b, 100, &mut rng))
            .collect();
        let kept_off = all.iter().filter(|i| !i.on_task && keep(&i.text)).count();
        let dropped_on = all.iter().filter(|i| i.on_task && !keep(&i.text)).count();
        assert!(kept_off <= 12, "off-task kept: {kept_off}");
        assert!(dropped_on < 30, "on-task dropped: {dropped_on}");
    }
}
