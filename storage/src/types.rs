//! The domain types the repositories read and write, shared with the HTTP API
//! (they derive its JSON and OpenAPI schemas).

use chrono::{DateTime, Utc};
use serde::{Deserialize, Serialize};
use taskstudio_learn::VerbFrame;
use utoipa::ToSchema;

pub type Timestamp = DateTime<Utc>;

/// One task domain, e.g. "T-shirt folding".
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema, sqlx::FromRow)]
pub struct Project {
    pub id: String,
    pub name: String,
    pub description: String,
    pub revision: i64,
    pub demonstration_count: i64,
    pub created_at: DateTime<Utc>,
    pub updated_at: DateTime<Utc>,
}

#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewProject {
    #[schema(
        pattern = "^[^\\u0000-\\u001F\\u007F-\\u009F]*\\S[^\\u0000-\\u001F\\u007F-\\u009F]*$",
        max_length = 500
    )]
    pub name: String,
    #[serde(default)]
    pub description: String,
}

#[derive(Debug, Clone, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ProjectPatch {
    #[schema(
        pattern = "^[^\\u0000-\\u001F\\u007F-\\u009F]*\\S[^\\u0000-\\u001F\\u007F-\\u009F]*$",
        max_length = 500
    )]
    pub name: Option<String>,
    pub description: Option<String>,
}

/// What ffprobe read from a media file: the editor's frame clock comes from here.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct MediaProbe {
    pub duration_ms: Option<i64>,
    /// Frames per second of the video track (its average frame rate).
    pub fps: Option<f64>,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub has_video: bool,
    pub has_audio: bool,
    /// Whether a browser can play it, by its container and codecs (null:
    /// probed before the studio recorded them, or ffprobe did not say).
    #[serde(default)]
    pub browser_playable: Option<bool>,
    /// The first video and audio tracks' codecs, as ffprobe names them.
    #[serde(default)]
    pub video_codec: Option<String>,
    #[serde(default)]
    pub audio_codec: Option<String>,
}

/// A media file of a demonstration, stored once by content hash.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Media {
    pub sha256: String,
    pub size_bytes: i64,
    pub media_type: String,
    /// Where the API serves it (with `Range` support).
    pub url: String,
    /// `None` until the server has probed the file.
    pub probe: Option<MediaProbe>,
}

/// Which media slot of a demonstration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum MediaKind {
    Video,
    Audio,
}

impl MediaKind {
    pub fn as_str(self) -> &'static str {
        match self {
            MediaKind::Video => "video",
            MediaKind::Audio => "audio",
        }
    }
}

/// What a stream holds, without its samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct StreamSummary {
    pub name: String,
    pub kind: String,
    pub dim: i64,
    pub n_samples: i64,
    /// One name per dimension, when the uploader gave them.
    pub schema: Option<Vec<String>>,
    pub start_ms: Option<i64>,
    pub end_ms: Option<i64>,
}

/// One recorded demonstration of the task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Demonstration {
    pub id: String,
    pub project_id: String,
    pub name: String,
    pub teacher: String,
    pub notes: String,
    pub revision: i64,
    pub created_at: DateTime<Utc>,
    pub updated_at: DateTime<Utc>,
    pub video: Option<Media>,
    pub audio: Option<Media>,
    pub streams: Vec<StreamSummary>,
    pub utterance_count: i64,
}

#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewDemonstration {
    #[schema(
        pattern = "^[^\\u0000-\\u001F\\u007F-\\u009F]*\\S[^\\u0000-\\u001F\\u007F-\\u009F]*$",
        max_length = 500
    )]
    pub name: String,
    #[serde(default)]
    pub teacher: String,
    #[serde(default)]
    pub notes: String,
}

#[derive(Debug, Clone, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DemonstrationPatch {
    #[schema(
        pattern = "^[^\\u0000-\\u001F\\u007F-\\u009F]*\\S[^\\u0000-\\u001F\\u007F-\\u009F]*$",
        max_length = 500
    )]
    pub name: Option<String>,
    pub teacher: Option<String>,
    pub notes: Option<String>,
}

/// Where an utterance's text came from.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema, sqlx::Type,
)]
#[serde(rename_all = "snake_case")]
#[sqlx(rename_all = "snake_case")]
pub enum UtteranceSource {
    #[default]
    Typed,
    Imported,
    SpeechDetector,
    Recogniser,
}

/// Time-stamped speech of a demonstration, with its parsed verb frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Utterance {
    pub id: String,
    pub demonstration_id: String,
    pub start_ms: i64,
    pub end_ms: i64,
    pub text: String,
    pub speaker: String,
    pub source: UtteranceSource,
    pub verb_frame: Option<VerbFrame>,
    /// Made by a speech job and not yet accepted by a teacher (accepting is
    /// a PATCH with `proposed: false`; rejecting is a DELETE).
    pub proposed: bool,
    pub revision: i64,
    pub created_at: DateTime<Utc>,
    pub updated_at: DateTime<Utc>,
}

#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewUtterance {
    #[schema(minimum = 0)]
    pub start_ms: i64,
    #[schema(minimum = 0)]
    pub end_ms: i64,
    pub text: String,
    #[serde(default)]
    pub speaker: String,
    #[serde(default)]
    pub source: UtteranceSource,
    #[serde(default)]
    pub verb_frame: Option<VerbFrame>,
    #[serde(default)]
    pub proposed: bool,
}

