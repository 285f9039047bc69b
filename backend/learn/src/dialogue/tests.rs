//! Dialogue tests: the act grammar on a table of phrasings, the edits each
//! act produces, the reading of a parse, and re-parsing under corrections.

use super::*;
use crate::VerbFrame;
use crate::aog::evaluate::{complex_labels, primitive_labels};
use crate::aog::{self, AlignedFrame, AogConfig, InductionConfig, Similarity};
use crate::frames::default_cloth_grammar;

fn f(s: &str) -> VerbFrame {
    VerbFrame::parse(s).unwrap()
}

fn act(text: &str) -> Act {
    let grammar = default_cloth_grammar();
    parse_act(text, &|p| grammar.parse_utterance(p).map(|x| x.frame))
}

#[test]
fn act_grammar_reads_a_table_of_phrasings() {
    let left = f("FOLD [PART: left sleeve]");
    let sleeves = act("steps 2 and 3 together are called fold the sleeves");
    let Act::Name { steps, frame } = &sleeves else {
        panic!("{sleeves:?}")
    };
    assert_eq!(*steps, (2, 3));
    assert_eq!(frame.verb, "FOLD");
    let table: Vec<(&str, Act)> = vec![
        ("yes", Act::Yes),
        ("Yes.", Act::Yes),
        ("yeah", Act::Yes),
        ("that's right", Act::Yes),
        ("Correct!", Act::Yes),
        ("no", Act::No),
        ("Nope.", Act::No),
        ("that's wrong", Act::No),
        ("undo", Act::Undo),
        ("take that back", Act::Undo),
        ("stop", Act::Stop),
        ("that's all", Act::Stop),
        ("skip", Act::Skip),
        ("I don't know", Act::Skip),
        ("that was two steps", Act::Split),
        ("no, that was 2 steps", Act::Split),
        ("it was several steps", Act::Split),
        ("those were one step", Act::Merge { steps: None }),
        ("these are a single step", Act::Merge { steps: None }),
        (
            "steps 2 and 3 were one step",
            Act::Merge {
                steps: Some((2, 3)),
            },
        ),
        (
            "merge steps three and four",
            Act::Merge {
                steps: Some((3, 4)),
            },
        ),
        (
            "no, that was FOLD [PART: left sleeve]",
            Act::Relabel {
                frame: left.clone(),
                affirmed: false,
            },
        ),
        (
            "no, that was fold the left sleeve",
            Act::Relabel {
                frame: act_frame("fold the left sleeve"),
                affirmed: false,
            },
        ),
        (
            "that was fold the left sleeve",
            Act::Relabel {
                frame: act_frame("fold the left sleeve"),
                affirmed: false,
            },
        ),
        (
            "yes, that was fold the left sleeve",
            Act::Relabel {
                frame: act_frame("fold the left sleeve"),
                affirmed: true,
            },
        ),
    ];
    for (text, want) in table {
        assert_eq!(act(text), want, "{text:?}");
    }
}

fn act_frame(text: &str) -> VerbFrame {
    default_cloth_grammar()
        .parse_utterance(text)
        .expect("the cloth grammar reads it")
        .frame
}

#[test]
fn act_grammar_asks_instead_of_guessing() {
    for text in [
        "",
        "yes and no",
        "yes, no",
        "maybe",
        "I think so",
        "the weather is nice",
        "no, that was",
        "no, that was flibbertigibbet wobble",
        "steps 2 and 2 were one step",
        "steps 0 and 1 were one step",
        "steps 2 and 3",
        "yes, that was two steps",
    ] {
        assert!(
            matches!(act(text), Act::Unclear(_)),
            "{text:?} should get a clarification, got {:?}",
            act(text)
        );
    }
}

/// Four observations per demonstration, two ways through: 0 → 1 → 3 (right
/// then left) and 0 → 2 → 3 (left then right); states are 1-D.
fn two_way_graph() -> aog::AndOrGraph {
    let right = f("FOLD [PART: right sleeve]");
    let left = f("FOLD [PART: left sleeve]");
    let mut demos = Vec::new();
    for r in 0..6 {
        let jitter = r as f32 * 0.1;
        let (mid, first, second) = if r % 2 == 0 {
            (10.0, right.clone(), left.clone())
        } else {
            (20.0, left.clone(), right.clone())
        };
        demos.push(aog::Demonstration {
            states: vec![vec![jitter], vec![mid + jitter], vec![30.0 + jitter]],
            utterances: vec![
                AlignedFrame {
                    frame: first,
                    span: (0, 1),
                },
                AlignedFrame {
                    frame: second,
                    span: (1, 2),
                },
            ],
        });
    }
    let states: Vec<&[f32]> = demos
        .iter()
        .flat_map(|d| d.states.iter().map(Vec::as_slice))
        .collect();
    let sim = Similarity::fit_distance(&states, 1.0);
    aog::fit(
        &demos,
        &sim,
        &AogConfig {
            cluster_threshold: 0.5,
            induction: InductionConfig {
                min_support: 1,
                ..InductionConfig::default()
            },
        },
    )
}

