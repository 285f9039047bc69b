//! What the teachers say and how it is aligned to the observed states.
//!
//! Each utterance is rendered from a verb frame with the teacher's habits
//! ([`Style`]): which roles they mention (`PART`, `POSITION`, `MANNER`), the
//! verb they use ("fold", "bring", "tuck", or none), fillers ("okay, now …").
//! The utterance's `frame` is what a semantic parser would recover from the
//! text: every verb maps to `FOLD`, and only the roles actually said appear.
//!
//! Alignment (Δ) comes from timing alone, as in the paper; see [`align`].

use super::task::{Group, Step};
use super::teachers::Style;
use rand::Rng;
use taskstudio_learn::{FrameArg, VerbFrame};

/// The words for one frame: `(spoken words, frame value)` per role.
struct Roles {
    part: Option<(&'static str, &'static str)>,
    position: Option<(&'static str, &'static str)>,
    manner: Option<(&'static str, &'static str)>,
    verbs: &'static [&'static str],
}

fn step_roles(step: Step, after_half: bool) -> Roles {
    let sleeve_verbs: &[&str] = &["fold", "tuck", "fold over"];
    match step {
        Step::RightSleeve => Roles {
            part: Some(("the right sleeve", "right sleeve")),
            position: Some(("to the middle", "middle")),
            manner: None,
            verbs: sleeve_verbs,
        },
        Step::LeftSleeve => Roles {
            part: Some(("the left sleeve", "left sleeve")),
            position: Some(("to the middle", "middle")),
            manner: None,
            verbs: sleeve_verbs,
        },
        Step::BothSleeves => Roles {
            part: Some(("both sleeves", "sleeves")),
            position: Some(("to the middle", "middle")),
            manner: Some(("together", "together")),
            verbs: sleeve_verbs,
        },
        Step::RightThird => Roles {
            part: Some(("the right side", "right side")),
            position: Some(("to the middle", "middle")),
            manner: Some(("in thirds", "in thirds")),
            verbs: &["fold", "fold over"],
        },
        Step::LeftThird => Roles {
            part: Some(("the left side", "left side")),
            position: Some(("to the middle", "middle")),
            manner: Some(("in thirds", "in thirds")),
            verbs: &["fold", "fold over"],
        },
        Step::BottomUp => Roles {
            part: Some(("the bottom", "bottom")),
            position: Some(("up to the collar", "top")),
            manner: Some(("in half", "in half")),
            verbs: &["fold", "bring"],
        },
        Step::Lengthwise => Roles {
            part: Some(("the left half", "left half")),
            position: Some(("onto the right", "right")),
            manner: Some(if after_half {
                ("in half again", "in half")
            } else {
                ("in half", "in half")
            }),
            verbs: &["fold", "fold over"],
        },
    }
}

fn group_roles(group: Group) -> Roles {
    match group {
        Group::Sleeves => Roles {
            part: Some(("the two sleeves", "sleeves")),
            position: Some(("in to the middle", "middle")),
            manner: None,
            verbs: &["fold", "tuck"],
        },
        Group::Sides => Roles {
            part: Some(("the sides", "sides")),
            position: Some(("to the middle", "middle")),
            manner: Some(("in thirds", "in thirds")),
            verbs: &["fold"],
        },
        Group::Halves => Roles {
            part: Some(("the t-shirt", "t-shirt")),
            position: None,
            manner: Some(("in half twice", "in half twice")),
            verbs: &["fold"],
        },
    }
}

/// Renders a frame's roles in a teacher's style: `(text, parsed frame)`.
fn render(roles: &Roles, style: Style, rng: &mut impl Rng) -> (String, VerbFrame) {
    // (say position, say manner, filler, drop the verb)
    let (p_pos, p_man, p_fill, p_drop) = match style {
        Style::Terse => (0.2, 0.5, 0.2, 0.4),
        Style::Plain => (0.5, 0.7, 0.4, 0.0),
        Style::Chatty => (0.85, 0.9, 0.8, 0.0),
    };
    let position = roles.position.filter(|_| rng.random_bool(p_pos));
    let mut manner = roles.manner.filter(|_| rng.random_bool(p_man));
    // A frame needs a part or a manner; "fold it in half" has no part.
    let part = if roles.part.is_some() && manner.is_some() && rng.random_bool(0.35) {
        None
    } else {
        roles.part
    };
    if part.is_none() && manner.is_none() {
        manner = roles.manner;
    }
    let mut words: Vec<&str> = Vec::new();
    if rng.random_bool(p_fill) {
        let fillers: &[&str] = match style {
            Style::Chatty => &["okay, now", "and then we", "next you", "now"],
            _ => &["now", "then", "next,"],
        };
        words.push(fillers[rng.random_range(0..fillers.len())]);
    }
    let verb = roles.verbs[rng.random_range(0..roles.verbs.len())];
    let drop_verb = part.is_some() && rng.random_bool(p_drop);
    if !drop_verb {
        words.push(verb);
    }
    words.push(part.map_or("it", |p| p.0));
    if let Some(p) = position {
        words.push(p.0);
    }
    if let Some(m) = manner {
        words.push(m.0);
    }
    let mut args = Vec::new();
    for (role, v) in [("PART", part), ("POSITION", position), ("MANNER", manner)] {
        if let Some((_, value)) = v {
            args.push(FrameArg {
                role: role.into(),
                value: value.into(),
            });
        }
    }
    let frame = VerbFrame {
        verb: "FOLD".into(),
        args,
    };
    (words.join(" "), frame)
}

