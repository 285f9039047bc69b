//! And-Or graphs (the cloth-folding paper): demonstrations turned into the
//! learner's input and models stored ([`learning`]), the `learn-aog`,
//! `cross-validate` and `parse` jobs, correction dialogues over parses
//! ([`dialogue`]), the `/dialogues` routes, and the
//! `learn aog`, `model export` and `parse` commands ([`cli`]).
//!
//! Its job kinds:
//! - `learn-aog` (a project): an And-Or graph from its demonstrations (config:
//!   λ, threshold, min support, beam, a similarity project, a selection),
//!   stored as the project's next model; the job's `model_id` names it.
//! - `parse` (a demonstration): parsed with an AoG model (config `model_id`,
//!   `k`); the parse is stored, and the job's result names it (`parse_id`).
//! - `cross-validate` (a project): fold by fold, learn from the rest and
//!   parse the fold; the result has primitive MED and complex P/R/F.

pub mod cli;
pub mod dialogue;
pub(crate) mod diff_route;
pub(crate) mod learn_jobs;
pub mod learning;
pub mod model;
pub mod parse_body;
pub(crate) mod parse_job;
pub(crate) mod routes;

use crate::jobs::kinds::{JobKind, RunsOn, schema};

/// Its kinds of job, in the order the API document lists them.
pub(crate) const JOB_KINDS: &[JobKind] = &[
    JobKind {
        name: "learn-aog",
        about: "learn an And-Or graph from the project's demonstrations and store it as a model",
        runs_on: RunsOn::Project,
        check: learn_jobs::check,
        run: |ctx| Box::pin(learn_jobs::learn(ctx)),
        config: schema::<learn_jobs::LearnConfig>,
        result: schema::<learn_jobs::LearnAogResult>,
    },
    JobKind {
        name: "parse",
        about: "parse the demonstration with an AoG model (config: model_id) and store the parse",
        runs_on: RunsOn::Demonstration,
        check: parse_job::check,
        run: |ctx| Box::pin(parse_job::run(ctx)),
        config: schema::<parse_job::ParseJobConfig>,
        result: schema::<parse_job::ParseJobResult>,
    },
    JobKind {
        name: "cross-validate",
        about: "learn and parse fold by fold; report primitive MED and complex-action F",
        runs_on: RunsOn::Project,
        check: learn_jobs::check,
        run: |ctx| Box::pin(learn_jobs::cross_validate(ctx)),
        config: schema::<learn_jobs::LearnConfig>,
        result: schema::<learn_jobs::CrossValidation>,
    },
];

use crate::auth::policy::{Rule, Scope::*, rule};
use taskstudio_storage::{Owned::*, Role::*};

/// The role each of its routes needs (see `auth::policy`).
pub(crate) const RULES: &[Rule] = &[
    rule(
        "GET",
        "/dialogues",
        Viewer,
        Query("demonstration_id", Demonstration),
    ),
    rule("POST", "/dialogues", Reviewer, Body),
    rule("GET", "/dialogues/{id}", Viewer, Path(Dialogue)),
    rule("POST", "/dialogues/{id}/turns", Reviewer, Path(Dialogue)),
    rule("GET", "/models/{id}/diff", Viewer, PathAndOther(Model)),
];
