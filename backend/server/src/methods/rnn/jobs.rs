//! `train-rnn` (a project): an LSTM trained on fresh sequences of the flag
//! task (§3.2) or the bell task (§4.3), scored closed-loop as §3.3 and §4.3
//! score them, and stored as an `rnn` model. It trains in chunks of [`CHUNK`] updates on the blocking pool:
//! between chunks it reports progress and the loss, honours cancel and the
//! job budget, and writes a checkpoint (weights, Adam's moments, the loss
//! so far) that a re-queued job resumes from after a restart. Each chunk
//! draws its sequences from its own seed, so a resumed run trains on what
//! an uninterrupted one would have.
//!
//! The flag task's defaults are the design note's reduced configuration (§7:
//! 64 units, 5,000 updates of 64 sequences of 6 episodes, lr 3e-3, β1 0.95),
//! which learns the first three types in minutes; the bell task's are the
//! bench's quick run (100 units, 3,000 updates of 32 sequences of 6
//! episodes). The paper's sizes are settings.

use crate::jobs::settings::{self, Settings, range};
use crate::jobs::{JobContext, JobError, JobSuccess};
use crate::methods::rnn::studio::{CellPca, CellPoint, RNN_KIND, RnnBody};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::path::PathBuf;
use taskstudio_datasets::logic_words::evaluate::{
    cells_after_instructions, evaluate_until, summarise,
};
use taskstudio_datasets::logic_words::flag::{self, SequenceConfig, Situation, SituationType};
use taskstudio_datasets::logic_words::instruct::{bell_training_batch, training_batch};
use taskstudio_datasets::logic_words::{Task, bell, bell_score};
use taskstudio_learn::rnn::{Adam, Cell, Lstm, ModelFile, train_step};
use taskstudio_storage::NewModel;
use utoipa::ToSchema;

/// Updates between progress reports and checkpoints.
pub const CHUNK: usize = 50;

fn failed(e: impl std::fmt::Display) -> JobError {
    JobError::Failed(e.to_string())
}

/// The settings of `train-rnn`.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = TrainRnnConfig)]
pub(crate) struct TrainConfig {
    /// The task: `flag` (default, §3) or `bell` (§4, its arm trajectories
    /// synthesised: the paper's are not public).
    #[schema(pattern = "^(flag|bell)$")]
    task: Option<String>,
    /// The situations trained on: `all` (default) or `one` (one-objective
    /// instructions only, which learn in a fraction of the time).
    #[schema(pattern = "^(all|one)$")]
    situations: Option<String>,
    /// `peephole` (default, the paper's cell) or `plain` (the authors' code's).
    #[schema(pattern = "^(peephole|plain)$")]
    cell: Option<String>,
    /// LSTM units (default 64 flag, 100 bell; the paper's sizes are 50–300 flag, 100–700 bell).
    #[schema(minimum = 4, maximum = 700)]
    hidden_size: Option<usize>,
    /// Updates (default 5000 flag, 3000 bell).
    #[schema(minimum = 1, maximum = 200000)]
    updates: Option<usize>,
    /// Fresh sequences per update (default 64 flag, 32 bell).
    #[schema(minimum = 1, maximum = 2048)]
    batch: Option<usize>,
    /// Episodes per sequence (default 6; the paper's sequences have 10 flag, 8 bell).
    #[schema(minimum = 1, maximum = 20)]
    episodes: Option<usize>,
    /// Adam's step size (default 0.003).
    #[schema(minimum = 0.00001, maximum = 0.1)]
    lr: Option<f32>,
    /// Adam's β1 (default 0.95, the authors' code).
    #[schema(minimum = 0, maximum = 0.999)]
    beta1: Option<f32>,
    /// SD of the joints' Gaussian noise (default 0.02, §3.2; 0 is the noise-free variant).
    #[schema(minimum = 0, maximum = 0.2)]
    noise_sd: Option<f64>,
    /// Closed-loop trials per situation when scoring (default 10, §3.3, §4.3).
    #[schema(minimum = 1, maximum = 10)]
    trials: Option<usize>,
    /// The random seed (default 2017).
    seed: Option<u64>,
}

