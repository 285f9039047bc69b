//! Grammars as text: probabilistic context-free grammars in NLTK's format
//! ([`pcfg`]) and the stochastic action grammars teachers write over detector
//! events ([`scfg`]).

pub mod pcfg;
pub mod scfg;

pub use pcfg::{GrammarError, Pcfg, Rule, Symbol};
pub use scfg::{
    Diagnostic, Scfg, ScfgOptions, ScfgReport, ScfgRule, ScfgSymbol, Severity, check_scfg,
    parse_scfg,
};
