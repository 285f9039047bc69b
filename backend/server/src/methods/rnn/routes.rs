//! The robot page's routes: what the project's robot knows (its newest
//! `rnn` model of each task, the vocabularies, where meshcat clients
//! connect), drawing the flag or bell robot in the project's scene, and
//! running a typed instruction through the model closed-loop (§2.2), the
//! arms moving in the scene as the prediction unrolls.

use crate::http::error::{ApiError, ApiResult, Problem};
use crate::http::extract::ApiJson;
use crate::meshcat::protocol::Command;
use crate::methods::rnn::studio::{RNN_KIND, RnnBody, newest_rnn, newest_rnn_summary, task_of};
use crate::methods::rnn::{bell_robot, robot};
use crate::state::AppState;
use axum::Json;
use axum::extract::{Path, State};
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use std::time::Duration;
use taskstudio_datasets::logic_words::Task;
use taskstudio_datasets::logic_words::bell::{self, Bells};
use taskstudio_datasets::logic_words::flag::Flags;
use taskstudio_datasets::logic_words::instruct::{
    bell_instruction_rows, colour_of, instruction_rows, parse_words,
};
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
    /// The newest `rnn` model of the project (of either task), if it has one.
    model: Option<ModelSummary>,
    /// That model's task (`flag` without one).
    task: String,
    /// The words that task's network knows.
    vocabulary: Vec<String>,
    /// Its arrangements: the flags `left-right`, or the bells `left-centre-right`.
    arrangements: Vec<String>,
    /// Each task (`flag`, `bell`): its newest model, words and arrangements.
    tasks: Vec<RobotTask>,
    /// The ZeroMQ endpoint meshcat clients may connect to, when the server has one.
    meshcat_zmq: Option<String>,
    /// Whether meshcat clients draw into this project's scene now.
    clients_draw_here: bool,
}

/// One task on the robot page.
#[derive(Debug, Serialize, ToSchema)]
pub struct RobotTask {
    /// `flag` or `bell`.
    task: String,
    /// Its newest `rnn` model, if the project has one.
    model: Option<ModelSummary>,
    vocabulary: Vec<String>,
    arrangements: Vec<String>,
}

fn arrangements(task: Task) -> Vec<String> {
    match task {
        Task::Flag => Flags::all().into_iter().map(Flags::name).collect(),
        Task::Bell => Bells::all().into_iter().map(Bells::name).collect(),
    }
}

/// The newest model of `task`, or none (404 is only a missing model).
async fn newest_of(app: &AppState, project: &str, task: Task) -> ApiResult<Option<ModelSummary>> {
    match newest_rnn_summary(&app.store, project, Some(task)).await {
        Ok(m) => Ok(Some(m)),
        Err(e) if e.status() == StatusCode::NOT_FOUND => Ok(None),
        Err(e) => Err(e),
    }
}

/// The project's robot: its model, vocabulary and meshcat endpoint.
#[utoipa::path(get, path = "/projects/{id}/robot", tag = "rnn", params(("id" = String, Path)),
    responses((status = 200, body = RobotView), (status = 404, body = Problem)))]
