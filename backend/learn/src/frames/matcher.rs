//! Robust, Phoenix-style matching of an utterance against a frame grammar:
//! nets matched at every word position, then per frame a dynamic program over
//! positions that fills each slot at most once and skips filler words; and
//! the checks, made as a grammar is read, that matching relies on.

use super::grammar::{Ref, error};
use super::{Element, Frame, FrameGrammar, FrameParse, GrammarError, Net, Sequence};
use crate::{FrameArg, VerbFrame};
use std::collections::HashMap;

/// Lower-case words of a text: runs of letters and digits, keeping an inner
/// `'` or `-` (`t-shirt`, `don't`); all other characters separate words.
pub fn tokenize(text: &str) -> Vec<String> {
    let chars: Vec<char> = text
        .chars()
        .map(|c| if c == '\u{2019}' { '\'' } else { c })
        .collect();
    let mut words = Vec::new();
    let mut word = String::new();
    for (i, &c) in chars.iter().enumerate() {
        let joiner = (c == '\'' || c == '-')
            && !word.is_empty()
            && chars.get(i + 1).is_some_and(|n| n.is_alphanumeric());
        if c.is_alphanumeric() || joiner {
            word.extend(c.to_lowercase());
        } else if !word.is_empty() {
            words.push(std::mem::take(&mut word));
        }
    }
    if !word.is_empty() {
        words.push(word);
    }
    words
}

/// Matches of `(end, value)` from one start, distinct ends, first derivation
/// first (alternatives in order, an optional element present before absent).
type Matches = Vec<(usize, String)>;

/// A used word span `(start, end, slot index or None for the verb, value)`.
type Piece = (usize, usize, Option<usize>, String);

struct Matcher<'a> {
    grammar: &'a FrameGrammar,
    words: &'a [String],
    memo: HashMap<(&'a str, usize), Matches>,
}

fn join(a: &str, b: &str) -> String {
    match (a.is_empty(), b.is_empty()) {
        (true, _) => b.to_string(),
        (_, true) => a.to_string(),
        _ => format!("{a} {b}"),
    }
}

/// Whether `(covered, fills, _)` `a` beats `b`: more words, then fewer fills.
fn better<T>(a: (usize, usize, T), b: (usize, usize, T)) -> bool {
    a.0 > b.0 || (a.0 == b.0 && a.1 < b.1)
}

fn add(out: &mut Matches, end: usize, value: String) {
    if !out.iter().any(|(e, _)| *e == end) {
        out.push((end, value));
    }
}

impl<'a> Matcher<'a> {
    fn net(&mut self, name: &'a str, start: usize) -> Matches {
        if let Some(m) = self.memo.get(&(name, start)) {
            return m.clone();
        }
        let mut out = Vec::new();
        // A validated grammar defines every net it names and has no recursion.
        let grammar = self.grammar;
        if let Some(net) = grammar.net(name) {
            for rule in &net.rules {
                for (end, v) in self.alternatives(&rule.alternatives, start) {
                    add(&mut out, end, rule.value.clone().unwrap_or(v));
                }
            }
        }
        self.memo.insert((name, start), out.clone());
        out
    }

    fn alternatives(&mut self, alternatives: &'a [Sequence], start: usize) -> Matches {
        let mut out = Vec::new();
        for seq in alternatives {
            for (end, v) in self.sequence(seq, start) {
                add(&mut out, end, v);
            }
        }
        out
    }

    fn sequence(&mut self, seq: &'a [Element], start: usize) -> Matches {
        let mut states = vec![(start, String::new())];
        for element in seq {
            let mut next = Vec::new();
            for (pos, value) in &states {
                for (end, v) in self.element(element, *pos) {
                    add(&mut next, end, join(value, &v));
                }
            }
            states = next;
            if states.is_empty() {
                break;
            }
        }
        states
    }

    fn element(&mut self, element: &'a Element, start: usize) -> Matches {
        match element {
            Element::Word(w) => match self.words.get(start) {
                Some(x) if x == w => vec![(start + 1, w.clone())],
                _ => Vec::new(),
            },
            Element::Net(name) => self.net(name, start),
            Element::Group(alternatives) => self.alternatives(alternatives, start),
            Element::Optional(inner) => {
                let mut out = self.element(inner, start);
                add(&mut out, start, String::new());
                out
            }
        }
    }

    /// The longest non-empty match from `start`.
    fn longest(matches: Matches, start: usize) -> Option<(usize, String)> {
        matches
            .into_iter()
            .filter(|(e, _)| *e > start)
            .max_by_key(|(e, _)| *e)
    }

