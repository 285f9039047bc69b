//! The logic-words method's storage glue: the `rnn` model body (the model
//! file of `learn::rnn::format`, the task and its vocabulary, the loss
//! curve and the job's scores), and finding a project's newest one.

use crate::http::error::{ApiError, ApiResult};
use serde::{Deserialize, Serialize};
use taskstudio_datasets::logic_words::Task;
use taskstudio_learn::rnn::{Lstm, ModelFile};
use taskstudio_storage::{Model, ModelSummary, PageRequest, Store};
use utoipa::ToSchema;

/// The model kind of a logic-words LSTM.
pub const RNN_KIND: &str = "rnn";

/// An `rnn` model as stored.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[schema(as = RnnBody)]
pub struct RnnBody {
    /// The task it was trained on: `flag` or `bell`.
    pub task: String,
    /// The words of its input vector, in order.
    pub vocabulary: Vec<String>,
    /// The weights, in the format `taskstudio rnn export` writes.
    pub model: ModelFile,
    /// `[update, loss]` pairs, every 50 updates.
    pub loss: Vec<[f64; 2]>,
    /// Per situation type: the share of closed-loop trials that succeeded
    /// (§3.3, §4.3), and how many situations were appropriately learned;
    /// for the bell task also the median RMSE of a miss and Table 2's choices.
    pub scores: serde_json::Value,
    /// The memory cells after each instruction of fresh runs, on their first
    /// two principal components (Figs. 6–9, 14); absent in older models.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pca: Option<CellPca>,
}

/// Memory-cell states on their first two principal components.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct CellPca {
    /// The variance along each component.
    pub variance: [f64; 2],
    pub points: Vec<CellPoint>,
}

/// One instruction's memory cells, projected.
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
pub struct CellPoint {
    pub x: f64,
    pub y: f64,
    /// The instruction's words, e.g. `red and blue up true`.
    pub words: String,
    /// Its type: `one`, `and`, `or_unique`, `or_ambiguous` (flag);
    /// `one`, `and`, `or`, `not` (bell).
    pub kind: String,
    /// The flags, `left-right` (flag), or the bells, `left-centre-right`
    /// (bell). Models stored before the bell task call it `flags`, and
    /// `GET /models/{id}` returns their bodies as stored.
    #[serde(alias = "flags")]
    pub arrangement: String,
    /// The posture it was heard in, e.g. `UD` (flag); `home` (bell).
    pub posture: String,
    /// The bell task's action then taken, e.g. `left hand → left bell`, or
    /// `missed`; absent for the flag task.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action: Option<String>,
}

impl RnnBody {
    /// The body of a stored model, checked (the weights' shapes too).
    pub fn of(model: &Model) -> ApiResult<(RnnBody, Lstm)> {
        let body: RnnBody = serde_json::from_value(model.body.clone()).map_err(|e| {
            ApiError::internal(format!(
                "model {} is not an rnn body: {e}",
                model.summary.id
            ))
        })?;
        let lstm = Lstm::try_from(&body.model)
            .map_err(|e| ApiError::internal(format!("model {}: {e}", model.summary.id)))?;
        Ok((body, lstm))
    }
}

/// The task a model was trained on: its job's `task` setting (absent: the flag task).
pub fn task_of(summary: &ModelSummary) -> Option<Task> {
    match summary.config.get("task").and_then(|t| t.as_str()) {
        None => Some(Task::Flag),
        Some(key) => Task::from_key(key),
    }
}

/// The project's newest `rnn` model (of `task`, when given), or 404 saying
/// how to make one.
pub async fn newest_rnn(store: &Store, project_id: &str, task: Option<Task>) -> ApiResult<Model> {
    let summary = newest_rnn_summary(store, project_id, task).await?;
    Ok(store.model(&summary.id).await?)
}

/// [`newest_rnn`] without the body (its weights).
pub async fn newest_rnn_summary(
    store: &Store,
    project_id: &str,
    task: Option<Task>,
) -> ApiResult<ModelSummary> {
    let mut page = PageRequest {
        cursor: None,
        limit: Some(500),
    };
    loop {
        let models = store.models(project_id, &page).await?;
        let found = models
            .items
            .into_iter()
            .find(|m| m.kind == RNN_KIND && (task.is_none() || task_of(m) == task));
        if let Some(found) = found {
            return Ok(found);
        }
        match models.next_cursor {
            Some(next) => page.cursor = Some(next),
            None => {
                let of = task.map_or(String::new(), |t| format!(" of the {} task", t.key()));
                return Err(ApiError::not_found(format!(
                    "project {project_id} has no rnn model{of} yet: train one (a train-rnn job)"
                )));
            }
        }
    }
}
