//! The job runner: a pool of workers that take queued jobs from the
//! database (oldest first), run them off the async runtime where they are
//! CPU-heavy, report progress (stored, and broadcast to the server-sent
//! event streams of `GET /jobs/{id}/events`), and record how they ended.
//! Cancelling a running job sets a flag that its work checks between steps
//! and, through [`JobContext::interrupt`], from inside the learners' loops;
//! the same check stops a job that runs past its time budget or while the
//! server's memory is past the memory budget ([`JobBudget`]). On start,
//! jobs a dead process left running go back to the queue, at most
//! [`taskstudio_storage::MAX_JOB_RESTARTS`] times; then they fail.
//!
//! The kinds of job, and what each does, are in [`kinds`].

pub mod document;
pub mod kinds;
pub mod recogniser;
pub mod settings;
mod speech;

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use taskstudio_storage::{Job, JobOutcome, Store};
use tokio::sync::{Notify, broadcast};

/// What a job sends its watchers: the job as it is now.
pub type JobUpdate = Job;

/// How many jobs run at once, and where the runner finds its tools.
#[derive(Debug, Clone)]
pub struct RunnerConfig {
    pub workers: usize,
    /// The Python with PocketSphinx for the recogniser (see `make speech-venv`).
    pub speech_python: Option<std::path::PathBuf>,
    pub budget: JobBudget,
}

impl Default for RunnerConfig {
    fn default() -> Self {
        RunnerConfig {
            workers: 2,
            speech_python: None,
            budget: JobBudget::default(),
        }
    }
}

/// What one job may use before it is stopped and failed with the reason.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JobBudget {
    /// Wall-clock time from the job's start (default one hour).
    pub max_seconds: f64,
    /// The server process's resident memory while the job runs (default
    /// 4 GiB): the process is measured, not the job, so with several
    /// workers the job that notices pays for all of them.
    pub max_memory_bytes: u64,
}

impl Default for JobBudget {
    fn default() -> Self {
        JobBudget {
            max_seconds: 3600.0,
            max_memory_bytes: 4 << 30,
        }
    }
}

/// This process's resident set size, from `/proc/self/statm` (Linux);
/// `None` where that cannot be read.
pub fn resident_bytes() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

/// Shared by the API (to queue, cancel and watch) and the workers.
#[derive(Debug, Clone)]
pub struct JobRunner {
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    store: Store,
    config: RunnerConfig,
    wake: Notify,
    cancels: Mutex<HashMap<String, Arc<AtomicBool>>>,
    updates: broadcast::Sender<JobUpdate>,
}

/// A job's handle on the runner while it works.
#[derive(Debug, Clone)]
pub struct JobContext {
    pub store: Store,
    pub job: Job,
    pub config: RunnerConfig,
    cancelled: Arc<AtomicBool>,
    updates: broadcast::Sender<JobUpdate>,
    last_report: Arc<Mutex<Instant>>,
    started: Instant,
    /// Why the job went over its budget, once it has.
    over_budget: Arc<Mutex<Option<String>>>,
}

/// Why a job stopped early.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    #[error("cancelled")]
    Cancelled,
    #[error("{0}")]
    Failed(String),
}

impl From<anyhow::Error> for JobError {
    fn from(e: anyhow::Error) -> Self {
        JobError::Failed(format!("{e:#}"))
    }
}

impl From<taskstudio_storage::StorageError> for JobError {
    fn from(e: taskstudio_storage::StorageError) -> Self {
        JobError::Failed(e.to_string())
    }
}

/// What a job made.
#[derive(Debug, Clone, Default)]
pub struct JobSuccess {
    pub result: serde_json::Value,
    pub model_id: Option<String>,
    pub message: String,
}

impl JobSuccess {
    /// A success with its kind's result (the type its `JobKind` documents).
    pub fn new(
        message: String,
        result: &impl serde::Serialize,
        model_id: Option<String>,
    ) -> Result<Self, JobError> {
        Ok(JobSuccess {
            result: serde_json::to_value(result)
                .map_err(|e| JobError::Failed(format!("the result is not JSON: {e}")))?,
            model_id,
            message,
        })
    }
}

impl JobContext {
    /// Whether someone asked to cancel this job.
    pub fn is_cancelled(&self) -> bool {
        self.cancelled.load(Ordering::Relaxed)
    }

    /// `Err(Cancelled)` when cancelled, `Err(Failed)` with the reason once
    /// over budget: call between steps.
    pub fn check(&self) -> Result<(), JobError> {
        if self.is_cancelled() {
            return Err(JobError::Cancelled);
        }
        match self.budget_exceeded() {
            Some(reason) => Err(JobError::Failed(reason)),
            None => Ok(()),
        }
    }

    /// Whether the work should stop now: cancelled or over budget.
    pub fn should_stop(&self) -> bool {
        self.is_cancelled() || self.budget_exceeded().is_some()
    }

    /// The learners' handle on [`JobContext::should_stop`], for their configs.
    pub fn interrupt(&self) -> taskstudio_learn::Interrupt {
        let ctx = self.clone();
        taskstudio_learn::Interrupt::new(move || ctx.should_stop())
    }

    /// The reason this job is over its budget, if it is (remembered once found).
    fn budget_exceeded(&self) -> Option<String> {
        let mut over = self.over_budget.lock().expect("not poisoned");
        if over.is_none() {
            let budget = self.config.budget;
            let elapsed = self.started.elapsed().as_secs_f64();
            if elapsed > budget.max_seconds {
                *over = Some(format!(
                    "stopped: the job ran past its time budget of {} s",
                    budget.max_seconds
                ));
            } else if let Some(rss) = resident_bytes().filter(|&r| r > budget.max_memory_bytes) {
                *over = Some(format!(
                    "stopped: the server's memory reached {} MiB, past the job budget of {} MiB",
                    rss >> 20,
                    budget.max_memory_bytes >> 20
                ));
            }
        }
        over.clone()
    }

