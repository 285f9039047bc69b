//! The speech jobs: voice-activity detection and PocketSphinx recognition
//! over a demonstration's audio, written back as proposed utterances.

use super::recogniser::{Heard, RATE, Recogniser, words_of};
use super::settings::{self, Settings, range};
use super::{JobContext, JobError, JobSuccess};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use taskstudio_datasets::audio::{self, SpeechRegion, VadConfig};
use taskstudio_storage::{NewUtterance, UtteranceSource};
use utoipa::ToSchema;

/// The settings of `detect-speech` and `recognise-speech`: each overrides
/// the detector's default.
#[derive(Debug, Default, Deserialize, ToSchema)]
#[serde(default, deny_unknown_fields)]
pub(crate) struct DetectConfig {
    /// How far above the noise floor speech lies (dB).
    #[schema(minimum = 0, maximum = 60)]
    margin_db: Option<f64>,
    /// The shortest speech region (ms).
    #[schema(minimum = 0, maximum = 60000)]
    min_speech_ms: Option<u32>,
    /// The shortest pause that splits two regions (ms).
    #[schema(minimum = 0, maximum = 60000)]
    min_silence_ms: Option<u32>,
    /// Added before and after each region (ms).
    #[schema(minimum = 0, maximum = 10000)]
    padding_ms: Option<u32>,
    /// recognise-speech only: words to add to the project's vocabulary
    /// (each at most 64 characters).
    #[schema(max_items = 1000)]
    words: Vec<String>,
}

impl Settings for DetectConfig {
    fn check(&self) -> Result<(), String> {
        range("margin_db", self.margin_db, 0.0, 60.0)?;
        range("min_speech_ms", self.min_speech_ms, 0, 60_000)?;
        range("min_silence_ms", self.min_silence_ms, 0, 60_000)?;
        range("padding_ms", self.padding_ms, 0, 10_000)?;
        range("words (how many)", Some(self.words.len()), 0, 1_000)?;
        match self.words.iter().find(|w| w.chars().count() > 64) {
            Some(w) => Err(format!("config.words: {w:?} is longer than 64 characters")),
            None => Ok(()),
        }
    }
}

pub(crate) fn check(config: &serde_json::Value) -> Result<(), String> {
    settings::read::<DetectConfig>(config).map(drop)
}

impl DetectConfig {
    fn parse(config: &serde_json::Value) -> Result<DetectConfig, JobError> {
        settings::read(config).map_err(JobError::Failed)
    }

    fn vad(&self) -> VadConfig {
        let d = VadConfig::default();
        VadConfig {
            margin_db: self.margin_db.unwrap_or(d.margin_db),
            min_speech_ms: self.min_speech_ms.unwrap_or(d.min_speech_ms),
            min_silence_ms: self.min_silence_ms.unwrap_or(d.min_silence_ms),
            padding_ms: self.padding_ms.unwrap_or(d.padding_ms),
            ..d
        }
    }
}

/// Decodes the demonstration's audio (its audio file, else its video's
/// audio track) to 16 kHz mono WAV at `out` with ffmpeg.
async fn decode_audio(ctx: &JobContext, out: &Path) -> Result<(), JobError> {
    let id = ctx.job.demonstration_id.as_deref().unwrap_or_default();
    let demo = ctx.store.demonstration(id).await?;
    let media = demo.audio.or(demo.video).ok_or_else(|| {
        JobError::Failed("the demonstration has no audio or video to listen to".into())
    })?;
    let source = ctx.store.blobs().path(&media.sha256)?;
    let ffmpeg = taskstudio_datasets::video::find_ffmpeg()
        .ok_or_else(|| JobError::Failed("ffmpeg is not installed (make run installs it)".into()))?;
    let output = tokio::process::Command::new(ffmpeg)
        .args(["-y", "-loglevel", "error"])
        .args(taskstudio_datasets::video::input(&source))
        .args(["-vn", "-ac", "1", "-ar", &RATE.to_string(), "-f", "wav"])
        .arg(out)
        .output()
        .await
        .map_err(|e| JobError::Failed(format!("cannot run ffmpeg: {e}")))?;
    if !output.status.success() {
        let err = String::from_utf8_lossy(&output.stderr);
        let reason =
            if err.contains("does not contain any stream") || err.contains("matches no streams") {
                "the demonstration's media has no audio track".to_string()
            } else {
                format!(
                    "ffmpeg could not decode the audio: {}",
                    taskstudio_datasets::video::scrub(&output.stderr, &source)
                )
            };
        return Err(JobError::Failed(reason));
    }
    Ok(())
}

