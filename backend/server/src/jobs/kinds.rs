//! The registry of job kinds: each [`JobKind`] says what it does, what it
//! runs on, how its settings are checked at the door and how it runs. The
//! kinds no method owns are here (speech and waveform peaks); each method
//! lists its own in `methods::<m>::JOB_KINDS`, and [`all`] chains them in
//! the order the API document lists them.
//!
//! - `detect-speech` (a demonstration): voice-activity detection over the
//!   demonstration's audio (or its video's audio track); each region becomes
//!   a proposed utterance with source `speech_detector`.
//! - `recognise-speech` (a demonstration): PocketSphinx over each detected
//!   region, with a word-loop grammar of the project's vocabulary; each
//!   region's words become a proposed utterance with source `recogniser`.
//! - `compute-peaks` (a demonstration): the waveform peaks of its media,
//!   cached for the editor; queued on every media upload so long media is
//!   decoded once, in the background.
//!
//! A new run of a speech job replaces the proposals its previous run left
//! that no teacher has accepted yet.

use super::{JobContext, JobError, JobSuccess, speech};
use std::future::Future;
use std::pin::Pin;
use utoipa::openapi::{RefOr, Schema};

/// A running job's work, borrowing its context.
pub type JobFuture<'a> = Pin<Box<dyn Future<Output = Result<JobSuccess, JobError>> + Send + 'a>>;

/// What a kind of job runs on: the body of `POST /jobs` must name it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunsOn {
    Project,
    Demonstration,
    ProjectOrDemonstration,
}

/// One kind of job.
#[derive(Debug)]
pub struct JobKind {
    /// The `kind` of `POST /jobs`.
    pub name: &'static str,
    /// What it does, in a line.
    pub about: &'static str,
    pub runs_on: RunsOn,
    /// Its settings, read and checked as the job will read them (the error
    /// names the setting).
    pub check: fn(&serde_json::Value) -> Result<(), String>,
    pub run: for<'a> fn(&'a JobContext) -> JobFuture<'a>,
    /// The schema of its `config` (the type `check` reads), for the API document.
    pub config: SchemaOf,
    /// The schema of its `result` once it succeeded.
    pub result: SchemaOf,
}

/// Adds a type's schema (and those it refers to) to a document's list and
/// names it: [`schema`]`::<T>`.
pub type SchemaOf = fn(&mut Vec<(String, RefOr<Schema>)>) -> String;

/// [`SchemaOf`] for `T`.
pub fn schema<T: utoipa::ToSchema>(out: &mut Vec<(String, RefOr<Schema>)>) -> String {
    T::schemas(out);
    out.push((T::name().into_owned(), T::schema()));
    T::name().into_owned()
}

/// The kinds no method owns.
const SHARED: &[JobKind] = &[
    JobKind {
        name: "detect-speech",
        about: "propose utterances where the demonstration's audio has speech",
        runs_on: RunsOn::Demonstration,
        check: speech::check,
        run: |ctx| Box::pin(speech::detect(ctx)),
        config: schema::<speech::DetectConfig>,
        result: schema::<speech::DetectSpeechResult>,
    },
    JobKind {
        name: "recognise-speech",
        about: "propose utterances with the words PocketSphinx recognises",
        runs_on: RunsOn::Demonstration,
        check: speech::check,
        run: |ctx| Box::pin(speech::recognise(ctx)),
        config: schema::<speech::DetectConfig>,
        result: schema::<speech::RecogniseSpeechResult>,
    },
    JobKind {
        name: "compute-peaks",
        about: "compute and cache the waveform of the demonstration's media",
        runs_on: RunsOn::Demonstration,
        check: no_settings,
        run: |ctx| Box::pin(compute_peaks(ctx)),
        config: schema::<NoSettings>,
        result: schema::<PeaksResult>,
    },
];

/// Every kind: the shared ones, then each method's, in the order of
/// `methods::job_kinds` (the order the API document's enum shows).
pub fn all() -> impl Iterator<Item = &'static JobKind> {
    SHARED
        .iter()
        .chain(crate::methods::job_kinds().into_iter().flatten())
}

/// The kind named `name`.
pub fn find(name: &str) -> Option<&'static JobKind> {
    all().find(|k| k.name == name)
}

/// Checks a job request before it is queued: the kind, what it runs on,
/// and every setting of `config` against its documented range.
pub fn validate(
    kind: &str,
    project_id: Option<&str>,
    demonstration_id: Option<&str>,
    config: &serde_json::Value,
) -> Result<(), String> {
    let Some(found) = find(kind) else {
        let known: Vec<&str> = all().map(|k| k.name).collect();
        return Err(format!(
            "unknown job kind {kind:?}; known kinds: {}",
            known.join(", ")
        ));
    };
    let named = match found.runs_on {
        RunsOn::Project => project_id.is_some(),
        RunsOn::Demonstration => demonstration_id.is_some(),
        RunsOn::ProjectOrDemonstration => project_id.is_some() || demonstration_id.is_some(),
    };
    if !named {
        return Err(match found.runs_on {
            RunsOn::Project => format!("a {kind} job needs a project_id"),
            RunsOn::Demonstration => format!("a {kind} job needs a demonstration_id"),
            RunsOn::ProjectOrDemonstration => {
                format!("a {kind} job needs a project_id or a demonstration_id")
            }
        });
    }
    (found.check)(config)
}

/// Runs one job to its end.
pub async fn run(ctx: JobContext) -> Result<JobSuccess, JobError> {
    match find(&ctx.job.kind) {
        Some(kind) => (kind.run)(&ctx).await,
        None => Err(JobError::Failed(format!(
            "no runner for job kind {:?}",
            ctx.job.kind
        ))),
    }
}

/// The settings check of a kind that has none: `{}` or nothing.
fn no_settings(config: &serde_json::Value) -> Result<(), String> {
    super::settings::read::<NoSettings>(config).map(drop)
}

/// A kind without settings takes `{}` or nothing.
#[derive(Debug, serde::Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
struct NoSettings {}

impl super::settings::Settings for NoSettings {
    fn check(&self) -> Result<(), String> {
        Ok(())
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
        done.push(CachedPeaks {
            sha256: m.sha256.clone(),
            peaks: peaks.len(),
        });
    }
    JobSuccess::new(
        format!("{} waveform(s) cached", done.len()),
        &PeaksResult { media: done },
        None,
    )
}

/// What `compute-peaks` cached.
#[derive(Debug, serde::Serialize, utoipa::ToSchema)]
struct PeaksResult {
    media: Vec<CachedPeaks>,
}

/// One medium's cached waveform.
#[derive(Debug, serde::Serialize, utoipa::ToSchema)]
struct CachedPeaks {
    sha256: String,
    /// How many peaks (min/max pairs) it holds.
    peaks: usize,
}
