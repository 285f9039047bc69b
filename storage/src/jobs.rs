//! The job queue: rows that move queued → running → succeeded | failed |
//! cancelled, with progress, a message, a log and a result. Jobs are
//! operational state, not teaching data, so their changes write no events:
//! a job's row is its own timeline (created, started, finished). Each call
//! here is one short autocommit statement on the writer connection.

use crate::columns::Table;
use crate::db::{new_id, now};
use crate::{Result, StorageError, Store, Timestamp};
use chrono::{DateTime, Utc};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Where a job is in its life.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema, sqlx::Type)]
#[serde(rename_all = "snake_case")]
#[sqlx(rename_all = "snake_case")]
pub enum JobStatus {
    Queued,
    Running,
    Succeeded,
    Failed,
    Cancelled,
}

impl JobStatus {
    /// Succeeded, failed or cancelled: nothing more will happen.
    pub fn is_finished(self) -> bool {
        matches!(
            self,
            JobStatus::Succeeded | JobStatus::Failed | JobStatus::Cancelled
        )
    }
}

/// A job as stored.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Job {
    pub id: String,
    pub kind: String,
    pub status: JobStatus,
    pub project_id: Option<String>,
    pub demonstration_id: Option<String>,
    #[schema(value_type = Object)]
    pub config: serde_json::Value,
    /// 0..=1.
    pub progress: f64,
    /// What the job is doing now, or how it ended.
    pub message: String,
    /// One line per entry, oldest first.
    pub log: String,
    pub error: Option<String>,
    /// What the job made (kind-specific), once it succeeded.
    #[schema(value_type = Object)]
    pub result: serde_json::Value,
    pub model_id: Option<String>,
    pub created_at: DateTime<Utc>,
    pub started_at: Option<DateTime<Utc>>,
    pub finished_at: Option<DateTime<Utc>>,
    /// While queued: how many queued jobs run before it (0: it is next);
    /// null once it has started.
    #[schema(required, minimum = 0)]
    pub queue_position: Option<u32>,
}

/// How many times a job that was running when the server stopped goes back
/// in the queue; the next time it fails (so a job that crashes the server
/// cannot bring it down again on every start).
pub const MAX_JOB_RESTARTS: i64 = 3;

/// What [`Store::requeue_interrupted_jobs`] did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Requeued {
    pub requeued: Vec<String>,
    /// Jobs that had been re-queued [`MAX_JOB_RESTARTS`] times already.
    pub failed: Vec<String>,
}

/// What to queue.
#[derive(Debug, Clone, Default)]
pub struct NewJob {
    pub kind: String,
    pub project_id: Option<String>,
    pub demonstration_id: Option<String>,
    pub config: serde_json::Value,
}

/// How a running job ended.
#[derive(Debug, Clone)]
pub enum JobOutcome {
    Succeeded {
        result: serde_json::Value,
        model_id: Option<String>,
        message: String,
    },
    Failed {
        error: String,
    },
    Cancelled,
}

#[derive(sqlx::FromRow)]
struct JobRow {
    id: String,
    kind: String,
    status: JobStatus,
    project_id: Option<String>,
    demonstration_id: Option<String>,
    config: String,
    progress: f64,
    message: String,
    log: String,
    error: Option<String>,
    result: String,
    model_id: Option<String>,
    created_at: Timestamp,
    started_at: Option<Timestamp>,
    finished_at: Option<Timestamp>,
}

impl From<JobRow> for Job {
    fn from(r: JobRow) -> Job {
        let json = |s: &str| serde_json::from_str(s).unwrap_or(serde_json::Value::Null);
        Job {
            config: json(&r.config),
            result: json(&r.result),
            id: r.id,
            kind: r.kind,
            status: r.status,
            project_id: r.project_id,
            demonstration_id: r.demonstration_id,
            progress: r.progress,
            message: r.message,
            log: r.log,
            error: r.error,
            model_id: r.model_id,
            created_at: r.created_at,
            started_at: r.started_at,
            finished_at: r.finished_at,
            queue_position: None,
        }
    }
}

const JOB: Table = Table {
    name: "job",
    columns: &[
        "id",
        "kind",
        "status",
        "project_id",
        "demonstration_id",
        "config",
        "progress",
        "message",
        "log",
        "error",
        "result",
        "model_id",
        "created_at",
        "started_at",
        "finished_at",
    ],
};

/// Which jobs to list.
#[derive(Debug, Clone, Default)]
pub struct JobFilter {
    pub status: Option<JobStatus>,
    pub project_id: Option<String>,
    pub demonstration_id: Option<String>,
}

fn log_line(line: &str) -> String {
    format!("{} {line}\n", now().format("%Y-%m-%dT%H:%M:%S%.3fZ"))
}

