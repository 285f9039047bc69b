//! Stochastic context-free action grammars as teachers write them, in the
//! manner of Table I of "Towards incremental learning of task-dependent
//! action sequences using probabilistic parsing":
//!
//! ```text
//! # DROP, as Table I gives it
//! BEGIN -> DROP [1.0]
//! DROP  -> AOBJ CONTACT ABOX LOBJ OGONE [1.0]
//! AOBJ  -> AOBJ aobj [0.5]
//!        | aobj [0.4]
//!        | SKIP aobj [0.1]
//! ```
//!
//! - Nonterminals are upper case (`AOBJ`, `NEXT_BOX2`), terminals — the
//!   names of low-level detectors — lower case (`aobj`, `h-leave`); `SKIP` is
//!   the wildcard that absorbs any one observation.
//! - `->`, `=>`, `⇒` and `→` all separate a left-hand side from its
//!   alternatives; alternatives are separated by `|` and may continue on
//!   following lines that start with `|`, or (as in the paper's table) on
//!   indented lines with no arrow.
//! - Every alternative ends with its probability in brackets, a decimal or a
//!   fraction: `[0.5]`, `[1/3]`. The alternatives of a left-hand side must sum
//!   to 1 (within 1e-6), or, when asked, are normalised with a warning.
//! - `#` and `//` start comments. The left-hand side of the first rule is the
//!   start symbol. A left-hand side may be continued further down; the
//!   grammar keeps its rules grouped by left-hand side, in the order the
//!   left-hand sides first appear, so printing and reading it back gives the
//!   same grammar.
//!
//! [`parse_scfg`] reports every problem it finds with its line and column
//! (counted from 1): syntax, undefined and unreachable nonterminals, ones
//! that never finish, duplicated alternatives and sums. There are no ε rules.
//! Reading is linear in the text, which may be at most [`MAX_SCFG_BYTES`];
//! a report lists at most [`MAX_DIAGNOSTICS`] problems.

use serde::{Deserialize, Serialize};
use std::collections::{BTreeSet, HashMap, HashSet};
use std::fmt;

/// The name of the wildcard symbol.
pub const SKIP: &str = "SKIP";

/// How far the probabilities of one left-hand side may stray from 1.
pub const SUM_TOLERANCE: f64 = 1e-6;

/// The largest grammar text read, in bytes; a larger one is refused unread.
pub const MAX_SCFG_BYTES: usize = 1 << 20;

/// The most diagnostics a report lists (in text order); one more says how
/// many were left out.
pub const MAX_DIAGNOSTICS: usize = 100;

#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "kind", content = "name", rename_all = "snake_case")]
pub enum ScfgSymbol {
    Nonterminal(String),
    Terminal(String),
    /// The wildcard: absorbs any one observation.
    Skip,
}

impl ScfgSymbol {
    pub fn name(&self) -> &str {
        match self {
            ScfgSymbol::Nonterminal(n) | ScfgSymbol::Terminal(n) => n,
            ScfgSymbol::Skip => SKIP,
        }
    }
}

impl fmt::Display for ScfgSymbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ScfgRule {
    pub lhs: String,
    pub rhs: Vec<ScfgSymbol>,
    pub probability: f64,
}

impl ScfgRule {
    /// A rule whose right-hand side is one nonterminal.
    pub fn is_unit(&self) -> bool {
        matches!(self.rhs.as_slice(), [ScfgSymbol::Nonterminal(_)])
    }
}

/// A grammar: its start symbol and its rules, grouped by left-hand side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Scfg {
    pub start: String,
    pub rules: Vec<ScfgRule>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Severity {
    Error,
    Warning,
}