/// Detects speech regions in `wav`, reporting progress in `lo..hi`.
async fn regions(
    ctx: &JobContext,
    wav: PathBuf,
    vad: VadConfig,
    (lo, hi): (f64, f64),
) -> Result<Vec<SpeechRegion>, JobError> {
    let (tx, mut rx) = tokio::sync::watch::channel(0.0f64);
    let work = tokio::task::spawn_blocking(move || -> anyhow::Result<Vec<SpeechRegion>> {
        let (samples, rate) = audio::read_wav_mono_path(&wav)?;
        Ok(audio::detect(&samples, rate, &vad, &mut |f| {
            let _ = tx.send(f);
        }))
    });
    tokio::pin!(work);
    loop {
        tokio::select! {
            done = &mut work => {
                return done.map_err(|e| JobError::Failed(format!("the detector crashed: {e}")))?
                    .map_err(JobError::from);
            }
            changed = rx.changed() => {
                if changed.is_ok() {
                    let f = *rx.borrow();
                    ctx.progress(lo + (hi - lo) * f, "detecting speech").await;
                }
                ctx.check()?;
            }
        }
    }
}

/// Replaces this source's unaccepted proposals with `proposals`, in one transaction.
async fn propose(
    ctx: &JobContext,
    source: UtteranceSource,
    proposals: Vec<(i64, i64, String)>,
) -> Result<Vec<String>, JobError> {
    let id = ctx.job.demonstration_id.as_deref().unwrap_or_default();
    let stale: Vec<_> = crate::http::listing::demonstration_utterances(&ctx.store, id)
        .await?
        .into_iter()
        .filter(|u| u.proposed && u.source == source)
        .collect();
    let grammar = crate::frame_grammar::demonstration_grammar(&ctx.store, id)
        .await
        .map_err(|e| JobError::Failed(e.message()))?;
    let mut tx = ctx.store.write(&format!("job:{}", ctx.job.id)).await?;
    for u in stale {
        tx.delete_utterance(&u.id, u.revision).await?;
    }
    let mut ids = Vec::new();
    for (start_ms, end_ms, text) in proposals {
        let verb_frame = crate::frame_grammar::frame_of(&grammar, &text);
        let u = tx
            .create_utterance(
                id,
                NewUtterance {
                    start_ms,
                    end_ms,
                    text,
                    speaker: String::new(),
                    source,
                    verb_frame,
                    proposed: true,
                },
            )
            .await?;
        ids.push(u.id);
    }
    ctx.check()?;
    tx.commit().await?;
    Ok(ids)
}

/// `detect-speech`.
pub async fn detect(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let config = DetectConfig::parse(&ctx.job.config)?;
    let dir = tempfile::tempdir().map_err(|e| JobError::Failed(e.to_string()))?;
    let wav = dir.path().join("audio.wav");
    ctx.progress(0.0, "decoding the audio").await;
    decode_audio(ctx, &wav).await?;
    let found = regions(ctx, wav, config.vad(), (0.1, 0.9)).await?;
    let proposals = found
        .iter()
        .map(|r| (r.start_ms, r.end_ms, String::new()))
        .collect();
    let ids = propose(ctx, UtteranceSource::SpeechDetector, proposals).await?;
    JobSuccess::new(
        format!("{} speech region(s) proposed", found.len()),
        &DetectSpeechResult {
            regions: found
                .iter()
                .map(|r| Region {
                    start_ms: r.start_ms,
                    end_ms: r.end_ms,
                    confidence: r.confidence,
                })
                .collect(),
            utterance_ids: ids,
        },
        None,
    )
}

