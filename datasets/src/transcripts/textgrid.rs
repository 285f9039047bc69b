//! Praat TextGrid, in both the long ("ooTextFile" with `key = value` lines)
//! and the short text format. Both carry the same values in the same order;
//! the long one adds keys and `[n]` indices, so the reader takes the value
//! tokens (quoted strings, numbers, `<exists>` flags) of either and reads
//! them in order. Interval tiers become segments; point tiers
//! (`TextTier`) become zero-length segments at their points. Empty
//! intervals (the silences Praat fills tiers with) are dropped.

use super::{Segment, Tier, TranscriptError, seconds_to_ms};

#[derive(Debug, Clone, PartialEq)]
enum Value {
    /// A quoted string, and whether it ran over more than one line.
    Text(String, bool),
    Number(f64),
    Flag(String),
}

/// The value tokens of the file with their line numbers.
fn tokens(text: &str) -> Result<Vec<(usize, Value)>, TranscriptError> {
    let mut out = Vec::new();
    let mut line = 1;
    let mut chars = text.char_indices().peekable();
    while let Some((at, c)) = chars.next() {
        match c {
            '\n' => line += 1,
            '"' => {
                // Praat doubles a quote inside a string.
                let start_line = line;
                let mut s = String::new();
                loop {
                    match chars.next() {
                        Some((_, '"')) if chars.peek().is_some_and(|&(_, c)| c == '"') => {
                            chars.next();
                            s.push('"');
                        }
                        Some((_, '"')) => break,
                        Some((_, ch)) => {
                            if ch == '\n' {
                                line += 1;
                            }
                            s.push(ch);
                        }
                        None => {
                            // Quotes pair off wrongly after a missing one:
                            // the first string that ran over lines is the likely cause.
                            let line = out
                                .iter()
                                .find(|t: &&(usize, Value)| matches!(t.1, Value::Text(_, true)))
                                .map_or(start_line, |t| t.0);
                            return Err(TranscriptError::at(
                                line,
                                format!(
                                    "a string is not closed (the string opened on line {line} may lack its closing quote)"
                                ),
                            ));
                        }
                    }
                }
                out.push((start_line, Value::Text(s, line > start_line)));
            }
            '<' => {
                let end = text[at..].find('>').ok_or_else(|| {
                    TranscriptError::at(line, "a `<` flag is not closed with `>`")
                })?;
                out.push((line, Value::Flag(text[at + 1..at + end].to_string())));
                while chars.peek().is_some_and(|&(i, _)| i <= at + end) {
                    chars.next();
                }
            }
            '[' => while chars.next_if(|&(_, c)| c != ']' && c != '\n').is_some() {},
            '!' => {
                // A comment to the end of the line (short format).
                while chars.next_if(|&(_, c)| c != '\n').is_some() {}
            }
            c if c.is_ascii_digit() || c == '-' || c == '.' => {
                let mut end = at + c.len_utf8();
                while let Some(&(i, ch)) = chars.peek() {
                    if ch.is_ascii_alphanumeric() || matches!(ch, '.' | '-' | '+') {
                        end = i + ch.len_utf8();
                        chars.next();
                    } else {
                        break;
                    }
                }
                let word = &text[at..end];
                let n: f64 = word
                    .parse()
                    .map_err(|_| TranscriptError::at(line, format!("{word:?} is not a number")))?;
                out.push((line, Value::Number(n)));
            }
            c if c.is_alphabetic() => {
                // A key (`xmin`, `intervals`, …): skip the word.
                while chars
                    .next_if(|&(_, c)| c.is_alphanumeric() || c == '_')
                    .is_some()
                {}
            }
            _ => {}
        }
    }
    Ok(out)
}

struct Reader {
    tokens: Vec<(usize, Value)>,
    at: usize,
}

impl Reader {
    fn line(&self) -> usize {
        self.tokens
            .get(self.at)
            .or(self.tokens.last())
            .map_or(1, |t| t.0)
    }

    fn next(&mut self, what: &str) -> Result<Value, TranscriptError> {
        let t = self.tokens.get(self.at).cloned().ok_or_else(|| {
            TranscriptError::at(
                self.line(),
                format!("the file ends where {what} was expected"),
            )
        })?;
        self.at += 1;
        Ok(t.1)
    }

