//! The robot page's routes: what the project's robot knows (its newest
//! `rnn` model, the vocabulary, where meshcat clients connect), drawing the
//! robot in the project's scene, and running a typed instruction through
//! the model closed-loop (§2.2), the arms moving in the scene as the
//! prediction unrolls.

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::ApiJson;
use crate::meshcat::protocol::Command;
use crate::methods::rnn::robot;
use crate::methods::rnn::studio::{RNN_KIND, RnnBody, newest_rnn};
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use std::time::Duration;
use taskstudio_datasets::logic_words::flag::{self, Flags};
use taskstudio_datasets::logic_words::instruct::{colour_of, instruction_rows, parse_words};
use taskstudio_learn::rnn::closed_loop;
use taskstudio_storage::{Model, ModelSummary};
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(get_robot))
        .routes(routes!(pose_robot))
        .routes(routes!(run_robot))
}

/// One time step of the run, in milliseconds, as the scene plays it.
pub const STEP_MS: u64 = 100;

/// The most words an instruction may have (the task's longest has 5).
const MAX_WORDS: usize = 12;

/// What the robot page shows before a run.
#[derive(Debug, Serialize, ToSchema)]
pub struct RobotView {
    /// The newest `rnn` model of the project, if it has one.
    model: Option<ModelSummary>,
    /// The words the flag task's network knows.
    vocabulary: Vec<String>,
    /// The flag arrangements, `left-right`.
    arrangements: Vec<String>,
    /// The ZeroMQ endpoint meshcat clients may connect to, when the server has one.
    meshcat_zmq: Option<String>,
    /// Whether meshcat clients draw into this project's scene now.
    clients_draw_here: bool,
}

fn arrangement_name(f: Flags) -> String {
    format!("{}-{}", f.left.word(), f.right.word())
}

/// The project's robot: its model, vocabulary and meshcat endpoint.
#[utoipa::path(get, path = "/projects/{id}/robot", tag = "rnn", params(("id" = String, Path)),
    responses((status = 200, body = RobotView), (status = 404, body = Problem)))]
async fn get_robot(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Json<RobotView>> {
    app.store.project(&id).await?;
    let model = match newest_rnn(&app.store, &id).await {
        Ok(m) => Some(m.summary),
        Err(e) if e.status() == StatusCode::NOT_FOUND => None,
        Err(e) => return Err(e),
    };
    Ok(Json(RobotView {
        model,
        vocabulary: flag::WORDS.iter().map(|w| w.to_string()).collect(),
        arrangements: Flags::all().into_iter().map(arrangement_name).collect(),
        meshcat_zmq: app.config.meshcat_zmq.clone(),
        clients_draw_here: app.meshcat.client_project().as_deref() == Some(id.as_str()),
    }))
}

/// Both arms' joint values (shoulder pitch: UP 0.8, DOWN −0.8, §3.2).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ArmJoints {
    #[schema(minimum = -1, maximum = 1)]
    left: f64,
    #[schema(minimum = -1, maximum = 1)]
    right: f64,
}

impl ArmJoints {
    /// Both values, each checked to lie in −1 … 1 (`field` names them in an error).
    fn checked(self, field: &str) -> ApiResult<[f64; 2]> {
        for (name, v) in [("left", self.left), ("right", self.right)] {
            if !(-1.0..=1.0).contains(&v) {
                return Err(ApiError::bad_request(format!(
                    "{field}.{name} is {v}; it lies in -1 … 1"
                ))
                .with_field(format!("{field}.{name}")));
            }
        }
        Ok([self.left, self.right])
    }
}

/// Where the robot stands.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotPose {
    /// The flags, `left-right` (default `red-blue`).
    #[schema(pattern = "^(red-green|red-blue|green-red|green-blue|blue-red|blue-green)$")]
    flags: Option<String>,
    /// The arms (default both DOWN).
    joints: Option<ArmJoints>,
}

fn parse_flags(name: Option<&str>) -> ApiResult<Flags> {
    let name = name.unwrap_or("red-blue");
    let bad = || {
        ApiError::bad_request(format!(
            "flags {name:?} is not an arrangement; use left-right of two colours, e.g. red-blue"
        ))
        .with_field("flags")
    };
    let (l, r) = name.split_once('-').ok_or_else(bad)?;
    match (colour_of(l), colour_of(r)) {
        (Some(left), Some(right)) if left != right => Ok(Flags { left, right }),
        _ => Err(bad()),
    }
}

const DOWN: [f64; 2] = [-0.8, -0.8];

