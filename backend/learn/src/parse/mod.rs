//! Inference with learned grammars.
//!
//! - [`lattice`]: the AoG chart parser of §5.3 over a lattice of top-k symbolic
//!   state hypotheses per observation, with a partial cover when the whole
//!   input has no parse.

pub mod lattice;

pub use lattice::{Lattice, ParseConfig, ParseResult, ParseTree, parse};