/// Fields to change; `verb_frame: null` clears the frame, absent leaves it.
#[derive(Debug, Clone, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct UtterancePatch {
    #[schema(minimum = 0)]
    pub start_ms: Option<i64>,
    #[schema(minimum = 0)]
    pub end_ms: Option<i64>,
    pub text: Option<String>,
    pub speaker: Option<String>,
    #[serde(default, deserialize_with = "double_option")]
    #[schema(value_type = Option<VerbFrame>)]
    pub verb_frame: Option<Option<VerbFrame>>,
    pub proposed: Option<bool>,
}

/// The Δ of the AoG paper: an utterance describes states `start_index..=end_index`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema, sqlx::FromRow)]
pub struct Alignment {
    pub id: String,
    pub demonstration_id: String,
    pub utterance_id: String,
    pub stream: String,
    pub start_index: i64,
    pub end_index: i64,
    pub source: String,
    pub revision: i64,
    pub created_at: DateTime<Utc>,
    pub updated_at: DateTime<Utc>,
}

fn default_stream() -> String {
    "states".to_string()
}

fn default_source() -> String {
    "typed".to_string()
}

#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewAlignment {
    pub utterance_id: String,
    #[serde(default = "default_stream")]
    pub stream: String,
    pub start_index: i64,
    pub end_index: i64,
    #[serde(default = "default_source")]
    pub source: String,
}

#[derive(Debug, Clone, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AlignmentPatch {
    pub start_index: Option<i64>,
    pub end_index: Option<i64>,
}

/// Whether a label spans milliseconds or state indices.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema, sqlx::Type,
)]
#[serde(rename_all = "snake_case")]
#[sqlx(rename_all = "snake_case")]
pub enum LabelUnit {
    #[default]
    Ms,
    State,
}

/// One labelled span on a tier (ground truth, model-proposed, corrected, …).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema, sqlx::FromRow)]
pub struct Label {
    pub id: String,
    pub demonstration_id: String,
    pub tier: String,
    pub unit: LabelUnit,
    pub start: i64,
    pub end: i64,
    pub value: String,
    pub source: String,
    pub revision: i64,
    pub created_at: DateTime<Utc>,
    pub updated_at: DateTime<Utc>,
}

#[derive(Debug, Clone, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct NewLabel {
    #[schema(
        pattern = "^[^\\u0000-\\u001F\\u007F-\\u009F]*\\S[^\\u0000-\\u001F\\u007F-\\u009F]*$",
        max_length = 500
    )]
    pub tier: String,
    #[serde(default)]
    pub unit: LabelUnit,
    #[schema(minimum = 0)]
    pub start: i64,
    #[schema(minimum = 0)]
    pub end: i64,
    pub value: String,
    #[serde(default = "default_source")]
    pub source: String,
}

#[derive(Debug, Clone, Default, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct LabelPatch {
    #[schema(
        pattern = "^[^\\u0000-\\u001F\\u007F-\\u009F]*\\S[^\\u0000-\\u001F\\u007F-\\u009F]*$",
        max_length = 500
    )]
    pub tier: Option<String>,
    #[schema(minimum = 0)]
    pub start: Option<i64>,
    #[schema(minimum = 0)]
    pub end: Option<i64>,
    pub value: Option<String>,
}

/// What a change did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema, sqlx::Type)]
#[serde(rename_all = "snake_case")]
#[sqlx(rename_all = "snake_case")]
pub enum EventAction {
    Create,
    Update,
    Delete,
}

/// One entry of the history: who changed what, and the row before and after.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Event {
    pub seq: i64,
    pub at: DateTime<Utc>,
    pub actor: String,
    pub entity: String,
    pub entity_id: String,
    pub action: EventAction,
    pub before: Option<serde_json::Value>,
    pub after: Option<serde_json::Value>,
}

/// Filters of the utterance list.
#[derive(Debug, Clone, Default)]
pub struct UtteranceFilter {
    /// Only utterances that end at or after this time.
    pub from_ms: Option<i64>,
    /// Only utterances that start at or before this time.
    pub to_ms: Option<i64>,
    pub speaker: Option<String>,
}

/// Filters of the demonstration list.
#[derive(Debug, Clone, Default)]
pub struct DemonstrationFilter {
    pub teacher: Option<String>,
    /// Case-insensitive substring of the name.
    pub q: Option<String>,
}

/// Tells a missing field (keep) from an explicit `null` (clear).
fn double_option<'de, D, T>(d: D) -> Result<Option<Option<T>>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    Option::<T>::deserialize(d).map(Some)
}

/// A stored model without its body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ModelSummary {
    pub id: String,
    pub project_id: String,
    /// e.g. `aog`
    pub kind: String,
    /// 1, 2, … per project and kind.
    pub version: i64,
    pub parent_id: Option<String>,
    pub config: serde_json::Value,
    pub metrics: serde_json::Value,
    /// The exact training data: `[{"demonstration_id", "revision"}, …]`.
    pub training_data: serde_json::Value,
    pub created_at: DateTime<Utc>,
}

/// A stored model with its body (for an AoG: its nodes and edges).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Model {
    #[serde(flatten)]
    pub summary: ModelSummary,
    pub body: serde_json::Value,
    /// Where the model's nodes occur in its training data:
    /// `[{"node", "demonstration_id", "state_span", "time_span_ms"}, …]`.
    pub occurrences: serde_json::Value,
}

/// What a learning job hands to storage.
#[derive(Debug, Clone)]
pub struct NewModel {
    pub kind: String,
    pub parent_id: Option<String>,
    pub config: serde_json::Value,
    pub body: serde_json::Value,
    pub metrics: serde_json::Value,
    pub training_data: serde_json::Value,
    pub occurrences: serde_json::Value,
}