/// Draw the robot in the project's scene, holding the flags, arms where
/// `joints` says; every viewer of the scene sees it.
#[utoipa::path(post, path = "/projects/{id}/robot/pose", tag = "rnn", params(("id" = String, Path)),
    request_body = RobotPose,
    responses((status = 204, description = "Drawn"), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn pose_robot(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiJson(pose): ApiJson<RobotPose>,
) -> ApiResult<StatusCode> {
    app.store.project(&id).await?;
    let flags = parse_flags(pose.flags.as_deref())?;
    let joints = pose.joints.map(|j| j.checked("joints")).transpose()?;
    let scene = app.meshcat.scene(&id);
    scene.stop_animation();
    robot::draw(&scene, flags, joints.unwrap_or(DOWN));
    // Drawing the robot is a teacher's act (Teacher role): meshcat clients draw here now.
    app.meshcat.viewed(&id);
    Ok(StatusCode::NO_CONTENT)
}

/// An instruction to run.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotRun {
    /// Words of the flag task, e.g. `red and blue up true` (§3.1: objective, verb, truth value).
    #[schema(min_length = 1, max_length = 300)]
    instruction: String,
    /// The flags, `left-right` (default `red-blue`).
    #[schema(pattern = "^(red-green|red-blue|green-red|green-blue|blue-red|blue-green)$")]
    flags: Option<String>,
    /// Where the arms start (default both DOWN).
    start: Option<ArmJoints>,
    /// The model to run (default the project's newest `rnn` model).
    #[schema(max_length = 100)]
    model_id: Option<String>,
    /// Steps after the last word (default 12; the paper scores the sixth).
    #[schema(minimum = 6, maximum = 60)]
    steps_after: Option<usize>,
}

/// What the arms did.
#[derive(Debug, Serialize, ToSchema)]
pub struct RobotRunView {
    /// The model that ran.
    model_id: String,
    /// The words as the network heard them, one a step after a short wait.
    words: Vec<String>,
    flags: String,
    /// Milliseconds per step, as the scene plays them.
    step_ms: u64,
    /// The step of the last word: the arms should reach the answer six steps later (§3.3).
    last_word_step: usize,
    /// The joints at every step: the start, then the network's predictions.
    joints: Vec<[f64; 2]>,
}

/// The model a run uses: the one named (an `rnn` model of this project) or the newest.
async fn model_for(app: &AppState, project: &str, id: Option<&str>) -> ApiResult<Model> {
    let Some(id) = id else {
        return newest_rnn(&app.store, project).await;
    };
    let model = app.store.model(id).await?;
    if model.summary.project_id != project {
        return Err(ApiError::not_found(format!(
            "project {project} has no model {id}"
        )));
    }
    if model.summary.kind != RNN_KIND {
        return Err(ApiError::bad_request(format!(
            "model {id} is a {} model; the robot runs {RNN_KIND} models",
            model.summary.kind
        ))
        .with_field("model_id"));
    }
    Ok(model)
}

/// Run an instruction: the network hears its words one a step and drives
/// the arms closed-loop; the project's scene plays the motion at `step_ms`
/// a step. A word outside the vocabulary is 400, naming it and listing the
/// words known.
#[utoipa::path(post, path = "/projects/{id}/robot/run", tag = "rnn", params(("id" = String, Path)),
    request_body = RobotRun,
    responses((status = 200, body = RobotRunView), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn run_robot(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiJson(run): ApiJson<RobotRun>,
) -> ApiResult<Json<RobotRunView>> {
    app.store.project(&id).await?;
    // The longest instruction of the task has 5 words; a few more are heard, not thousands.
    if run.instruction.chars().count() > 300 {
        return Err(
            ApiError::bad_request("the instruction is longer than 300 characters")
                .with_field("instruction"),
        );
    }
    let words = parse_words(&run.instruction)
        .map_err(|e| ApiError::bad_request(e.to_string()).with_field("instruction"))?;
    if words.is_empty() || words.len() > MAX_WORDS {
        return Err(ApiError::bad_request(format!(
            "the instruction has {} words; it takes 1 to {MAX_WORDS}",
            words.len()
        ))
        .with_field("instruction"));
    }
    let flags = parse_flags(run.flags.as_deref())?;
    let start = run
        .start
        .map(|j| j.checked("start"))
        .transpose()?
        .unwrap_or(DOWN);
    let after = run.steps_after.unwrap_or(12);
    if !(6..=60).contains(&after) {
        return Err(ApiError::bad_request("steps_after lies in 6 … 60").with_field("steps_after"));
    }
    let model = model_for(&app, &id, run.model_id.as_deref()).await?;
    let (_, lstm) = RnnBody::of(&model)?;
    if lstm.input_size != flag::STEP_SIZE || lstm.output_size != 2 {
        return Err(ApiError::bad_request(format!(
            "model {} takes {} inputs and gives {} outputs; the flag task needs {} and 2",
            model.summary.id,
            lstm.input_size,
            lstm.output_size,
            flag::STEP_SIZE
        ))
        .with_field("model_id"));
    }
    let (rows, last_word_step) = instruction_rows(flags, &words, start, after);
    let inputs: Vec<f32> = rows.iter().flatten().map(|&v| v as f32).collect();
    let (predicted, _) =
        crate::http::blocking::off_runtime(move || Ok(closed_loop(&lstm, &inputs, &[0, 1])))
            .await?;
    let mut joints = vec![start];
    joints.extend(
        predicted
            .chunks(2)
            .map(|p| [f64::from(p[0]), f64::from(p[1])]),
    );
    joints.truncate(rows.len());
    // The scene plays it: the robot drawn with these flags, then a pose a step.
    let scene = app.meshcat.scene(&id);
    robot::draw(&scene, flags, start);
    let frames: Vec<Vec<Command>> = joints.iter().map(|j| robot::pose_commands(*j)).collect();
    scene.animate(frames, Duration::from_millis(STEP_MS));
    Ok(Json(RobotRunView {
        model_id: model.summary.id,
        words: words.iter().map(|w| w.to_string()).collect(),
        flags: arrangement_name(flags),
        step_ms: STEP_MS,
        last_word_step,
        joints,
    }))
}