/// What `detect-speech` found and proposed.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct DetectSpeechResult {
    regions: Vec<Region>,
    /// The proposed utterances, one per region.
    utterance_ids: Vec<String>,
}

/// A stretch of the audio with speech.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct Region {
    start_ms: i64,
    end_ms: i64,
    /// 0..1
    confidence: f64,
}

/// What `recognise-speech` proposed.
#[derive(Debug, Serialize, ToSchema)]
pub(crate) struct RecogniseSpeechResult {
    /// The proposed utterances with their recognised words.
    utterance_ids: Vec<String>,
    /// How many speech regions were recognised.
    regions: usize,
    /// The size of the word-loop grammar's vocabulary.
    vocabulary: usize,
}

/// The words of every utterance of the demonstration's project, plus `extra`.
async fn vocabulary(ctx: &JobContext, extra: &[String]) -> Result<Vec<String>, JobError> {
    let mut words: std::collections::BTreeSet<String> =
        extra.iter().map(|w| w.to_lowercase()).collect();
    if let Some(project) = &ctx.job.project_id {
        for u in crate::http::listing::project_utterances(&ctx.store, project).await? {
            words.extend(words_of(&u.text));
        }
    }
    Ok(words.into_iter().collect())
}

/// `recognise-speech`.
pub async fn recognise(ctx: &JobContext) -> Result<JobSuccess, JobError> {
    let python = ctx.config.speech_python.clone().ok_or_else(|| {
        JobError::Failed(
            "speech recognition is not set up: run the server with --speech-python pointing at a Python with pocketsphinx (make run does this)".into(),
        )
    })?;
    let config = DetectConfig::parse(&ctx.job.config)?;
    let dir = tempfile::tempdir().map_err(|e| JobError::Failed(e.to_string()))?;
    let wav = dir.path().join("audio.wav");
    ctx.progress(0.0, "decoding the audio").await;
    decode_audio(ctx, &wav).await?;
    let found = regions(ctx, wav.clone(), config.vad(), (0.05, 0.2)).await?;
    let words = vocabulary(ctx, &config.words).await?;
    ctx.log(&format!(
        "{} speech regions; a vocabulary of {} words",
        found.len(),
        words.len()
    ))
    .await;
    let regions: Vec<[i64; 2]> = found.iter().map(|r| [r.start_ms, r.end_ms]).collect();
    let total = regions.len();
    ctx.progress(0.2, &format!("recognising {total} speech region(s)"))
        .await;
    let mut recogniser =
        Recogniser::start(&python, &wav, &regions, &words).map_err(JobError::Failed)?;
    let mut proposals = Vec::new();
    while let Some(heard) = recogniser.next().await.map_err(JobError::Failed)? {
        ctx.check()?;
        let Heard { done, total, words } = heard;
        ctx.progress(
            0.2 + 0.75 * done as f64 / total.max(1) as f64,
            &format!("recognised region {done} of {total}"),
        )
        .await;
        let text = words.text();
        if !text.is_empty() {
            proposals.push((words.start_ms, words.end_ms, text));
        }
    }
    recogniser.finish().await.map_err(JobError::Failed)?;
    let n = proposals.len();
    let ids = propose(ctx, UtteranceSource::Recogniser, proposals).await?;
    JobSuccess::new(
        format!("{n} utterance(s) recognised"),
        &RecogniseSpeechResult {
            utterance_ids: ids,
            regions: found.len(),
            vocabulary: words.len(),
        },
        None,
    )
}