/// One problem in a grammar text: where (line, columns from 1; `end_column`
/// is one past the last character) and what.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Diagnostic {
    pub line: usize,
    pub column: usize,
    pub end_column: usize,
    pub severity: Severity,
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(
            f,
            "line {}, column {}: {what}: {}",
            self.line, self.column, self.message
        )
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ScfgOptions {
    /// Divide each left-hand side's probabilities by their sum (with a
    /// warning) instead of refusing a sum other than 1.
    pub normalise: bool,
}

/// What reading a grammar text found: the grammar when there is no error,
/// and every diagnostic (errors and warnings) in text order.
#[derive(Debug, Clone, PartialEq)]
pub struct ScfgReport {
    pub grammar: Option<Scfg>,
    pub diagnostics: Vec<Diagnostic>,
}

impl ScfgReport {
    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
    }
}

/// Reads a grammar; `Err` holds the errors (and warnings), `Ok` the grammar
/// and its warnings.
pub fn parse_scfg(
    text: &str,
    options: ScfgOptions,
) -> Result<(Scfg, Vec<Diagnostic>), Vec<Diagnostic>> {
    let report = check_scfg(text, options);
    match report.grammar {
        Some(g) => Ok((g, report.diagnostics)),
        None => Err(report.diagnostics),
    }
}

/// Reads a grammar and reports everything wrong with it, for the editor.
pub fn check_scfg(text: &str, options: ScfgOptions) -> ScfgReport {
    if text.len() > MAX_SCFG_BYTES {
        let at = Span {
            line: 1,
            column: 1,
            end: 1,
        };
        let message = format!(
            "the grammar is {} bytes; at most {MAX_SCFG_BYTES} are read",
            text.len()
        );
        return ScfgReport {
            grammar: None,
            diagnostics: vec![diagnostic(at, Severity::Error, message)],
        };
    }
    let mut reader = Reader::default();
    for (n, line) in text.lines().enumerate() {
        reader.line(n + 1, line);
    }
    reader.finish(options)
}

/// Where a piece of the text is: line, first column, one past the last.
#[derive(Debug, Clone, Copy)]
struct Span {
    line: usize,
    column: usize,
    end: usize,
}

#[derive(Debug, Clone)]
struct Alternative {
    lhs: String,
    lhs_at: Span,
    rhs: Vec<(ScfgSymbol, Span)>,
    probability: f64,
    at: Span,
}

#[derive(Debug, Default)]
struct Reader {
    alternatives: Vec<Alternative>,
    /// The left-hand side that continuation lines extend.
    current: Option<(String, Span)>,
    diagnostics: Vec<Diagnostic>,
}

#[derive(Debug, Clone, PartialEq)]
enum Token {
    Name(String),
    Arrow,
    Bar,
    Probability(Result<f64, String>),
}

fn diagnostic(at: Span, severity: Severity, message: impl Into<String>) -> Diagnostic {
    Diagnostic {
        line: at.line,
        column: at.column,
        end_column: at.end.max(at.column + 1),
        severity,
        message: message.into(),
    }
}

/// Splits one line (comments removed) into tokens with their spans.
fn tokens(number: usize, line: &str) -> Result<Vec<(Token, Span)>, Diagnostic> {
    let chars: Vec<char> = line.chars().collect();
    let span = |column: usize, end: usize| Span {
        line: number,
        column: column + 1,
        end: end + 1,
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let rest = &chars[i..];
        if c == '#' || rest.starts_with(&['/', '/']) {
            break;
        } else if c.is_whitespace() {
            i += 1;
        } else if rest.starts_with(&['-', '>']) || rest.starts_with(&['=', '>']) {
            out.push((Token::Arrow, span(i, i + 2)));
            i += 2;
        } else if c == '⇒' || c == '→' {
            out.push((Token::Arrow, span(i, i + 1)));
            i += 1;
        } else if c == '|' {
            out.push((Token::Bar, span(i, i + 1)));
            i += 1;
        } else if c == '[' {
            let Some(close) = rest.iter().position(|&c| c == ']') else {
                return Err(diagnostic(
                    span(i, chars.len()),
                    Severity::Error,
                    "unclosed [: a probability is written [0.5] or [1/3]",
                ));
            };
            let inside: String = rest[1..close].iter().collect();
            out.push((
                Token::Probability(probability(inside.trim())),
                span(i, i + close + 1),
            ));
            i += close + 1;
        } else if c.is_alphanumeric() || c == '_' {
            let start = i;
            while i < chars.len()
                && (chars[i].is_alphanumeric() || chars[i] == '_' || chars[i] == '-')
                && !chars[i..].starts_with(&['-', '>'])
            {
                i += 1;
            }
            out.push((
                Token::Name(chars[start..i].iter().collect()),
                span(start, i),
            ));
        } else {
            return Err(diagnostic(
                span(i, i + 1),
                Severity::Error,
                format!("unexpected {c:?}: expected a symbol, ->, | or a [probability]"),
            ));
        }
    }
    Ok(out)
}

