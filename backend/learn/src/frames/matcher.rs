//! Robust, Phoenix-style matching of an utterance against a frame grammar:
//! nets matched at every word position, then per frame a dynamic program over
//! positions that fills each slot at most once and skips filler words; and
//! the checks, made as a grammar is read, that matching relies on.

use super::grammar::{Ref, error};
use super::{
    Element, FILLER_NET, Frame, FrameGrammar, FrameParse, GrammarError, MAX_MATCH_WORK,
    MAX_NET_DEPTH, MAX_UTTERANCE_WORDS, Net, Sequence,
};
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
    /// The grammar's nets by name.
    nets: HashMap<&'a str, &'a Net>,
    words: &'a [String],
    memo: HashMap<(&'a str, usize), Matches>,
    /// The matches of each `( … )` group (by its address) from a start:
    /// groups nested in optional elements were otherwise matched 2^depth
    /// times.
    groups: HashMap<(usize, usize), Matches>,
    /// Work left of [`MAX_MATCH_WORK`]; at 0 every match comes back empty
    /// and the utterance is left unparsed.
    fuel: u64,
}

/// The work of handing out a copy of `m`: one step per match and per 16
/// bytes of value.
fn copy_work(m: &Matches) -> usize {
    m.iter().map(|(_, v)| 1 + v.len() / 16).sum()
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
    /// Takes `work` steps from the fuel; false once it is spent.
    fn spend(&mut self, work: usize) -> bool {
        self.fuel = self.fuel.saturating_sub(work as u64);
        self.fuel > 0
    }

    fn net(&mut self, name: &'a str, start: usize) -> Matches {
        if let Some(m) = self.memo.get(&(name, start)) {
            let m = m.clone();
            self.spend(copy_work(&m));
            return m;
        }
        let mut out = Vec::new();
        // A validated grammar defines every net it names and has no
        // recursion, and nets lead at most MAX_NET_DEPTH deep, so this
        // recursion ends, and soon.
        if let Some(net) = self.nets.get(name).copied() {
            for rule in &net.rules {
                for (end, v) in self.alternatives(&rule.alternatives, start) {
                    self.spend(1 + out.len());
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
                self.spend(1 + out.len());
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
                    // The first way to reach `end` gives its value: join
                    // only then.
                    if !next.iter().any(|(e, _)| *e == end) {
                        let value = join(value, &v);
                        self.spend(1 + next.len() + value.len() / 16);
                        next.push((end, value));
                    } else {
                        self.spend(1 + next.len());
                    }
                }
            }
            states = next;
            if states.is_empty() || self.fuel == 0 {
                break;
            }
        }
        states
    }

    fn element(&mut self, element: &'a Element, start: usize) -> Matches {
        if !self.spend(1) {
            return Vec::new();
        }
        match element {
            Element::Word(w) => match self.words.get(start) {
                Some(x) if x == w => vec![(start + 1, w.clone())],
                _ => Vec::new(),
            },
            Element::Net(name) => self.net(name, start),
            Element::Group(alternatives) => {
                let key = (alternatives.as_ptr() as usize, start);
                if let Some(m) = self.groups.get(&key) {
                    let m = m.clone();
                    self.spend(copy_work(&m));
                    return m;
                }
                let out = self.alternatives(alternatives, start);
                self.groups.insert(key, out.clone());
                out
            }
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

    /// Whether a cover may stand: it has the frame's verb, or the frame has
    /// no verb phrase, or every word it skips is in a phrase of the
    /// grammar's `[Filler]` net (so "pick up the shirt" is no verbless FOLD,
    /// while "and then the right sleeve to the middle" is).
    fn verb_or_only_fillers(&mut self, frame: &'a Frame, pieces: &[Piece]) -> bool {
        if frame.verbs.is_empty() || pieces.iter().any(|p| p.2.is_none()) {
            return true;
        }
        let mut from = 0;
        for &(start, end, _, _) in pieces {
            if !self.only_fillers(from, start) {
                return false;
            }
            from = end;
        }
        self.only_fillers(from, self.words.len())
    }

    /// Whether words `from..to` are a run of `[Filler]` phrases (an empty run is).
    fn only_fillers(&mut self, from: usize, to: usize) -> bool {
        let mut reached = vec![false; to - from + 1];
        reached[0] = true;
        for i in from..to {
            if !reached[i - from] {
                continue;
            }
            for (end, _) in self.net(FILLER_NET, i) {
                if end <= to {
                    reached[end - from] = true;
                }
            }
        }
        reached[to - from]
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
    if words.len() > MAX_UTTERANCE_WORDS {
        return None;
    }
    let mut m = Matcher {
        nets: grammar
            .nets()
            .iter()
            .map(|n| (n.name.as_str(), n))
            .collect(),
        words: &words,
        memo: HashMap::new(),
        groups: HashMap::new(),
        fuel: MAX_MATCH_WORK,
    };
    let mut best: Option<(usize, usize, &Frame, Vec<_>)> = None;
    for frame in grammar.frames() {
        if let Some((covered, fills, pieces)) = m.frame(frame)
            && m.verb_or_only_fillers(frame, &pieces)
            && best
                .as_ref()
                .is_none_or(|b| better((covered, fills, ()), (b.0, b.1, ())))
        {
            best = Some((covered, fills, frame, pieces));
        }
    }
    // Out of fuel, some matches were cut short: no parse to trust.
    if m.fuel == 0 {
        return None;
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
/// no net is recursive (so matching ends), and no net leads through more
/// than [`MAX_NET_DEPTH`] nets (so matching recurses a bounded depth). Each
/// check is linear in the grammar.
pub(super) fn check(
    frames: &[Frame],
    nets: &[Net],
    net_index: &HashMap<String, usize>,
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
        let Some(&to) = net_index.get(&r.name) else {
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
    let (mut out, mut into) = (vec![Vec::new(); nets.len()], vec![Vec::new(); nets.len()]);
    for &(from, to, _) in &edges {
        out[from].push(to);
        into[to].push(from);
    }
    // A reference from n to a net that leads back to n closes a cycle: it
    // joins two nets of one strongly connected component (or n to itself).
    let component = components(&out, &into);
    for &(from, to, at) in &edges {
        if component[from] == component[to] {
            let (a, b) = (&nets[from].name, &nets[to].name);
            return error(
                at,
                format!("net [{a}] is recursive: [{b}] leads back to [{a}]"),
            );
        }
    }
    let (depth, via) = depths(&out, &into);
    if let Some(n) = (0..nets.len()).find(|&n| depth[n] > MAX_NET_DEPTH) {
        let inner = via[n].map_or(String::new(), |m| format!(" (through [{}])", nets[m].name));
        return error(
            (net_lines[n], 1),
            format!(
                "net [{}] leads {} nets deep{inner}: nets may be nested at most {MAX_NET_DEPTH} deep",
                nets[n].name, depth[n]
            ),
        );
    }
    Ok(())
}

/// The strongly connected component of each net (Kosaraju's two passes,
/// with explicit stacks): `out` and `into` are the references from and to
/// each net.
fn components(out: &[Vec<usize>], into: &[Vec<usize>]) -> Vec<usize> {
    let n = out.len();
    let (mut seen, mut finished) = (vec![false; n], Vec::with_capacity(n));
    for start in 0..n {
        if std::mem::replace(&mut seen[start], true) {
            continue;
        }
        let mut stack = vec![(start, 0)];
        while let Some(&(v, i)) = stack.last() {
            match out[v].get(i) {
                Some(&w) => {
                    stack.last_mut().expect("not empty").1 += 1;
                    if !std::mem::replace(&mut seen[w], true) {
                        stack.push((w, 0));
                    }
                }
                None => {
                    finished.push(v);
                    stack.pop();
                }
            }
        }
    }
    let mut component = vec![usize::MAX; n];
    let mut count = 0;
    for &root in finished.iter().rev() {
        if component[root] != usize::MAX {
            continue;
        }
        component[root] = count;
        let mut stack = vec![root];
        while let Some(v) = stack.pop() {
            for &w in &into[v] {
                if component[w] == usize::MAX {
                    component[w] = count;
                    stack.push(w);
                }
            }
        }
        count += 1;
    }
    component
}

/// For each net of an acyclic grammar, how many nets a match through it
/// may lead (1: it names no net), and the net it names that leads deepest.
fn depths(out: &[Vec<usize>], into: &[Vec<usize>]) -> (Vec<usize>, Vec<Option<usize>>) {
    let n = out.len();
    let (mut depth, mut via) = (vec![1; n], vec![None; n]);
    // Nets whose every named net has its depth, leaves first.
    let mut left: Vec<usize> = out.iter().map(Vec::len).collect();
    let mut ready: Vec<usize> = (0..n).filter(|&v| left[v] == 0).collect();
    while let Some(w) = ready.pop() {
        for &v in &into[w] {
            if depth[w] + 1 > depth[v] {
                (depth[v], via[v]) = (depth[w] + 1, Some(w));
            }
            left[v] -= 1;
            if left[v] == 0 {
                ready.push(v);
            }
        }
    }
    (depth, via)
}
