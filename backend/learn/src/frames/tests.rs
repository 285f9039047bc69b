//! Tests of the frame grammar: syntax errors, matching, the cloth grammar
//! against the simulator's phrasings, and the pretty-printer's round trip.

use super::*;

const SMALL: &str = "\
# a small grammar
FRAME FOLD
  verb: fold (over)? | tuck
  slot PART: [Part]
  slot POSITION: [Position]

FRAME WAVE
  verb: wave
[Part]
  [Det]? right (sleeve | arm) => right sleeve
  [Det]? (two sleeves | both sleeves) => sleeves
  [Det]? collar
[Position]
  (to | over to | onto)? the (middle | center) => middle
[Det]
  the | this
";

fn small() -> FrameGrammar {
    FrameGrammar::parse(SMALL).unwrap()
}

/// Checks lines of `utterance => FRAME`.
fn expect_frames(g: &FrameGrammar, cases: &str) {
    for line in cases.lines().map(str::trim).filter(|l| !l.is_empty()) {
        let (text, frame) = line.split_once(" => ").unwrap();
        let expected = VerbFrame::parse(frame).unwrap();
        assert_eq!(
            g.parse_utterance(text).map(|p| p.frame),
            Some(expected),
            "{text}"
        );
    }
}

#[test]
fn reads_frames_slots_and_nets() {
    let g = small();
    assert_eq!(g.frames().len(), 2);
    let fold = &g.frames()[0];
    assert_eq!(fold.name, "FOLD");
    assert_eq!(fold.verbs.len(), 2);
    assert_eq!(
        fold.slots[1],
        Slot {
            role: "POSITION".into(),
            net: "Position".into()
        }
    );
    assert_eq!(
        g.nets().iter().map(|n| n.name.as_str()).collect::<Vec<_>>(),
        ["Part", "Position", "Det"]
    );
    let part = g.net("Part").unwrap();
    assert_eq!(part.rules[0].value.as_deref(), Some("right sleeve"));
    assert_eq!(part.rules[2].value, None);
    assert_eq!(
        part.rules[0].alternatives[0][0],
        Element::Optional(Box::new(Element::Net("Det".into())))
    );
}

/// Bad grammars and their errors: undefined net, net and frame defined twice,
/// slot naming an unknown net, empty alternatives and values, recursion, syntax.
#[rustfmt::skip]
const ERRORS: [(&str, &str); 18] = [
    ("FRAME F\n  slot PART: [Part]\n[Part]\n  the [Side] sleeve\n", "line 4, column 7: undefined net [Side]"),
    ("FRAME F\n  slot PART: [P]\n[P]\n  a\n[P]\n  b\n", "line 5, column 1: net [P] is defined twice"),
    ("FRAME F\n  verb: x\nFRAME f\n  verb: y\n", "line 3, column 1: frame F is defined twice"),
    ("FRAME F\n  verb: go\n  slot PART:  [Nope]\n", "line 3, column 15: slot PART names an unknown net [Nope]"),
    ("FRAME F\n  slot P: [N]\n  slot p: [N]\n[N]\n  a\n", "line 3, column 8: slot P is defined twice in frame F"),
    ("[P]\n  a | | b\n", "line 2, column 7: empty alternative"),
    ("[P]\n  a |\n", "line 2, column 6: empty alternative"),
    ("[P]\n  => x\n", "line 2, column 3: empty alternative"),
    ("[P]\n  a () b\n", "line 2, column 6: empty alternative"),
    ("[P]\n  a => \n", "line 2, column 7: empty value after '=>'"),
    ("[P]\n  a => x | y\n", "line 2, column 10: a value may not contain '[', ']', '|' or '='"),
    ("[P]\n  (a | b c\n", "line 2, column 11: expected ')' to close the '(' at column 3"),
    ("[P]\n  a ! b\n", "line 2, column 5: unexpected '!'"),
    ("[P]\n  a = b\n", "line 2, column 5: expected '=> value' or the end of the line"),
    ("# top\n  a\n", "line 2, column 3: an indented line needs a header above it"),
    ("FRAME F\n  verb: go\n  sloth X: [P]\n", "line 3, column 3: expected 'verb: …' or 'slot ROLE: [Net]' in frame F"),
    ("FRAME F\n[P]\n  a\n", "line 1, column 1: frame F has no verb phrase and no slot"),
    ("[A]\n  x [B]\n[B]\n  y | [A] z\n", "line 2, column 5: net [A] is recursive: [B] leads back to [A]"),
];

