//! The text formats of Tu et al.'s And-Or grammar learner (jAOG), as the
//! OpenBottle data uses them, read and written back unchanged.
//!
//! A corpus:
//!
//! ```text
//! 12            the number of terminal patterns
//! 0             one pattern per line
//! …
//!               a blank line
//! 65            the number of samples
//! 0 [0 0] 3 [1 1] 6 [2 2] …    per sample: terminal ids, each with parameters
//! ```
//!
//! A grammar: `Terminal# n`, `AndNode# n`, `OrNode# n`, `StartSymbol id`, the
//! relation and combiner class names, then `Terminals` (`id<TAB>pattern`),
//! `AndNodes` (`id<TAB>[children ][relations ][combiner]`) and `OrNodes`
//! (`id<TAB>[children ] [weights ]`, weights being counts).

use crate::grammar::{GrammarError, Scfg, ScfgRule, ScfgSymbol};
use std::collections::{BTreeMap, HashSet};

/// The largest corpus or grammar text read, in bytes; a larger one is
/// refused unread (the OpenBottle files are a few kilobytes).
pub const MAX_JAOG_BYTES: usize = 16 << 20;

fn error(line: usize, column: usize, message: impl Into<String>) -> GrammarError {
    GrammarError {
        line,
        column,
        message: message.into(),
    }
}

fn check_size(text: &str) -> Result<(), GrammarError> {
    if text.len() > MAX_JAOG_BYTES {
        let size = text.len();
        return Err(error(
            1,
            1,
            format!("the text is {size} bytes; at most {MAX_JAOG_BYTES} are read"),
        ));
    }
    Ok(())
}

/// One sample of a corpus: terminal ids with their parameters.
pub type Sample = Vec<(String, Vec<i64>)>;

#[derive(Debug, Clone, PartialEq)]
pub struct JaogCorpus {
    pub terminals: Vec<String>,
    pub samples: Vec<Sample>,
}

/// Reads `[a b c ]` at the start of `s` (after white space): the items and the rest.
fn bracket(s: &str) -> Option<(Vec<&str>, &str)> {
    let s = s.trim_start();
    let body = s.strip_prefix('[')?;
    let close = body.find(']')?;
    Some((
        body[..close].split_whitespace().collect(),
        &body[close + 1..],
    ))
}