/// What a teacher says for one step; `after_half` is true when the shirt is
/// already folded in half (so the lengthwise fold is "in half again").
pub fn say_step(
    step: Step,
    after_half: bool,
    style: Style,
    rng: &mut impl Rng,
) -> (String, VerbFrame) {
    render(&step_roles(step, after_half), style, rng)
}

/// What a teacher says for a whole sub-procedure.
pub fn say_group(group: Group, style: Style, rng: &mut impl Rng) -> (String, VerbFrame) {
    render(&group_roles(group), style, rng)
}

/// Δ, from timing. The observed states are at `times` (ascending); change
/// `c` is the interval `[times[c], times[c+1]]`. An utterance spoken over
/// `[start, end]` covers change `c` when their overlap is at least
/// `min_overlap` × the shorter of the two durations; Δ is the span from the
/// first covered change's start state to the last covered change's end state
/// (covered changes in between included). When no change qualifies, the one
/// with the largest overlap is taken, and when the utterance overlaps none
/// at all, the change whose midpoint is nearest to the utterance's.
/// Always `i < j`; needs at least two states.
pub fn align(times: &[i64], start: i64, end: i64, min_overlap: f64) -> (usize, usize) {
    assert!(times.len() >= 2, "alignment needs a state change");
    let changes = times.len() - 1;
    let overlap = |c: usize| (end.min(times[c + 1]) - start.max(times[c])).max(0) as f64;
    let shorter = |c: usize| ((end - start).min(times[c + 1] - times[c])).max(1) as f64;
    let covered: Vec<usize> = (0..changes)
        .filter(|&c| overlap(c) > 0.0 && overlap(c) >= min_overlap * shorter(c))
        .collect();
    if let (Some(&a), Some(&b)) = (covered.first(), covered.last()) {
        return (a, b + 1);
    }
    let best = (0..changes)
        .max_by(|&a, &b| overlap(a).total_cmp(&overlap(b)).then(b.cmp(&a)))
        .unwrap_or(0);
    if overlap(best) > 0.0 {
        return (best, best + 1);
    }
    let mid = (start + end) as f64 / 2.0;
    let nearest = (0..changes)
        .min_by(|&a, &b| {
            let d = |c: usize| ((times[c] + times[c + 1]) as f64 / 2.0 - mid).abs();
            d(a).total_cmp(&d(b))
        })
        .unwrap_or(0);
    (nearest, nearest + 1)
}

/// Spoken duration of a text in ms.
pub fn duration_ms(text: &str, ms_per_word: f64) -> i64 {
    (250.0 + ms_per_word * text.split_whitespace().count() as f64) as i64
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn alignment_follows_timing() {
        let t = [0, 1000, 2000, 3000];
        assert_eq!(align(&t, 1100, 1800, 0.3), (1, 2));
        // Spoken across two changes, mostly in both.
        assert_eq!(align(&t, 1200, 2900, 0.3), (1, 3));
        // A small spill into the previous change does not count.
        assert_eq!(align(&t, 950, 1900, 0.3), (1, 2));
        // After the last state: the nearest change.
        assert_eq!(align(&t, 3500, 4000, 0.3), (2, 3));
    }

    #[test]
    fn rendered_text_and_frame_agree() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for _ in 0..200 {
            for style in [Style::Terse, Style::Plain, Style::Chatty] {
                let (text, frame) = say_step(Step::BottomUp, false, style, &mut rng);
                assert_eq!(frame.verb, "FOLD");
                assert!(frame.arg("PART").is_some() || frame.arg("MANNER").is_some());
                if frame.arg("MANNER").is_some() {
                    assert!(text.contains("in half"), "{text}");
                }
                assert_eq!(VerbFrame::parse(&frame.to_string()).unwrap(), frame);
            }
        }
    }
}