#[test]
fn syntax_errors_name_line_and_column() {
    for (text, expected) in ERRORS {
        let e = FrameGrammar::parse(text).expect_err(text);
        assert_eq!(e.to_string(), expected, "{text:?}");
    }
    let e = FrameGrammar::parse("[P]\n  -a\n").unwrap_err();
    assert_eq!((e.line, e.column), (2, 3));
    assert!(e.message.starts_with("'-a' can never match a word"), "{e}");
    assert!(
        FrameGrammar::parse("[A]\n  x [A]?\n").is_err(),
        "a net naming itself"
    );
    assert!(
        FrameGrammar::parse("[P]\n  a\n[Q]\n").is_err(),
        "an empty net"
    );
}

#[test]
fn different_phrasings_give_one_canonical_value() {
    expect_frames(
        &small(),
        "fold the right sleeve => FOLD [PART: right sleeve]
         fold this right arm => FOLD [PART: right sleeve]
         fold right sleeve => FOLD [PART: right sleeve]
         tuck both sleeves onto the center => FOLD [PART: sleeves] [POSITION: middle]",
    );
    // Without `=> value`, the value is the words matched, nets included.
    expect_frames(&small(), "fold the collar => FOLD [PART: the collar]");
}

#[test]
fn fillers_are_skipped() {
    let g = small();
    let text = "okay, um, now fold the right sleeve over to the middle please";
    let p = g.parse_utterance(text).unwrap();
    assert_eq!(
        p.frame.to_string(),
        "FOLD [PART: right sleeve] [POSITION: middle]"
    );
    // okay um now | fold | the right sleeve | over to the middle | please
    assert_eq!(p.covered, [(3, 4), (4, 7), (7, 11)]);
    assert!((p.score - 8.0 / 12.0).abs() < 1e-12, "{}", p.score);
    assert_eq!(tokenize(text)[11], "please");
}

#[test]
fn optional_elements_may_be_left_out() {
    expect_frames(
        &small(),
        "fold the right sleeve to the middle => FOLD [PART: right sleeve] [POSITION: middle]
         fold right sleeve the middle => FOLD [PART: right sleeve] [POSITION: middle]
         fold over right sleeve over to the center => FOLD [PART: right sleeve] [POSITION: middle]
         to the middle, the right arm => FOLD [POSITION: middle] [PART: right sleeve]
         wave => WAVE",
    );
}

#[test]
fn unparsed_input_gives_none() {
    let g = small();
    assert_eq!(g.parse_utterance(""), None);
    assert_eq!(g.parse_utterance("okay, um, now please"), None);
    assert_eq!(
        g.parse_utterance("the left sleeve"),
        None,
        "'the' alone is no Part"
    );
    assert!(
        default_cloth_grammar()
            .parse_utterance("what a lovely day")
            .is_none()
    );
}

#[test]
fn the_frame_covering_most_words_wins() {
    // UNFOLD covers its verb too; with no verb said, the tie goes to FOLD,
    // the first frame; each slot fills once, so a second part is skipped.
    expect_frames(
        &default_cloth_grammar(),
        "unfold the right sleeve => UNFOLD [PART: right sleeve]
         open up both sleeves => UNFOLD [PART: sleeves]
         the right sleeve => FOLD [PART: right sleeve]
         fold the right sleeve the left sleeve => FOLD [PART: right sleeve]",
    );
}