    fn text(&mut self, what: &str) -> Result<String, TranscriptError> {
        let line = self.line();
        match self.next(what)? {
            Value::Text(s, _) => Ok(s),
            other => Err(TranscriptError::at(
                line,
                format!("expected {what} (a quoted string), found {other:?}"),
            )),
        }
    }

    fn number(&mut self, what: &str) -> Result<f64, TranscriptError> {
        let line = self.line();
        match self.next(what)? {
            Value::Number(n) if n.is_finite() => Ok(n),
            other => Err(TranscriptError::at(
                line,
                format!("expected {what} (a number), found {other:?}"),
            )),
        }
    }

    fn count(&mut self, what: &str) -> Result<usize, TranscriptError> {
        let line = self.line();
        let n = self.number(what)?;
        if n < 0.0 || n.fract() != 0.0 || n > 1e7 {
            return Err(TranscriptError::at(
                line,
                format!("{what} must be a whole number, found {n}"),
            ));
        }
        Ok(n as usize)
    }
}

/// Reads a TextGrid's tiers.
pub fn parse(text: &str) -> Result<Vec<Tier>, TranscriptError> {
    let mut r = Reader {
        tokens: tokens(text)?,
        at: 0,
    };
    read(&mut r).map_err(|e| {
        // A label may span lines, so a missing closing quote only shows
        // later, where the structure breaks: point at the likely cause.
        let runaway = r.tokens[..r.at.min(r.tokens.len())]
            .iter()
            .rev()
            .find(|t| matches!(t.1, Value::Text(_, true)));
        match runaway {
            Some(&(line, _)) => TranscriptError::at(
                line,
                format!(
                    "{} (the string opened on line {line} may lack its closing quote)",
                    e.message
                ),
            ),
            None => e,
        }
    })
}

fn read(r: &mut Reader) -> Result<Vec<Tier>, TranscriptError> {
    if r.text("the file type")? != "ooTextFile" {
        return Err(TranscriptError::at(
            1,
            "not a Praat text file: the file type must be \"ooTextFile\"",
        ));
    }
    if r.text("the object class")? != "TextGrid" {
        return Err(TranscriptError::at(
            r.line(),
            "the object class must be \"TextGrid\"",
        ));
    }
    r.number("the grid's xmin")?;
    r.number("the grid's xmax")?;
    let line = r.line();
    match r.next("<exists> or <absent>")? {
        Value::Flag(f) if f == "exists" => {}
        Value::Flag(f) if f == "absent" => return Ok(Vec::new()),
        other => {
            return Err(TranscriptError::at(
                line,
                format!("expected <exists>, found {other:?}"),
            ));
        }
    }
    let n_tiers = r.count("the number of tiers")?;
    // The count is the file's claim: reserve no more than its tokens could hold.
    let mut tiers = Vec::with_capacity(n_tiers.min(r.tokens.len() - r.at));
    for _ in 0..n_tiers {
        let class_line = r.line();
        let class = r.text("the tier class")?;
        let name = r.text("the tier name")?;
        r.number("the tier's xmin")?;
        r.number("the tier's xmax")?;
        let n = r.count("the number of intervals or points")?;
        let mut segments = Vec::new();
        for _ in 0..n {
            let line = r.line();
            let (start, end) = match class.as_str() {
                "IntervalTier" => (
                    r.number("an interval's xmin")?,
                    r.number("an interval's xmax")?,
                ),
                "TextTier" => {
                    let t = r.number("a point's time")?;
                    (t, t)
                }
                other => {
                    return Err(TranscriptError::at(
                        class_line,
                        format!("unknown tier class {other:?}: expected IntervalTier or TextTier"),
                    ));
                }
            };
            let label = r.text("a label")?;
            if end < start {
                return Err(TranscriptError::at(
                    line,
                    "an interval ends before it starts",
                ));
            }
            if !label.trim().is_empty() {
                segments.push(Segment {
                    start_ms: seconds_to_ms(start, line)?,
                    end_ms: seconds_to_ms(end, line)?,
                    text: label.trim().to_string(),
                    speaker: String::new(),
                });
            }
        }
        tiers.push(Tier {
            name,
            parent: None,
            constraint: None,
            segments,
        });
    }
    Ok(tiers)
}
