//! Probabilistic context-free grammars in NLTK's text format, the one
//! `nltk.PCFG.fromstring` reads:
//!
//! ```text
//! # a comment
//! S -> NP VP [1.0]
//! NP -> Det N [0.6] | 'John' [0.4]
//!     | 'Mary' [0.0]
//! ```
//!
//! Nonterminals are bare names; terminals are quoted (`'a'` or `"a"`); every
//! alternative carries its probability in brackets; alternatives may continue
//! on lines that start with `|`. The start symbol is the left-hand side of the
//! first rule, as in NLTK. The probabilities of each left-hand side must sum to
//! 1 (within 1e-6).

use std::collections::BTreeMap;
use std::fmt;

#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Symbol {
    Nonterminal(String),
    Terminal(String),
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Symbol::Nonterminal(n) => f.write_str(n),
            Symbol::Terminal(t) if t.contains('\'') => write!(f, "\"{t}\""),
            Symbol::Terminal(t) => write!(f, "'{t}'"),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub lhs: String,
    pub rhs: Vec<Symbol>,
    pub probability: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Pcfg {
    pub start: String,
    pub rules: Vec<Rule>,
}

/// Where and why a grammar text is wrong (line and column count from 1).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GrammarError {
    pub line: usize,
    pub column: usize,
    pub message: String,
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

struct Cursor {
    chars: Vec<char>,
    pos: usize,
    line: usize,
}

impl Cursor {
    fn err(&self, message: impl Into<String>) -> GrammarError {
        GrammarError {
            line: self.line,
            column: self.pos + 1,
            message: message.into(),
        }
    }

    fn skip_ws(&mut self) {
        while self.pos < self.chars.len() && self.chars[self.pos].is_whitespace() {
            self.pos += 1;
        }
    }

    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    fn eat(&mut self, s: &str) -> bool {
        let n = s.chars().count();
        if self.chars[self.pos..].iter().take(n).copied().eq(s.chars()) {
            self.pos += n;
            true
        } else {
            false
        }
    }

    fn name(&mut self) -> Option<String> {
        let start = self.pos;
        while self.peek().is_some_and(|c| {
            c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '$' | '@' | '<' | '>' | '/')
        }) {
            // `->` ends a name even without a space before it.
            if self.chars[self.pos..].starts_with(&['-', '>']) {
                break;
            }
            self.pos += 1;
        }
        (self.pos > start).then(|| self.chars[start..self.pos].iter().collect())
    }

    /// `alternative [p] | alternative [p] …` up to the end of the line.
    fn alternatives(&mut self, lhs: &str, out: &mut Vec<Rule>) -> Result<(), GrammarError> {
        loop {
            let mut rhs = Vec::new();
            loop {
                self.skip_ws();
                match self.peek() {
                    Some('[') => break,
                    Some(q @ ('\'' | '"')) => {
                        let open = self.pos;
                        self.pos += 1;
                        let end = self.chars[self.pos..]
                            .iter()
                            .position(|&c| c == q)
                            .ok_or_else(|| GrammarError {
                                line: self.line,
                                column: open + 1,
                                message: "unclosed quote".into(),
                            })?;
                        rhs.push(Symbol::Terminal(
                            self.chars[self.pos..self.pos + end].iter().collect(),
                        ));
                        self.pos += end + 1;
                    }
                    Some(_) => match self.name() {
                        Some(n) => rhs.push(Symbol::Nonterminal(n)),
                        None => return Err(self.err("expected a symbol or a [probability]")),
                    },
                    None => return Err(self.err("expected a [probability] after the alternative")),
                }
            }
            if rhs.is_empty() {
                return Err(self.err("empty alternatives are not supported"));
            }
            let open = self.pos;
            self.pos += 1;
            let close = self.chars[self.pos..]
                .iter()
                .position(|&c| c == ']')
                .ok_or_else(|| self.err("unclosed ["))?;
            let text: String = self.chars[self.pos..self.pos + close].iter().collect();
            let probability: f64 = text.trim().parse().map_err(|_| GrammarError {
                line: self.line,
                column: open + 2,
                message: format!("{text:?} is not a probability"),
            })?;
            if !(0.0..=1.0).contains(&probability) {
                return Err(GrammarError {
                    line: self.line,
                    column: open + 2,
                    message: format!("probability {probability} is not within [0, 1]"),
                });
            }
            self.pos += close + 1;
            out.push(Rule {
                lhs: lhs.to_string(),
                rhs,
                probability,
            });
            self.skip_ws();
            match self.peek() {
                None => return Ok(()),
                Some('|') => self.pos += 1,
                Some(_) => return Err(self.err("expected | or the end of the line")),
            }
        }
    }
}