/// `0.5`, `1`, `.25` or `1/3`.
fn probability(text: &str) -> Result<f64, String> {
    let value = match text.split_once('/') {
        Some((a, b)) => {
            let a: f64 = a.trim().parse().map_err(|_| bad_probability(text))?;
            let b: f64 = b.trim().parse().map_err(|_| bad_probability(text))?;
            if b == 0.0 {
                return Err(format!("[{text}] divides by zero"));
            }
            a / b
        }
        None => text.parse().map_err(|_| bad_probability(text))?,
    };
    if !value.is_finite() || !(0.0..=1.0).contains(&value) {
        return Err(format!("probability [{text}] is not within [0, 1]"));
    }
    Ok(value)
}

fn bad_probability(text: &str) -> String {
    format!("[{text}] is not a probability: write a decimal like [0.5] or a fraction like [1/3]")
}

/// What a name is, by its case.
fn symbol(name: &str) -> Result<ScfgSymbol, String> {
    if name == SKIP {
        return Ok(ScfgSymbol::Skip);
    }
    let first = name.chars().next().unwrap_or(' ');
    let has_upper = name.chars().any(char::is_uppercase);
    let has_lower = name.chars().any(char::is_lowercase);
    if first.is_uppercase() && !has_lower {
        Ok(ScfgSymbol::Nonterminal(name.to_string()))
    } else if first.is_lowercase() && !has_upper {
        Ok(ScfgSymbol::Terminal(name.to_string()))
    } else if has_upper && has_lower {
        Err(format!(
            "{name:?} mixes cases: nonterminals are upper case ({}), terminals lower case ({})",
            name.to_uppercase(),
            name.to_lowercase()
        ))
    } else {
        Err(format!(
            "{name:?} is not a symbol: names start with a letter (AOBJ for a nonterminal, aobj for a terminal)"
        ))
    }
}

impl Reader {
    fn error(&mut self, at: Span, message: impl Into<String>) {
        self.diagnostics
            .push(diagnostic(at, Severity::Error, message));
    }

