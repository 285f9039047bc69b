//! Learned symbols and language grounding (Gopalan et al. 2020, issue 19,
//! in progress). The learner is `taskstudio_learn::symbols`.
//!
//! - [`cli`]: `taskstudio cluster dbscan` and `taskstudio classify
//!   one-class-svm`, the clustering and the symbol classifiers on CSV points
//!   (the interfaces scripts compare with scikit-learn's).
//!
//! Still to come: the corridor world, skills from change points, the
//! translation model, planning, and the studio's navigation pages.

pub mod cli;