fn config() -> crate::parse::ParseConfig {
    crate::parse::ParseConfig {
        k: 3,
        temperature: 5.0,
        ..Default::default()
    }
}

#[test]
fn reading_without_corrections_reads_as_the_evaluation_does() {
    let g = two_way_graph();
    let states = vec![vec![0.0], vec![10.0], vec![30.0]];
    let (parse, reading) = reparse(&g, &states, &config(), &[]);
    assert_eq!(reading.primitive_labels(), primitive_labels(&g, &parse));
    assert_eq!(reading.complex_labels(), complex_labels(&g, &parse));
    let text = narrate::narrate(&reading, Granularity::Primitive);
    assert!(
        text.starts_with("First you folded the right sleeve"),
        "{text}"
    );
    assert!(text.contains("Then you folded the left sleeve"), "{text}");
}

#[test]
fn a_rejection_re_parses_the_other_way() {
    let g = two_way_graph();
    // Halfway between the two middle states: either reading is possible.
    let states = vec![vec![0.0], vec![15.0], vec![30.0]];
    let (_, before) = reparse(&g, &states, &config(), &[]);
    let first = before.steps(Granularity::Primitive)[0]
        .frame
        .clone()
        .unwrap();
    let reject = Correction::not_action(first.clone(), (0, 1));
    let (_, after) = reparse(&g, &states, &config(), &[reject]);
    let now = after.steps(Granularity::Primitive)[0].frame.clone();
    assert!(now.is_some(), "the other reading is labelled");
    assert_ne!(now.unwrap(), first, "the rejected label is gone");
    // And confirming the first reading keeps it.
    let confirm = Correction::action(first.clone(), (0, 1));
    let (_, kept) = reparse(&g, &states, &config(), &[confirm]);
    let step = kept.steps(Granularity::Primitive)[0];
    assert_eq!(step.frame.as_ref(), Some(&first));
    assert!(step.corrected && step.confidence == 1.0);
}

#[test]
fn every_act_produces_its_edit() {
    let g = two_way_graph();
    let states = vec![vec![0.0], vec![10.0], vec![30.0]];
    let (_, reading) = reparse(&g, &states, &config(), &[]);
    let steps = reading.steps(Granularity::Primitive);
    assert_eq!(steps.len(), 2);
    // Unlabelled nodes come first: their label confidence is 0.
    let first = reading.next_question(&[], 1.1, None).unwrap();
    assert!(first.frame.is_none() || reading.items.iter().all(|i| i.root || i.frame.is_some()));
    let q = Question::of(steps[0]);
    let asked = q.frame.clone().unwrap();
    let only = |o: Outcome| match o {
        Outcome::Correct(mut v) if v.len() == 1 => v.remove(0),
        other => panic!("{other:?}"),
    };
    let (c, name) = only(interpret(&Act::Yes, Some(&q), &steps));
    assert_eq!(
        (c.kind, name, c.span),
        (CorrectionKind::Action, "confirm", q.span)
    );
    let (c, name) = only(interpret(&Act::No, Some(&q), &steps));
    assert_eq!(
        (c.kind, name, c.frame),
        (CorrectionKind::NotAction, "reject", Some(asked.clone()))
    );
    let other = f("FOLD [MANNER: in half]");
    let relabel = Act::Relabel {
        frame: other.clone(),
        affirmed: false,
    };
    let (c, name) = only(interpret(&relabel, Some(&q), &steps));
    assert_eq!(
        (c.kind, name, c.frame),
        (CorrectionKind::Action, "relabel", Some(other.clone()))
    );
    let (c, name) = only(interpret(&Act::Split, Some(&q), &steps));
    assert_eq!((c.kind, name), (CorrectionKind::SeveralSteps, "split"));
    let merge = Act::Merge {
        steps: Some((1, 2)),
    };
    let (c, name) = only(interpret(&merge, Some(&q), &steps));
    assert_eq!(
        (c.kind, name, c.span),
        (CorrectionKind::OneStep, "merge", (0, 2))
    );
    let named = Act::Name {
        steps: (1, 2),
        frame: f("FOLD [PART: sleeves]"),
    };
    let (c, name) = only(interpret(&named, Some(&q), &steps));
    assert_eq!(
        (c.kind, name, c.span),
        (CorrectionKind::Action, "name", (0, 2))
    );
    // Out of range, a merge of a single change, and a yes that names another action.
    let far = Act::Merge {
        steps: Some((2, 5)),
    };
    assert!(matches!(
        interpret(&far, Some(&q), &steps),
        Outcome::Clarify(_)
    ));
    let one = Act::Merge { steps: None };
    assert!(matches!(
        interpret(&one, Some(&q), &steps),
        Outcome::Clarify(_)
    ));
    let contradiction = Act::Relabel {
        frame: other,
        affirmed: true,
    };
    assert!(matches!(
        interpret(&contradiction, Some(&q), &steps),
        Outcome::Clarify(_)
    ));
    assert_eq!(interpret(&Act::Undo, Some(&q), &steps), Outcome::Undo);
    assert!(matches!(
        interpret(&Act::Yes, None, &steps),
        Outcome::Clarify(_)
    ));

    // A merge then a name: the two steps read as one named step.
    let corrections = vec![
        Correction::segment(CorrectionKind::OneStep, (0, 2)),
        Correction::action(f("FOLD [PART: sleeves]"), (0, 2)),
    ];
    let (_, merged) = reparse(&g, &states, &config(), &corrections);
    let steps = merged.steps(Granularity::Primitive);
    assert_eq!(steps.len(), 1, "{steps:?}");
    assert_eq!(steps[0].frame, Some(f("FOLD [PART: sleeves]")));
    assert_eq!(
        merged.complex_labels(),
        vec![(f("FOLD [PART: sleeves]"), (0, 2))]
    );
}