    fn line(&mut self, number: usize, line: &str) {
        let toks = match tokens(number, line) {
            Ok(t) => t,
            Err(d) => {
                self.diagnostics.push(d);
                return;
            }
        };
        if toks.is_empty() {
            return;
        }
        let arrow = toks.iter().position(|(t, _)| *t == Token::Arrow);
        let body = match arrow {
            Some(a) => {
                let (lhs, lhs_at) = match &toks[..a] {
                    [(Token::Name(n), at)] => (n.clone(), *at),
                    [] => {
                        self.current = None;
                        return self.error(toks[a].1, "a rule needs a left-hand side before ->");
                    }
                    more => {
                        self.current = None;
                        // `|->` puts one non-name before the arrow: point at it.
                        let at = more.get(1).map_or(more[0].1, |t| t.1);
                        return self.error(at, "a rule has one nonterminal on its left-hand side");
                    }
                };
                match symbol(&lhs) {
                    Ok(ScfgSymbol::Nonterminal(_)) => {}
                    Ok(ScfgSymbol::Skip) => {
                        self.current = None;
                        return self.error(lhs_at, "SKIP is the wildcard and has no rules");
                    }
                    Ok(ScfgSymbol::Terminal(_)) => {
                        self.current = None;
                        return self.error(
                            lhs_at,
                            format!(
                                "{lhs:?} is a terminal (lower case); a left-hand side is a nonterminal like {}",
                                lhs.to_uppercase()
                            ),
                        );
                    }
                    Err(message) => {
                        self.current = None;
                        return self.error(lhs_at, message);
                    }
                }
                self.current = Some((lhs, lhs_at));
                &toks[a + 1..]
            }
            None => {
                let continues =
                    matches!(toks[0].0, Token::Bar) || line.starts_with(char::is_whitespace);
                if !continues || self.current.is_none() {
                    return self.error(
                        toks[0].1,
                        "expected a rule `NAME -> alternative [p]` or a continuation line starting with |",
                    );
                }
                match toks[0].0 {
                    Token::Bar => &toks[1..],
                    _ => &toks[..],
                }
            }
        };
        self.alternatives_of(body, toks.last().map(|t| t.1));
    }

    /// `symbols [p] | symbols [p] …`
    fn alternatives_of(&mut self, body: &[(Token, Span)], last: Option<Span>) {
        let Some((lhs, lhs_at)) = self.current.clone() else {
            return;
        };
        let mut rhs: Vec<(ScfgSymbol, Span)> = Vec::new();
        let mut start: Option<Span> = None;
        let mut expecting_bar = false;
        for (token, at) in body {
            if expecting_bar {
                if *token != Token::Bar {
                    return self.error(
                        *at,
                        "expected | or the end of the line after a [probability]",
                    );
                }
                expecting_bar = false;
                continue;
            }
            match token {
                Token::Name(name) => {
                    start.get_or_insert(*at);
                    match symbol(name) {
                        Ok(s) => rhs.push((s, *at)),
                        Err(message) => return self.error(*at, message),
                    }
                }
                Token::Probability(p) => {
                    let p = match p {
                        Ok(p) => *p,
                        Err(message) => return self.error(*at, message.clone()),
                    };
                    if rhs.is_empty() {
                        return self.error(
                            *at,
                            "empty alternative: taskstudio's grammars have no ε rules",
                        );
                    }
                    let first = start.take().unwrap_or(*at);
                    self.alternatives.push(Alternative {
                        lhs: lhs.clone(),
                        lhs_at,
                        rhs: std::mem::take(&mut rhs),
                        probability: p,
                        at: Span {
                            line: first.line,
                            column: first.column,
                            end: at.end,
                        },
                    });
                    expecting_bar = true;
                }
                Token::Bar => {
                    return self.error(*at, "this alternative has no [probability] before the |");
                }
                Token::Arrow => return self.error(*at, "one -> per rule"),
            }
        }
        // A line may end after a `|` or right after the arrow: the next
        // line continues it. It may not end inside an alternative.
        if !rhs.is_empty() {
            let at = last.unwrap_or(lhs_at);
            self.error(
                Span {
                    line: at.line,
                    column: at.end,
                    end: at.end + 1,
                },
                "expected a [probability] at the end of the alternative",
            );
        }
    }

