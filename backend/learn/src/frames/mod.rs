//! Semantic frame grammars, Phoenix style: teachers' utterances become
//! [`VerbFrame`]s (`FOLD [PART: left sleeve] [POSITION: middle]`), as the AoG
//! paper (§3) did with CMU Phoenix.
//!
//! A grammar has *frames* (a verb, the phrases that name it, and named slots)
//! and *nets* (non-terminals: alternatives of words and other nets). Parsing is
//! robust: words no net covers are skipped as fillers, and the frame whose
//! slots and verb cover the most words wins ([`FrameGrammar::parse_utterance`]).
//!
//! # The text format
//!
//! ```text
//! # a comment runs to the end of the line
//! FRAME FOLD                              # header lines start in column 1
//!   verb: fold (over)? | tuck | bring     # phrases naming the verb (optional line)
//!   slot PART: [Part]                     # a role, filled by a net
//!   slot POSITION: [Position]
//!
//! [Part]                                  # a net; its lines are indented
//!   [Det]? right (sleeve | arm) => right sleeve
//!   [Det]? two sleeves | both sleeves => sleeves
//! [Position]
//!   (to | over to | into)? the (middle | center) => middle
//! [Det]
//!   the | this | that
//! ```
//!
//! - A header line, unindented, is `FRAME NAME` or `[NetName]`; the indented
//!   lines after it are its body. Frame names and roles are upper-cased; net
//!   names are case-sensitive (letters, digits, `_`).
//! - A frame's body has `verb: phrases` lines and `slot ROLE: [Net]` lines
//!   (at most [`MAX_SLOTS`] slots). A frame needs a verb phrase or a slot; it
//!   can be matched without its verb word ("the right sleeve to the middle").
//! - A net line is `alternative | alternative … => value`. An alternative is
//!   a sequence of words, `[Net]` references and `( … | … )` groups; `?` right
//!   after an element makes it optional. Words are lower-cased letters and
//!   digits, with inner `'` or `-` (`t-shirt`), matched like the utterance's
//!   tokens ([`tokenize`]).
//! - The `=> value` is the canonical value the line's alternatives give a
//!   slot, so different phrasings fill a slot alike. Without it, a match's
//!   value is its words, each nested net contributing its own value.
//! - Nets may be used before they are defined, but not recursively.
//! - `x??` is `x?`: an element is optional once, however many `?` follow it.
//! - Bounds: a text of at most [`MAX_GRAMMAR_BYTES`], groups nested at most
//!   [`MAX_GROUP_DEPTH`] deep, a net leading through at most
//!   [`MAX_NET_DEPTH`] nets; utterances of more than [`MAX_UTTERANCE_WORDS`]
//!   words, or needing more than [`MAX_MATCH_WORK`] steps, are not matched.
//! - Matching takes each slot's (and the verb's) longest match at a word, so
//!   a verb phrase should not swallow a slot's first word (no `fold in` when
//!   `in half` is a manner).
//!
//! Errors carry line and column: undefined net, net or frame defined twice,
//! a slot naming an unknown net, empty alternative or value, recursion,
//! nesting past a bound, bad syntax. `Display` writes the text back; `parse(display(g)) == g`.
//!
//! Serde stores a grammar as its text (deserialising parses and validates).

mod grammar;
mod matcher;
#[cfg(test)]
mod tests;

pub use matcher::tokenize;

use crate::VerbFrame;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The net whose phrases a frame matched without its verb may skip (any
/// other skipped word leaves such an utterance unparsed).
pub const FILLER_NET: &str = "Filler";

/// The most slots one frame may have (the matcher tracks used slots as bits).
pub const MAX_SLOTS: usize = 12;

/// The largest grammar text read, in bytes (the cloth grammar is about 2 KB).
pub const MAX_GRAMMAR_BYTES: usize = 64 * 1024;

/// How deeply `( … )` groups may nest in one line: the reader and the
/// matcher recurse once per group.
pub const MAX_GROUP_DEPTH: usize = 32;

/// How many nets one match may lead through, a net inside a net (the
/// matcher recurses once per net): a net that names no net is 1 deep.
pub const MAX_NET_DEPTH: usize = 32;

/// The most work matching one utterance may take, in steps (a match
/// carried over one element, or 16 bytes of value copied); an utterance
/// that needs more is left unparsed. The cloth grammar takes about 5,000
/// steps for an utterance of 200 words, a tenth of a second's worth in a
/// debug build.
pub const MAX_MATCH_WORK: u64 = 10_000_000;

/// The most words of an utterance matched; a longer one is left unparsed
/// (the matcher's table grows with the words times 2^(slots + 1)).
pub const MAX_UTTERANCE_WORDS: usize = 200;

/// A validated frame grammar: frames in grammar order and the nets they use.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub struct FrameGrammar {
    frames: Vec<Frame>,
    nets: Vec<Net>,
}

/// A frame: the verb it produces, phrases that name it, and its slots.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// Upper-case verb of the produced [`VerbFrame`], e.g. `FOLD`.
    pub name: String,
    /// Phrases naming the verb; empty when the frame has none.
    pub verbs: Vec<Sequence>,
    pub slots: Vec<Slot>,
}

