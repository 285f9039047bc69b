//! Transcript files from other tools, read into tiers of timed segments:
//! WebVTT and SRT ([`subtitles`]), ELAN `.eaf` ([`eaf`]) and Praat TextGrid
//! ([`textgrid`]). Every reader is strict where it matters (times, structure)
//! and says where it stopped: a [`TranscriptError`] carries the 1-based line
//! (and column where known) of the offending text, and nothing is returned
//! on error, so an import either takes the whole file or none of it.
//!
//! Every reader is bounded before it allocates or recurses: a file over
//! [`MAX_TRANSCRIPT_BYTES`] is refused unread, XML nested deeper than
//! [`xml_depth::MAX_XML_DEPTH`] is refused before roxmltree (which
//! recurses) sees it, an ELAN document may have at most
//! [`eaf::MAX_XML_NODES`] nodes, a count in a header reserves no more than
//! the file could hold, and a time beyond ±[`MAX_TIME_MS`] is an error at
//! its line, never a wrapped number.
//!
//! [`Transcript::split`] decides which tier holds the utterances and which
//! are label tiers; the server turns the result into rows in one transaction.

pub mod eaf;
pub mod subtitles;
pub mod textgrid;
pub mod write;
pub mod xml_depth;

use serde::Serialize;

/// A file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    Vtt,
    Srt,
    Eaf,
    #[serde(rename = "textgrid")]
    TextGrid,
}

impl Format {
    /// Parses a `format=` query value; `auto` is `None`.
    pub fn from_name(name: &str) -> Result<Option<Format>, String> {
        match name.to_ascii_lowercase().as_str() {
            "auto" | "" => Ok(None),
            "vtt" | "webvtt" => Ok(Some(Format::Vtt)),
            "srt" => Ok(Some(Format::Srt)),
            "eaf" | "elan" => Ok(Some(Format::Eaf)),
            "textgrid" | "praat" => Ok(Some(Format::TextGrid)),
            other => Err(format!(
                "unknown transcript format {other:?}: use auto, vtt, srt, eaf or textgrid"
            )),
        }
    }

    /// Recognises a format from the text itself (then from the file name's
    /// extension, when given).
    pub fn detect(text: &str, file_name: Option<&str>) -> Option<Format> {
        let head = text.trim_start_matches('\u{feff}').trim_start();
        if head.starts_with("WEBVTT") {
            return Some(Format::Vtt);
        }
        if head.starts_with("File type") && head.contains("TextGrid") {
            return Some(Format::TextGrid);
        }
        if head.starts_with("<?xml") || head.starts_with("<ANNOTATION_DOCUMENT") {
            return head.contains("ANNOTATION_DOCUMENT").then_some(Format::Eaf);
        }
        let first_block: Vec<&str> = head.lines().take(2).collect();
        if first_block.len() == 2
            && first_block[0].trim().parse::<u64>().is_ok()
            && first_block[1].contains("-->")
        {
            return Some(Format::Srt);
        }
        let ext = file_name?.rsplit_once('.')?.1.to_ascii_lowercase();
        Format::from_name(&ext).ok().flatten()
    }
}

/// The largest transcript read, in bytes (of the file, and of its text as
/// UTF-8): a long session in ELAN takes a few megabytes. A larger file is
/// refused before it is decoded or parsed.
pub const MAX_TRANSCRIPT_BYTES: usize = 16 << 20;

fn too_large(bytes: usize) -> TranscriptError {
    TranscriptError::at(
        1,
        format!(
            "the transcript is {bytes} bytes; at most {MAX_TRANSCRIPT_BYTES} ({} MiB) are read",
            MAX_TRANSCRIPT_BYTES >> 20
        ),
    )
}

/// Where and why a file was rejected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}{}: {message}", column.map(|c| format!(", column {c}")).unwrap_or_default())]
pub struct TranscriptError {
    /// 1-based line of the offending text.
    pub line: usize,
    /// 1-based column, where the reader knows it.
    pub column: Option<usize>,
    pub message: String,
}

impl TranscriptError {
    pub fn at(line: usize, message: impl Into<String>) -> TranscriptError {
        TranscriptError {
            line,
            column: None,
            message: message.into(),
        }
    }
}

/// One timed piece of text.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Segment {
    pub start_ms: i64,
    pub end_ms: i64,
    pub text: String,
    /// The speaker, where the format names one (WebVTT `<v Name>`, ELAN's
    /// tier participant).
    pub speaker: String,
}

/// A named sequence of segments, as a tier of ELAN or Praat.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Tier {
    pub name: String,
    /// The tier this one depends on (ELAN's PARENT_REF).
    pub parent: Option<String>,
    /// ELAN's linguistic-type constraint of a dependent tier
    /// (`Symbolic_Association`, `Included_In`, …), if any.
    pub constraint: Option<String>,
    pub segments: Vec<Segment>,
}

/// A whole file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Transcript {
    pub format: Format,
    pub tiers: Vec<Tier>,
}

/// What a transcript becomes in a demonstration.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Split<'a> {
    /// The utterance tier, if the file has a tier with segments.
    pub utterances: Option<&'a Tier>,
    /// A dependent tier of the utterance tier named like verb frames
    /// (`frame`, `frames`, `verb frame`…), one value per utterance.
    pub frames: Option<&'a Tier>,
    /// Every other tier with segments: label tiers.
    pub labels: Vec<&'a Tier>,
}