impl Store {
    /// Queues a job. The project and demonstration, when named, must exist
    /// (the demonstration's project is filled in when only it is named).
    /// How many jobs wait in the queue.
    pub async fn queued_job_count(&self) -> Result<i64> {
        let (n,): (i64,) = sqlx::query_as("SELECT count(*) FROM job WHERE status = 'queued'")
            .fetch_one(&self.read)
            .await?;
        Ok(n)
    }

    pub async fn create_job(&self, new: NewJob) -> Result<Job> {
        let kind = new.kind.trim();
        if kind.is_empty() || kind.len() > 100 {
            return Err(StorageError::invalid(
                "kind",
                "a job needs a kind (at most 100 characters)",
            ));
        }
        let mut project_id = new.project_id.clone();
        if let Some(d) = &new.demonstration_id {
            let demo = self.demonstration(d).await?;
            if project_id.as_ref().is_some_and(|p| *p != demo.project_id) {
                return Err(StorageError::invalid(
                    "demonstration_id",
                    format!("demonstration {d} is not in project {}", demo.project_id),
                ));
            }
            project_id = Some(demo.project_id);
        } else if let Some(p) = &project_id {
            self.project(p).await?;
        }
        // RETURNING reads the row as inserted: a worker may claim it before
        // a separate SELECT would run, and the caller must see it queued.
        let row: JobRow = sqlx::query_as(&format!(
            "INSERT INTO job (id, kind, status, project_id, demonstration_id, config, created_at, log)
             VALUES (?1, ?2, 'queued', ?3, ?4, ?5, ?6, ?7) RETURNING {}",
            JOB.columns()
        ))
        .bind(new_id())
        .bind(kind)
        .bind(&project_id)
        .bind(&new.demonstration_id)
        .bind(new.config.to_string())
        .bind(now())
        .bind(log_line("queued"))
        .fetch_one(&self.write)
        .await?;
        self.placed(Job::from(row)).await
    }

    /// `job` with its place in the queue filled in, when it is queued.
    async fn placed(&self, mut job: Job) -> Result<Job> {
        if job.status == JobStatus::Queued {
            // The order claim_next_job takes them in.
            let (ahead,): (i64,) = sqlx::query_as(
                "SELECT count(*) FROM job WHERE status = 'queued'
                   AND (created_at < ?1 OR (created_at = ?1 AND id < ?2))",
            )
            .bind(job.created_at)
            .bind(&job.id)
            .fetch_one(&self.write)
            .await?;
            job.queue_position = Some(u32::try_from(ahead).unwrap_or(u32::MAX));
        }
        Ok(job)
    }

    /// The queued jobs, in the order they will run, each with its place.
    pub async fn queue(&self) -> Result<Vec<Job>> {
        let rows: Vec<JobRow> = sqlx::query_as(&format!(
            "SELECT {} FROM job WHERE status = 'queued' ORDER BY created_at, id",
            JOB.columns()
        ))
        .fetch_all(&self.write)
        .await?;
        Ok(rows
            .into_iter()
            .enumerate()
            .map(|(i, r)| Job {
                queue_position: Some(u32::try_from(i).unwrap_or(u32::MAX)),
                ..Job::from(r)
            })
            .collect())
    }

    pub async fn job(&self, id: &str) -> Result<Job> {
        let row: Option<JobRow> =
            sqlx::query_as(&format!("SELECT {} FROM job WHERE id = ?1", JOB.columns()))
                .bind(id)
                .fetch_optional(&self.write)
                .await?;
        let job = row
            .map(Job::from)
            .ok_or_else(|| StorageError::not_found("job", id))?;
        self.placed(job).await
    }

    /// The newest `limit` jobs matching `filter`, newest first.
    pub async fn jobs(&self, filter: &JobFilter, limit: u32) -> Result<Vec<Job>> {
        let rows: Vec<JobRow> = sqlx::query_as(&format!(
            "SELECT {} FROM job
             WHERE (?1 IS NULL OR status = ?1) AND (?2 IS NULL OR project_id = ?2)
               AND (?3 IS NULL OR demonstration_id = ?3)
             ORDER BY created_at DESC, id DESC LIMIT ?4",
            JOB.columns()
        ))
        .bind(filter.status)
        .bind(&filter.project_id)
        .bind(&filter.demonstration_id)
        .bind(limit.clamp(1, 500))
        .fetch_all(&self.read)
        .await?;
        let mut jobs = Vec::with_capacity(rows.len());
        for row in rows {
            jobs.push(self.placed(Job::from(row)).await?);
        }
        Ok(jobs)
    }