impl JaogCorpus {
    pub fn parse(text: &str) -> Result<JaogCorpus, GrammarError> {
        check_size(text)?;
        let lines: Vec<&str> = text.lines().collect();
        let count = |i: usize, what: &str| -> Result<usize, GrammarError> {
            let line = lines
                .get(i)
                .ok_or_else(|| error(i + 1, 1, format!("expected {what}, found the end")))?;
            line.trim()
                .parse()
                .map_err(|_| error(i + 1, 1, format!("expected {what}, found {line:?}")))
        };
        let n = count(0, "the number of terminal patterns")?;
        if n > lines.len() {
            return Err(error(
                1,
                1,
                format!(
                    "{n} terminal patterns, but the file has {} lines",
                    lines.len()
                ),
            ));
        }
        let terminals: Vec<String> = (1..=n)
            .map(|i| {
                lines
                    .get(i)
                    .map(|l| l.trim().to_string())
                    .unwrap_or_default()
            })
            .collect();
        let known: HashSet<&str> = terminals.iter().map(String::as_str).collect();
        let mut at = n + 1;
        while lines.get(at).is_some_and(|l| l.trim().is_empty()) {
            at += 1;
        }
        let m = count(at, "the number of samples")?;
        let mut samples = Vec::with_capacity(m.min(lines.len()));
        for (k, line) in lines.iter().enumerate().skip(at + 1) {
            if line.trim().is_empty() {
                continue;
            }
            // `rest` is a suffix of `body`, so their lengths give columns
            // (the writer ends sample lines with a space).
            let body = line.trim_end();
            let mut rest = body.trim_start();
            let mut sample = Vec::new();
            while !rest.is_empty() {
                let id_end = rest
                    .find(|c: char| c.is_whitespace() || c == '[')
                    .unwrap_or(rest.len());
                let id = &rest[..id_end];
                if !known.contains(id) {
                    let column = body.len() - rest.len() + 1;
                    return Err(error(
                        k + 1,
                        column,
                        format!("{id:?} is not one of the corpus's terminal patterns"),
                    ));
                }
                let (items, after) = bracket(&rest[id_end..]).ok_or_else(|| {
                    error(
                        k + 1,
                        body.len() - rest.len() + id_end + 1,
                        "expected the terminal's [parameters]",
                    )
                })?;
                let params = items
                    .iter()
                    .map(|p| p.parse::<i64>())
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|_| {
                        error(
                            k + 1,
                            body.len() - rest.len() + 1,
                            "parameters are integers",
                        )
                    })?;
                sample.push((id.to_string(), params));
                rest = after.trim_start();
            }
            samples.push(sample);
        }
        if samples.len() != m {
            return Err(error(
                at + 1,
                1,
                format!("the corpus says {m} samples and holds {}", samples.len()),
            ));
        }
        Ok(JaogCorpus { terminals, samples })
    }

    /// The corpus in jAOG's text form.
    pub fn to_text(&self) -> String {
        let mut out = format!("{}\n", self.terminals.len());
        for t in &self.terminals {
            out.push_str(&format!("{t}\n"));
        }
        out.push_str(&format!("\n{}\n", self.samples.len()));
        for s in &self.samples {
            for (id, params) in s {
                let p: Vec<String> = params.iter().map(i64::to_string).collect();
                out.push_str(&format!("{id} [{}] ", p.join(" ")));
            }
            out.push('\n');
        }
        out
    }

    /// The samples as sequences of terminal ids.
    pub fn sequences(&self) -> Vec<Vec<String>> {
        self.samples
            .iter()
            .map(|s| s.iter().map(|(id, _)| id.clone()).collect())
            .collect()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum JaogNode {
    Terminal {
        pattern: String,
    },
    /// Children in order, with jAOG's relation and combiner fields kept as written.
    And {
        children: Vec<usize>,
        relations: String,
        combiner: String,
    },
    /// Alternatives with their counts.
    Or {
        children: Vec<usize>,
        weights: Vec<f64>,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub struct JaogGrammar {
    pub start: usize,
    pub relation: String,
    pub combiner: String,
    pub nodes: BTreeMap<usize, JaogNode>,
}

impl JaogGrammar {
    pub fn parse(text: &str) -> Result<JaogGrammar, GrammarError> {
        check_size(text)?;
        let lines: Vec<&str> = text.lines().collect();
        let header = |i: usize, key: &str| -> Result<usize, GrammarError> {
            let line = lines.get(i).copied().unwrap_or_default();
            line.strip_prefix(key)
                .and_then(|v| v.trim().parse().ok())
                .ok_or_else(|| {
                    error(
                        i + 1,
                        1,
                        format!("expected `{key} <number>`, found {line:?}"),
                    )
                })
        };
        let (terminals, ands, ors) = (
            header(0, "Terminal#")?,
            header(1, "AndNode#")?,
            header(2, "OrNode#")?,
        );
        let start = header(3, "StartSymbol")?;
        let relation = lines.get(4).copied().unwrap_or_default().trim().to_string();
        let combiner = lines.get(5).copied().unwrap_or_default().trim().to_string();
        let mut nodes = BTreeMap::new();
        let mut i = 6;
        for (section, count) in [
            ("Terminals", terminals),
            ("AndNodes", ands),
            ("OrNodes", ors),
        ] {
            if lines.get(i).map(|l| l.trim()) != Some(section) {
                return Err(error(i + 1, 1, format!("expected the `{section}` section")));
            }
            i += 1;
            for _ in 0..count {
                let line = lines.get(i).copied().unwrap_or_default();
                let n = i + 1;
                i += 1;
                let (id, rest) = line
                    .split_once('\t')
                    .ok_or_else(|| error(n, 1, format!("expected `id<TAB>…` in {section}")))?;
                let id: usize = id
                    .trim()
                    .parse()
                    .map_err(|_| error(n, 1, format!("{id:?} is not a node id")))?;
                let ids = |items: Vec<&str>| -> Result<Vec<usize>, GrammarError> {
                    items
                        .iter()
                        .map(|c| {
                            c.parse()
                                .map_err(|_| error(n, 1, format!("{c:?} is not a node id")))
                        })
                        .collect()
                };
                let node = match section {
                    "Terminals" => JaogNode::Terminal {
                        pattern: rest.trim().to_string(),
                    },
                    "AndNodes" => {
                        let (children, rest) =
                            bracket(rest).ok_or_else(|| error(n, 1, "expected [children ]"))?;
                        let relations = rest
                            .strip_prefix('[')
                            .and_then(|r| {
                                r.find("][")
                                    .map(|end| (r[..end].to_string(), &r[end + 1..]))
                            })
                            .ok_or_else(|| error(n, 1, "expected [relations ][combiner]"))?;
                        let combiner = relations
                            .1
                            .strip_prefix('[')
                            .and_then(|c| c.strip_suffix(']'))
                            .ok_or_else(|| error(n, 1, "expected [combiner]"))?;
                        JaogNode::And {
                            children: ids(children)?,
                            relations: relations.0,
                            combiner: combiner.to_string(),
                        }
                    }
                    _ => {
                        let (children, rest) =
                            bracket(rest).ok_or_else(|| error(n, 1, "expected [children ]"))?;
                        let (weights, _) =
                            bracket(rest).ok_or_else(|| error(n, 1, "expected [weights ]"))?;
                        let weights = weights
                            .iter()
                            .map(|w| {
                                // Weights are counts: NaN, infinities and negatives
                                // would make NaN probabilities downstream.
                                w.parse::<f64>()
                                    .ok()
                                    .filter(|v| v.is_finite() && *v >= 0.0)
                                    .ok_or_else(|| {
                                        error(n, 1, format!("{w:?} is not a weight (a count ≥ 0)"))
                                    })
                            })
                            .collect::<Result<Vec<_>, _>>()?;
                        let children = ids(children)?;
                        if weights.len() != children.len() {
                            return Err(error(n, 1, "an Or-node needs one weight per child"));
                        }
                        JaogNode::Or { children, weights }
                    }
                };
                if nodes.insert(id, node).is_some() {
                    return Err(error(n, 1, format!("node {id} is defined twice")));
                }
            }
        }
        let g = JaogGrammar {
            start,
            relation,
            combiner,
            nodes,
        };
        for (id, node) in &g.nodes {
            let children = match node {
                JaogNode::And { children, .. } | JaogNode::Or { children, .. } => children,
                JaogNode::Terminal { .. } => continue,
            };
            if let Some(c) = children.iter().find(|c| !g.nodes.contains_key(c)) {
                return Err(error(
                    1,
                    1,
                    format!("node {id} names node {c}, which the grammar does not define"),
                ));
            }
        }
        if !g.nodes.contains_key(&start) {
            return Err(error(
                4,
                1,
                format!("the start symbol {start} is not a node"),
            ));
        }
        Ok(g)
    }

    /// The grammar in jAOG's text form.
    pub fn to_text(&self) -> String {
        let of = |want: u8| -> Vec<(&usize, &JaogNode)> {
            self.nodes
                .iter()
                .filter(|(_, n)| match n {
                    JaogNode::Terminal { .. } => want == 0,
                    JaogNode::And { .. } => want == 1,
                    JaogNode::Or { .. } => want == 2,
                })
                .collect()
        };
        let (t, a, o) = (of(0), of(1), of(2));
        let mut out = format!(
            "Terminal# {}\nAndNode# {}\nOrNode# {}\nStartSymbol {}\n{}\n{}\nTerminals\n",
            t.len(),
            a.len(),
            o.len(),
            self.start,
            self.relation,
            self.combiner
        );
        let list = |ids: &[usize]| ids.iter().map(|c| format!("{c} ")).collect::<String>();
        for (id, n) in t {
            if let JaogNode::Terminal { pattern } = n {
                out.push_str(&format!("{id}\t{pattern}\n"));
            }
        }
        out.push_str("AndNodes\n");
        for (id, n) in a {
            if let JaogNode::And {
                children,
                relations,
                combiner,
            } = n
            {
                out.push_str(&format!(
                    "{id}\t[{}][{relations}][{combiner}]\n",
                    list(children)
                ));
            }
        }
        out.push_str("OrNodes\n");
        for (id, n) in o {
            if let JaogNode::Or { children, weights } = n {
                let w: String = weights.iter().map(|w| format!("{w:?} ")).collect();
                out.push_str(&format!("{id}\t[{}] [{w}]\n", list(children)));
            }
        }
        out
    }

    /// The grammar as an SCFG: And-node `id` becomes `A{id}` with one rule,
    /// Or-node `id` becomes `O{id}` with its counts normalised, and a terminal
    /// becomes the terminal `name(pattern)`.
    pub fn to_scfg(&self, name: &dyn Fn(&str) -> String) -> Scfg {
        let symbol = |id: usize| match &self.nodes[&id] {
            JaogNode::Terminal { pattern } => ScfgSymbol::Terminal(name(pattern)),
            JaogNode::And { .. } => ScfgSymbol::Nonterminal(format!("A{id}")),
            JaogNode::Or { .. } => ScfgSymbol::Nonterminal(format!("O{id}")),
        };
        let mut rules = Vec::new();
        for (id, node) in &self.nodes {
            match node {
                JaogNode::Terminal { .. } => {}
                JaogNode::And { children, .. } => rules.push(ScfgRule {
                    lhs: format!("A{id}"),
                    rhs: children.iter().map(|&c| symbol(c)).collect(),
                    probability: 1.0,
                }),
                JaogNode::Or { children, weights } => {
                    let total: f64 = weights.iter().sum();
                    for (&c, &w) in children.iter().zip(weights) {
                        rules.push(ScfgRule {
                            lhs: format!("O{id}"),
                            rhs: vec![symbol(c)],
                            probability: if total > 0.0 {
                                w / total
                            } else {
                                1.0 / children.len() as f64
                            },
                        });
                    }
                }
            }
        }
        // The start symbol's rules first, as the SCFG text form expects.
        let start = symbol(self.start).name().to_string();
        rules.sort_by_key(|r| r.lhs != start);
        Scfg { start, rules }
    }
}

/// The bounds of reading jAOG texts (the formats' other tests are in
/// `openbottle_tests.rs`).
#[cfg(test)]
mod bound_tests {
    use super::*;

    #[test]
    fn weights_are_finite_counts() {
        let grammar = |w: &str| {
            format!(
                "Terminal# 2\nAndNode# 0\nOrNode# 1\nStartSymbol 2\nR\nC\nTerminals\n0\ta\n1\tb\nAndNodes\nOrNodes\n2\t[0 1 ] [1 {w} ]\n"
            )
        };
        assert!(JaogGrammar::parse(&grammar("3.5")).is_ok());
        for bad in ["NaN", "inf", "-1"] {
            let e = JaogGrammar::parse(&grammar(bad)).unwrap_err();
            assert!(e.to_string().contains("is not a weight"), "{bad}: {e}");
        }
    }

    #[test]
    fn a_corpus_with_many_terminals_is_read_in_linear_time() {
        // Each terminal of each sample was looked up by a scan of every
        // pattern.
        let n = 30_000;
        let mut text = format!("{n}\n");
        for i in 0..n {
            text += &format!("p{i}\n");
        }
        let samples = 10_000;
        text += &format!("\n{samples}\n");
        let last = format!("p{} [0 1] ", n - 1);
        for _ in 0..samples {
            text += &last.repeat(10);
            text.push('\n');
        }
        let started = std::time::Instant::now();
        let corpus = JaogCorpus::parse(&text).unwrap();
        assert!(started.elapsed().as_secs() < 5, "{:?}", started.elapsed());
        assert_eq!(corpus.samples.len(), samples);
        let stranger = text.replacen(&last, "q7 [0 1] ", 1);
        let e = JaogCorpus::parse(&stranger).unwrap_err();
        assert_eq!((e.line, e.column), (n + 4, 1), "{e}");
    }

    #[test]
    fn texts_over_max_jaog_bytes_are_refused_unread() {
        let big = format!("1\np\n\n1\np [0]\n{}", "\n".repeat(MAX_JAOG_BYTES));
        let e = JaogCorpus::parse(&big).unwrap_err();
        assert_eq!((e.line, e.column), (1, 1));
        assert!(e.message.contains("bytes"), "{e}");
        let e = JaogGrammar::parse(&big).unwrap_err();
        assert!(e.message.contains("bytes"), "{e}");
    }
}