    fn finish(mut self, options: ScfgOptions) -> ScfgReport {
        if self.alternatives.is_empty() && self.diagnostics.is_empty() {
            self.diagnostics.push(diagnostic(
                Span {
                    line: 1,
                    column: 1,
                    end: 1,
                },
                Severity::Error,
                "the grammar has no rules: write one like `BEGIN -> ACTION [1.0]`",
            ));
        }
        // The whole-grammar checks only make sense (and only avoid cascades
        // of follow-on errors) once every line reads.
        let syntax_ok = self.diagnostics.is_empty();
        let alternatives = std::mem::take(&mut self.alternatives);
        if syntax_ok {
            self.check(&alternatives, options);
        }
        self.diagnostics
            .sort_by_key(|d| (d.line, d.column, d.severity == Severity::Warning));
        let has_error = self
            .diagnostics
            .iter()
            .any(|d| d.severity == Severity::Error);
        if self.diagnostics.len() > MAX_DIAGNOSTICS {
            let left_out = self.diagnostics.split_off(MAX_DIAGNOSTICS);
            let first = &left_out[0];
            let severity = match left_out.iter().any(|d| d.severity == Severity::Error) {
                true => Severity::Error,
                false => Severity::Warning,
            };
            let message = format!(
                "{} more problems from here on are not listed (a report lists {MAX_DIAGNOSTICS})",
                left_out.len()
            );
            let at = Span {
                line: first.line,
                column: first.column,
                end: first.end_column,
            };
            self.diagnostics.push(diagnostic(at, severity, message));
        }
        let grammar = (syntax_ok && !has_error).then(|| grammar_of(&alternatives, options));
        ScfgReport {
            grammar,
            diagnostics: self.diagnostics,
        }
    }

    /// The checks that need the whole grammar.
    fn check(&mut self, alternatives: &[Alternative], options: ScfgOptions) {
        let Some(start) = alternatives.first().map(|a| a.lhs.clone()) else {
            return;
        };
        let mut order: Vec<&str> = Vec::new();
        let mut by_lhs: HashMap<&str, Vec<&Alternative>> = HashMap::new();
        let mut seen: HashSet<(&str, Vec<&ScfgSymbol>)> = HashSet::new();
        for a in alternatives {
            let entry = by_lhs.entry(&a.lhs).or_default();
            if entry.is_empty() {
                order.push(&a.lhs);
            }
            if !seen.insert((&a.lhs, symbols(a))) {
                self.error(a.at, format!("{} has this alternative twice", a.lhs));
            }
            entry.push(a);
        }
        // Undefined nonterminals, at their first use.
        let mut reported = HashSet::new();
        for a in alternatives {
            for (s, at) in &a.rhs {
                if let ScfgSymbol::Nonterminal(n) = s
                    && !by_lhs.contains_key(n.as_str())
                    && reported.insert(n.clone())
                {
                    self.error(
                        *at,
                        format!("{n} has no rules: define it (`{n} -> … [1.0]`) or write the terminal {}", n.to_lowercase()),
                    );
                }
            }
        }
        // Sums.
        for lhs in &order {
            let alts = &by_lhs[lhs];
            let sum: f64 = alts.iter().map(|a| a.probability).sum();
            if (sum - 1.0).abs() <= SUM_TOLERANCE {
                continue;
            }
            let at = alts[0].lhs_at;
            if options.normalise && sum > 0.0 {
                self.diagnostics.push(diagnostic(
                    at,
                    Severity::Warning,
                    format!("the probabilities of {lhs} sum to {sum}; divided by {sum}"),
                ));
            } else {
                self.error(
                    at,
                    format!("the probabilities of {lhs} sum to {sum}, not 1 (check the rules, or normalise)"),
                );
            }
        }
        // Reachable from the start.
        let mut reached: HashSet<&str> = HashSet::from([start.as_str()]);
        let mut todo = vec![start.as_str()];
        while let Some(n) = todo.pop() {
            for a in by_lhs.get(n).into_iter().flatten() {
                for (s, _) in &a.rhs {
                    if let ScfgSymbol::Nonterminal(m) = s
                        && by_lhs.contains_key(m.as_str())
                        && reached.insert(m)
                    {
                        todo.push(m);
                    }
                }
            }
        }
        for lhs in &order {
            if !reached.contains(lhs) {
                let at = by_lhs[lhs][0].lhs_at;
                self.error(
                    at,
                    format!("{lhs} is never reached from the start symbol {start}"),
                );
            }
        }
        // Productive: derives some finite string of terminals. Undefined
        // symbols count as productive here: they have their own error.
        let mut productive: HashSet<&str> = alternatives
            .iter()
            .flat_map(|a| a.rhs.iter())
            .filter_map(|(s, _)| match s {
                ScfgSymbol::Nonterminal(m) if !by_lhs.contains_key(m.as_str()) => Some(m.as_str()),
                _ => None,
            })
            .collect();
        // Each alternative waits for its nonterminals not yet known to be
        // productive; each one found productive is taken once, so this is
        // linear (a pass per round took a round per link of a chain).
        let mut missing = vec![0usize; alternatives.len()];
        let mut uses: HashMap<&str, Vec<usize>> = HashMap::new();
        let mut found = Vec::new();
        for (i, a) in alternatives.iter().enumerate() {
            for (s, _) in &a.rhs {
                if let ScfgSymbol::Nonterminal(m) = s
                    && !productive.contains(m.as_str())
                {
                    missing[i] += 1;
                    uses.entry(m).or_default().push(i);
                }
            }
            if missing[i] == 0 && productive.insert(&a.lhs) {
                found.push(a.lhs.as_str());
            }
        }
        while let Some(m) = found.pop() {
            for &i in uses.get(m).into_iter().flatten() {
                missing[i] -= 1;
                if missing[i] == 0 && productive.insert(&alternatives[i].lhs) {
                    found.push(&alternatives[i].lhs);
                }
            }
        }
        for lhs in &order {
            if !productive.contains(lhs) && reached.contains(lhs) {
                self.error(
                    by_lhs[lhs][0].lhs_at,
                    format!("{lhs} never finishes: every alternative needs {lhs} (or a symbol that needs it) again"),
                );
            }
        }
    }
}