async fn get_robot(
    State(app): State<AppState>,
    Path(id): Path<String>,
) -> ApiResult<Json<RobotView>> {
    app.store.project(&id).await?;
    let mut tasks = Vec::new();
    for t in Task::ALL {
        tasks.push(RobotTask {
            task: t.key().into(),
            model: newest_of(&app, &id, t).await?,
            vocabulary: t.words().iter().map(|w| w.to_string()).collect(),
            arrangements: arrangements(t),
        });
    }
    // The newest of the tasks' newest models.
    let model = tasks
        .iter()
        .filter_map(|t| t.model.clone())
        .max_by_key(|m| (m.created_at, m.id.clone()));
    let task = model.as_ref().and_then(task_of).unwrap_or(Task::Flag);
    Ok(Json(RobotView {
        model,
        task: task.key().into(),
        vocabulary: task.words().iter().map(|w| w.to_string()).collect(),
        arrangements: arrangements(task),
        tasks,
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

/// Where the robot stands: the flag robot, or with `bells` the bell robot (arms at home).
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotPose {
    /// The flags, `left-right` (default `red-blue`).
    #[schema(pattern = "^(red-green|red-blue|green-red|green-blue|blue-red|blue-green)$")]
    flags: Option<String>,
    /// The flag robot's arms (default both DOWN).
    joints: Option<ArmJoints>,
    /// The bell task's bells, `left-centre-right`, e.g. `red-green-blue`: draws the bell robot.
    #[schema(
        pattern = "^(red-green-blue|red-blue-green|green-red-blue|green-blue-red|blue-red-green|blue-green-red)$"
    )]
    bells: Option<String>,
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

fn parse_bells(name: Option<&str>) -> ApiResult<Bells> {
    let name = name.unwrap_or("red-green-blue");
    let colours: Vec<_> = name.split('-').map(colour_of).collect();
    match colours.as_slice() {
        [Some(a), Some(b), Some(c)] if a != b && b != c && a != c => Ok(Bells([*a, *b, *c])),
        _ => Err(ApiError::bad_request(format!(
            "bells {name:?} is not an arrangement; use left-centre-right of the three colours, e.g. red-green-blue"
        ))
        .with_field("bells")),
    }
}

const DOWN: [f64; 2] = [-0.8, -0.8];

/// Where a run starts: the flags and the arms, or the bells (arms at home).
#[derive(Clone, Copy)]
enum Setting {
    Flag(Flags, [f64; 2]),
    Bell(Bells),
}

/// A 400 for a field the other task's robot takes.
fn not_for_bells(field: &str) -> ApiError {
    ApiError::bad_request(format!(
        "{field} is for the flag task; the bell robot starts at home before its bells"
    ))
    .with_field(field)
}

/// Draw the robot in the project's scene: the flag robot holding the flags,
/// arms where `joints` says, or with `bells` the bell robot at home before
/// them; every viewer of the scene sees it.
#[utoipa::path(post, path = "/projects/{id}/robot/pose", tag = "rnn", params(("id" = String, Path)),
    request_body = RobotPose,
    responses((status = 204, description = "Drawn"), (status = 400, body = Problem), (status = 404, body = Problem)))]
async fn pose_robot(
    State(app): State<AppState>,
    Path(id): Path<String>,
    ApiJson(pose): ApiJson<RobotPose>,
) -> ApiResult<StatusCode> {
    app.store.project(&id).await?;
    let scene = app.meshcat.scene(&id);
    if let Some(bells) = pose.bells.as_deref() {
        for (field, given) in [
            ("flags", pose.flags.is_some()),
            ("joints", pose.joints.is_some()),
        ] {
            if given {
                return Err(not_for_bells(field));
            }
        }
        let bells = parse_bells(Some(bells))?;
        scene.stop_animation();
        bell_robot::draw(&scene, bells, &[0.0; 2 * bell::ARM_JOINTS]);
    } else {
        let flags = parse_flags(pose.flags.as_deref())?;
        let joints = pose.joints.map(|j| j.checked("joints")).transpose()?;
        scene.stop_animation();
        robot::draw(&scene, flags, joints.unwrap_or(DOWN));
    }
    // Drawing the robot is a teacher's act (Teacher role): meshcat clients draw here now.
    app.meshcat.viewed(&id);
    Ok(StatusCode::NO_CONTENT)
}

/// An instruction to run.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotRun {
    /// Words of the task, e.g. `red and blue up true` (flag, §3.1: objective,
    /// verb, truth value) or `hit not green slowly` (bell, §4.1: verb,
    /// objective, adverb).
    #[schema(min_length = 1, max_length = 300)]
    instruction: String,
    /// `flag` or `bell` (default: the model's task with `model_id`; else
    /// `bell` with `bells`, otherwise `flag`).
    #[schema(pattern = "^(flag|bell)$")]
    task: Option<String>,
    /// The flags, `left-right` (flag task; default `red-blue`).
    #[schema(pattern = "^(red-green|red-blue|green-red|green-blue|blue-red|blue-green)$")]
    flags: Option<String>,
    /// The bells, `left-centre-right` (bell task; default `red-green-blue`).
    #[schema(
        pattern = "^(red-green-blue|red-blue-green|green-red-blue|green-blue-red|blue-red-green|blue-green-red)$"
    )]
    bells: Option<String>,
    /// Where the flag robot's arms start (default both DOWN; the bell robot starts at home).
    start: Option<ArmJoints>,
    /// The model to run (default the project's newest `rnn` model of the task).
    #[schema(max_length = 100)]
    model_id: Option<String>,
    /// Steps after the last word (default 12 flag, the paper scores the
    /// sixth; 30 bell, a slow action takes 25).
    #[schema(minimum = 6, maximum = 60)]
    steps_after: Option<usize>,
}

