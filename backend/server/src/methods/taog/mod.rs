//! Temporal And-Or graphs from tactile-glove data (the glove paper): glove
//! recordings, the glove view, label tiers and T-AOG models as graphs, jAOG
//! import ([`studio`]), the `segment-glove` and `learn-taog` jobs, and the
//! glove and `taog/import` routes.
//!
//! Its job kinds:
//! - `segment-glove` (a project): the glove demonstrations segmented and
//!   labelled without supervision (ACA, then k-means over the segments'
//!   DTAK), written as the `events` tier.
//! - `learn-taog` (a project): a T-AOG induced from the `events` tier,
//!   stored as a `taog` model, and the labels annealed under it as the
//!   `events_taog` tier.

pub(crate) mod jobs;
pub mod model;
pub(crate) mod routes;
pub mod studio;

use crate::jobs::kinds::{JobKind, RunsOn, schema};

/// Its kinds of job, in the order the API document lists them.
pub(crate) const JOB_KINDS: &[JobKind] = &[
    JobKind {
        name: "segment-glove",
        about: "segment and label the glove demonstrations without supervision (the events tier)",
        runs_on: RunsOn::Project,
        check: jobs::check_segment,
        run: |ctx| Box::pin(jobs::segment_glove(ctx)),
        config: schema::<jobs::SegmentConfig>,
        result: schema::<jobs::SegmentResult>,
    },
    JobKind {
        name: "learn-taog",
        about: "induce a T-AOG from the events tier and refine the labels with it (the events_taog tier)",
        runs_on: RunsOn::Project,
        check: jobs::check_learn,
        run: |ctx| Box::pin(jobs::learn_taog(ctx)),
        config: schema::<jobs::LearnConfig>,
        result: schema::<jobs::LearnTaogResult>,
    },
];

use crate::auth::policy::{Rule, Scope::*, rule};
use taskstudio_storage::{Owned::*, Role::*};

/// The role each of its routes needs (see `auth::policy`).
pub(crate) const RULES: &[Rule] = &[
    rule("POST", "/projects/{id}/taog/import", Teacher, Path(Project)),
    rule(
        "GET",
        "/demonstrations/{id}/glove",
        Viewer,
        Path(Demonstration),
    ),
];
