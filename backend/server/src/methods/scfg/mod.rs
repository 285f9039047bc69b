//! Stochastic action grammars (the box-study paper): grammar text and
//! detector weights ([`grammar`]), the models, recognitions, confusion and
//! associations the studio keeps ([`studio`]), the `recognise-actions` and
//! `estimate-scfg` jobs, and the `/scfg`, grammar and recognition routes.
//!
//! Its job kinds:
//! - `recognise-actions` (a project or a demonstration): each
//!   demonstration's `detectors` stream parsed with a stochastic action
//!   grammar (config `model_id`); the recognitions are stored as parses.
//! - `estimate-scfg` (a project): a grammar's rule probabilities
//!   re-estimated by EM from the detectors, stored as its next version.

pub mod grammar;
pub(crate) mod jobs;
pub mod model;
pub(crate) mod routes;
pub mod studio;

use crate::jobs::kinds::{JobKind, RunsOn, schema};

/// Its kinds of job, in the order the API document lists them.
pub(crate) const JOB_KINDS: &[JobKind] = &[
    JobKind {
        name: "recognise-actions",
        about: "recognise the action of each demonstration's detectors with a grammar (config: model_id)",
        runs_on: RunsOn::ProjectOrDemonstration,
        check: jobs::check_recognise,
        run: |ctx| Box::pin(jobs::recognise_actions(ctx)),
        config: schema::<jobs::RecogniseConfig>,
        result: schema::<jobs::RecogniseActionsResult>,
    },
    JobKind {
        name: "estimate-scfg",
        about: "re-estimate a grammar's rule probabilities by EM from the detectors (config: model_id)",
        runs_on: RunsOn::Project,
        check: jobs::check_estimate,
        run: |ctx| Box::pin(jobs::estimate_scfg(ctx)),
        config: schema::<jobs::EstimateConfig>,
        result: schema::<jobs::EstimateResult>,
    },
];

use crate::auth::policy::{Rule, Scope::*, rule};
use taskstudio_storage::{Owned::*, Role::*};

/// The role each of its routes needs (see `auth::policy`).
pub(crate) const RULES: &[Rule] = &[
    rule("GET", "/projects/{id}/associations", Viewer, Path(Project)),
    rule("GET", "/projects/{id}/confusion", Viewer, Path(Project)),
    rule("POST", "/projects/{id}/grammars", Teacher, Path(Project)),
    rule(
        "GET",
        "/demonstrations/{id}/recognition",
        Viewer,
        Path(Demonstration),
    ),
    rule("POST", "/scfg/check", Viewer, SignedIn),
];
