//! The learning methods, one folder each: what a method adds to the studio
//! (its routes, job kinds, model kind, CLI commands and studio glue) lives
//! in its folder, on top of the shared layers (`http`, `jobs`, `io`, `cli`,
//! `routes`). See `docs/architecture.md`.
//!
//! - [`aog`]: And-Or graphs of the cloth-folding paper, learned from
//!   demonstrations, parsing, and the correction dialogue;
//! - [`scfg`]: stochastic context-free action grammars of the box study,
//!   recognition from detector weights and EM re-estimation;
//! - [`taog`]: temporal And-Or graphs from tactile-glove data (segmenting,
//!   induction, annealing), and jAOG grammars.

pub mod aog;
pub mod scfg;
pub mod taog;