/// Sentences in the cloth simulator's phrasing and the frames it attaches.
const SIMULATOR: &str = "\
fold the right sleeve => FOLD [PART: right sleeve]
now the right sleeve to the middle => FOLD [PART: right sleeve] [POSITION: middle]
okay, now fold over the left sleeve to the middle => FOLD [PART: left sleeve] [POSITION: middle]
okay, now fold the left sleeve over to the middle => FOLD [PART: left sleeve] [POSITION: middle]
tuck the left sleeve => FOLD [PART: left sleeve]
and then we fold both sleeves to the middle together => FOLD [PART: sleeves] [POSITION: middle] [MANNER: together]
next, both sleeves together => FOLD [PART: sleeves] [MANNER: together]
fold the right side to the middle in thirds => FOLD [PART: right side] [POSITION: middle] [MANNER: in thirds]
right side in thirds => FOLD [PART: right side] [MANNER: in thirds]
then fold over the left side in thirds => FOLD [PART: left side] [MANNER: in thirds]
fold it in thirds => FOLD [MANNER: in thirds]
fold the bottom up to the collar in half => FOLD [PART: bottom] [POSITION: top] [MANNER: in half]
next you bring the bottom in half => FOLD [PART: bottom] [MANNER: in half]
bring it in half => FOLD [MANNER: in half]
fold the left half onto the right in half again => FOLD [PART: left half] [POSITION: right] [MANNER: in half]
okay, now fold over the left half in half => FOLD [PART: left half] [MANNER: in half]
fold it in half again => FOLD [MANNER: in half]
fold the two sleeves in to the middle => FOLD [PART: sleeves] [POSITION: middle]
then tuck the two sleeves => FOLD [PART: sleeves]
now fold the sides to the middle in thirds => FOLD [PART: sides] [POSITION: middle] [MANNER: in thirds]
then the sides in thirds => FOLD [PART: sides] [MANNER: in thirds]
fold the t-shirt in half twice => FOLD [PART: t-shirt] [MANNER: in half twice]
fold it in half twice => FOLD [MANNER: in half twice]
next, the t-shirt => FOLD [PART: t-shirt]
";

#[test]
fn simulator_sentences_parse_to_their_frames() {
    let g = default_cloth_grammar();
    for line in SIMULATOR.lines() {
        let (text, frame) = line.split_once(" => ").unwrap();
        let expected = VerbFrame::parse(frame).unwrap();
        assert_eq!(
            g.parse_utterance(text).map(|p| p.frame),
            Some(expected),
            "{text}"
        );
    }
    assert_eq!(SIMULATOR.lines().count(), 24);
}

/// The simulator's phrasing tables (`step_roles`, `group_roles` in
/// datasets/src/cloth/language.rs): part; position; manner, each `words =
/// value` or `-`; then the verbs.
const TABLES: &str = "\
the right sleeve = right sleeve; to the middle = middle; -; fold, tuck, fold over
the left sleeve = left sleeve; to the middle = middle; -; fold, tuck, fold over
both sleeves = sleeves; to the middle = middle; together = together; fold, tuck, fold over
the right side = right side; to the middle = middle; in thirds = in thirds; fold, fold over
the left side = left side; to the middle = middle; in thirds = in thirds; fold, fold over
the bottom = bottom; up to the collar = top; in half = in half; fold, bring
the left half = left half; onto the right = right; in half = in half; fold, fold over
the left half = left half; onto the right = right; in half again = in half; fold, fold over
the two sleeves = sleeves; in to the middle = middle; -; fold, tuck
the sides = sides; to the middle = middle; in thirds = in thirds; fold
the t-shirt = t-shirt; -; in half twice = in half twice; fold
";

#[test]
fn every_simulator_rendering_parses_to_its_frame() {
    let g = default_cloth_grammar();
    let fillers = "|okay, now|and then we|next you|now|then|next,".split('|');
    let mut checked = 0;
    for row in TABLES.lines() {
        let cols: Vec<&str> = row.split("; ").collect();
        let role = |i: usize| cols[i].split_once(" = ");
        // As `render`: a part or a manner ("it" without a part); the verb may
        // be dropped when a part is said.
        for mask in 0..8 {
            let [part, position, manner] =
                [0, 1, 2].map(|i| role(i).filter(|_| mask & 1 << i != 0));
            if part.is_none() && manner.is_none() {
                continue;
            }
            let mut frame = String::from("FOLD");
            for (name, said) in [("PART", part), ("POSITION", position), ("MANNER", manner)] {
                if let Some((_, value)) = said {
                    frame += &format!(" [{name}: {value}]");
                }
            }
            let verbs = cols[3].split(", ").chain(part.map(|_| ""));
            for (filler, verb) in fillers
                .clone()
                .flat_map(|f| verbs.clone().map(move |v| (f, v)))
            {
                let mut words = vec![filler, verb, part.map_or("it", |p| p.0)];
                words.extend(position.map(|p| p.0).into_iter().chain(manner.map(|m| m.0)));
                words.retain(|w| !w.is_empty());
                expect_frames(&g, &format!("{} => {frame}", words.join(" ")));
                checked += 1;
            }
        }
    }
    assert!(checked > 1000, "{checked}");
}

