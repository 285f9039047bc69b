//! Reading the frame-grammar text format (described in [`super`]) into a
//! validated [`FrameGrammar`], with line and column on every error.

use super::matcher::{check, tokenize};
use super::{
    Element, Frame, FrameGrammar, GrammarError, MAX_GRAMMAR_BYTES, MAX_GROUP_DEPTH, MAX_SLOTS, Net,
    Rule, Sequence, Slot,
};
use std::collections::{HashMap, HashSet};

type Res<T> = Result<T, GrammarError>;

/// A `[Net]` reference seen while reading: from which net (`None`: a frame),
/// for which slot role, and where (line, column).
pub(super) struct Ref {
    pub(super) from: Option<usize>,
    pub(super) slot: Option<String>,
    pub(super) name: String,
    pub(super) at: (usize, usize),
}

/// One line being read; `pos` indexes `chars`, columns count from 1. The
/// references it reads go to `refs`, as made from net `from`; `groups`
/// counts the `(` open around `pos`.
struct Cursor {
    chars: Vec<char>,
    pos: usize,
    line: usize,
    from: Option<usize>,
    refs: Vec<Ref>,
    groups: usize,
}

pub(super) fn error<T>(at: (usize, usize), message: impl Into<String>) -> Res<T> {
    let (line, column) = at;
    Err(GrammarError {
        line,
        column,
        message: message.into(),
    })
}

fn is_word_char(c: char) -> bool {
    c.is_alphanumeric() || c == '\'' || c == '-'
}

impl Cursor {
    fn fail_at<T>(&self, pos: usize, message: impl Into<String>) -> Res<T> {
        error((self.line, pos + 1), message)
    }
    fn fail<T>(&self, message: impl Into<String>) -> Res<T> {
        self.fail_at(self.pos, message)
    }
    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }
    fn skip_ws(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.pos += 1;
        }
    }
    fn at_end(&mut self) -> bool {
        self.skip_ws();
        self.pos == self.chars.len()
    }
    /// Fails with `message` unless the line ends here.
    fn end(&mut self, message: &str) -> Res<()> {
        if self.at_end() {
            return Ok(());
        }
        self.fail(message)
    }
    /// A run of characters satisfying `ok` (possibly empty).
    fn take(&mut self, ok: fn(char) -> bool) -> String {
        let start = self.pos;
        while self.peek().is_some_and(ok) {
            self.pos += 1;
        }
        self.chars[start..self.pos].iter().collect()
    }
    /// A run of letters, digits and `_`.
    fn ident(&mut self) -> String {
        self.take(|c| c.is_alphanumeric() || c == '_')
    }
    /// Consumes `word` when it comes next as a whole identifier.
    fn keyword(&mut self, word: &str) -> bool {
        let save = self.pos;
        let found = self.ident() == word;
        if !found {
            self.pos = save;
        }
        found
    }
    fn expect(&mut self, c: char, what: &str) -> Res<()> {
        self.skip_ws();
        if self.peek() != Some(c) {
            return self.fail(format!("expected {what}"));
        }
        self.pos += 1;
        Ok(())
    }
    /// `[Name]`, recording the reference.
    fn net_ref(&mut self, slot: Option<String>) -> Res<String> {
        self.skip_ws();
        let open = self.pos;
        self.expect('[', "'[' and a net name")?;
        let name = self.ident();
        if name.is_empty() {
            return self.fail("expected a net name (letters, digits, '_')");
        }
        self.expect(']', "']' to close the net name")?;
        let (from, at) = (self.from, (self.line, open + 1));
        self.refs.push(Ref {
            from,
            slot,
            name: name.clone(),
            at,
        });
        Ok(name)
    }
    /// `seq | seq | …`, stopping before `)`, `=` or the end of the line.
    fn alternatives(&mut self) -> Res<Vec<Sequence>> {
        let mut out = Vec::new();
        loop {
            let mut seq = Vec::new();
            loop {
                self.skip_ws();
                match self.peek() {
                    None | Some('|' | ')' | '=') => break,
                    Some(_) => seq.push(self.element()?),
                }
            }
            if seq.is_empty() {
                return self.fail("empty alternative");
            }
            out.push(seq);
            if self.peek() != Some('|') {
                return Ok(out);
            }
            self.pos += 1;
        }
    }
    fn element(&mut self) -> Res<Element> {
        let start = self.pos;
        let mut e = match self.peek() {
            Some('[') => Element::Net(self.net_ref(None)?),
            Some('(') => {
                // Reading a group recurses: bound it before going in.
                if self.groups == MAX_GROUP_DEPTH {
                    let why = format!("groups may be nested at most {MAX_GROUP_DEPTH} deep");
                    return self.fail(format!("this '(' is nested too deeply: {why}"));
                }
                self.pos += 1;
                self.groups += 1;
                let inner = self.alternatives()?;
                self.groups -= 1;
                if self.peek() != Some(')') {
                    let at = start + 1;
                    return self.fail(format!("expected ')' to close the '(' at column {at}"));
                }
                self.pos += 1;
                Element::Group(inner)
            }
            Some(c) if is_word_char(c) => {
                let word = self.take(is_word_char).to_lowercase();
                if tokenize(&word) != [word.clone()] {
                    let why = "words are letters and digits, with inner ' or -";
                    return self.fail_at(start, format!("'{word}' can never match a word: {why}"));
                }
                Element::Word(word)
            }
            Some(c) => return self.fail(format!("unexpected '{c}'")),
            None => return self.fail("unexpected end of line"),
        };
        // `x??` is `x?`: one Optional however many `?` (no deeper tree).
        if self.peek() == Some('?') {
            while self.peek() == Some('?') {
                self.pos += 1;
            }
            e = Element::Optional(Box::new(e));
        }
        Ok(e)
    }
}