fn symbols(a: &Alternative) -> Vec<&ScfgSymbol> {
    a.rhs.iter().map(|(s, _)| s).collect()
}

fn grammar_of(alternatives: &[Alternative], options: ScfgOptions) -> Scfg {
    let mut order: Vec<&str> = Vec::new();
    let mut by_lhs: HashMap<&str, Vec<&Alternative>> = HashMap::new();
    for a in alternatives {
        let entry = by_lhs.entry(&a.lhs).or_default();
        if entry.is_empty() {
            order.push(&a.lhs);
        }
        entry.push(a);
    }
    let mut rules = Vec::new();
    for lhs in &order {
        let alts = &by_lhs[lhs];
        let sum: f64 = alts.iter().map(|a| a.probability).sum();
        let divide = options.normalise && (sum - 1.0).abs() > SUM_TOLERANCE && sum > 0.0;
        for a in alts {
            rules.push(ScfgRule {
                lhs: a.lhs.clone(),
                rhs: a.rhs.iter().map(|(s, _)| s.clone()).collect(),
                probability: if divide {
                    a.probability / sum
                } else {
                    a.probability
                },
            });
        }
    }
    Scfg {
        start: order[0].to_string(),
        rules,
    }
}

impl Scfg {
    /// A PCFG in NLTK's form as an SCFG (names kept as they are; its rules
    /// grouped by left-hand side in the order they first appear).
    pub fn from_pcfg(p: &crate::grammar::Pcfg) -> Scfg {
        // Each left-hand side's place in the order of first appearance.
        let mut order: HashMap<&str, usize> = HashMap::new();
        for r in &p.rules {
            let next = order.len();
            order.entry(&r.lhs).or_insert(next);
        }
        let mut rules: Vec<ScfgRule> = p
            .rules
            .iter()
            .map(|r| ScfgRule {
                lhs: r.lhs.clone(),
                rhs: r
                    .rhs
                    .iter()
                    .map(|s| match s {
                        crate::grammar::Symbol::Terminal(t) => ScfgSymbol::Terminal(t.clone()),
                        crate::grammar::Symbol::Nonterminal(n) => {
                            ScfgSymbol::Nonterminal(n.clone())
                        }
                    })
                    .collect(),
                probability: r.probability,
            })
            .collect();
        rules.sort_by_key(|r| order[r.lhs.as_str()]);
        Scfg {
            start: p.start.clone(),
            rules,
        }
    }

