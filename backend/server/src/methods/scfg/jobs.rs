//! `recognise-actions` (a project, or one demonstration): every
//! demonstration with a `detectors` stream parsed with a stochastic action
//! grammar (config `model_id`, optional `min_logprob_per_step` and
//! `demonstration_ids`); each result is stored as a parse of the
//! demonstration by the grammar.
//!
//! `estimate-scfg` (a project): the grammar's rule probabilities
//! re-estimated by inside–outside EM from those demonstrations (config
//! `model_id`, optional `iterations`, `demonstration_ids`), stored as the
//! grammar's next version.

use crate::io::export::project_demonstrations;
use crate::jobs::settings::{self, Settings, range};
use crate::jobs::{JobContext, JobError, JobSuccess};
use crate::methods::scfg::grammar::DETECTORS_STREAM;
use crate::methods::scfg::studio::{
    GrammarBody, SCFG_KIND, detector_rows, grammar_model, recognise,
};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use taskstudio_learn::parse::{EarleyGrammar, EmConfig, Observations, RecognitionConfig, estimate};
use taskstudio_storage::NewModel;
use utoipa::ToSchema;

/// The settings of `recognise-actions`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct RecogniseConfig {
    /// The grammar (`scfg` model) to parse with.
    model_id: String,
    /// The recognition threshold (default −3).
    #[schema(minimum = -1000, maximum = 0)]
    min_logprob_per_step: Option<f64>,
    /// Only these demonstrations (default: all of the project's).
    #[schema(max_items = 10000)]
    demonstration_ids: Option<Vec<String>>,
}

impl Settings for RecogniseConfig {
    fn check(&self) -> Result<(), String> {
        range("min_logprob_per_step", self.min_logprob_per_step, -1e3, 0.0)?;
        settings::selection(&self.demonstration_ids)
    }
}

pub(crate) fn check_recognise(config: &serde_json::Value) -> Result<(), String> {
    settings::read::<RecogniseConfig>(config).map(drop)
}

fn failed(e: impl std::fmt::Display) -> JobError {
    JobError::Failed(e.to_string())
}

/// The demonstrations a job works on: its own, or the project's (or a selection of them).
async fn targets(
    ctx: &JobContext,
    only: Option<&[String]>,
) -> Result<Vec<(String, String)>, JobError> {
    if let Some(id) = &ctx.job.demonstration_id {
        let d = ctx.store.demonstration(id).await?;
        return Ok(vec![(d.id, d.name)]);
    }
    let project = ctx.job.project_id.as_deref().unwrap_or_default();
    let refs = project_demonstrations(&ctx.store, project, only)
        .await
        .map_err(failed)?;
    Ok(refs.into_iter().map(|d| (d.id, d.name)).collect())
}

pub async fn recognise_actions(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let c: RecogniseConfig = settings::read(&ctx.job.config).map_err(failed)?;
    let recognition = RecognitionConfig {
        min_logprob_per_step: c
            .min_logprob_per_step
            .unwrap_or(RecognitionConfig::default().min_logprob_per_step),
    };
    let model = grammar_model(&ctx.store, &c.model_id)
        .await
        .map_err(|e| failed(e.message()))?;
    let g = Arc::new(EarleyGrammar::new(&model.grammar, true).map_err(failed)?);
    let demos = targets(ctx, c.demonstration_ids.as_deref()).await?;
    let (mut recognised, mut failed_count, mut without) = (0, 0, 0);
    let mut parse_ids = Vec::new();
    for (i, (id, name)) in demos.iter().enumerate() {
        ctx.check()?;
        ctx.progress(
            i as f64 / demos.len().max(1) as f64,
            &format!("parsing {name}"),
        )
        .await;
        let Some(result) = recognise(&ctx.store, id, g.clone(), recognition)
            .await
            .map_err(|e| failed(e.message()))?
        else {
            without += 1;
            continue;
        };
        if result.parse.recognised {
            recognised += 1;
        } else {
            failed_count += 1;
        }
        let mut tx = ctx.store.write(&format!("job:{}", ctx.job.id)).await?;
        let stored = tx
            .create_parse(
                id,
                &c.model_id,
                Some(&ctx.job.id),
                &serde_json::to_value(&result).map_err(|e| failed(e.to_string()))?,
            )
            .await?;
        tx.commit().await?;
        parse_ids.push(stored.id);
    }
    if parse_ids.is_empty() {
        return Err(failed(format!(
            "none of the {} demonstration(s) has a {DETECTORS_STREAM} stream to recognise",
            demos.len()
        )));
    }
    JobSuccess::new(
        format!(
            "{recognised} recognised, {failed_count} not recognised, {without} without detectors"
        ),
        &RecogniseActionsResult {
            recognised,
            not_recognised: failed_count,
            without_detectors: without,
            parse_ids,
        },
        None,
    )
}

