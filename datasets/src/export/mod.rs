//! Exports of a project's data in other tools' formats: LeRobot v3.0
//! datasets ([`lerobot`]), Rerun recordings ([`rrd`]), flat CSV/JSONL tables
//! ([`tables`]), and the EAF/TextGrid/WebVTT/SRT documents of one
//! demonstration ([`documents`]). Every writer takes [`DemoRecord`]s, one at
//! a time where it can, so a project's export holds one demonstration in
//! memory at once. The server reads the records out of the store.

pub mod documents;
pub mod lerobot;
mod lerobot_episodes;
#[cfg(feature = "rrd")]
pub mod rrd;
pub mod tables;

use serde::{Deserialize, Serialize};
use taskstudio_learn::Samples;

/// A media file of a demonstration, on disk.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MediaFile {
    pub path: std::path::PathBuf,
    pub media_type: String,
    pub duration_ms: Option<i64>,
    pub fps: Option<f64>,
    pub width: Option<u32>,
    pub height: Option<u32>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UtteranceRecord {
    pub id: String,
    pub start_ms: i64,
    pub end_ms: i64,
    pub text: String,
    pub speaker: String,
    pub source: String,
    /// The verb frame as text (`fold(sleeve: right)`), if any.
    pub verb_frame: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AlignmentRecord {
    pub id: String,
    pub utterance_id: String,
    pub stream: String,
    pub start_index: i64,
    pub end_index: i64,
    pub source: String,
}

/// A label with its span in milliseconds (labels on state indices are
/// converted through the states' sample times).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LabelRecord {
    pub id: String,
    pub tier: String,
    /// The stored unit (`ms` or `state`) and span, as stored.
    pub unit: String,
    pub start: i64,
    pub end: i64,
    pub start_ms: i64,
    pub end_ms: i64,
    pub value: String,
    pub source: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StreamRecord {
    pub name: String,
    pub kind: String,
    /// One name per dimension (`v0`, `v1`, … where the uploader gave none).
    pub columns: Vec<String>,
    pub samples: Samples,
}

/// A node of a parse tree, flattened: its depth (0 = the whole task), label
/// and span.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParseNode {
    pub depth: usize,
    pub parent: Option<usize>,
    pub label: String,
    pub start_ms: i64,
    pub end_ms: i64,
    pub confidence: Option<f64>,
}

/// Everything an export needs of one demonstration.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DemoRecord {
    pub id: String,
    pub name: String,
    pub teacher: String,
    pub notes: String,
    pub video: Option<MediaFile>,
    pub audio: Option<MediaFile>,
    pub utterances: Vec<UtteranceRecord>,
    pub alignments: Vec<AlignmentRecord>,
    pub labels: Vec<LabelRecord>,
    pub streams: Vec<StreamRecord>,
    /// The newest parse, flattened in depth-first order.
    pub parse: Vec<ParseNode>,
}

impl DemoRecord {
    /// How long the demonstration runs: its media, or else the end of the
    /// last thing on it.
    pub fn duration_ms(&self) -> i64 {
        let media = [&self.video, &self.audio]
            .into_iter()
            .flatten()
            .filter_map(|m| m.duration_ms)
            .max();
        if let Some(ms) = media {
            return ms;
        }
        let ends = self
            .utterances
            .iter()
            .map(|u| u.end_ms)
            .chain(self.labels.iter().map(|l| l.end_ms))
            .chain(
                self.streams
                    .iter()
                    .filter_map(|s| s.samples.t_ms.last().copied()),
            )
            .chain(self.parse.iter().map(|p| p.end_ms));
        ends.max().unwrap_or(0).max(0)
    }

    /// The time of an alignment's span, through its stream's sample times.
    pub fn alignment_ms(&self, a: &AlignmentRecord) -> Option<(i64, i64)> {
        let stream = self.streams.iter().find(|s| s.name == a.stream)?;
        let t = &stream.samples.t_ms;
        let at = |i: i64| usize::try_from(i).ok().and_then(|i| t.get(i)).copied();
        Some((at(a.start_index)?, at(a.end_index).or(t.last().copied())?))
    }
}

/// A graph to draw in a recording: node ids with labels, and directed edges
/// between ids.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct GraphSpec {
    pub nodes: Vec<(String, String)>,
    pub edges: Vec<(String, String)>,
}

/// What the recording writer (`taskstudio-rrd`, [`rrd::write`] with the
/// `rrd` feature) is given: the demonstration, its video as MP4 if it has
/// one, and the graph of the model behind its parse.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RecordingRequest {
    pub demonstration: DemoRecord,
    pub video_mp4: Option<std::path::PathBuf>,
    pub fps: Option<f64>,
    pub model: Option<GraphSpec>,
}

/// A file-name-safe form of `name` (lower case, `-` between words), never
/// empty.
pub fn slug(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if c.is_alphanumeric() {
            out.extend(c.to_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
        if out.len() >= 60 {
            break;
        }
    }
    let out = out.trim_end_matches('-').to_string();
    if out.is_empty() {
        "untitled".into()
    } else {
        out
    }
}

/// File names for demonstrations: their slugs, made unique by a number.
pub fn unique_names(names: &[&str]) -> Vec<String> {
    let mut used = std::collections::HashSet::<String>::new();
    names
        .iter()
        .map(|n| {
            let base = slug(n);
            let mut name = base.clone();
            let mut k = 1;
            while !used.insert(name.clone()) {
                k += 1;
                name = format!("{base}-{k}");
            }
            name
        })
        .collect()
}

#[cfg(test)]
pub(crate) mod tests;