    /// Takes the oldest queued job and marks it running, atomically (two
    /// workers never get the same job).
    pub async fn claim_next_job(&self) -> Result<Option<Job>> {
        let row: Option<JobRow> = sqlx::query_as(&format!(
            "UPDATE job SET status = 'running', started_at = ?1, message = 'started',
                    log = log || ?2
             WHERE id = (SELECT id FROM job WHERE status = 'queued' ORDER BY created_at, id LIMIT 1)
             RETURNING {}",
            JOB.columns()
        ))
        .bind(now())
        .bind(log_line("started"))
        .fetch_optional(&self.write)
        .await?;
        Ok(row.map(Job::from))
    }

    /// Records a running job's progress (clamped to 0..=1) and message.
    pub async fn set_job_progress(&self, id: &str, progress: f64, message: &str) -> Result<()> {
        let progress = if progress.is_finite() {
            progress.clamp(0.0, 1.0)
        } else {
            0.0
        };
        sqlx::query("UPDATE job SET progress = ?, message = ? WHERE id = ? AND status = 'running'")
            .bind(progress)
            .bind(message)
            .bind(id)
            .execute(&self.write)
            .await?;
        Ok(())
    }

    /// Appends a line to a job's log.
    pub async fn append_job_log(&self, id: &str, line: &str) -> Result<()> {
        sqlx::query("UPDATE job SET log = log || ? WHERE id = ?")
            .bind(log_line(line))
            .bind(id)
            .execute(&self.write)
            .await?;
        Ok(())
    }

    /// Ends a running job.
    pub async fn finish_job(&self, id: &str, outcome: JobOutcome) -> Result<Job> {
        let (status, message, error, result, model_id) = match outcome {
            JobOutcome::Succeeded {
                result,
                model_id,
                message,
            } => (JobStatus::Succeeded, message, None, result, model_id),
            JobOutcome::Failed { error } => (
                JobStatus::Failed,
                "failed".to_string(),
                Some(error),
                serde_json::json!({}),
                None,
            ),
            JobOutcome::Cancelled => (
                JobStatus::Cancelled,
                "cancelled".to_string(),
                None,
                serde_json::json!({}),
                None,
            ),
        };
        let line = match &error {
            Some(e) => format!("failed: {e}"),
            None => message.clone(),
        };
        sqlx::query(
            "UPDATE job SET status = ?, message = ?, error = ?, result = ?, model_id = ?,
                    progress = CASE WHEN ? = 'succeeded' THEN 1 ELSE progress END,
                    finished_at = ?, log = log || ?
             WHERE id = ? AND status = 'running'",
        )
        .bind(status)
        .bind(&message)
        .bind(&error)
        .bind(result.to_string())
        .bind(&model_id)
        .bind(status)
        .bind(now())
        .bind(log_line(&line))
        .bind(id)
        .execute(&self.write)
        .await?;
        self.job(id).await
    }

    /// Cancels a job that has not started; a running one is left to its
    /// runner (which checks for cancellation), a finished one as it is.
    pub async fn cancel_queued_job(&self, id: &str) -> Result<Job> {
        sqlx::query(
            "UPDATE job SET status = 'cancelled', message = 'cancelled', finished_at = ?, log = log || ?
             WHERE id = ? AND status = 'queued'",
        )
        .bind(now())
        .bind(log_line("cancelled before it started"))
        .bind(id)
        .execute(&self.write)
        .await?;
        self.job(id).await
    }

    /// At start-up: jobs left running by a process that died go back to the
    /// queue (their work is redone from the start), at most
    /// [`MAX_JOB_RESTARTS`] times each; after that they fail with the reason.
    pub async fn requeue_interrupted_jobs(&self) -> Result<Requeued> {
        let failed: Vec<(String,)> = sqlx::query_as(
            "UPDATE job SET status = 'failed', finished_at = ?1, error = ?2, message = ?2,
                    log = log || ?3
             WHERE status = 'running' AND restarts >= ?4 RETURNING id",
        )
        .bind(now())
        .bind(format!(
            "the server stopped {} times while this job ran; it is not re-queued again",
            MAX_JOB_RESTARTS + 1
        ))
        .bind(log_line(
            "the server stopped while this job ran; failed, too many restarts",
        ))
        .bind(MAX_JOB_RESTARTS)
        .fetch_all(&self.write)
        .await?;
        let requeued: Vec<(String,)> = sqlx::query_as(
            "UPDATE job SET status = 'queued', progress = 0, started_at = NULL,
                    restarts = restarts + 1, message = 're-queued after a restart', log = log || ?
             WHERE status = 'running' RETURNING id",
        )
        .bind(log_line("the server stopped while this job ran; re-queued"))
        .fetch_all(&self.write)
        .await?;
        Ok(Requeued {
            requeued: requeued.into_iter().map(|(id,)| id).collect(),
            failed: failed.into_iter().map(|(id,)| id).collect(),
        })
    }
}
