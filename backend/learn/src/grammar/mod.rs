//! Grammars as text: probabilistic context-free grammars in NLTK's format.

pub mod pcfg;

pub use pcfg::{GrammarError, Pcfg, Rule, Symbol};
