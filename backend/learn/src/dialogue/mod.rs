//! Dialogue-style correction of a parse: the studio narrates its
//! reading of a demonstration, asks about its least confident node, reads
//! the teacher's answer ([`acts`]), turns it into corrections (labels), and
//! re-parses with the corrections as constraints ([`reading::bias`]).
//!
//! - [`acts`]: the dialogue-act grammar (answer text → [`Act`]).
//! - [`reading`]: corrections, the parse under them, steps, the next question.
//! - [`narrate`]: the studio's sentences.
//! - [`teacher`]: a simulated teacher answering from ground truth (benchmarks, tests).
//!
//! Everything here is pure; storing turns and labels is the server's.

pub mod acts;
pub mod narrate;
pub mod reading;
pub mod teacher;
#[cfg(test)]
mod tests;

pub use acts::{Act, parse_act};
pub use reading::{Correction, CorrectionKind, Granularity, Item, Reading, bias, same_action};

use crate::aog::AndOrGraph;
use crate::parse::{Lattice, ParseConfig, ParseResult, parse_biased};

/// What the studio asked about last.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Question {
    pub span: (usize, usize),
    pub frame: Option<crate::VerbFrame>,
}

impl Question {
    pub fn of(item: &Item) -> Question {
        Question {
            span: item.span,
            frame: item.frame.clone(),
        }
    }
}

/// What to do with an answer.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Store these corrections; the string names the act (`confirm`,
    /// `relabel`, `reject`, `split`, `merge`, `name`).
    Correct(Vec<(Correction, &'static str)>),
    /// Reverse the teacher's last edit.
    Undo,
    /// Close the dialogue.
    Stop,
    /// Leave the question unanswered and move on.
    Skip,
    /// Ask this instead of guessing.
    Clarify(String),
}

/// Turns an act into what to store, given the question it answers and the
/// steps the teacher sees (numbered from 1).
pub fn interpret(act: &Act, question: Option<&Question>, steps: &[&Item]) -> Outcome {
    let need_question = || {
        Outcome::Clarify(
            "I have not asked about anything yet. Name steps by number, e.g. \"steps 2 and 3 together are called …\".".into(),
        )
    };
    let span_of = |(a, b): (usize, usize)| -> Result<(usize, usize), Outcome> {
        if b > steps.len() {
            return Err(Outcome::Clarify(format!(
                "There {} only {} step{} — which ones did you mean?",
                if steps.len() == 1 { "is" } else { "are" },
                steps.len(),
                if steps.len() == 1 { "" } else { "s" }
            )));
        }
        Ok((steps[a - 1].span.0, steps[b - 1].span.1))
    };
    match act {
        Act::Undo => Outcome::Undo,
        Act::Stop => Outcome::Stop,
        Act::Skip => Outcome::Skip,
        Act::Unclear(q) => Outcome::Clarify(q.clone()),
        Act::Yes => match question {
            None => need_question(),
            Some(Question { frame: None, .. }) => Outcome::Clarify(
                "Yes — but what was it? Say \"that was …\" with the action's name.".into(),
            ),
            Some(Question {
                frame: Some(f),
                span,
            }) => Outcome::Correct(vec![(Correction::action(f.clone(), *span), "confirm")]),
        },
        Act::No => match question {
            None => need_question(),
            Some(Question { frame: None, .. }) => Outcome::Skip,
            Some(Question {
                frame: Some(f),
                span,
            }) => Outcome::Correct(vec![(Correction::not_action(f.clone(), *span), "reject")]),
        },
        Act::Relabel { frame, affirmed } => match question {
            None => need_question(),
            Some(q) => match &q.frame {
                Some(asked) if same_action(asked, frame) => {
                    Outcome::Correct(vec![(Correction::action(asked.clone(), q.span), "confirm")])
                }
                Some(asked) if *affirmed => Outcome::Clarify(format!(
                    "You said yes, but named another action. Was it \u{201c}{}\u{201d} or \u{201c}{}\u{201d}?",
                    narrate::phrase(asked),
                    narrate::phrase(frame)
                )),
                _ => Outcome::Correct(vec![(Correction::action(frame.clone(), q.span), "relabel")]),
            },
        },
        Act::Split => match question {
            None => Outcome::Clarify(
                "Which step was more than one? Answer while I ask about it.".into(),
            ),
            Some(q) => Outcome::Correct(vec![(
                Correction::segment(CorrectionKind::SeveralSteps, q.span),
                "split",
            )]),
        },
        Act::Merge { steps: Some(range) } => match span_of(*range) {
            Ok(span) => Outcome::Correct(vec![(
                Correction::segment(CorrectionKind::OneStep, span),
                "merge",
            )]),
            Err(o) => o,
        },
        Act::Merge { steps: None } => {
            // "Those" are the steps inside the span asked about.
            let inside = question.map_or(0, |q| {
                steps
                    .iter()
                    .filter(|s| s.span.0 >= q.span.0 && s.span.1 <= q.span.1)
                    .count()
            });
            match question {
                Some(q) if inside >= 2 || q.span.1 >= q.span.0 + 2 => Outcome::Correct(vec![(
                    Correction::segment(CorrectionKind::OneStep, q.span),
                    "merge",
                )]),
                _ => Outcome::Clarify(
                    "Which steps were one step? Say e.g. \"steps 2 and 3 were one step\".".into(),
                ),
            }
        }
        Act::Name {
            steps: range,
            frame,
        } => match span_of(*range) {
            Ok(span) => Outcome::Correct(vec![(Correction::action(frame.clone(), span), "name")]),
            Err(o) => o,
        },
    }
}

/// Parses a demonstration's states with a graph under corrections and reads
/// the result.
pub fn reparse(
    g: &AndOrGraph,
    states: &[Vec<f32>],
    config: &ParseConfig,
    corrections: &[Correction],
) -> (ParseResult, Reading) {
    let lattice = Lattice::from_states(&g.states, states, config.k, config.temperature);
    let b = bias(g, corrections);
    let parse = parse_biased(g, &lattice, config, &b);
    let reading = Reading::new(g, &parse, corrections);
    (parse, reading)
}
