//! The kinds of job the runner knows, what each needs, and the dispatch.
//!
//! - `detect-speech` (a demonstration): voice-activity detection over the
//!   demonstration's audio (or its video's audio track); each region becomes
//!   a proposed utterance with source `speech_detector`.
//! - `recognise-speech` (a demonstration): PocketSphinx over each detected
//!   region, with a word-loop grammar of the project's vocabulary; each
//!   region's words become a proposed utterance with source `recogniser`.
//!
//! - `learn-aog` (a project): an And-Or graph from its demonstrations (config:
//!   λ, threshold, min support, beam, a similarity project, a selection),
//!   stored as the project's next model; the job's `model_id` names it.
//! - `parse` (a demonstration): parsed with an AoG model (config `model_id`,
//!   `k`); the parse is stored, and the job's result names it (`parse_id`).
//! - `cross-validate` (a project): fold by fold, learn from the rest and
//!   parse the fold; the result has primitive MED and complex P/R/F.
//! - `recognise-actions` (a project or a demonstration): each
//!   demonstration's `detectors` stream parsed with a stochastic action
//!   grammar (config `model_id`); the recognitions are stored as parses.
//! - `estimate-scfg` (a project): a grammar's rule probabilities
//!   re-estimated by EM from the detectors, stored as its next version.
//! - `segment-glove` (a project): the glove demonstrations segmented and
//!   labelled without supervision (ACA, then k-means over the segments'
//!   DTAK), written as the `events` tier.
//! - `learn-taog` (a project): a T-AOG induced from the `events` tier,
//!   stored as a `taog` model, and the labels annealed under it as the
//!   `events_taog` tier.
//! - `compute-peaks` (a demonstration): the waveform peaks of its media,
//!   cached for the editor; queued on every media upload so long media is
//!   decoded once, in the background.
//!
//! A new run of a speech job replaces the proposals its previous run left
//! that no teacher has accepted yet.

use super::{JobContext, JobError, JobSuccess, speech};
use crate::methods::aog::{learn_jobs as learn, parse_job as parse};
use crate::methods::scfg::jobs as recognise;
use crate::methods::taog::jobs as taog;

/// (kind, what it does) of every kind.
pub const KINDS: [(&str, &str); 10] = [
    (
        "detect-speech",
        "propose utterances where the demonstration's audio has speech",
    ),
    (
        "recognise-speech",
        "propose utterances with the words PocketSphinx recognises",
    ),
    (
        "compute-peaks",
        "compute and cache the waveform of the demonstration's media",
    ),
    (
        "learn-aog",
        "learn an And-Or graph from the project's demonstrations and store it as a model",
    ),
    (
        "parse",
        "parse the demonstration with an AoG model (config: model_id) and store the parse",
    ),
    (
        "cross-validate",
        "learn and parse fold by fold; report primitive MED and complex-action F",
    ),
    (
        "recognise-actions",
        "recognise the action of each demonstration's detectors with a grammar (config: model_id)",
    ),
    (
        "estimate-scfg",
        "re-estimate a grammar's rule probabilities by EM from the detectors (config: model_id)",
    ),
    (
        "segment-glove",
        "segment and label the glove demonstrations without supervision (the events tier)",
    ),
    (
        "learn-taog",
        "induce a T-AOG from the events tier and refine the labels with it (the events_taog tier)",
    ),
];

/// Checks a job request before it is queued: the kind, what it runs on,
/// and every setting of `config` against its documented range.
pub fn validate(
    kind: &str,
    project_id: Option<&str>,
    demonstration_id: Option<&str>,
    config: &serde_json::Value,
) -> Result<(), String> {
    if !KINDS.iter().any(|(k, _)| *k == kind) {
        let known: Vec<&str> = KINDS.iter().map(|(k, _)| *k).collect();
        return Err(format!(
            "unknown job kind {kind:?}; known kinds: {}",
            known.join(", ")
        ));
    }
    if matches!(
        kind,
        "learn-aog" | "cross-validate" | "estimate-scfg" | "segment-glove" | "learn-taog"
    ) {
        if project_id.is_none() {
            return Err(format!("a {kind} job needs a project_id"));
        }
    } else if kind == "recognise-actions" {
        if project_id.is_none() && demonstration_id.is_none() {
            return Err(format!(
                "a {kind} job needs a project_id or a demonstration_id"
            ));
        }
    } else if demonstration_id.is_none() {
        return Err(format!("a {kind} job needs a demonstration_id"));
    }
    check_config(kind, config)
}

/// The settings of each kind, checked as the job will read them.
fn check_config(kind: &str, config: &serde_json::Value) -> Result<(), String> {
    match kind {
        "detect-speech" | "recognise-speech" => speech::check(config),
        "learn-aog" | "cross-validate" => learn::check(config),
        "parse" => parse::check(config),
        "recognise-actions" => recognise::check_recognise(config),
        "estimate-scfg" => recognise::check_estimate(config),
        "segment-glove" => taog::check_segment(config),
        "learn-taog" => taog::check_learn(config),
        // compute-peaks has no settings.
        _ => super::settings::read::<NoSettings>(config).map(drop),
    }
}

/// A kind without settings takes `{}` or nothing.
#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct NoSettings {}

impl super::settings::Settings for NoSettings {
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
}

/// Runs one job to its end.
pub async fn run(ctx: JobContext) -> Result<JobSuccess, JobError> {
    match ctx.job.kind.as_str() {
        "detect-speech" => speech::detect(&ctx).await,
        "recognise-speech" => speech::recognise(&ctx).await,
        "compute-peaks" => compute_peaks(&ctx).await,
        "learn-aog" => learn::learn(&ctx).await,
        "cross-validate" => learn::cross_validate(&ctx).await,
        "parse" => parse::run(&ctx).await,
        "recognise-actions" => recognise::recognise_actions(&ctx).await,
        "estimate-scfg" => recognise::estimate_scfg(&ctx).await,
        "segment-glove" => taog::segment_glove(&ctx).await,
        "learn-taog" => taog::learn_taog(&ctx).await,
        other => Err(JobError::Failed(format!(
            "no runner for job kind {other:?}"
        ))),
    }
}

/// `compute-peaks`: every medium of the demonstration, at the editor's rate.
async fn compute_peaks(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let id = ctx.job.demonstration_id.as_deref().unwrap_or_default();
    let demo = ctx.store.demonstration(id).await?;
    let media: Vec<_> = [demo.video, demo.audio].into_iter().flatten().collect();
    let mut done = Vec::new();
    for (i, m) in media.iter().enumerate() {
        ctx.check()?;
        ctx.progress(i as f64 / media.len().max(1) as f64, "decoding the audio")
            .await;
        let has_audio = m.probe.as_ref().is_none_or(|p| p.has_audio);
        if !has_audio {
            continue;
        }
        let peaks = crate::io::media_probe::peaks(
            &ctx.store,
            &m.sha256,
            crate::io::media_probe::EDITOR_PEAKS_PER_SECOND,
        )
        .await
        .map_err(|e| JobError::Failed(e.message()))?;
        done.push(serde_json::json!({"sha256": m.sha256, "peaks": peaks.len()}));
    }
    Ok(JobSuccess {
        message: format!("{} waveform(s) cached", done.len()),
        result: serde_json::json!({"media": done}),
        model_id: None,
    })
}
