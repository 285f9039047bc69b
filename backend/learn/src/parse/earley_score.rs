//! How well a grammar explains a corpus: the corpus log-likelihood (the sum
//! of each sequence's inside log probability under the Earley–Stolcke
//! parser, natural logs), how many sequences parse, and the grammar's size
//! as And-Or graph nodes and right-hand-side symbols.

use super::earley::parse_tokens;
use super::earley_grammar::EarleyGrammar;
use crate::grammar::Scfg;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CorpusScore {
    /// Σ ln P(sequence) over the sequences that parse.
    pub loglik: f64,
    pub parsed: usize,
    pub total: usize,
    /// Nonterminals with one alternative of two or more symbols, plus
    /// alternatives of two or more symbols under an Or-node (implicit And-nodes).
    pub and_nodes: usize,
    /// The other nonterminals.
    pub or_nodes: usize,
    /// Symbols on all right-hand sides.
    pub rhs_symbols: usize,
}

/// (And-nodes, Or-nodes, right-hand-side symbols) of a grammar read as an And-Or graph.
pub fn graph_size(g: &Scfg) -> (usize, usize, usize) {
    let mut alternatives: HashMap<&str, Vec<usize>> = HashMap::new();
    for r in &g.rules {
        alternatives.entry(&r.lhs).or_default().push(r.rhs.len());
    }
    let (mut and, mut or) = (0, 0);
    for lengths in alternatives.values() {
        match lengths.as_slice() {
            [len] if *len >= 2 => and += 1,
            _ => {
                or += 1;
                and += lengths.iter().filter(|&&l| l >= 2).count();
            }
        }
    }
    let rhs = g.rules.iter().map(|r| r.rhs.len()).sum();
    (and, or, rhs)
}

/// Scores `g` on `corpus` (sequences of terminal names).
pub fn score_corpus(g: &Scfg, corpus: &[Vec<String>]) -> Result<CorpusScore, String> {
    let compiled = EarleyGrammar::new(g, false)?;
    let mut loglik = 0.0;
    let mut parsed = 0;
    for sequence in corpus {
        let tokens: Vec<&str> = sequence.iter().map(String::as_str).collect();
        if let Some(l) = parse_tokens(&compiled, &tokens).inside_logprob {
            loglik += l;
            parsed += 1;
        }
    }
    let (and_nodes, or_nodes, rhs_symbols) = graph_size(g);
    Ok(CorpusScore {
        loglik,
        parsed,
        total: corpus.len(),
        and_nodes,
        or_nodes,
        rhs_symbols,
    })
}