/// Tier names taken as the utterances when present (case-insensitive).
const UTTERANCE_NAMES: [&str; 7] = [
    "utterances",
    "utterance",
    "speech",
    "transcript",
    "transcription",
    "subtitles",
    "default",
];

impl Transcript {
    /// Chooses the utterance tier: `preferred` when given (an error if no
    /// tier has that name), else the first tier with a conventional name,
    /// else the first top-level tier. A verb-frame tier is a child of it
    /// whose name contains "frame"; all other non-empty tiers are labels.
    pub fn split(&self, preferred: Option<&str>) -> Result<Split<'_>, String> {
        let utterances = match preferred {
            Some(name) => Some(self.tiers.iter().find(|t| t.name == name).ok_or_else(|| {
                let names: Vec<&str> = self.tiers.iter().map(|t| t.name.as_str()).collect();
                format!("no tier named {name:?}; the file has {names:?}")
            })?),
            None => self
                .tiers
                .iter()
                .find(|t| UTTERANCE_NAMES.contains(&t.name.to_lowercase().as_str()))
                .or_else(|| self.tiers.iter().find(|t| t.parent.is_none())),
        };
        let frames = utterances.and_then(|u| {
            self.tiers.iter().find(|t| {
                t.parent.as_deref() == Some(u.name.as_str())
                    && t.name.to_lowercase().contains("frame")
            })
        });
        let labels = self
            .tiers
            .iter()
            .filter(|t| !t.segments.is_empty())
            .filter(|t| Some(*t) != utterances && Some(*t) != frames)
            .collect();
        Ok(Split {
            utterances,
            frames,
            labels,
        })
    }
}

/// Reads `bytes` as text: UTF-8 (with or without a byte-order mark) or
/// UTF-16 with a byte-order mark (Praat writes UTF-16 when a file needs it).
pub fn decode_text(bytes: &[u8]) -> Result<String, TranscriptError> {
    if bytes.len() > MAX_TRANSCRIPT_BYTES {
        return Err(too_large(bytes.len()));
    }
    let utf16 = |be: bool| -> Result<String, TranscriptError> {
        let units: Vec<u16> = bytes[2..]
            .chunks(2)
            .map(|c| {
                let pair = [c[0], *c.get(1).unwrap_or(&0)];
                if be {
                    u16::from_be_bytes(pair)
                } else {
                    u16::from_le_bytes(pair)
                }
            })
            .collect();
        String::from_utf16(&units).map_err(|_| TranscriptError::at(1, "invalid UTF-16 text"))
    };
    match bytes {
        [0xFF, 0xFE, ..] => utf16(false),
        [0xFE, 0xFF, ..] => utf16(true),
        _ => {
            let body = bytes.strip_prefix(&[0xEF, 0xBB, 0xBF]).unwrap_or(bytes);
            std::str::from_utf8(body).map(str::to_owned).map_err(|e| {
                let line = 1 + body[..e.valid_up_to()]
                    .iter()
                    .filter(|&&b| b == b'\n')
                    .count();
                TranscriptError::at(line, "the file is not UTF-8 text")
            })
        }
    }
}

/// Parses `text` in `format`, or in the format [`Format::detect`] finds.
pub fn parse(
    text: &str,
    format: Option<Format>,
    file_name: Option<&str>,
) -> Result<Transcript, TranscriptError> {
    if text.len() > MAX_TRANSCRIPT_BYTES {
        return Err(too_large(text.len()));
    }
    let format = format
        .or_else(|| Format::detect(text, file_name))
        .ok_or_else(|| {
            TranscriptError::at(
                1,
                "cannot tell the format: expected WebVTT, SRT, ELAN .eaf or a Praat TextGrid",
            )
        })?;
    let tiers = match format {
        Format::Vtt => vec![subtitles::parse_vtt(text)?],
        Format::Srt => vec![subtitles::parse_srt(text)?],
        Format::Eaf => eaf::parse(text)?,
        Format::TextGrid => textgrid::parse(text)?,
    };
    Ok(Transcript { format, tiers })
}

/// The latest time (and, negated, the earliest) a transcript may give, in
/// ms: 2^53, about 285,000 years, so every time is exact in a JSON number
/// (an f64) and the difference of two times cannot overflow an i64.
pub const MAX_TIME_MS: i64 = 1 << 53;

/// `ms` as a time, or an error at `line` naming `what` (the time as the
/// file wrote it) when it lies beyond ±[`MAX_TIME_MS`]. Callers compute in
/// i128, so nothing wraps before the check.
fn check_time(ms: i128, line: usize, what: &str) -> Result<i64, TranscriptError> {
    if ms.unsigned_abs() > u128::from(MAX_TIME_MS.unsigned_abs()) {
        return Err(TranscriptError::at(
            line,
            format!("{what} is out of range: times are at most {MAX_TIME_MS} ms"),
        ));
    }
    Ok(ms as i64)
}

/// Seconds (as Praat writes them) to whole milliseconds, or an error at
/// `line` beyond ±[`MAX_TIME_MS`].
fn seconds_to_ms(s: f64, line: usize) -> Result<i64, TranscriptError> {
    let ms = (s * 1000.0).round();
    if !ms.is_finite() || ms.abs() > MAX_TIME_MS as f64 {
        return Err(TranscriptError::at(
            line,
            format!("the time {s} s is out of range: times are at most {MAX_TIME_MS} ms"),
        ));
    }
    Ok(ms as i64)
}

#[cfg(test)]
mod tests;