impl Pcfg {
    /// Parses NLTK's text format.
    pub fn parse(text: &str) -> Result<Pcfg, GrammarError> {
        let mut rules: Vec<Rule> = Vec::new();
        let mut current: Option<String> = None;
        for (n, raw) in text.lines().enumerate() {
            let mut c = Cursor {
                chars: raw.chars().collect(),
                pos: 0,
                line: n + 1,
            };
            c.skip_ws();
            if c.peek().is_none() || c.peek() == Some('#') {
                continue;
            }
            if c.eat("|") {
                let lhs = current
                    .clone()
                    .ok_or_else(|| c.err("a continuation line needs a rule above it"))?;
                c.alternatives(&lhs, &mut rules)?;
                continue;
            }
            let lhs = c.name().ok_or_else(|| c.err("expected a nonterminal"))?;
            c.skip_ws();
            if !(c.eat("->") || c.eat("⇒") || c.eat("=>")) {
                return Err(c.err("expected ->"));
            }
            c.alternatives(&lhs, &mut rules)?;
            current = Some(lhs);
        }
        let start = rules
            .first()
            .map(|r| r.lhs.clone())
            .ok_or_else(|| GrammarError {
                line: 1,
                column: 1,
                message: "the grammar has no rules".into(),
            })?;
        let g = Pcfg { start, rules };
        g.check_sums(text)?;
        Ok(g)
    }

    fn check_sums(&self, text: &str) -> Result<(), GrammarError> {
        let mut sums: BTreeMap<&str, f64> = BTreeMap::new();
        for r in &self.rules {
            *sums.entry(&r.lhs).or_default() += r.probability;
        }
        for (lhs, sum) in sums {
            if (sum - 1.0).abs() > 1e-6 {
                let line = text
                    .lines()
                    .position(|l| l.trim_start().starts_with(lhs) && l.contains("->"))
                    .map_or(1, |l| l + 1);
                return Err(GrammarError {
                    line,
                    column: 1,
                    message: format!("the probabilities of {lhs} sum to {sum}, not 1"),
                });
            }
        }
        Ok(())
    }

    /// Writes the grammar back in NLTK's format, one line per left-hand side,
    /// the start symbol first.
    pub fn to_text(&self) -> String {
        let mut order: Vec<&str> = Vec::new();
        for r in &self.rules {
            if !order.contains(&r.lhs.as_str()) {
                order.push(&r.lhs);
            }
        }
        let mut out = String::new();
        for lhs in order {
            let alts: Vec<String> = self
                .rules
                .iter()
                .filter(|r| r.lhs == lhs)
                .map(|r| {
                    let rhs: Vec<String> = r.rhs.iter().map(Symbol::to_string).collect();
                    format!("{} [{}]", rhs.join(" "), r.probability)
                })
                .collect();
            out.push_str(&format!("{lhs} -> {}\n", alts.join(" | ")));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_nltk_text_and_writes_it_back() {
        let text = "# toy\nS -> NP VP [1.0]\nNP -> 'John' [0.6] | Det N [0.4]\nVP -> V NP [0.7]\n   | 'ran' [0.3]\nDet -> \"the\" [1.0]\nN -> 'dog' [1.0]\nV -> 'saw' [1.0]\n";
        let g = Pcfg::parse(text).unwrap();
        assert_eq!(g.start, "S");
        assert_eq!(g.rules.len(), 8);
        assert_eq!(g.rules[1].rhs, vec![Symbol::Terminal("John".into())]);
        assert_eq!(
            g.rules[4].lhs, "VP",
            "a continuation line belongs to the rule above"
        );
        assert_eq!(Pcfg::parse(&g.to_text()).unwrap(), g);
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = Pcfg::parse("S -> A [1.0]\nA -> 'a' [0.5] | 'b' [0.4]\n").unwrap_err();
        assert_eq!(e.line, 2);
        assert!(e.message.contains("sum to"), "{e}");
        let e = Pcfg::parse("S -> A [x]\n").unwrap_err();
        assert_eq!((e.line, e.column), (1, 9));
        let e = Pcfg::parse("S A [1.0]\n").unwrap_err();
        assert_eq!((e.line, e.column), (1, 3));
        assert!(
            Pcfg::parse("S -> 'a [1.0]")
                .unwrap_err()
                .message
                .contains("quote")
        );
        assert!(Pcfg::parse("| 'a' [1.0]").is_err());
        assert!(Pcfg::parse("").is_err());
        assert!(Pcfg::parse("S -> 'a' [1.5]").is_err());
    }
}
