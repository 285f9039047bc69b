//! And-Or graphs (the cloth-folding paper): demonstrations turned into the
//! learner's input and models stored ([`learning`]), the `learn-aog`,
//! `cross-validate` and `parse` jobs, correction dialogues over parses
//! ([`dialogue`]), the `/parses` and `/dialogues` routes, and the
//! `learn aog`, `model export` and `parse` commands ([`cli`]).

pub mod cli;
pub mod dialogue;
pub(crate) mod learn_jobs;
pub mod learning;
pub(crate) mod parse_job;
pub(crate) mod routes;
