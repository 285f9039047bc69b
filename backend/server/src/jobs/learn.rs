//! `learn-aog`: an And-Or graph learned from a project's demonstrations (or a
//! selection of them), stored as the project's next immutable `aog` model.

use super::{JobContext, JobError, JobSuccess};
use crate::learning::{LearnInput, learn_aog, store_aog_model};
use serde::Deserialize;
use taskstudio_learn::aog::{AogConfig, InductionConfig, SimilarityConfig, SimilarityKind};

/// The job's settings; every field has the learner's default.
#[derive(Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct LearnConfig {
    /// λ of h(A): 0.5 "tight", 0 "loose".
    lambda: f64,
    /// Stop when no candidate's h(A) reaches this.
    threshold: f64,
    min_support: usize,
    beam: usize,
    cluster_threshold: f64,
    /// Distance similarity's bandwidth (z units).
    bandwidth: f64,
    /// Learn the "same status?" model from this project's `status` labels
    /// (the paper's separate set) instead of using a plain distance.
    similarity_project_id: Option<String>,
    /// Only these demonstrations (default: all of the project's).
    demonstration_ids: Option<Vec<String>>,
    /// The model this one refines (e.g. after corrections).
    parent_model_id: Option<String>,
}

impl Default for LearnConfig {
    fn default() -> Self {
        let a = AogConfig::default();
        LearnConfig {
            lambda: a.induction.lambda,
            threshold: a.induction.threshold,
            min_support: a.induction.min_support,
            beam: a.induction.beam_width,
            cluster_threshold: a.cluster_threshold,
            bandwidth: SimilarityConfig::default().bandwidth,
            similarity_project_id: None,
            demonstration_ids: None,
            parent_model_id: None,
        }
    }
}

pub async fn learn(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let c: LearnConfig = if ctx.job.config.is_null() {
        LearnConfig::default()
    } else {
        serde_json::from_value(ctx.job.config.clone())
            .map_err(|e| JobError::Failed(format!("bad job config: {e}")))?
    };
    let project = ctx
        .job
        .project_id
        .clone()
        .ok_or_else(|| JobError::Failed("a learn-aog job needs a project_id".into()))?;
    ctx.progress(0.05, "reading the demonstrations").await;
    let mut training = LearnInput::from_project(&ctx.store, &project).await?;
    if let Some(ids) = &c.demonstration_ids {
        training.retain(|id| ids.iter().any(|x| x == id));
        if training.demonstrations.is_empty() {
            return Err(JobError::Failed(
                "none of demonstration_ids is a usable demonstration of the project".into(),
            ));
        }
    }
    let similarity_set = match &c.similarity_project_id {
        Some(p) => Some(LearnInput::from_project(&ctx.store, p).await?),
        None => None,
    };
    ctx.check()?;
    let similarity = SimilarityConfig {
        kind: if similarity_set.is_some() {
            SimilarityKind::Learned
        } else {
            SimilarityKind::Distance
        },
        bandwidth: c.bandwidth,
        ..SimilarityConfig::default()
    };
    let config = AogConfig {
        cluster_threshold: c.cluster_threshold,
        induction: InductionConfig {
            lambda: c.lambda,
            threshold: c.threshold,
            min_support: c.min_support,
            beam_width: c.beam,
            ..InductionConfig::default()
        },
    };
    ctx.progress(0.2, "clustering states and inducing the graph")
        .await;
    let (training, g) = tokio::task::spawn_blocking(move || {
        let g = learn_aog(&training, similarity_set.as_ref(), &similarity, &config);
        (training, g.map(|g| (g, similarity, config)))
    })
    .await
    .map_err(|e| JobError::Failed(format!("learning crashed: {e}")))?;
    let (g, similarity, config) = g?;
    ctx.check()?;
    ctx.progress(0.9, "storing the model").await;
    let summary = crate::commands::describe(&g);
    let stored = store_aog_model(
        &ctx.store,
        &format!("job:{}", ctx.job.id),
        &project,
        &training,
        serde_json::json!({"similarity": similarity, "aog": config}),
        &g,
        c.parent_model_id,
    )
    .await?;
    Ok(JobSuccess {
        result: serde_json::json!({"model_id": stored.id, "version": stored.version, "summary": summary}),
        model_id: Some(stored.id),
        message: format!("learned aog v{}: {summary}", stored.version),
    })
}
