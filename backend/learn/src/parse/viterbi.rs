//! Viterbi parsing of a token string with a PCFG (NLTK's `ViterbiParser`
//! computes the same thing): the most probable tree whose leaves are the
//! tokens, by CKY over a binarised grammar with unary closure in every cell.
//!
//! Rules longer than two symbols are split into a chain of hidden binary rules
//! (the rule's probability on the first), and terminals inside longer rules get
//! hidden pre-terminals; both are spliced out of the returned tree, so it uses
//! the grammar's own rules. Probabilities are handled in natural log space.

use crate::grammar::{Pcfg, Symbol};
use std::collections::HashMap;
use std::fmt;

/// A parse tree in NLTK's bracketed form: `(S (NP John) (VP (V saw) (NP Mary)))`.
#[derive(Debug, Clone, PartialEq)]
pub enum Tree {
    Node { label: String, children: Vec<Tree> },
    Leaf(String),
}

impl fmt::Display for Tree {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tree::Leaf(t) => f.write_str(t),
            Tree::Node { label, children } => {
                write!(f, "({label}")?;
                for c in children {
                    write!(f, " {c}")?;
                }
                f.write_str(")")
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct ViterbiParse {
    /// Natural log of the best tree's probability.
    pub log_prob: f64,
    pub tree: Tree,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Hidden {
    No,
    /// Part of a split rule: its children belong to the parent.
    Chain,
    /// Stands for a terminal inside a longer rule: becomes the bare leaf.
    Terminal,
}

/// The grammar compiled for CKY.
#[derive(Debug, Clone)]
pub struct CompiledPcfg {
    names: Vec<String>,
    hidden: Vec<Hidden>,
    start: usize,
    /// (A, token) → log p
    lexical: HashMap<String, Vec<(usize, f64)>>,
    /// B → [(A, C, log p)] for A → B C
    binary_by_left: Vec<Vec<(usize, usize, f64)>>,
    /// (A, B, log p) for A → B
    unary: Vec<(usize, usize, f64)>,
}

impl CompiledPcfg {
    pub fn new(g: &Pcfg) -> CompiledPcfg {
        let mut c = CompiledPcfg {
            names: Vec::new(),
            hidden: Vec::new(),
            start: 0,
            lexical: HashMap::new(),
            binary_by_left: Vec::new(),
            unary: Vec::new(),
        };
        let mut ids: HashMap<String, usize> = HashMap::new();
        let mut intern = |c: &mut CompiledPcfg, name: String, hidden: Hidden| -> usize {
            *ids.entry(name.clone()).or_insert_with(|| {
                c.names.push(name);
                c.hidden.push(hidden);
                c.binary_by_left.push(Vec::new());
                c.names.len() - 1
            })
        };
        c.start = intern(&mut c, g.start.clone(), Hidden::No);
        let mut chains = 0usize;
        for r in &g.rules {
            let a = intern(&mut c, r.lhs.clone(), Hidden::No);
            let lp = r.probability.ln();
            if let [Symbol::Terminal(t)] = r.rhs.as_slice() {
                c.lexical.entry(t.clone()).or_default().push((a, lp));
                continue;
            }
            let mut syms = Vec::with_capacity(r.rhs.len());
            for s in &r.rhs {
                syms.push(match s {
                    Symbol::Nonterminal(n) => intern(&mut c, n.clone(), Hidden::No),
                    Symbol::Terminal(t) => {
                        let id = intern(&mut c, format!("\u{0}'{t}"), Hidden::Terminal);
                        let entry = c.lexical.entry(t.clone()).or_default();
                        if !entry.iter().any(|(x, _)| *x == id) {
                            entry.push((id, 0.0));
                        }
                        id
                    }
                });
            }
            match syms.as_slice() {
                [b] => c.unary.push((a, *b, lp)),
                _ => {
                    // A → X1 X2 … Xn as A → X1 H1, H1 → X2 H2, …, H(n−2) → X(n−1) Xn.
                    let mut parent = a;
                    let mut p = lp;
                    for x in syms.iter().take(syms.len() - 2) {
                        chains += 1;
                        let h = intern(&mut c, format!("\u{0}chain{chains}"), Hidden::Chain);
                        c.binary_by_left[*x].push((parent, h, p));
                        parent = h;
                        p = 0.0;
                    }
                    let (x, y) = (syms[syms.len() - 2], syms[syms.len() - 1]);
                    c.binary_by_left[x].push((parent, y, p));
                }
            }
        }
        c
    }

    /// The most probable parse of `tokens` from the start symbol, if any.
    pub fn parse(&self, tokens: &[&str]) -> Option<ViterbiParse> {
        let n = tokens.len();
        if n == 0 {
            return None;
        }
        let s = self.names.len();
        let idx = |i: usize, j: usize| i * (n + 1) + j;
        let mut score = vec![f64::NEG_INFINITY; (n + 1) * (n + 1) * s];
        let mut back: Vec<Back> = vec![Back::None; (n + 1) * (n + 1) * s];
        for len in 1..=n {
            for i in 0..=n - len {
                let j = i + len;
                let cell = idx(i, j) * s;
                if len == 1 {
                    for &(a, lp) in tokens
                        .get(i)
                        .and_then(|t| self.lexical.get(*t))
                        .into_iter()
                        .flatten()
                    {
                        if lp > score[cell + a] {
                            score[cell + a] = lp;
                            back[cell + a] = Back::Lexical;
                        }
                    }
                }
                for k in i + 1..j {
                    let (left, right) = (idx(i, k) * s, idx(k, j) * s);
                    for b in 0..s {
                        let sb = score[left + b];
                        if sb == f64::NEG_INFINITY {
                            continue;
                        }
                        for &(a, c, lp) in &self.binary_by_left[b] {
                            let v = sb + score[right + c] + lp;
                            if v > score[cell + a] {
                                score[cell + a] = v;
                                back[cell + a] = Back::Binary {
                                    split: k,
                                    left: b,
                                    right: c,
                                };
                            }
                        }
                    }
                }
                // Unary closure: relax until nothing improves (probabilities ≤ 1,
                // so every improvement is strict and this ends).
                loop {
                    let mut changed = false;
                    for &(a, b, lp) in &self.unary {
                        let v = score[cell + b] + lp;
                        if v > score[cell + a] {
                            score[cell + a] = v;
                            back[cell + a] = Back::Unary(b);
                            changed = true;
                        }
                    }
                    if !changed {
                        break;
                    }
                }
            }
        }
        let best = score[idx(0, n) * s + self.start];
        if best == f64::NEG_INFINITY {
            return None;
        }
        let mut children = self.build(&back, tokens, 0, n, self.start, &idx);
        let tree = children.pop().expect("the start symbol is not hidden");
        Some(ViterbiParse {
            log_prob: best,
            tree,
        })
    }

    /// The trees for symbol `a` over `i..j` (more than one when `a` is hidden).
    fn build(
        &self,
        back: &[Back],
        tokens: &[&str],
        i: usize,
        j: usize,
        a: usize,
        idx: &dyn Fn(usize, usize) -> usize,
    ) -> Vec<Tree> {
        let children = match back[idx(i, j) * self.names.len() + a] {
            Back::None => unreachable!("a finite score has a back-pointer"),
            Back::Lexical => vec![Tree::Leaf(tokens[i].to_string())],
            Back::Unary(b) => self.build(back, tokens, i, j, b, idx),
            Back::Binary { split, left, right } => {
                let mut c = self.build(back, tokens, i, split, left, idx);
                c.extend(self.build(back, tokens, split, j, right, idx));
                c
            }
        };
        match self.hidden[a] {
            Hidden::No => vec![Tree::Node {
                label: self.names[a].clone(),
                children,
            }],
            Hidden::Chain | Hidden::Terminal => children,
        }
    }
}

#[derive(Debug, Clone, Copy)]
enum Back {
    None,
    Lexical,
    Unary(usize),
    Binary {
        split: usize,
        left: usize,
        right: usize,
    },
}

/// Parses `tokens` with `g` (compiling it first).
pub fn viterbi(g: &Pcfg, tokens: &[&str]) -> Option<ViterbiParse> {
    CompiledPcfg::new(g).parse(tokens)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOY: &str = "S -> NP VP [1.0]
NP -> 'John' [0.3] | 'Mary' [0.3] | Det N [0.4]
Det -> 'the' [1.0]
N -> 'dog' [0.5] | 'telescope' [0.5]
VP -> V NP [0.6] | V NP PP [0.3] | 'ran' [0.1]
PP -> P NP [1.0]
P -> 'with' [1.0]
V -> 'saw' [1.0]
";

    #[test]
    fn finds_the_most_probable_tree() {
        let g = Pcfg::parse(TOY).unwrap();
        let p = viterbi(&g, &["John", "saw", "the", "dog"]).unwrap();
        assert_eq!(
            p.tree.to_string(),
            "(S (NP John) (VP (V saw) (NP (Det the) (N dog))))"
        );
        let expected = (0.3f64 * 0.6 * 0.4 * 0.5).ln();
        assert!((p.log_prob - expected).abs() < 1e-12);
        // A three-symbol rule, binarised inside and whole in the tree.
        let p = viterbi(&g, &["Mary", "saw", "John", "with", "the", "telescope"]).unwrap();
        assert_eq!(
            p.tree.to_string(),
            "(S (NP Mary) (VP (V saw) (NP John) (PP (P with) (NP (Det the) (N telescope)))))"
        );
        assert!((p.log_prob - (0.3f64 * 0.3 * 0.3 * 0.4 * 0.5).ln()).abs() < 1e-12);
        assert!(viterbi(&g, &["saw", "John"]).is_none());
        assert!(viterbi(&g, &[]).is_none());
    }

    #[test]
    fn unary_chains_and_terminals_inside_rules() {
        let g = Pcfg::parse(
            "S -> A [0.5] | 'x' B 'y' [0.5]\nA -> B [1.0]\nB -> 'b' [0.8] | 'c' [0.2]\n",
        )
        .unwrap();
        let p = viterbi(&g, &["b"]).unwrap();
        assert_eq!(p.tree.to_string(), "(S (A (B b)))");
        assert!((p.log_prob - (0.5f64 * 0.8).ln()).abs() < 1e-12);
        let p = viterbi(&g, &["x", "c", "y"]).unwrap();
        assert_eq!(p.tree.to_string(), "(S x (B c) y)");
        assert!((p.log_prob - (0.5f64 * 0.2).ln()).abs() < 1e-12);
    }
}
