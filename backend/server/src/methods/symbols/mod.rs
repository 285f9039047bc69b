//! Learned symbols and language grounding (Gopalan et al. 2020, issue 19,
//! in progress). The learners are `taskstudio_learn::symbols` and
//! `taskstudio_learn::seq2seq`, the corridor world and its planner
//! `taskstudio_datasets::corridor`, the measurements `taskstudio bench symbols`.
//!
//! - [`cli`]: `taskstudio cluster dbscan` and `taskstudio classify
//!   one-class-svm`, the clustering and the symbol classifiers on CSV points
//!   (the interfaces scripts compare with scikit-learn's).
//!
//! Still to come here: the studio's navigation project, its jobs, routes and pages.

pub mod cli;