/// A role of a frame and the net that fills it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Slot {
    /// Upper-case role, e.g. `PART`.
    pub role: String,
    pub net: String,
}

/// A net (non-terminal): its lines, each alternatives with an optional value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Net {
    pub name: String,
    pub rules: Vec<Rule>,
}

/// One net line: `a | b => value`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rule {
    pub alternatives: Vec<Sequence>,
    /// The canonical value; `None` means "the matched words".
    pub value: Option<String>,
}

/// Elements matched one after the other.
pub type Sequence = Vec<Element>;

/// One element of an alternative.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Element {
    /// A lower-case word.
    Word(String),
    /// A reference to a net by name.
    Net(String),
    /// `( … | … )`: one of several sequences.
    Group(Vec<Sequence>),
    /// `x?`: the element or nothing.
    Optional(Box<Element>),
}

/// Where and why a grammar text is wrong (line and column count from 1).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct GrammarError {
    pub line: usize,
    pub column: usize,
    pub message: String,
}

/// The parse of an utterance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameParse {
    /// The frame, its arguments in the order they were said.
    pub frame: VerbFrame,
    /// Word spans `[start, end)` (indices into [`tokenize`]'s words) that the
    /// verb and the slots used, ascending; the other words were skipped.
    pub covered: Vec<(usize, usize)>,
    /// The share of the utterance's words covered, in `(0, 1]`.
    pub score: f64,
}

impl FrameGrammar {
    /// Reads the text format described in the module docs.
    pub fn parse(text: &str) -> Result<Self, GrammarError> {
        grammar::parse(text)
    }

    /// The frames, in grammar order (the order that breaks ties).
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// The nets, in the order they were defined.
    pub fn nets(&self) -> &[Net] {
        &self.nets
    }

    /// The net with this name.
    pub fn net(&self, name: &str) -> Option<&Net> {
        self.nets.iter().find(|n| n.name == name)
    }

    /// Robust parse of an utterance: the frame covering the most words (ties:
    /// fewer slot fills, then grammar order), each slot filled at most once by
    /// its longest match, fillers skipped. `None` when no verb phrase and no
    /// slot matched anything, or only slots matched and a skipped word is no
    /// `[Filler]` phrase, or the utterance has more than
    /// [`MAX_UTTERANCE_WORDS`] words, or matching it would take more than
    /// [`MAX_MATCH_WORK`] steps: the utterance is unparsed.
    pub fn parse_utterance(&self, text: &str) -> Option<FrameParse> {
        matcher::parse_utterance(self, text)
    }
}

/// The default grammar for the cloth-folding task (`cloth.frames`): the
/// phrasings of the cloth simulator's teachers, parsed into the frames the
/// simulator attaches to them, plus an `UNFOLD` frame.
pub fn default_cloth_grammar() -> FrameGrammar {
    FrameGrammar::parse(include_str!("cloth.frames")).expect("cloth.frames is a valid grammar")
}

impl fmt::Display for GrammarError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}, column {}: {}",
            self.line, self.column, self.message
        )
    }
}

impl std::error::Error for GrammarError {}

fn write_alternatives(f: &mut fmt::Formatter<'_>, alternatives: &[Sequence]) -> fmt::Result {
    for (i, seq) in alternatives.iter().enumerate() {
        if i > 0 {
            f.write_str(" | ")?;
        }
        for (j, e) in seq.iter().enumerate() {
            if j > 0 {
                f.write_str(" ")?;
            }
            write!(f, "{e}")?;
        }
    }
    Ok(())
}

impl fmt::Display for Element {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Element::Word(w) => f.write_str(w),
            Element::Net(n) => write!(f, "[{n}]"),
            Element::Group(alternatives) => {
                f.write_str("(")?;
                write_alternatives(f, alternatives)?;
                f.write_str(")")
            }
            Element::Optional(e) => write!(f, "{e}?"),
        }
    }
}

impl fmt::Display for FrameGrammar {
    /// Writes the text format: frames first, then nets, a blank line between.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        let mut gap = |f: &mut fmt::Formatter<'_>| {
            let r = if first { Ok(()) } else { f.write_str("\n") };
            first = false;
            r
        };
        for frame in &self.frames {
            gap(f)?;
            writeln!(f, "FRAME {}", frame.name)?;
            if !frame.verbs.is_empty() {
                f.write_str("  verb: ")?;
                write_alternatives(f, &frame.verbs)?;
                f.write_str("\n")?;
            }
            for s in &frame.slots {
                writeln!(f, "  slot {}: [{}]", s.role, s.net)?;
            }
        }
        for net in &self.nets {
            gap(f)?;
            writeln!(f, "[{}]", net.name)?;
            for rule in &net.rules {
                f.write_str("  ")?;
                write_alternatives(f, &rule.alternatives)?;
                if let Some(v) = &rule.value {
                    write!(f, " => {v}")?;
                }
                f.write_str("\n")?;
            }
        }
        Ok(())
    }
}

impl From<FrameGrammar> for String {
    fn from(g: FrameGrammar) -> String {
        g.to_string()
    }
}

impl TryFrom<String> for FrameGrammar {
    type Error = GrammarError;
    fn try_from(text: String) -> Result<Self, GrammarError> {
        FrameGrammar::parse(&text)
    }
}