#[test]
fn the_pretty_printer_round_trips() {
    for g in [small(), default_cloth_grammar()] {
        let text = g.to_string();
        let again = FrameGrammar::parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(again, g);
        assert_eq!(again.to_string(), text);
    }
    let text = small().to_string();
    assert!(
        text.starts_with("FRAME FOLD\n  verb: fold (over)? | tuck\n  slot PART: [Part]\n"),
        "{text}"
    );
    assert!(
        text.contains("\n[Part]\n  [Det]? right (sleeve | arm) => right sleeve\n"),
        "{text}"
    );
}

#[test]
fn serde_stores_the_grammar_as_text() {
    let g = small();
    let json = serde_json::to_value(&g).unwrap();
    assert_eq!(json, serde_json::Value::String(g.to_string()));
    assert_eq!(serde_json::from_value::<FrameGrammar>(json).unwrap(), g);
    assert!(serde_json::from_str::<FrameGrammar>("\"[P]\\n  a | | b\"").is_err());
    let p = g.parse_utterance("fold the right sleeve").unwrap();
    let back: FrameParse = serde_json::from_value(serde_json::to_value(&p).unwrap()).unwrap();
    assert_eq!(back, p);
}

#[test]
fn deeply_nested_groups_are_refused_where_they_go_too_deep() {
    // 100,000 `(` overflowed the parser's stack; so did 30,000, which fit
    // in MAX_GRAMMAR_BYTES.
    for n in [100_000, 30_000] {
        let text = format!("[P]\n  {}a{}\n", "(".repeat(n), ")".repeat(n));
        let started = std::time::Instant::now();
        let e = FrameGrammar::parse(&text).unwrap_err();
        assert!(started.elapsed().as_secs() < 2, "{e}");
        if text.len() > MAX_GRAMMAR_BYTES {
            assert!(e.message.contains("bytes"), "{e}");
        } else {
            assert_eq!((e.line, e.column), (2, 3 + MAX_GROUP_DEPTH), "{e}");
            assert!(e.message.contains("nested"), "{e}");
        }
    }
    // At the limit the groups read, match and print back.
    let deepest = format!(
        "FRAME F\n  slot X: [P]\n[P]\n  {}a?{}\n",
        "(b? ".repeat(MAX_GROUP_DEPTH),
        ")?".repeat(MAX_GROUP_DEPTH)
    );
    let g = FrameGrammar::parse(&deepest).unwrap();
    // Each group is matched once per start (this took 2^32 group matches).
    let started = std::time::Instant::now();
    let p = g.parse_utterance(&"b ".repeat(MAX_GROUP_DEPTH)).unwrap();
    assert!(started.elapsed().as_secs() < 2);
    assert_eq!(p.covered, [(0, MAX_GROUP_DEPTH)]);
    assert_eq!(FrameGrammar::parse(&g.to_string()).unwrap(), g);
}

