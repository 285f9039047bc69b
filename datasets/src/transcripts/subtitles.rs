//! WebVTT (the W3C format browsers play) and SRT (SubRip): cues with a start,
//! an end and text. Both become one tier, "utterances"; WebVTT's `<v Name>`
//! voice tag becomes the speaker, other markup is dropped.

use super::{Segment, Tier, TranscriptError, check_time};

/// The blocks of a file (runs of non-blank lines), each with the 1-based
/// line number of its first line.
fn blocks(text: &str) -> Vec<(usize, Vec<&str>)> {
    let mut out: Vec<(usize, Vec<&str>)> = Vec::new();
    let mut current: Option<(usize, Vec<&str>)> = None;
    for (i, line) in text.lines().enumerate() {
        let line = line.strip_suffix('\r').unwrap_or(line);
        if line.trim().is_empty() {
            out.extend(current.take());
        } else {
            current
                .get_or_insert_with(|| (i + 1, Vec::new()))
                .1
                .push(line);
        }
    }
    out.extend(current);
    out
}

/// `[hh:]mm:ss.mmm` (WebVTT) or `hh:mm:ss,mmm` (SRT) in milliseconds; hours
/// too many for a time ([`MAX_TIME_MS`](super::MAX_TIME_MS)) are an error,
/// not a wrapped number.
fn timestamp(s: &str, line: usize, decimal: char) -> Result<i64, TranscriptError> {
    let bad = || {
        let example = if decimal == ',' {
            "00:01:02,500"
        } else {
            "01:02.500"
        };
        TranscriptError::at(
            line,
            format!("bad timestamp {s:?}: expected e.g. {example}"),
        )
    };
    let (clock, millis) = s.rsplit_once(decimal).ok_or_else(bad)?;
    if millis.len() != 3 || !millis.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    let parts: Vec<&str> = clock.split(':').collect();
    let two_digits = |p: &str| {
        let ok = p.len() == 2 && p.bytes().all(|b| b.is_ascii_digit());
        ok.then(|| p.parse::<i128>().ok()).flatten()
    };
    let (h, m, sec) = match parts.as_slice() {
        [m, s] if decimal == '.' => (0, two_digits(m), two_digits(s)),
        [h, m, s] => {
            if h.is_empty() || !h.bytes().all(|b| b.is_ascii_digit()) {
                return Err(bad());
            }
            // More digits than an i128 holds are out of range all the same.
            let h = h.parse::<i128>().unwrap_or(i128::MAX);
            (h, two_digits(m), two_digits(s))
        }
        _ => return Err(bad()),
    };
    let (m, sec) = (m.ok_or_else(bad)?, sec.ok_or_else(bad)?);
    if m >= 60 || sec >= 60 {
        return Err(bad());
    }
    let millis: i128 = millis.parse().map_err(|_| bad())?;
    let ms = h
        .checked_mul(3_600_000)
        .and_then(|h| h.checked_add((m * 60 + sec) * 1000 + millis))
        .unwrap_or(i128::MAX);
    check_time(ms, line, &format!("timestamp {s:?}"))
}

/// `start --> end [settings]`.
fn timing(s: &str, line: usize, decimal: char) -> Result<(i64, i64), TranscriptError> {
    let (a, rest) = s.split_once("-->").ok_or_else(|| {
        TranscriptError::at(
            line,
            format!("expected a cue timing line `start --> end`, found {s:?}"),
        )
    })?;
    let b = rest.split_whitespace().next().unwrap_or("");
    let (start, end) = (
        timestamp(a.trim(), line, decimal)?,
        timestamp(b, line, decimal)?,
    );
    if end < start {
        return Err(TranscriptError::at(line, "the cue ends before it starts"));
    }
    Ok((start, end))
}