#[test]
fn the_simulated_teacher_answers_from_the_truth() {
    let right = f("FOLD [PART: right sleeve] [POSITION: middle]");
    let truth = teacher::Truth {
        actions: vec![(right.clone(), (0, 1))],
    };
    let ask = |frame: &str, span| Question {
        span,
        frame: Some(f(frame)),
    };
    assert_eq!(
        truth.answer(&ask("FOLD [PART: right sleeve]", (0, 1))),
        "yes"
    );
    let no = truth.answer(&ask("FOLD [PART: left sleeve]", (0, 1)));
    assert_eq!(
        act(&no),
        Act::Relabel {
            frame: right,
            affirmed: false
        }
    );
    assert_eq!(truth.answer(&ask("FOLD [PART: left sleeve]", (1, 2))), "no");
}

#[test]
fn past_tense_and_clock() {
    assert_eq!(narrate::past("fold"), "folded");
    assert_eq!(narrate::past("place"), "placed");
    assert_eq!(narrate::past("flip"), "flipped");
    assert_eq!(narrate::past("put"), "put");
    assert_eq!(narrate::past("carry"), "carried");
    assert_eq!(narrate::clock(72_500), "1:12");
    assert_eq!(narrate::span_clock((0, 1), &[12_000, 18_000]), "0:12–0:18");
}

#[test]
fn a_merge_keeps_a_label_from_its_parts() {
    let g = two_way_graph();
    let states = vec![vec![0.0], vec![10.0], vec![30.0]];
    let (_, reading) = reparse(&g, &states, &config(), &[]);
    let parts = reading.steps(Granularity::Primitive);
    assert_eq!(parts.len(), 2);
    let (a, b) = (
        parts[0].frame.clone().unwrap(),
        parts[1].frame.clone().unwrap(),
    );
    assert!(
        !same_action(&a, &b),
        "the fixture's two steps are different actions"
    );
    let merge = Correction::segment(CorrectionKind::OneStep, (0, 2));

    // Two different actions: the merged step is named after one of them and
    // asked about, not left as "?".
    let (_, merged) = reparse(&g, &states, &config(), std::slice::from_ref(&merge));
    let steps = merged.steps(Granularity::Primitive);
    assert_eq!(steps.len(), 1, "{steps:?}");
    let named = steps[0]
        .frame
        .clone()
        .expect("the merged step keeps a label");
    assert!(same_action(&named, &a) || same_action(&named, &b));
    let q = merged
        .next_step_question(&steps, &[], 1.1)
        .expect("it asks which");
    assert_eq!(q.span, (0, 2));

    // Both parts called the same: the merged step is that, and settled.
    let same = vec![
        Correction::action(a.clone(), (0, 1)),
        Correction::action(a.clone(), (1, 2)),
        merge,
    ];
    let (_, merged) = reparse(&g, &states, &config(), &same);
    let steps = merged.steps(Granularity::Primitive);
    assert_eq!(steps.len(), 1);
    assert_eq!(steps[0].frame.as_ref(), Some(&a));
    assert!(steps[0].corrected);
}

#[test]
fn the_studio_asks_about_listed_steps_never_the_whole_demonstration() {
    let g = two_way_graph();
    let states = vec![vec![0.0], vec![10.0], vec![30.0]];
    let (_, reading) = reparse(&g, &states, &config(), &[]);
    let whole = reading
        .items
        .iter()
        .find(|i| i.root)
        .expect("a full parse has a root")
        .span;
    for granularity in [
        Granularity::Primitive,
        Granularity::Intermediate,
        Granularity::Task,
    ] {
        let steps = reading.steps(granularity);
        let mut asked = Vec::new();
        while let Some(q) = reading.next_step_question(&steps, &asked, 1.1) {
            assert_ne!(
                q.span, whole,
                "{granularity:?} asked about the whole demonstration"
            );
            assert!(
                steps.iter().any(|s| s.span == q.span),
                "{granularity:?} asked about a step not listed"
            );
            asked.push(q.span);
        }
    }
    // Each step's fit is the parse's own confidence, the figure the parse panel shows.
    for s in reading.steps(Granularity::Primitive) {
        assert!(s.fit > 0.0 && s.fit <= 1.0);
        assert!(s.confidence <= s.fit);
    }
}
