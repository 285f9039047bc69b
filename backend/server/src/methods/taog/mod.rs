//! Temporal And-Or graphs from tactile-glove data (the glove paper): glove
//! recordings, the glove view, label tiers and T-AOG models as graphs, jAOG
//! import ([`studio`]), the `segment-glove` and `learn-taog` jobs, and the
//! glove and `taog/import` routes.

pub(crate) mod jobs;
pub(crate) mod routes;
pub mod studio;
