//! Learned symbols and language grounding (Gopalan et al., RSS 2020): skills
//! found by change-point detection in the demonstrations' actions, the
//! symbols that mark where skills end, and their classifiers.
//!
//! - [`hdp_hmm`]: skills: a sticky HDP-HMM with autoregressive Gaussian
//!   emissions, blocked Gibbs sampling, Viterbi labels (§III-A3);
//!   [`segments`]: labels to segments (the 0.5 s rule) and change-point F1;
//! - [`dbscan`]: DBSCAN with scikit-learn's semantics, clustering each
//!   skill's termination scans (§III-A4);
//! - [`one_class_svm`]: one-class SVMs solved as libsvm does, with the
//!   paper's sigmoid kernel or the Gaussian, γ from the data (§III-A5);
//! - [`merge`]: the 85 % rule that merges a skill's overlapping symbols;
//! - [`pipeline`]: demonstrations to skills, symbols and symbol sequences;
//! - [`linalg`]: the small dense matrices the emissions need.
//!
//! The design note `../shared/design/symbols.md` reads the paper against the
//! authors' code. Where they differ, each module says which it follows and
//! why: the paper's sticky, sampled HDP-HMM and 0.5 s rule; the code's
//! SVM settings (sigmoid, ν = 0.1, γ = 1/(d·Var)) and scan window; ours
//! where neither says (DBSCAN's noise makes no symbol; a segment's symbol is
//! its scans' majority).

pub mod dbscan;
pub mod hdp_hmm;
pub mod linalg;
pub mod merge;
pub mod one_class_svm;
pub mod pipeline;
pub mod segments;

pub use dbscan::{DbscanError, dbscan};
pub use merge::{MERGE_ACCEPTANCE, MergedSymbol, merge_symbols};
pub use one_class_svm::{
    Gamma, Kernel, KernelKind, OneClassSvm, SvmError, SvmSettings, scale_gamma,
};
