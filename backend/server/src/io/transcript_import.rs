//! Importing a transcript file (WebVTT, SRT, ELAN, TextGrid) into a
//! demonstration: its utterance tier becomes utterances (with verb frames
//! from a frame tier, where the file has one), every other tier becomes a
//! label tier. One transaction: a file is imported whole or not at all.

use crate::http::error::ApiError;
use axum::http::StatusCode;
use serde::Serialize;
use taskstudio_datasets::transcripts::{self, Format, TranscriptError};
use taskstudio_learn::VerbFrame;
use taskstudio_learn::frames::FrameGrammar;
use taskstudio_storage::{NewLabel, NewUtterance, Store, UtteranceSource};
use utoipa::ToSchema;

/// What an import added.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct TranscriptImport {
    /// The format read (`vtt`, `srt`, `eaf` or `textgrid`).
    pub format: String,
    pub utterances: usize,
    pub labels: usize,
    /// The file's tiers, in file order.
    pub tiers: Vec<String>,
    /// The tier taken as the utterances, if any.
    pub utterance_tier: Option<String>,
    /// Utterances given a verb frame from the file's frame tier (the others
    /// get theirs from the project's frame grammar, where it parses them).
    pub frames: usize,
}

impl From<TranscriptError> for ApiError {
    fn from(e: TranscriptError) -> Self {
        // The line travels in the problem's own field, not in the sentence.
        ApiError::new(StatusCode::BAD_REQUEST, "malformed", e.message)
            .with_position(e.line as u64, e.column.map(|c| c as u64))
    }
}

/// Options of one import.
#[derive(Debug, Clone, Default)]
pub struct ImportOptions {
    /// `None`: tell the format from the content (then `file_name`).
    pub format: Option<Format>,
    pub file_name: Option<String>,
    /// The tier to take as utterances (default: see [`transcripts::Transcript::split`]).
    pub utterance_tier: Option<String>,
}

/// What a file turns into, made off the async workers before the write.
struct Plan {
    summary: TranscriptImport,
    utterances: Vec<NewUtterance>,
    labels: Vec<NewLabel>,
}

/// Parses `bytes` and adds its tiers to `demonstration_id` as `actor`.
pub async fn import(
    store: &Store,
    actor: &str,
    demonstration_id: &str,
    bytes: &[u8],
    options: &ImportOptions,
) -> Result<TranscriptImport, ApiError> {
    let grammar = crate::frame_grammar::demonstration_grammar(store, demonstration_id).await?;
    let (bytes, options) = (bytes.to_vec(), options.clone());
    let plan = crate::http::blocking::off_runtime(move || plan(&bytes, &options, &grammar)).await?;
    // A few statements for the whole file: the write connection is held for moments.
    let mut tx = store.write(actor).await?;
    tx.create_utterances(demonstration_id, plan.utterances)
        .await
        .map_err(|e| ApiError::from(e.error))?;
    tx.create_labels(demonstration_id, plan.labels)
        .await
        .map_err(|e| ApiError::from(e.error))?;
    tx.commit().await?;
    Ok(plan.summary)
}

fn plan(bytes: &[u8], options: &ImportOptions, grammar: &FrameGrammar) -> Result<Plan, ApiError> {
    let text = transcripts::decode_text(bytes)?;
    let transcript = transcripts::parse(&text, options.format, options.file_name.as_deref())?;
    let split = transcript
        .split(options.utterance_tier.as_deref())
        .map_err(ApiError::bad_request)?;
    let format = crate::enum_text(&transcript.format);
    let source = format!("imported:{format}");
    // Frame annotations by start, so each utterance finds the earliest one
    // inside its span without scanning them all.
    let mut frame_segments: Vec<_> = split.frames.iter().flat_map(|f| &f.segments).collect();
    frame_segments.sort_by_key(|f| (f.start_ms, f.end_ms));
    let mut utterances = Vec::new();
    let mut frames = 0;
    for s in split.utterances.iter().flat_map(|t| &t.segments) {
        let first = frame_segments.partition_point(|f| f.start_ms < s.start_ms);
        let frame = frame_segments[first..]
            .iter()
            .take_while(|f| f.start_ms <= s.end_ms)
            .find(|f| f.end_ms <= s.end_ms)
            .and_then(|f| VerbFrame::parse(&f.text).ok());
        frames += usize::from(frame.is_some());
        // Without a frame in the file, the project's grammar reads one.
        let frame = frame.or_else(|| crate::frame_grammar::frame_of(grammar, &s.text));
        utterances.push(NewUtterance {
            start_ms: s.start_ms,
            end_ms: s.end_ms,
            text: s.text.clone(),
            speaker: s.speaker.clone(),
            source: UtteranceSource::Imported,
            verb_frame: frame,
            proposed: false,
        });
    }
    let labels: Vec<NewLabel> = split
        .labels
        .iter()
        .flat_map(|tier| {
            tier.segments.iter().map(|s| NewLabel {
                tier: tier.name.clone(),
                unit: Default::default(),
                start: s.start_ms,
                end: s.end_ms,
                value: s.text.clone(),
                source: source.clone(),
            })
        })
        .collect();
    Ok(Plan {
        summary: TranscriptImport {
            format,
            utterances: utterances.len(),
            labels: labels.len(),
            tiers: transcript.tiers.iter().map(|t| t.name.clone()).collect(),
            utterance_tier: split.utterances.map(|t| t.name.clone()),
            frames,
        },
        utterances,
        labels,
    })
}