/// Removes `<…>` tags, returning the text and the first voice (`<v Name>`).
fn strip_tags(s: &str) -> (String, Option<String>) {
    let mut text = String::new();
    let mut voice = None;
    let mut rest = s;
    while let Some(open) = rest.find('<') {
        text.push_str(&rest[..open]);
        let Some(close) = rest[open..].find('>') else {
            text.push_str(&rest[open..]);
            rest = "";
            break;
        };
        let tag = &rest[open + 1..open + close];
        if let Some(name) = tag.strip_prefix('v').filter(|t| t.starts_with([' ', '.'])) {
            // `<v.loud Name>`: classes before the space, the name after.
            let name = name.split_once(' ').map_or("", |(_, n)| n).trim();
            voice.get_or_insert_with(|| name.to_string());
        }
        rest = &rest[open + close + 1..];
    }
    text.push_str(rest);
    (text, voice)
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&nbsp;", " ")
        .replace("&lrm;", "")
        .replace("&rlm;", "")
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
}

fn tier(segments: Vec<Segment>) -> Tier {
    Tier {
        name: "utterances".into(),
        parent: None,
        constraint: None,
        segments,
    }
}

/// A WebVTT file: the `WEBVTT` line, an optional header, then cues
/// (optional identifier, timing line, payload); NOTE, STYLE and REGION
/// blocks are skipped.
pub fn parse_vtt(text: &str) -> Result<Tier, TranscriptError> {
    let text = text.trim_start_matches('\u{feff}');
    let first = text.lines().next().unwrap_or("");
    let signature_ok = first
        .strip_prefix("WEBVTT")
        .is_some_and(|r| r.is_empty() || r.starts_with([' ', '\t', '\r']));
    if !signature_ok {
        return Err(TranscriptError::at(
            1,
            "a WebVTT file starts with the line `WEBVTT`",
        ));
    }
    let mut segments = Vec::new();
    // The first block is the signature and header.
    for (line, lines) in blocks(text).into_iter().skip(1) {
        let head = lines[0];
        if ["NOTE", "STYLE", "REGION"].iter().any(|k| {
            head == *k || head.starts_with(&format!("{k} ")) || head.starts_with(&format!("{k}\t"))
        }) {
            continue;
        }
        let (timing_at, body) = if head.contains("-->") {
            (0, &lines[1..])
        } else {
            (1, lines.get(2..).unwrap_or(&[]))
        };
        let timing_line = lines
            .get(timing_at)
            .ok_or_else(|| TranscriptError::at(line, format!("cue {head:?} has no timing line")))?;
        let (start_ms, end_ms) = timing(timing_line, line + timing_at, '.')?;
        let (raw, voice) = strip_tags(&body.join(" "));
        segments.push(Segment {
            start_ms,
            end_ms,
            text: unescape(
                raw.split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" ")
                    .as_str(),
            ),
            speaker: voice.unwrap_or_default(),
        });
    }
    Ok(tier(segments))
}

/// An SRT file: blocks of a cue number, a timing line
/// (`00:00:01,000 --> 00:00:02,500`) and text lines.
pub fn parse_srt(text: &str) -> Result<Tier, TranscriptError> {
    let text = text.trim_start_matches('\u{feff}');
    let mut segments = Vec::new();
    for (line, lines) in blocks(text) {
        if lines[0].trim().parse::<u64>().is_err() {
            return Err(TranscriptError::at(
                line,
                format!("expected a cue number, found {:?}", lines[0]),
            ));
        }
        let timing_line = lines
            .get(1)
            .ok_or_else(|| TranscriptError::at(line, "the cue has no timing line"))?;
        let (start_ms, end_ms) = timing(timing_line, line + 1, ',')?;
        let (raw, _) = strip_tags(&lines[2..].join(" "));
        // `{\an8}`-style positioning codes some editors write.
        let raw: String = raw
            .split('{')
            .enumerate()
            .map(|(i, p)| {
                if i == 0 {
                    p
                } else {
                    p.split_once('}').map_or(p, |(_, r)| r)
                }
            })
            .collect();
        segments.push(Segment {
            start_ms,
            end_ms,
            text: raw.split_whitespace().collect::<Vec<_>>().join(" "),
            speaker: String::new(),
        });
    }
    Ok(tier(segments))
}