/// What the arms did.
#[derive(Debug, Serialize, ToSchema)]
pub struct RobotRunView {
    /// The model that ran.
    model_id: String,
    /// `flag` or `bell`.
    task: String,
    /// The words as the network heard them, one a step after a short wait.
    words: Vec<String>,
    /// The flags, `left-right` (flag task).
    #[serde(skip_serializing_if = "Option::is_none")]
    flags: Option<String>,
    /// The bells, `left-centre-right` (bell task).
    #[serde(skip_serializing_if = "Option::is_none")]
    bells: Option<String>,
    /// Milliseconds per step, as the scene plays them.
    step_ms: u64,
    /// The step of the last word: the flag arms should reach the answer six
    /// steps later (§3.3); the bell arms act over the next `action_steps`.
    last_word_step: usize,
    /// Bell task: the steps the instruction's action takes (16 quickly, 25
    /// slowly, §4.2), when it names an adverb.
    #[serde(skip_serializing_if = "Option::is_none")]
    action_steps: Option<usize>,
    /// The joints at every step: the start, then the network's predictions
    /// (2 a step, left and right shoulder, for the flag task; 10 for the
    /// bell task, the left arm's five then the right's).
    joints: Vec<Vec<f64>>,
}

/// The model a run names: an `rnn` model of this project.
async fn named_model(app: &AppState, project: &str, id: &str) -> ApiResult<Model> {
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
    let named = match run.model_id.as_deref() {
        Some(mid) => Some(named_model(&app, &id, mid).await?),
        None => None,
    };
    let asked = run
        .task
        .as_deref()
        .map(|k| {
            Task::from_key(k).ok_or_else(|| {
                ApiError::bad_request(format!("task {k:?} is not flag or bell")).with_field("task")
            })
        })
        .transpose()?;
    let task = match (&named, asked) {
        (Some(m), asked) => {
            let of_model = task_of(&m.summary).unwrap_or(Task::Flag);
            if asked.is_some_and(|t| t != of_model) {
                return Err(ApiError::bad_request(format!(
                    "model {} was trained on the {} task",
                    m.summary.id,
                    of_model.key()
                ))
                .with_field("task"));
            }
            of_model
        }
        (None, Some(t)) => t,
        (None, None) if run.bells.is_some() => Task::Bell,
        (None, None) => Task::Flag,
    };
    let words = parse_words(&run.instruction, task)
        .map_err(|e| ApiError::bad_request(e.to_string()).with_field("instruction"))?;
    if words.is_empty() || words.len() > MAX_WORDS {
        return Err(ApiError::bad_request(format!(
            "the instruction has {} words; it takes 1 to {MAX_WORDS}",
            words.len()
        ))
        .with_field("instruction"));
    }
    let after = run
        .steps_after
        .unwrap_or(if task == Task::Bell { 30 } else { 12 });
    if !(6..=60).contains(&after) {
        return Err(ApiError::bad_request("steps_after lies in 6 … 60").with_field("steps_after"));
    }
    // The arrangement and the start, checked before the newest model is
    // looked for (a named one was loaded above: it says the task).
    let setting = match task {
        Task::Flag => {
            if run.bells.is_some() {
                return Err(
                    ApiError::bad_request("bells are for the bell task").with_field("bells")
                );
            }
            let flags = parse_flags(run.flags.as_deref())?;
            let start = run
                .start
                .map(|j| j.checked("start"))
                .transpose()?
                .unwrap_or(DOWN);
            Setting::Flag(flags, start)
        }
        Task::Bell => {
            for (field, given) in [
                ("flags", run.flags.is_some()),
                ("start", run.start.is_some()),
            ] {
                if given {
                    return Err(not_for_bells(field));
                }
            }
            Setting::Bell(parse_bells(run.bells.as_deref())?)
        }
    };
    let model = match named {
        Some(m) => m,
        None => newest_rnn(&app.store, &id, Some(task)).await?,
    };
    let (_, lstm) = RnnBody::of(&model)?;
    if lstm.input_size != task.step_size() || lstm.output_size != task.joints() {
        return Err(ApiError::bad_request(format!(
            "model {} takes {} inputs and gives {} outputs; the {} task needs {} and {}",
            model.summary.id,
            lstm.input_size,
            lstm.output_size,
            task.key(),
            task.step_size(),
            task.joints()
        ))
        .with_field("model_id"));
    }
    let (inputs, rows, last_word_step, start): (Vec<f32>, usize, usize, Vec<f64>) = match setting {
        Setting::Flag(flags, start) => {
            let (rows, last) = instruction_rows(flags, &words, start, after);
            let inputs = rows.iter().flatten().map(|&v| v as f32).collect();
            (inputs, rows.len(), last, start.to_vec())
        }
        Setting::Bell(bells) => {
            let (rows, last) = bell_instruction_rows(bells, &words, after);
            let inputs = rows.iter().flatten().map(|&v| v as f32).collect();
            (inputs, rows.len(), last, vec![0.0; task.joints()])
        }
    };
    let outputs: Vec<usize> = (0..task.joints()).collect();
    let (predicted, _) =
        crate::http::blocking::off_runtime(move || Ok(closed_loop(&lstm, &inputs, &outputs)))
            .await?;
    let mut joints = vec![start.clone()];
    joints.extend(
        predicted
            .chunks(task.joints())
            .map(|p| p.iter().map(|&v| f64::from(v)).collect::<Vec<f64>>()),
    );
    joints.truncate(rows);
    // The scene plays it: the robot drawn at the start, then a pose a step.
    let scene = app.meshcat.scene(&id);
    let (flags, bells, frames) = match setting {
        Setting::Flag(flags, start) => {
            robot::draw(&scene, flags, start);
            let frames = joints
                .iter()
                .map(|j| robot::pose_commands([j[0], j[1]]))
                .collect::<Vec<Vec<Command>>>();
            (Some(flags.name()), None, frames)
        }
        Setting::Bell(bells) => {
            bell_robot::draw(&scene, bells, &start);
            let frames = joints
                .iter()
                .map(|j| bell_robot::pose_commands(j))
                .collect();
            (None, Some(bells.name()), frames)
        }
    };
    scene.animate(frames, Duration::from_millis(STEP_MS));
    let action_steps = (task == Task::Bell)
        .then(|| {
            words.iter().find_map(|w| match *w {
                "slowly" => Some(bell::action_steps(bell::Adverb::Slowly)),
                "quickly" => Some(bell::action_steps(bell::Adverb::Quickly)),
                _ => None,
            })
        })
        .flatten();
    Ok(Json(RobotRunView {
        model_id: model.summary.id,
        task: task.key().into(),
        words: words.iter().map(|w| w.to_string()).collect(),
        flags,
        bells,
        step_ms: STEP_MS,
        last_word_step,
        action_steps,
        joints,
    }))
}
