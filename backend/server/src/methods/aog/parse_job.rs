//! `parse`: one demonstration parsed with a chosen AoG model (config
//! `model_id`, optional `k` and `temperature`); the parse is stored and the
//! job's result names it (`parse_id`).

use crate::jobs::settings::{self, Settings, range};
use crate::jobs::{JobContext, JobError, JobSuccess};
use crate::methods::aog::learning::{ParseInput, describe_parse, parse_input};
use serde::Deserialize;
use taskstudio_learn::parse::{Lattice, ParseConfig, parse};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ParseJobConfig {
    model_id: String,
    k: Option<usize>,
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
        .create_parse(&demo_id, &c.model_id, Some(&ctx.job.id), &described)
        .await?;
    tx.commit().await?;
    let partial = described["partial"].as_bool().unwrap_or(true);
    Ok(JobSuccess {
        message: if partial {
            "parsed (partial: the model does not cover the whole demonstration)".into()
        } else {
            "parsed".into()
        },
        result: serde_json::json!({"parse_id": stored.id, "partial": partial}),
        model_id: None,
    })
}