    /// NLTK's PCFG text form, terminals quoted (NLTK has no wildcard: a
    /// `SKIP` is written as a bare symbol NLTK will not know).
    pub fn to_nltk(&self) -> String {
        let mut out = String::new();
        for r in &self.rules {
            let rhs: Vec<String> = r
                .rhs
                .iter()
                .map(|s| match s {
                    ScfgSymbol::Terminal(t) => format!("'{t}'"),
                    other => other.name().to_string(),
                })
                .collect();
            out.push_str(&format!(
                "{} -> {} [{}]\n",
                r.lhs,
                rhs.join(" "),
                r.probability
            ));
        }
        out
    }

    /// Nonterminals in the order their rules appear.
    pub fn nonterminals(&self) -> Vec<&str> {
        let mut seen = HashSet::new();
        self.rules
            .iter()
            .map(|r| r.lhs.as_str())
            .filter(|n| seen.insert(*n))
            .collect()
    }

    /// Terminals (detector names) in the order they first appear; not SKIP.
    pub fn terminals(&self) -> Vec<&str> {
        let mut seen = HashSet::new();
        self.rules
            .iter()
            .flat_map(|r| r.rhs.iter())
            .filter_map(|s| match s {
                ScfgSymbol::Terminal(t) => Some(t.as_str()),
                _ => None,
            })
            .filter(|t| seen.insert(*t))
            .collect()
    }

    /// The top-level actions: the nonterminals the start symbol's rules
    /// name, when every one of them is a unit rule (`BEGIN -> DROP [1/3] |
    /// PLACE [1/3] | …`); otherwise the start symbol alone.
    pub fn actions(&self) -> Vec<&str> {
        let start_rules: Vec<&ScfgRule> =
            self.rules.iter().filter(|r| r.lhs == self.start).collect();
        if start_rules.iter().all(|r| r.is_unit()) {
            let mut seen = BTreeSet::new();
            start_rules
                .iter()
                .map(|r| r.rhs[0].name())
                .filter(|n| seen.insert(*n))
                .collect()
        } else {
            vec![self.start.as_str()]
        }
    }

    /// The grammar in its text form, one left-hand side per block:
    /// reading it back gives this grammar.
    pub fn to_text(&self) -> String {
        self.to_string()
    }

    /// The same grammar with every rule's probability replaced, in rule order.
    pub fn with_probabilities(&self, probabilities: &[f64]) -> Scfg {
        Scfg {
            start: self.start.clone(),
            rules: self
                .rules
                .iter()
                .zip(probabilities)
                .map(|(r, p)| ScfgRule {
                    probability: *p,
                    ..r.clone()
                })
                .collect(),
        }
    }
}

impl fmt::Display for Scfg {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let width = self
            .rules
            .iter()
            .map(|r| r.lhs.chars().count())
            .max()
            .unwrap_or(0);
        let mut previous: Option<&str> = None;
        for r in &self.rules {
            let rhs: Vec<&str> = r.rhs.iter().map(ScfgSymbol::name).collect();
            if previous == Some(r.lhs.as_str()) {
                write!(f, "{:width$}  | ", "")?;
            } else {
                write!(f, "{:width$} -> ", r.lhs)?;
            }
            // `{}` prints the shortest decimal that reads back as the same f64.
            writeln!(f, "{} [{}]", rhs.join(" "), r.probability)?;
            previous = Some(&r.lhs);
        }
        Ok(())
    }
}

