//! `parse`: one demonstration parsed with a chosen AoG model (config
//! `model_id`, optional `k` and `temperature`); the parse is stored and the
//! job's result names it (`parse_id`).

use crate::jobs::settings::{self, Settings, range};
use crate::jobs::{JobContext, JobError, JobSuccess};
use crate::methods::aog::learning::{ParseInput, parse_input};
use crate::methods::aog::parse_body::describe_parse;
use serde::{Deserialize, Serialize};
use taskstudio_learn::parse::{Lattice, ParseConfig, parse};
use utoipa::ToSchema;

/// The settings of `parse`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub(crate) struct ParseJobConfig {
    /// The AoG model to parse with.
    model_id: String,
    /// Hypotheses per observation (default 10).
    #[schema(minimum = 1, maximum = 50)]
    k: Option<usize>,
    /// The softness of the state likelihoods (default 0.2).
    #[schema(minimum = 0.001, maximum = 1000)]
    temperature: Option<f64>,
}

impl Settings for ParseJobConfig {
    fn check(&self) -> Result<(), String> {
        range("k", self.k, 1, 50)?;
        range("temperature", self.temperature, 1e-3, 1e3)
    }
}

pub(crate) fn check(config: &serde_json::Value) -> Result<(), String> {
    settings::read::<ParseJobConfig>(config).map(drop)
}

pub async fn run(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let c: ParseJobConfig = settings::read(&ctx.job.config).map_err(JobError::Failed)?;
    let demo_id = ctx.job.demonstration_id.clone().unwrap_or_default();
    ctx.progress(0.05, "reading the model and the demonstration")
        .await;
    let ParseInput { g, states, t_ms } = parse_input(&ctx.store, &demo_id, &c.model_id)
        .await
        .map_err(|e| JobError::Failed(e.message()))?;
    let defaults = ParseConfig::default();
    let config = ParseConfig {
        k: c.k.unwrap_or(defaults.k),
        temperature: c.temperature.unwrap_or(defaults.temperature),
        ..defaults
    };
    ctx.check()?;
    ctx.progress(0.2, &format!("parsing {} states", states.len()))
        .await;
    let described = tokio::task::spawn_blocking(move || {
        let lattice = Lattice::from_states(&g.states, &states, config.k, config.temperature);
        let result = parse(&g, &lattice, &config);
        describe_parse(&g, &result, &t_ms)
    })
    .await
    .map_err(|e| JobError::Failed(format!("parsing crashed: {e}")))?;
    ctx.check()?;
    let mut tx = ctx.store.write(&format!("job:{}", ctx.job.id)).await?;
    let stored = tx
        .create_parse(
            &demo_id,
            &c.model_id,
            Some(&ctx.job.id),
            &serde_json::to_value(&described).map_err(|e| JobError::Failed(e.to_string()))?,
        )
        .await?;
    tx.commit().await?;
    let partial = described.partial;
    JobSuccess::new(
        if partial {
            "parsed (partial: the model does not cover the whole demonstration)".into()
        } else {
            "parsed".into()
        },
        &ParseJobResult {
            parse_id: stored.id,
            partial,
        },
        None,
    )
}

/// What `parse` stored.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct ParseJobResult {
    /// The parse (`GET /parses/{id}`).
    parse_id: String,
    /// The model does not cover the whole demonstration.
    partial: bool,
}