/// What `recognise-actions` found.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct RecogniseActionsResult {
    recognised: usize,
    not_recognised: usize,
    /// Demonstrations without a `detectors` stream (skipped).
    without_detectors: usize,
    /// The stored recognitions (`GET /parses/{id}`).
    parse_ids: Vec<String>,
}

/// What `estimate-scfg` stored.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct EstimateResult {
    /// The re-estimated grammar, the next version.
    model_id: String,
    /// ln likelihood of the demonstrations after each iteration.
    log_likelihoods: Vec<f64>,
}

/// The settings of `estimate-scfg`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct EstimateConfig {
    /// The grammar (`scfg` model) to re-estimate.
    model_id: String,
    /// EM iterations at most (default 20).
    #[schema(minimum = 1, maximum = 200)]
    iterations: Option<usize>,
    /// Only these demonstrations (default: all of the project's).
    #[schema(max_items = 10000)]
    demonstration_ids: Option<Vec<String>>,
}

impl Settings for EstimateConfig {
    fn check(&self) -> Result<(), String> {
        range("iterations", self.iterations, 1, 200)?;
        settings::selection(&self.demonstration_ids)
    }
}

pub(crate) fn check_estimate(config: &serde_json::Value) -> Result<(), String> {
    settings::read::<EstimateConfig>(config).map(drop)
}

pub async fn estimate_scfg(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let c: EstimateConfig = settings::read(&ctx.job.config).map_err(failed)?;
    let model = grammar_model(&ctx.store, &c.model_id)
        .await
        .map_err(|e| failed(e.message()))?;
    let g = EarleyGrammar::new(&model.grammar, false).map_err(failed)?;
    let demos = targets(ctx, c.demonstration_ids.as_deref()).await?;
    let mut inputs = Vec::new();
    let mut used = Vec::new();
    for (i, (id, _)) in demos.iter().enumerate() {
        ctx.check()?;
        ctx.progress(
            0.1 * i as f64 / demos.len().max(1) as f64,
            "reading the detectors",
        )
        .await;
        let Some((_, rows)) = detector_rows(&ctx.store, id, &g)
            .await
            .map_err(|e| failed(e.message()))?
        else {
            continue;
        };
        inputs.push(Observations::Weights(rows));
        used.push(id.clone());
    }
    if inputs.is_empty() {
        return Err(failed(
            "no demonstration has a detectors stream to learn from",
        ));
    }
    let config = EmConfig {
        iterations: c.iterations.unwrap_or(EmConfig::default().iterations),
        ..EmConfig::default()
    };
    let grammar = model.grammar.clone();
    let iterations = config.iterations;
    let (tx_progress, mut rx_progress) = tokio::sync::mpsc::unbounded_channel();
    let cancelled = ctx.clone();
    let work = tokio::task::spawn_blocking(move || {
        estimate(&grammar, &inputs, &config, &mut |i, ll| {
            let _ = tx_progress.send((i, ll));
            !cancelled.should_stop()
        })
    });
    while let Some((i, ll)) = rx_progress.recv().await {
        ctx.progress(
            0.1 + 0.85 * i as f64 / iterations as f64,
            &format!("iteration {i}: log-likelihood {ll:.3}"),
        )
        .await;
    }
    let result = work
        .await
        .map_err(|e| failed(format!("estimation crashed: {e}")))?
        .map_err(failed)?;
    ctx.check()?;
    let text = format!(
        "# Re-estimated by EM from {} demonstration(s) (v{} of this grammar).\n{}",
        result.parsed,
        model.model.summary.version,
        result.grammar.to_text()
    );
    let project = model.model.summary.project_id.clone();
    let mut tx = ctx.store.write(&format!("job:{}", ctx.job.id)).await?;
    let stored = tx
        .create_model(
            &project,
            NewModel {
                kind: SCFG_KIND.into(),
                parent_id: Some(c.model_id.clone()),
                config: serde_json::json!({"estimated": true, "iterations": iterations}),
                body: serde_json::to_value(GrammarBody {
                    text,
                    grammar: result.grammar.clone(),
                })
                .map_err(|e| failed(e.to_string()))?,
                metrics: serde_json::json!({
                    "log_likelihoods": result.log_likelihoods,
                    "parsed": result.parsed,
                    "total": result.total,
                    "rules": result.grammar.rules.len(),
                }),
                training_data: serde_json::json!({"demonstration_ids": used}),
                occurrences: serde_json::json!([]),
            },
        )
        .await?;
    tx.commit().await?;
    let first = result.log_likelihoods.first().copied().unwrap_or_default();
    let last = result.log_likelihoods.last().copied().unwrap_or_default();
    JobSuccess::new(
        format!(
            "re-estimated from {} of {} demonstration(s): log-likelihood {first:.3} → {last:.3}",
            result.parsed, result.total
        ),
        &EstimateResult {
            model_id: stored.id.clone(),
            log_likelihoods: result.log_likelihoods.clone(),
        },
        Some(stored.id),
    )
}