#[cfg(test)]
#[path = "scfg_tests.rs"]
mod tests;

/// The bounds of reading a grammar text (the other tests of the format are
/// in `scfg_tests.rs`).
#[cfg(test)]
mod bound_tests {
    use super::*;

    /// Found by the `scfg` fuzz target: a bar and an arrow with nothing
    /// before them indexed past the left-hand side.
    #[test]
    fn a_bar_before_an_arrow_is_an_error_not_a_panic() {
        for text in ["|-> A a [1]\n", "S -> a [1]\n  |-> b [1]\n", "| -> a\n"] {
            let report = check_scfg(text, ScfgOptions::default());
            assert!(report.grammar.is_none(), "{text:?}");
            assert!(
                report
                    .diagnostics
                    .iter()
                    .any(|d| d.severity == Severity::Error),
                "{text:?}: {:?}",
                report.diagnostics
            );
        }
    }
    use std::time::Instant;

    /// A grammar of `n` alternatives of one left-hand side.
    fn wide(n: usize) -> String {
        let p = 1.0 / n as f64;
        let mut text = format!("S -> t0 [{p}]\n");
        for i in 1..n {
            text += &format!("  | t{i} [{p}]\n");
        }
        text
    }

    #[test]
    fn many_alternatives_of_one_side_are_checked_in_linear_time() {
        // The duplicate check compared each alternative with every one
        // before it (20,000 took 26 s in a debug build).
        let n = 20_000;
        let text = wide(n);
        let started = Instant::now();
        let (g, _) = parse_scfg(&text, ScfgOptions::default()).unwrap();
        assert!(started.elapsed().as_secs() < 5, "{:?}", started.elapsed());
        assert_eq!(g.rules.len(), n);
        let twice = format!("{text}  | t7 [0]\n");
        let e = parse_scfg(&twice, ScfgOptions::default()).unwrap_err();
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!((e[0].line, e[0].column), (n + 1, 5));
        assert!(e[0].message.contains("twice"), "{}", e[0]);
    }

    #[test]
    fn a_long_chain_of_nonterminals_is_checked_in_linear_time() {
        // Each nonterminal needs the next: finding the productive ones took
        // a pass over every rule per link of the chain.
        let n = 20_000;
        let mut chain = String::new();
        for i in 0..n {
            chain += &format!("A{i} -> A{} [1]\n", i + 1);
        }
        chain += &format!("A{n} -> a [1]\n");
        let started = Instant::now();
        let (g, _) = parse_scfg(&chain, ScfgOptions::default()).unwrap();
        assert!(started.elapsed().as_secs() < 5, "{:?}", started.elapsed());
        assert_eq!(g.rules.len(), n + 1);
        // The same chain closed into a loop never finishes: 20,001 errors,
        // of which the report lists the first MAX_DIAGNOSTICS.
        let looped = chain.replace(&format!("A{n} -> a [1]"), &format!("A{n} -> A0 [1]"));
        let e = parse_scfg(&looped, ScfgOptions::default()).unwrap_err();
        assert!(e[0].message.contains("never finishes"), "{}", e[0]);
        assert_eq!(e.len(), MAX_DIAGNOSTICS + 1);
        let last = &e[MAX_DIAGNOSTICS];
        assert_eq!(last.line, MAX_DIAGNOSTICS + 1);
        assert!(last.message.starts_with("19901 more problems"), "{last}");
    }

    #[test]
    fn a_text_over_max_scfg_bytes_is_refused_unread() {
        let text = format!("S -> a [1]\n{}", "# padding\n".repeat(MAX_SCFG_BYTES / 10));
        let e = parse_scfg(&text, ScfgOptions::default()).unwrap_err();
        assert_eq!(e.len(), 1);
        assert_eq!((e[0].line, e[0].column), (1, 1));
        assert!(e[0].message.contains("bytes"), "{}", e[0]);
    }
}
