//! The kinds of job the runner knows, what each needs, and the dispatch.
//!
//! - `detect-speech` (a demonstration): voice-activity detection over the
//!   demonstration's audio (or its video's audio track); each region becomes
//!   a proposed utterance with source `speech_detector`.
//! - `recognise-speech` (a demonstration): PocketSphinx over each detected
//!   region, with a word-loop grammar of the project's vocabulary; each
//!   region's words become a proposed utterance with source `recogniser`.
//!
//! A new run of either replaces the proposals its previous run left that no
//! teacher has accepted yet.

use super::{JobContext, JobError, JobSuccess, speech};

/// (kind, what it does) of every kind.
pub const KINDS: [(&str, &str); 2] = [
    (
        "detect-speech",
        "propose utterances where the demonstration's audio has speech",
    ),
    (
        "recognise-speech",
        "propose utterances with the words PocketSphinx recognises",
    ),
];

/// Checks a job request before it is queued.
pub fn validate(kind: &str, demonstration_id: Option<&str>) -> Result<(), String> {
    if !KINDS.iter().any(|(k, _)| *k == kind) {
        let known: Vec<&str> = KINDS.iter().map(|(k, _)| *k).collect();
        return Err(format!(
            "unknown job kind {kind:?}; known kinds: {}",
            known.join(", ")
        ));
    }
    if demonstration_id.is_none() {
        return Err(format!("a {kind} job needs a demonstration_id"));
    }
    Ok(())
}

/// Runs one job to its end.
pub async fn run(ctx: JobContext) -> Result<JobSuccess, JobError> {
    match ctx.job.kind.as_str() {
        "detect-speech" => speech::detect(&ctx).await,
        "recognise-speech" => speech::recognise(&ctx).await,
        other => Err(JobError::Failed(format!(
            "no runner for job kind {other:?}"
        ))),
    }
}