    /// The best cover of the words by this frame: `(covered, slot fills,
    /// pieces)`, pieces in utterance order; `None` when nothing matched.
    fn frame(&mut self, frame: &'a Frame) -> Option<(usize, usize, Vec<Piece>)> {
        let n = self.words.len();
        let k = frame.slots.len();
        // pieces[i]: the verb (bit k) and each slot's longest match from i.
        let mut pieces: Vec<Vec<(usize, usize, String)>> = vec![Vec::new(); n];
        for (i, at) in pieces.iter_mut().enumerate() {
            if let Some((e, v)) = Self::longest(self.alternatives(&frame.verbs, i), i) {
                at.push((k, e, v));
            }
            for (s, slot) in frame.slots.iter().enumerate() {
                if let Some((e, v)) = Self::longest(self.net(&slot.net, i), i) {
                    at.push((s, e, v));
                }
            }
        }
        // best[i * masks + used] = (covered, fills, choice) for words i.. with
        // the pieces in `used` taken; choice: index into pieces[i], or skip.
        let masks = 1usize << (k + 1);
        let mut best = vec![(0usize, 0usize, None::<usize>); (n + 1) * masks];
        for i in (0..n).rev() {
            for used in 0..masks {
                // The first best piece taken here, unless skipping word i is better.
                let mut b: Option<(usize, usize, Option<usize>)> = None;
                for (c, &(bit, e, _)) in pieces[i].iter().enumerate() {
                    if used & (1 << bit) != 0 {
                        continue;
                    }
                    let rest = best[e * masks + (used | 1 << bit)];
                    let cand = (rest.0 + e - i, rest.1 + usize::from(bit < k), Some(c));
                    if b.is_none_or(|b| better(cand, b)) {
                        b = Some(cand);
                    }
                }
                let skip = best[(i + 1) * masks + used];
                let skip = (skip.0, skip.1, None);
                let b = b.filter(|&b| !better(skip, b)).unwrap_or(skip);
                best[i * masks + used] = b;
            }
        }
        let (covered, fills, _) = best[0];
        if covered == 0 {
            return None;
        }
        let (mut i, mut used, mut out) = (0, 0usize, Vec::new());
        while i < n {
            match best[i * masks + used].2 {
                None => i += 1,
                Some(c) => {
                    let (bit, e, v) = pieces[i][c].clone();
                    out.push((i, e, (bit < k).then_some(bit), v));
                    used |= 1 << bit;
                    i = e;
                }
            }
        }
        Some((covered, fills, out))
    }
}

pub(super) fn parse_utterance(grammar: &FrameGrammar, text: &str) -> Option<FrameParse> {
    let words = tokenize(text);
    let mut m = Matcher {
        grammar,
        words: &words,
        memo: HashMap::new(),
    };
    let mut best: Option<(usize, usize, &Frame, Vec<_>)> = None;
    for frame in grammar.frames() {
        if let Some((covered, fills, pieces)) = m.frame(frame)
            && best
                .as_ref()
                .is_none_or(|b| better((covered, fills, ()), (b.0, b.1, ())))
        {
            best = Some((covered, fills, frame, pieces));
        }
    }
    let (covered, _, frame, pieces) = best?;
    let args = pieces
        .iter()
        .filter_map(|(_, _, slot, v)| {
            slot.map(|s| FrameArg {
                role: frame.slots[s].role.clone(),
                value: v.clone(),
            })
        })
        .collect();
    Some(FrameParse {
        frame: VerbFrame {
            verb: frame.name.clone(),
            args,
        },
        covered: pieces.iter().map(|p| (p.0, p.1)).collect(),
        score: covered as f64 / words.len() as f64,
    })
}

/// What matching needs of a grammar, checked as it is read: every frame has
/// something to match, every net an alternative, every net named is defined,
/// and no net is recursive (so matching ends).
pub(super) fn check(
    frames: &[Frame],
    nets: &[Net],
    frame_lines: &[usize],
    net_lines: &[usize],
    refs: &[Ref],
) -> Result<(), GrammarError> {
    for (f, &line) in frames.iter().zip(frame_lines) {
        if f.verbs.is_empty() && f.slots.is_empty() {
            return error(
                (line, 1),
                format!("frame {} has no verb phrase and no slot", f.name),
            );
        }
    }
    for (n, &line) in nets.iter().zip(net_lines) {
        if n.rules.is_empty() {
            return error((line, 1), format!("net [{}] has no alternatives", n.name));
        }
    }
    // (from, to, where) for each reference made from a net.
    let mut edges = Vec::new();
    for r in refs {
        let Some(to) = nets.iter().position(|n| n.name == r.name) else {
            let what = match &r.slot {
                Some(role) => format!("slot {role} names an unknown net"),
                None => "undefined net".to_string(),
            };
            return error(r.at, format!("{what} [{}]", r.name));
        };
        if let Some(from) = r.from {
            edges.push((from, to, r.at));
        }
    }
    // A reference from n to a net that leads back to n closes a cycle.
    let reaches = |start: usize, target: usize| {
        let (mut seen, mut stack) = (vec![false; nets.len()], vec![start]);
        while let Some(n) = stack.pop() {
            if n == target {
                return true;
            }
            if !std::mem::replace(&mut seen[n], true) {
                stack.extend(edges.iter().filter(|e| e.0 == n).map(|e| e.1));
            }
        }
        false
    };
    for &(from, to, at) in &edges {
        if reaches(to, from) {
            let (a, b) = (&nets[from].name, &nets[to].name);
            return error(
                at,
                format!("net [{a}] is recursive: [{b}] leads back to [{a}]"),
            );
        }
    }
    Ok(())
}
