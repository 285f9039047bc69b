//! taskstudio's learning algorithms, as pure functions over plain Rust types.
//!
//! This crate does no I/O, no async, no HTTP and no SQL: everything an algorithm
//! needs comes in as arguments (config structs with documented defaults, seeded
//! RNGs) and everything it produces goes out as return values. The server,
//! storage and dataset crates depend on it; it depends on nothing of ours.
//!
//! It holds the language-side types that the stored domain model shares with
//! the learners: [`VerbFrame`], the parsed form of an utterance (`FOLD [PART:
//! left sleeve] [POSITION: middle]`, the semantic-role frames of the AoG paper,
//! §3), and [`Samples`], the timed numeric sequences every learner reads; and the
//! learners, one module per method as ARCHITECTURE.md lays out.
//!
//! - [`frames`]: Phoenix-style semantic frame grammars that parse teachers'
//!   utterances into [`VerbFrame`]s, with the cloth task's default grammar.
//! - [`aog`]: And-Or graph learning (Liu et al. 2016), its evaluation, and
//!   graph comparison.
//! - [`grammar`]: PCFGs in NLTK's text format and stochastic action grammars
//!   (the SCFG paper's Table I form) with their checks.
//! - [`parse`]: the AoG chart parser, PCFG Viterbi, and Stolcke's Earley parser
//!   over tokens or per-step detector probabilities, with EM on its chart.
//! - [`rnn`]: the logic-words paper's recurrent policy: an LSTM layer
//!   (peephole or plain cells) with a tanh output, full BPTT and Adam.
//! - [`symbols`]: the learned-symbols paper's skills and symbols: a sticky
//!   HDP-HMM with AR emissions, DBSCAN, one-class SVMs, the 85 % merge and
//!   the pipeline that runs them; [`seq2seq`]: its translation from
//!   instructions to symbol sequences (GRU encoder-decoder with Bahdanau
//!   attention).
//! - [`taog`]: the tactile-glove paper's temporal And-Or graphs: Ward, DTAK,
//!   ACA, event labels across demonstrations, T-AOG induction (Tu et al.),
//!   annealed inference, jAOG's formats, and the pipeline that runs them.
//! - [`dialogue`]: dialogue-style correction of a parse: the act grammar,
//!   corrections as parser constraints, narration, and a simulated teacher.
//! - [`interrupt`]: how a caller stops a learner's loops early (cancel,
//!   time or memory budgets); every long-running config carries one.
//! - [`hmm`]: discrete hidden Markov models, the scaled forward algorithm and
//!   Baum–Welch (the SCFG paper's approach/leave detectors, §III-C).

pub mod aog;
pub mod dialogue;
pub mod frames;
pub mod grammar;
pub mod hmm;
pub mod interrupt;
pub mod parse;
pub mod rnn;
pub mod samples;
pub mod seq2seq;
pub mod symbols;
pub mod taog;
pub mod verb_frame;

pub use interrupt::Interrupt;
pub use samples::Samples;
pub use verb_frame::{FrameArg, VerbFrame, VerbFrameError};
