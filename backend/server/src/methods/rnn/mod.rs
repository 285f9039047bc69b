//! Logic words to robot motion (the logic-words paper, Yamada et al. 2017):
//! an LSTM that turns instructions like "red and blue up true" into arm
//! motion for the flag and bell tasks. The learner is `taskstudio_learn::rnn`,
//! the tasks `taskstudio_datasets::logic_words`.
//!
//! - [`jobs`]: `train-rnn` (a project), training with progress, cancel and
//!   checkpoints that survive a restart, then scoring as §3.3 does;
//! - [`studio`]: the `rnn` model body; [`model`]: its export (`json`);
//! - [`routes`]: the robot page's routes (`/projects/{id}/robot`, `…/pose`,
//!   `…/run`); [`robot`] and [`bell_robot`]: the flag and bell robots drawn
//!   in the project's meshcat scene;
//! - [`replay`]: `GET /demonstrations/{id}/scene`, a demonstration's joints
//!   (or a recorded meshcat stream) replayed in meshcat's viewer;
//! - [`cli`]: `taskstudio rnn situations`, `rnn forward`, `rnn export`.
//!
//! Both tasks train in the studio and run on the robot page; a model holds
//! its task in its body (`task`) and its job's settings.

pub mod bell_robot;
pub mod cli;
pub(crate) mod jobs;
pub mod model;
pub(crate) mod replay;
pub mod robot;
pub(crate) mod routes;
pub mod studio;

use crate::jobs::kinds::{JobKind, RunsOn, schema};

/// Its kinds of job.
pub(crate) const JOB_KINDS: &[JobKind] = &[JobKind {
    name: "train-rnn",
    about: "train the logic-words LSTM on fresh flag- or bell-task sequences and score it closed-loop",
    runs_on: RunsOn::Project,
    check: jobs::check_train,
    run: |ctx| Box::pin(jobs::train_rnn(ctx)),
    config: schema::<jobs::TrainConfig>,
    result: schema::<jobs::TrainResult>,
}];

use crate::auth::policy::{Rule, Scope::*, rule};
use taskstudio_storage::{Owned::*, Role::*};

/// The role each of its routes needs (see `auth::policy`).
pub(crate) const RULES: &[Rule] = &[
    rule("GET", "/projects/{id}/robot", Viewer, Path(Project)),
    rule("POST", "/projects/{id}/robot/pose", Teacher, Path(Project)),
    rule("POST", "/projects/{id}/robot/run", Teacher, Path(Project)),
    rule("GET", "/projects/{id}/scene", Viewer, Path(Project)),
    rule(
        "POST",
        "/projects/{id}/scene/recording",
        Teacher,
        Path(Project),
    ),
    rule(
        "GET",
        "/projects/{id}/scene/recording",
        Viewer,
        Path(Project),
    ),
    rule(
        "DELETE",
        "/projects/{id}/scene/recording",
        Teacher,
        Path(Project),
    ),
    rule(
        "GET",
        "/demonstrations/{id}/scene",
        Viewer,
        Path(Demonstration),
    ),
];