    /// Stores and broadcasts progress, at most every 200 ms (and always at 1).
    pub async fn progress(&self, fraction: f64, message: &str) {
        {
            let mut last = self.last_report.lock().expect("not poisoned");
            if fraction < 1.0 && last.elapsed() < Duration::from_millis(200) {
                return;
            }
            *last = Instant::now();
        }
        if let Err(e) = self
            .store
            .set_job_progress(&self.job.id, fraction, message)
            .await
        {
            tracing::warn!(job = %self.job.id, "cannot store progress: {e}");
        }
        if let Ok(job) = self.store.job(&self.job.id).await {
            let _ = self.updates.send(job);
        }
    }

    pub async fn log(&self, line: &str) {
        if let Err(e) = self.store.append_job_log(&self.job.id, line).await {
            tracing::warn!(job = %self.job.id, "cannot append to the log: {e}");
        }
    }
}

impl JobRunner {
    pub fn new(store: Store, config: RunnerConfig) -> JobRunner {
        let (updates, _) = broadcast::channel(256);
        JobRunner {
            inner: Arc::new(Inner {
                store,
                config,
                wake: Notify::new(),
                cancels: Mutex::new(HashMap::new()),
                updates,
            }),
        }
    }

    /// Re-queues interrupted jobs and starts the workers.
    pub async fn start(&self) -> anyhow::Result<()> {
        let done = self.inner.store.requeue_interrupted_jobs().await?;
        if !done.requeued.is_empty() {
            tracing::info!(
                "re-queued {} job(s) left running: {:?}",
                done.requeued.len(),
                done.requeued
            );
        }
        if !done.failed.is_empty() {
            tracing::warn!(
                "failed {} job(s) that were running at {} restarts in a row: {:?}",
                done.failed.len(),
                taskstudio_storage::MAX_JOB_RESTARTS + 1,
                done.failed
            );
        }
        for n in 0..self.inner.config.workers.max(1) {
            let runner = self.clone();
            tokio::spawn(async move { runner.work(n).await });
        }
        Ok(())
    }

    /// Tells an idle worker that a job was queued.
    pub fn wake(&self) {
        self.inner.wake.notify_one();
    }

    /// Watches every job's changes.
    pub fn subscribe(&self) -> broadcast::Receiver<JobUpdate> {
        self.inner.updates.subscribe()
    }

    /// Broadcasts a job's current state (after a change made outside a worker).
    pub fn announce(&self, job: &Job) {
        let _ = self.inner.updates.send(job.clone());
    }

    /// Broadcasts every queued job with its place in the queue, which moved
    /// (a job left the queue).
    pub async fn announce_queue(&self) {
        match self.inner.store.queue().await {
            Ok(queue) => queue.iter().for_each(|job| self.announce(job)),
            Err(e) => tracing::warn!("cannot read the queue: {e}"),
        }
    }

    /// Asks a running job to stop; returns whether one was running here.
    pub fn cancel_running(&self, id: &str) -> bool {
        match self.inner.cancels.lock().expect("not poisoned").get(id) {
            Some(flag) => {
                flag.store(true, Ordering::Relaxed);
                true
            }
            None => false,
        }
    }

    async fn work(&self, worker: usize) {
        loop {
            let job = match self.inner.store.claim_next_job().await {
                Ok(Some(job)) => {
                    self.announce_queue().await;
                    job
                }
                Ok(None) => {
                    // Woken when a job is queued; the timeout is a safety net.
                    let _ =
                        tokio::time::timeout(Duration::from_secs(2), self.inner.wake.notified())
                            .await;
                    continue;
                }
                Err(e) => {
                    tracing::error!("worker {worker}: cannot claim a job: {e}");
                    tokio::time::sleep(Duration::from_secs(2)).await;
                    continue;
                }
            };
            self.run(job).await;
        }
    }

    async fn run(&self, job: Job) {
        let id = job.id.clone();
        let cancelled = Arc::new(AtomicBool::new(false));
        self.inner
            .cancels
            .lock()
            .expect("not poisoned")
            .insert(id.clone(), cancelled.clone());
        self.announce(&job);
        crate::failpoint::hit("job.running").await;
        let ctx = JobContext {
            store: self.inner.store.clone(),
            job: job.clone(),
            config: self.inner.config.clone(),
            cancelled,
            updates: self.inner.updates.clone(),
            last_report: Arc::new(Mutex::new(Instant::now() - Duration::from_secs(1))),
            started: Instant::now(),
            over_budget: Arc::new(Mutex::new(None)),
        };
        tracing::info!(job = %id, kind = %job.kind, "job started");
        // A panic in a job fails the job, not the worker.
        let outcome = match tokio::spawn(kinds::run(ctx)).await {
            Ok(Ok(s)) => JobOutcome::Succeeded {
                result: s.result,
                model_id: s.model_id,
                message: s.message,
            },
            Ok(Err(JobError::Cancelled)) => JobOutcome::Cancelled,
            Ok(Err(JobError::Failed(error))) => JobOutcome::Failed { error },
            Err(e) => JobOutcome::Failed {
                error: format!("the job crashed: {e}"),
            },
        };
        self.inner.cancels.lock().expect("not poisoned").remove(&id);
        match self.inner.store.finish_job(&id, outcome).await {
            Ok(done) => {
                tracing::info!(job = %id, status = ?done.status, "job finished");
                self.announce(&done);
            }
            Err(e) => tracing::error!(job = %id, "cannot record the end of the job: {e}"),
        }
    }
}