impl Settings for TrainConfig {
    fn check(&self) -> Result<(), String> {
        let one_of = |field: &str, value: &Option<String>, allowed: &[&str]| match value {
            Some(v) if !allowed.contains(&v.as_str()) => Err(format!(
                "{field}: {v:?} is not one of {}",
                allowed.join(", ")
            )),
            _ => Ok(()),
        };
        one_of("task", &self.task, &["flag", "bell"])?;
        one_of("situations", &self.situations, &["all", "one"])?;
        one_of("cell", &self.cell, &["peephole", "plain"])?;
        range("hidden_size", self.hidden_size, 4, 700)?;
        range("updates", self.updates, 1, 200_000)?;
        range("batch", self.batch, 1, 2048)?;
        range("episodes", self.episodes, 1, 20)?;
        range("lr", self.lr, 0.00001, 0.1)?;
        range("beta1", self.beta1, 0.0, 0.999)?;
        range("noise_sd", self.noise_sd, 0.0, 0.2)?;
        range("trials", self.trials, 1, 10)
    }
}

pub(crate) fn check_train(config: &serde_json::Value) -> Result<(), String> {
    settings::read::<TrainConfig>(config).map(drop)
}

/// The settings with every default filled in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Plan {
    /// `flag` or `bell` (checkpoints written before the bell task had none).
    #[serde(default = "flag_task")]
    task: String,
    one_only: bool,
    cell: Cell,
    hidden: usize,
    updates: usize,
    batch: usize,
    episodes: usize,
    lr: f32,
    beta1: f32,
    noise_sd: f64,
    trials: usize,
    seed: u64,
}

fn flag_task() -> String {
    Task::Flag.key().into()
}

impl From<&TrainConfig> for Plan {
    fn from(c: &TrainConfig) -> Plan {
        let task = c
            .task
            .as_deref()
            .and_then(Task::from_key)
            .unwrap_or(Task::Flag);
        let bell = task == Task::Bell;
        Plan {
            task: task.key().into(),
            one_only: c.situations.as_deref() == Some("one"),
            cell: if c.cell.as_deref() == Some("plain") {
                Cell::Plain
            } else {
                Cell::Peephole
            },
            hidden: c.hidden_size.unwrap_or(if bell { 100 } else { 64 }),
            updates: c.updates.unwrap_or(if bell { 3_000 } else { 5_000 }),
            batch: c.batch.unwrap_or(if bell { 32 } else { 64 }),
            episodes: c.episodes.unwrap_or(6),
            lr: c.lr.unwrap_or(3e-3),
            beta1: c.beta1.unwrap_or(0.95),
            noise_sd: c.noise_sd.unwrap_or(0.02),
            trials: c.trials.unwrap_or(10),
            seed: c.seed.unwrap_or(2017),
        }
    }
}

/// What a checkpoint holds: enough to go on exactly where it stopped.
#[derive(Debug, Serialize, Deserialize)]
struct Checkpoint {
    plan: Plan,
    done: usize,
    model: ModelFile,
    adam: Adam,
    loss: Vec<[f64; 2]>,
}

/// The result of `train-rnn`.
#[derive(Debug, Serialize, ToSchema)]
#[schema(as = TrainRnnResult)]
pub(crate) struct TrainResult {
    /// The model stored.
    model_id: String,
    updates: usize,
    /// The loss of the last update.
    final_loss: f64,
    /// The update a checkpoint resumed from (0: from the start).
    resumed_from: usize,
    /// Seconds spent training in this run of the job.
    train_seconds: f64,
    /// Per type: the share of trials that succeeded, and the situations appropriately learned.
    scores: serde_json::Value,
}

fn checkpoint_path(ctx: &JobContext) -> PathBuf {
    ctx.store
        .blobs()
        .cache_dir()
        .join("rnn-checkpoints")
        .join(format!("{}.json", ctx.job.id))
}

/// The checkpoint of this job, if one was written for the same settings.
fn read_checkpoint(path: &std::path::Path, plan: &Plan) -> Option<(Checkpoint, Lstm)> {
    let text = std::fs::read_to_string(path).ok()?;
    let c: Checkpoint = serde_json::from_str(&text).ok()?;
    let lstm = Lstm::try_from(&c.model).ok()?;
    (c.plan == *plan && c.done <= plan.updates).then_some((c, lstm))
}

fn write_checkpoint(path: &std::path::Path, c: &Checkpoint) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    // Written aside and renamed, so a crash mid-write leaves the old one.
    let partial = path.with_extension("partial");
    std::fs::write(
        &partial,
        serde_json::to_vec(c).map_err(std::io::Error::other)?,
    )?;
    std::fs::rename(partial, path)
}

impl Plan {
    fn task(&self) -> Task {
        Task::from_key(&self.task).unwrap_or(Task::Flag)
    }

