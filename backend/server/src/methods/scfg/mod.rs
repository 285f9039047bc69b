//! Stochastic action grammars (the box-study paper): grammar text and
//! detector weights ([`grammar`]), the models, recognitions, confusion and
//! associations the studio keeps ([`studio`]), the `recognise-actions` and
//! `estimate-scfg` jobs, and the `/scfg`, grammar and recognition routes.

pub mod grammar;
pub(crate) mod jobs;
pub(crate) mod routes;
pub mod studio;
