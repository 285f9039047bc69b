//! Inference with learned and written grammars.
//!
//! - [`lattice`]: the AoG chart parser of §5.3 over a lattice of top-k symbolic
//!   state hypotheses per observation, with a partial cover when the whole
//!   input has no parse.
//! - [`viterbi`]: the most probable tree of a token string under a PCFG in
//!   NLTK's text format ([`crate::grammar::pcfg`]).
//! - [`earley`]: Stolcke's probabilistic Earley parser for stochastic action
//!   grammars ([`crate::grammar::scfg`]) over token strings or per-step
//!   detector probabilities: prefix, inside and Viterbi probabilities, per
//!   top-level action, incrementally; [`earley_grammar`] compiles a grammar
//!   for it; [`earley_em`] estimates rule probabilities by inside–outside;
//!   [`earley_score`] scores a grammar on a corpus.

pub mod earley;
pub mod earley_em;
pub mod earley_grammar;
pub mod earley_score;
pub mod lattice;
pub mod viterbi;

#[cfg(test)]
mod earley_tests;

pub use earley::{
    ActionScore, EarleyParse, EarleyParser, RecognitionConfig, ScfgTree, Step, StepPrefix,
    parse_steps, parse_tokens, parse_weights,
};
pub use earley_em::{EmConfig, EmResult, Observations, estimate, expected_counts};
pub use earley_grammar::EarleyGrammar;
pub use earley_score::{CorpusScore, graph_size, score_corpus};
pub use lattice::{Lattice, ParseConfig, ParseResult, ParseTree, parse, parse_biased};