#[test]
fn stacked_question_marks_make_an_element_optional_once() {
    // `a` and 1,000,000 `?` built a tree a million deep, which overflowed
    // the stack (dropping it, if nothing before); such a text is also
    // larger than a grammar may be.
    let text = format!("[P]\n  a{}\n", "?".repeat(1_000_000));
    let started = std::time::Instant::now();
    let e = FrameGrammar::parse(&text).unwrap_err();
    assert!(started.elapsed().as_secs() < 2, "{e}");
    assert_eq!((e.line, e.column), (1, 1));
    assert!(e.message.contains("bytes"), "{e}");
    let text = format!("FRAME F\n  slot X: [P]\n[P]\n  b a{}\n", "?".repeat(50_000));
    let g = FrameGrammar::parse(&text).unwrap();
    let optional_a = Element::Optional(Box::new(Element::Word("a".into())));
    assert_eq!(g.nets()[0].rules[0].alternatives[0][1], optional_a);
    assert_eq!(
        g.parse_utterance("b").unwrap().frame.to_string(),
        "F [X: b]"
    );
    assert_eq!(g.to_string(), "FRAME F\n  slot X: [P]\n\n[P]\n  b a?\n");
}

/// A frame whose slot net leads through `n` nets, one inside the next.
fn net_chain(n: usize) -> String {
    let mut text = String::from("FRAME F\n  slot X: [N0]\n");
    for i in 0..n - 1 {
        text += &format!("[N{i}]\n  [N{}]\n", i + 1);
    }
    text + &format!("[N{}]\n  a\n", n - 1)
}

#[test]
fn nets_lead_through_at_most_max_net_depth_nets() {
    let g = FrameGrammar::parse(&net_chain(MAX_NET_DEPTH)).unwrap();
    assert_eq!(
        g.parse_utterance("a").unwrap().frame.to_string(),
        "F [X: a]"
    );
    let e = FrameGrammar::parse(&net_chain(MAX_NET_DEPTH + 1)).unwrap_err();
    assert_eq!((e.line, e.column), (3, 1), "{e}");
    assert!(e.message.contains("deep"), "{e}");
    // 3,000 nets in a chain: the recursion check was quadratic in the
    // references and matching would have recursed 3,000 nets deep.
    let started = std::time::Instant::now();
    let e = FrameGrammar::parse(&net_chain(3_000)).unwrap_err();
    assert!(started.elapsed().as_secs() < 2, "{e}");
    assert!(e.message.contains("deep"), "{e}");
}

#[test]
fn an_utterance_longer_than_max_utterance_words_is_left_unparsed() {
    let g = small();
    let words = |n: usize| format!("fold the right sleeve{}", " um".repeat(n - 4));
    assert!(g.parse_utterance(&words(MAX_UTTERANCE_WORDS)).is_some());
    assert_eq!(g.parse_utterance(&words(MAX_UTTERANCE_WORDS + 1)), None);
    let started = std::time::Instant::now();
    assert_eq!(g.parse_utterance(&words(1_000_000)), None);
    assert!(started.elapsed().as_secs() < 5);
}

#[test]
fn matching_stops_when_its_work_is_spent() {
    // 2,000 optional words and 200 words to match: every prefix of the
    // utterance is a state at every element, hundreds of millions of
    // steps (seconds of a worker per utterance) without a budget.
    let text = format!("FRAME F\n  slot X: [P]\n[P]\n  {}\n", "a? ".repeat(2_000));
    let g = FrameGrammar::parse(&text).unwrap();
    let started = std::time::Instant::now();
    assert_eq!(g.parse_utterance(&"a ".repeat(200)), None);
    assert!(started.elapsed().as_secs() < 2);
    // Within the budget the same grammar matches.
    assert!(g.parse_utterance("a a a").is_some());
}

#[test]
fn a_frame_without_its_verb_skips_only_fillers() {
    let g = default_cloth_grammar();
    // "pick" is no filler: no verbless FOLD out of "up" and "the shirt".
    assert_eq!(g.parse_utterance("pick up the shirt"), None);
    assert_eq!(g.parse_utterance("grab the right sleeve"), None);
    expect_frames(
        &g,
        "and then the right sleeve to the middle => FOLD [PART: right sleeve] [POSITION: middle]",
    );
    // With its verb, a frame still skips any word.
    expect_frames(
        &g,
        "carefully fold the right sleeve => FOLD [PART: right sleeve]",
    );
    // A grammar without a [Filler] net takes a verbless frame only whole.
    let small = small();
    assert_eq!(small.parse_utterance("okay the right sleeve"), None);
    expect_frames(&small, "the right sleeve => FOLD [PART: right sleeve]");
}