/// Reads a grammar text; see the module docs of [`super`] for the format.
pub(super) fn parse(text: &str) -> Res<FrameGrammar> {
    if text.len() > MAX_GRAMMAR_BYTES {
        let size = text.len();
        return error(
            (1, 1),
            format!("the grammar is {size} bytes; at most {MAX_GRAMMAR_BYTES} are read"),
        );
    }
    let (mut frames, mut nets) = (Vec::<Frame>::new(), Vec::<Net>::new());
    // Header lines, for "empty block" errors.
    let (mut frame_lines, mut net_lines) = (Vec::new(), Vec::new());
    let mut refs: Vec<Ref> = Vec::new();
    // Names defined so far, to find a second definition without a scan.
    let (mut frame_names, mut net_names) = (HashSet::new(), HashMap::new());
    enum Block {
        None,
        Frame(usize),
        Net(usize),
    }
    let mut block = Block::None;
    for (i, raw) in text.lines().enumerate() {
        let chars: Vec<char> = raw.chars().take_while(|&c| c != '#').collect();
        let Some(first) = chars.iter().position(|c| !c.is_whitespace()) else {
            continue;
        };
        let from = match block {
            Block::Net(n) if first > 0 => Some(n),
            _ => None,
        };
        let line = i + 1;
        let refs_here = Vec::new();
        let mut cur = Cursor {
            chars,
            pos: first,
            line,
            from,
            refs: refs_here,
            groups: 0,
        };
        if first == 0 && cur.peek() == Some('[') {
            let name = cur.net_ref(None)?;
            cur.end("nothing may follow a net header")?;
            if net_names.insert(name.clone(), nets.len()).is_some() {
                return cur.fail_at(0, format!("net [{name}] is defined twice"));
            }
            nets.push(Net {
                name,
                rules: Vec::new(),
            });
            net_lines.push(line);
            block = Block::Net(nets.len() - 1);
            continue;
        } else if first == 0 && cur.keyword("FRAME") {
            cur.skip_ws();
            let name = cur.ident().to_uppercase();
            if name.is_empty() {
                return cur.fail("expected a frame name after FRAME");
            }
            cur.end("nothing may follow the frame name")?;
            if !frame_names.insert(name.clone()) {
                return cur.fail_at(0, format!("frame {name} is defined twice"));
            }
            frames.push(Frame {
                name,
                verbs: Vec::new(),
                slots: Vec::new(),
            });
            frame_lines.push(line);
            block = Block::Frame(frames.len() - 1);
            continue;
        }
        match block {
            _ if first == 0 => {
                return cur.fail("expected 'FRAME NAME' or '[NetName]' (body lines are indented)");
            }
            Block::None => return cur.fail("an indented line needs a header above it"),
            Block::Frame(f) if cur.keyword("verb") => {
                cur.expect(':', "':' after verb")?;
                let alternatives = cur.alternatives()?;
                cur.end("a verb phrase takes no '=> value'")?;
                frames[f].verbs.extend(alternatives);
            }
            Block::Frame(f) if cur.keyword("slot") => {
                cur.skip_ws();
                let at = cur.pos;
                let role = cur.ident().to_uppercase();
                let frame = &mut frames[f];
                if role.is_empty() {
                    return cur.fail("expected a role name after slot");
                } else if frame.slots.iter().any(|s| s.role == role) {
                    let message = format!("slot {role} is defined twice in frame {}", frame.name);
                    return cur.fail_at(at, message);
                } else if frame.slots.len() == MAX_SLOTS {
                    return cur.fail_at(at, format!("a frame has at most {MAX_SLOTS} slots"));
                }
                cur.expect(':', "':' after the role")?;
                let net = cur.net_ref(Some(role.clone()))?;
                cur.end("nothing may follow the slot's [Net]")?;
                frame.slots.push(Slot { role, net });
            }
            Block::Frame(f) => {
                let name = &frames[f].name;
                return cur.fail(format!(
                    "expected 'verb: …' or 'slot ROLE: [Net]' in frame {name}"
                ));
            }
            Block::Net(n) => {
                let alternatives = cur.alternatives()?;
                let value = (!cur.at_end()).then(|| value(&mut cur)).transpose()?;
                nets[n].rules.push(Rule {
                    alternatives,
                    value,
                });
            }
        }
        refs.append(&mut cur.refs);
    }
    check(&frames, &nets, &net_names, &frame_lines, &net_lines, &refs)?;
    Ok(FrameGrammar { frames, nets })
}

/// `=> value` up to the end of the line, whitespace collapsed.
fn value(cur: &mut Cursor) -> Res<String> {
    match cur.peek() {
        Some(')') => return cur.fail("unmatched ')'"),
        Some('=') if cur.chars.get(cur.pos + 1) == Some(&'>') => cur.pos += 2,
        _ => return cur.fail("expected '=> value' or the end of the line"),
    }
    let rest: String = cur.chars[cur.pos..].iter().collect();
    let value = rest.split_whitespace().collect::<Vec<_>>().join(" ");
    if value.is_empty() {
        return cur.fail("empty value after '=>'");
    }
    if let Some(bad) = rest.find(['[', ']', '|', '=']) {
        let pos = cur.pos + rest[..bad].chars().count();
        return cur.fail_at(pos, "a value may not contain '[', ']', '|' or '='");
    }
    Ok(value)
}