    /// A fresh network of the task's sizes, from the plan's seed.
    fn fresh_model(&self) -> Lstm {
        let task = self.task();
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        Lstm::new(
            self.cell,
            task.step_size(),
            self.hidden,
            task.joints(),
            &mut rng,
        )
    }
}

/// The flag situations the plan trains on.
fn situations(plan: &Plan) -> Vec<Situation> {
    flag::situations()
        .into_iter()
        .filter(|s| !plan.one_only || s.kind() == SituationType::One)
        .collect()
}

/// The bell situations the plan trains on.
fn bell_situations(plan: &Plan) -> Vec<bell::Situation> {
    bell::situations()
        .into_iter()
        .filter(|s| !plan.one_only || s.kind() == bell::SituationType::One)
        .collect()
}

/// `CHUNK` updates (fewer at the end) from chunk number `chunk`'s own seed.
fn train_chunk(plan: &Plan, model: &mut Lstm, adam: &mut Adam, chunk: usize, n: usize) -> f64 {
    // Mixed with the chunk's number + 1: chunk 0 must not replay the weights' draws.
    let mut rng =
        ChaCha8Rng::seed_from_u64(plan.seed ^ (chunk as u64 + 1).wrapping_mul(0x9e37_79b9));
    let mut loss = f64::NAN;
    match plan.task() {
        Task::Flag => {
            let config = SequenceConfig {
                episodes: plan.episodes,
                noise_sd: plan.noise_sd,
                ..SequenceConfig::default()
            };
            let allowed = situations(plan);
            for _ in 0..n {
                let batch = training_batch(&mut rng, &config, &allowed, plan.batch);
                loss = train_step(model, adam, &batch);
            }
        }
        Task::Bell => {
            let config = bell::SequenceConfig {
                episodes: plan.episodes,
                noise_sd: plan.noise_sd,
                ..bell::SequenceConfig::default()
            };
            let allowed = bell_situations(plan);
            for _ in 0..n {
                let batch = bell_training_batch(&mut rng, &config, &allowed, plan.batch);
                loss = train_step(model, adam, &batch);
            }
        }
    }
    loss
}

/// Memory-cell states (one row each) and the points they become on the PCA.
fn project_cells(rows: Vec<Vec<f32>>, point: impl Fn(usize, [f64; 2]) -> CellPoint) -> CellPca {
    let pcs = taskstudio_learn::rnn::pca::components(&rows);
    let points = rows
        .iter()
        .enumerate()
        .map(|(k, c)| point(k, pcs.project(c)))
        .collect();
    CellPca {
        variance: pcs.variance,
        points,
    }
}

/// The PCA of the memory cells after the instructions of 30 fresh runs
/// (300 flag instructions, 240 bell ones) over the situations trained on.
fn cell_pca(model: &Lstm, plan: &Plan, rng: &mut ChaCha8Rng) -> CellPca {
    if plan.task() == Task::Bell {
        let states =
            bell_score::cells_after_instructions(model, &bell_situations(plan), 30, rng, &|_| true);
        let rows = states.iter().map(|s| s.cells.clone()).collect();
        return project_cells(rows, |k, [x, y]| {
            let s = &states[k];
            CellPoint {
                x,
                y,
                words: s.situation.instruction.words().join(" "),
                kind: s.situation.kind().key().to_string(),
                arrangement: s.situation.bells.name(),
                posture: "home".into(),
                action: Some(match s.outcome {
                    bell_score::BellOutcome::Success { answer } => {
                        bell_score::action_name(&s.situation.answers()[answer])
                    }
                    bell_score::BellOutcome::Failure { .. } => "missed".into(),
                }),
            }
        });
    }
    let states = cells_after_instructions(model, &situations(plan), 30, rng);
    let rows = states.iter().map(|(_, c)| c.clone()).collect();
    project_cells(rows, |k, [x, y]| {
        let s = &states[k].0;
        CellPoint {
            x,
            y,
            words: s.instruction.words().join(" "),
            kind: s.kind().key().to_string(),
            arrangement: s.flags.name(),
            posture: s.posture.iter().map(|p| p.initial()).collect(),
            action: None,
        }
    })
}

/// Scores the model closed-loop (§3.3 or §4.3), giving up once `stop` says so.
fn score(
    model: &Lstm,
    plan: &Plan,
    rng: &mut ChaCha8Rng,
    stop: &dyn Fn() -> bool,
) -> serde_json::Value {
    match plan.task() {
        Task::Flag => summarise(&evaluate_until(
            model,
            plan.trials,
            &situations(plan),
            rng,
            &stop,
        )),
        Task::Bell => bell_score::summarise(&bell_score::evaluate_until(
            model,
            plan.trials,
            &bell_situations(plan),
            rng,
            stop,
        )),
    }
}

pub async fn train_rnn(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let path = checkpoint_path(ctx);
    let outcome = train_and_store(ctx, &path).await;
    // Only a crash leaves a checkpoint to resume from: a job that ended,
    // however it ended, is not run again.
    let _ = std::fs::remove_file(&path);
    outcome
}

async fn train_and_store(ctx: &JobContext, path: &std::path::Path) -> Result<JobSuccess, JobError> {
    let c: TrainConfig = settings::read(&ctx.job.config).map_err(failed)?;
    let plan = Plan::from(&c);
    let project = ctx.job.project_id.clone().unwrap_or_default();
    let (mut model, mut adam, mut loss, resumed_from) = match read_checkpoint(path, &plan) {
        Some((c, lstm)) => {
            ctx.log(&format!("resumed from the checkpoint at update {}", c.done))
                .await;
            (lstm, c.adam, c.loss, c.done)
        }
        None => {
            let model = plan.fresh_model();
            let mut adam = Adam::new(plan.lr);
            adam.beta1 = plan.beta1;
            (model, adam, Vec::new(), 0)
        }
    };
    let started = std::time::Instant::now();
    let mut done = resumed_from;
    while done < plan.updates {
        ctx.check()?;
        let n = CHUNK.min(plan.updates - done);
        let chunk = done / CHUNK;
        let p = plan.clone();
        let (m, a, last) = tokio::task::spawn_blocking(move || {
            let (mut m, mut a) = (model, adam);
            let last = train_chunk(&p, &mut m, &mut a, chunk, n);
            (m, a, last)
        })
        .await
        .map_err(|e| failed(format!("training crashed: {e}")))?;
        (model, adam) = (m, a);
        done += n;
        if !last.is_finite() {
            return Err(failed(format!(
                "the loss diverged at update {done} (try a smaller lr)"
            )));
        }
        loss.push([done as f64, last]);
        let checkpoint = Checkpoint {
            plan: plan.clone(),
            done,
            model: ModelFile::from(&model),
            adam: adam.clone(),
            loss: loss.clone(),
        };
        let at = path.to_path_buf();
        tokio::task::spawn_blocking(move || write_checkpoint(&at, &checkpoint))
            .await
            .map_err(failed)?
            .map_err(|e| failed(format!("cannot write the checkpoint: {e}")))?;
        crate::failpoint::hit("rnn.checkpoint").await;
        ctx.progress(
            0.9 * done as f64 / plan.updates as f64,
            &format!("update {done} of {}, loss {last:.4}", plan.updates),
        )
        .await;
    }
    let train_seconds = started.elapsed().as_secs_f64();
    ctx.progress(0.9, "scoring closed-loop runs").await;
    let p = plan.clone();
    let watch = ctx.clone();
    let (model, scores, pca) = tokio::task::spawn_blocking(move || {
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed.wrapping_add(1));
        let stop = || watch.should_stop();
        let scores = score(&model, &p, &mut rng, &stop);
        let pca = cell_pca(&model, &p, &mut rng);
        (model, scores, pca)
    })
    .await
    .map_err(failed)?;
    ctx.check()?;
    let final_loss = loss.last().map_or(f64::NAN, |l| l[1]);
    let task = plan.task();
    let body = RnnBody {
        task: task.key().into(),
        vocabulary: task.words().iter().map(|w| w.to_string()).collect(),
        model: ModelFile::from(&model),
        loss,
        scores: scores.clone(),
        pca: Some(pca),
    };
    let mut tx = ctx.store.write(&format!("job:{}", ctx.job.id)).await?;
    let stored = tx
        .create_model(
            &project,
            NewModel {
                kind: RNN_KIND.into(),
                parent_id: None,
                config: ctx.job.config.clone(),
                body: serde_json::to_value(&body).map_err(failed)?,
                metrics: json!({
                    "final_loss": final_loss,
                    "trial_success": scores["trial_success"],
                    "appropriately_learned": scores["appropriately_learned"],
                }),
                training_data: json!({"task": task.key(), "updates": plan.updates, "batch": plan.batch}),
                occurrences: json!([]),
            },
        )
        .await?;
    tx.commit().await?;
    let one = scores["trial_success"]["one"].as_f64().unwrap_or(0.0);
    JobSuccess::new(
        format!(
            "trained {} units on the {} task for {} updates: loss {final_loss:.4}, one-objective trials {:.0} % right",
            plan.hidden,
            task.key(),
            plan.updates,
            one * 100.0
        ),
        &TrainResult {
            model_id: stored.id.clone(),
            updates: plan.updates,
            final_loss,
            resumed_from,
            train_seconds,
            scores,
        },
        Some(stored.id),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny(task: &str) -> Plan {
        Plan::from(&TrainConfig {
            task: Some(task.into()),
            situations: Some("one".into()),
            cell: None,
            hidden_size: Some(6),
            updates: Some(4 * CHUNK),
            batch: Some(2),
            episodes: Some(2),
            lr: None,
            beta1: None,
            noise_sd: None,
            trials: Some(1),
            seed: Some(3),
        })
    }

    #[test]
    fn a_run_resumed_from_its_checkpoint_trains_as_an_uninterrupted_one() {
        resumes_as_uninterrupted(tiny("flag"));
        resumes_as_uninterrupted(tiny("bell"));
    }

    fn resumes_as_uninterrupted(plan: Plan) {
        let fresh = || (plan.fresh_model(), Adam::new(plan.lr));
        let (mut straight, mut adam) = fresh();
        for chunk in 0..4 {
            train_chunk(&plan, &mut straight, &mut adam, chunk, CHUNK);
        }
        // Two chunks, a checkpoint through the file, then the other two.
        let (mut model, mut adam) = fresh();
        for chunk in 0..2 {
            train_chunk(&plan, &mut model, &mut adam, chunk, CHUNK);
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rnn-checkpoints").join("job.json");
        let saved = Checkpoint {
            plan: plan.clone(),
            done: 2 * CHUNK,
            model: ModelFile::from(&model),
            adam,
            loss: vec![],
        };
        write_checkpoint(&path, &saved).unwrap();
        let (c, mut resumed) = read_checkpoint(&path, &plan).expect("the checkpoint reads back");
        assert_eq!(c.done, 2 * CHUNK);
        let mut adam = c.adam;
        for chunk in 2..4 {
            train_chunk(&plan, &mut resumed, &mut adam, chunk, CHUNK);
        }
        assert_eq!(ModelFile::from(&resumed), ModelFile::from(&straight));
        // Another job's settings do not resume from it.
        let other = Plan { hidden: 7, ..plan };
        assert!(read_checkpoint(&path, &other).is_none());
    }

    #[test]
    fn settings_out_of_range_are_refused_by_name() {
        for (config, field) in [
            (json!({"hidden_size": 2}), "hidden_size"),
            (json!({"task": "glove"}), "task"),
            (json!({"situations": "some"}), "situations"),
            (json!({"lr": 1.0}), "lr"),
        ] {
            let e = check_train(&config).unwrap_err();
            assert!(e.contains(field), "{config}: {e}");
        }
        check_train(&json!({})).unwrap();
        check_train(&json!({"task": "bell"})).unwrap();
    }

    #[test]
    fn each_task_has_its_own_sizes_and_defaults() {
        let flag = Plan::from(&serde_json::from_value::<TrainConfig>(json!({})).unwrap());
        let bell =
            Plan::from(&serde_json::from_value::<TrainConfig>(json!({"task": "bell"})).unwrap());
        assert_eq!(
            (flag.task(), flag.hidden, flag.updates),
            (Task::Flag, 64, 5_000)
        );
        assert_eq!(
            (bell.task(), bell.hidden, bell.updates),
            (Task::Bell, 100, 3_000)
        );
        let m = bell.fresh_model();
        assert_eq!((m.input_size, m.output_size), (bell::STEP_SIZE, 10));
        let m = flag.fresh_model();
        assert_eq!((m.input_size, m.output_size), (flag::STEP_SIZE, 2));
        // A checkpoint written before the bell task resumes as the flag task's.
        let mut old = serde_json::to_value(&flag).unwrap();
        old.as_object_mut().unwrap().remove("task");
        assert_eq!(serde_json::from_value::<Plan>(old).unwrap(), flag);
        // A tiny bell model scores and maps its cells.
        let small = Plan {
            hidden: 4,
            trials: 1,
            one_only: true,
            ..bell.clone()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let model = small.fresh_model();
        let scores = score(&model, &small, &mut rng, &|| false);
        assert!(scores["trial_success"]["one"].is_number(), "{scores}");
        let pca = cell_pca(&model, &small, &mut rng);
        assert_eq!(pca.points.len(), 30 * 8);
        assert!(
            pca.points
                .iter()
                .all(|p| p.kind == "one" && p.action.is_some())
        );
    }
}
