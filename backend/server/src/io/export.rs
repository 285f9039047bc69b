//! Exporting a project, or one demonstration, in the formats of
//! [`taskstudio_datasets::export`] (and the native bundle of
//! [`crate::io::bundle`]). Reads one demonstration at a time from the store
//! into a [`DemoRecord`] and hands it to the format's writer off the async
//! runtime, so an export's memory does not grow with the project. Used by
//! the CLI (`taskstudio export`, no server needed) and by the API.

use crate::enum_text;
use crate::http::listing::all;
use anyhow::Context;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use taskstudio_datasets::export::{
    AlignmentRecord, DemoRecord, GraphSpec, LabelRecord, MediaFile, ParseNode, RecordingRequest,
    StreamRecord, UtteranceRecord, documents, lerobot, tables, unique_names,
};
use taskstudio_datasets::transcripts::write::MediaDescriptor;
use taskstudio_datasets::video;
use taskstudio_storage::*;

/// An export the request itself makes impossible (the API answers 400).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Refused(pub String);

macro_rules! refuse {
    ($($arg:tt)*) => {
        return Err(Refused(format!($($arg)*)).into())
    };
}

/// An export format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Bundle,
    Lerobot,
    Eaf,
    TextGrid,
    Vtt,
    Srt,
    Rrd,
    Csv,
    Jsonl,
}

pub const FORMAT_NAMES: &str = "bundle, lerobot, eaf, textgrid, vtt, srt, rrd, csv or jsonl";

impl Format {
    pub fn from_name(name: &str) -> Result<Format, String> {
        Ok(match name.to_ascii_lowercase().as_str() {
            "bundle" => Format::Bundle,
            "lerobot" => Format::Lerobot,
            "eaf" | "elan" => Format::Eaf,
            "textgrid" | "praat" => Format::TextGrid,
            "vtt" | "webvtt" => Format::Vtt,
            "srt" => Format::Srt,
            "rrd" | "rerun" => Format::Rrd,
            "csv" => Format::Csv,
            "jsonl" => Format::Jsonl,
            other => {
                return Err(format!(
                    "unknown export format {other:?}: use {FORMAT_NAMES}"
                ));
            }
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Format::Bundle => "bundle",
            Format::Lerobot => "lerobot",
            Format::Eaf => "eaf",
            Format::TextGrid => "textgrid",
            Format::Vtt => "vtt",
            Format::Srt => "srt",
            Format::Rrd => "rrd",
            Format::Csv => "csv",
            Format::Jsonl => "jsonl",
        }
    }

    /// Formats written as one file per demonstration.
    pub fn per_demonstration(self) -> bool {
        matches!(
            self,
            Format::Eaf | Format::TextGrid | Format::Vtt | Format::Srt | Format::Rrd
        )
    }

    /// The file extension of a per-demonstration file.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Eaf => "eaf",
            Format::TextGrid => "TextGrid",
            Format::Vtt => "vtt",
            Format::Srt => "srt",
            Format::Rrd => "rrd",
            _ => "tar",
        }
    }

    pub fn media_type(self) -> &'static str {
        match self {
            Format::Eaf => "application/xml",
            Format::TextGrid => "text/plain; charset=utf-8",
            Format::Vtt => "text/vtt; charset=utf-8",
            Format::Srt => "application/x-subrip",
            Format::Rrd => "application/octet-stream",
            _ => "application/x-tar",
        }
    }
}

/// Choices an export takes beyond its format.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// WebVTT/SRT: write this label tier instead of the utterances.
    pub tier: Option<String>,
    /// LeRobot: the frame rate (default: the videos', else 30).
    pub fps: Option<f64>,
    /// LeRobot: the label tier whose labels are the subtasks (default: the
    /// aligned utterances).
    pub subtask_tier: Option<String>,
    /// Only these demonstrations (default: all of the project's).
    pub demonstrations: Option<Vec<String>>,
}

/// What an export wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Report {
    pub demonstrations: usize,
    pub files: Vec<String>,
    pub notes: Vec<String>,
}

fn media_file(store: &Store, media: &Option<Media>) -> anyhow::Result<Option<MediaFile>> {
    let Some(m) = media else { return Ok(None) };
    let probe = m.probe.clone().unwrap_or_default();
    Ok(Some(MediaFile {
        path: store.blobs().path(&m.sha256)?,
        media_type: m.media_type.clone(),
        duration_ms: probe.duration_ms,
        fps: probe.fps,
        width: probe.width,
        height: probe.height,
    }))
}

/// Flattens a stored parse (its `trees`) depth first.
fn parse_nodes(parse: &serde_json::Value) -> Vec<ParseNode> {
    fn walk(t: &serde_json::Value, depth: usize, parent: Option<usize>, out: &mut Vec<ParseNode>) {
        let span = &t["time_span_ms"];
        let (Some(start), Some(end)) = (span[0].as_i64(), span[1].as_i64()) else {
            return;
        };
        let label = t["name"].as_str().map(str::to_owned).unwrap_or_else(|| {
            format!(
                "{} {}",
                t["kind"].as_str().unwrap_or("node"),
                t["node"].as_i64().map_or("?".into(), |n| n.to_string())
            )
        });
        out.push(ParseNode {
            depth,
            parent,
            label,
            start_ms: start,
            end_ms: end,
            confidence: t["confidence"].as_f64(),
        });
        let me = out.len() - 1;
        for c in t["children"].as_array().into_iter().flatten() {
            walk(c, depth + 1, Some(me), out);
        }
    }
    let mut out = Vec::new();
    for t in parse["trees"].as_array().into_iter().flatten() {
        walk(t, 0, None, &mut out);
    }
    out
}

/// Reads everything an export needs of `demo`.
pub async fn demo_record(store: &Store, demo: &Demonstration) -> anyhow::Result<DemoRecord> {
    let id = demo.id.as_str();
    let utterances =
        all(|p| async move { store.utterances(id, &UtteranceFilter::default(), &p).await }).await?;
    let alignments = all(|p| async move { store.alignments(id, &p).await }).await?;
    let labels = all(|p| async move { store.labels(id, None, &p).await }).await?;
    let mut streams = Vec::new();
    for summary in &demo.streams {
        let (summary, samples) = store.stream(id, &summary.name).await?;
        let columns = summary
            .schema
            .clone()
            .filter(|s| s.len() == samples.dim)
            .unwrap_or_else(|| (0..samples.dim).map(|i| format!("v{i}")).collect());
        streams.push(StreamRecord {
            name: summary.name,
            kind: summary.kind,
            columns,
            samples,
        });
    }
    // Labels on state indices get times from the states' samples.
    let state_times: Option<&[i64]> = streams
        .iter()
        .find(|s| s.name == "states")
        .map(|s| s.samples.t_ms.as_slice());
    let to_ms = |unit: LabelUnit, i: i64| -> i64 {
        match unit {
            LabelUnit::Ms => i,
            LabelUnit::State => state_times
                .and_then(|t| usize::try_from(i).ok().and_then(|i| t.get(i).or(t.last())))
                .copied()
                .unwrap_or(i),
        }
    };
    let labels = labels
        .into_iter()
        .map(|l| LabelRecord {
            start_ms: to_ms(l.unit, l.start),
            end_ms: to_ms(l.unit, l.end),
            unit: enum_text(&l.unit),
            id: l.id,
            tier: l.tier,
            start: l.start,
            end: l.end,
            value: l.value,
            source: l.source,
        })
        .collect();
    let parse = store
        .parses(id, "aog", 1)
        .await?
        .first()
        .map(|p| parse_nodes(&p.result))
        .unwrap_or_default();
    Ok(DemoRecord {
        id: demo.id.clone(),
        name: demo.name.clone(),
        teacher: demo.teacher.clone(),
        notes: demo.notes.clone(),
        video: media_file(store, &demo.video)?,
        audio: media_file(store, &demo.audio)?,
        utterances: utterances
            .into_iter()
            .map(|u| UtteranceRecord {
                source: enum_text(&u.source),
                verb_frame: u.verb_frame.map(|f| f.to_string()),
                id: u.id,
                start_ms: u.start_ms,
                end_ms: u.end_ms,
                text: u.text,
                speaker: u.speaker,
            })
            .collect(),
        alignments: alignments
            .into_iter()
            .map(|a| AlignmentRecord {
                id: a.id,
                utterance_id: a.utterance_id,
                stream: a.stream,
                start_index: a.start_index,
                end_index: a.end_index,
                source: a.source,
            })
            .collect(),
        labels,
        streams,
        parse,
    })
}

/// The graph of the model behind a demonstration's newest parse.
async fn parse_model(store: &Store, demonstration_id: &str) -> Option<GraphSpec> {
    let parse = store
        .parses(demonstration_id, "aog", 1)
        .await
        .ok()?
        .into_iter()
        .next()?;
    let model = store.model(&parse.model_id).await.ok()?;
    let aog = crate::methods::aog::learning::aog_of(&model).ok()?;
    let view = crate::methods::aog::model::graph_view(&aog);
    Some(GraphSpec {
        nodes: view
            .nodes
            .iter()
            .map(|n| {
                let label = n
                    .label
                    .clone()
                    .unwrap_or_else(|| match (n.start_state, n.end_state) {
                        (Some(a), Some(b)) if n.kind == "terminal" => format!("s{a} → s{b}"),
                        _ => format!("{} {}", n.kind, n.id),
                    });
                (n.id.to_string(), label)
            })
            .collect(),
        edges: view
            .edges
            .iter()
            .map(|e| (e.from.to_string(), e.to.to_string()))
            .collect(),
    })
}

/// The video of `d` as an MP4 file (the stored file if it is one, else a
/// copy remuxed into `scratch`), or `None` with a note when that cannot be.
fn video_mp4(d: &DemoRecord, scratch: &Path, notes: &mut Vec<String>) -> Option<PathBuf> {
    let v = d.video.as_ref()?;
    if v.media_type == "video/mp4" {
        return Some(v.path.clone());
    }
    let Some(ffmpeg) = video::find_ffmpeg() else {
        notes.push(format!(
            "{}: no ffmpeg to copy its {} video into MP4; left out",
            d.name, v.media_type
        ));
        return None;
    };
    let out = scratch.join(format!("{}.mp4", d.id));
    match video::remux_mp4(&ffmpeg, &v.path, &out) {
        Ok(()) => Some(out),
        Err(e) => {
            notes.push(format!("{}: {e}; video left out", d.name));
            None
        }
    }
}

/// A demonstration of an export, by id and name: a long export keeps no more
/// of each while it works through a project (it loads one at a time).
#[derive(Debug, Clone)]
pub struct DemoRef {
    pub id: String,
    pub name: String,
}

/// The project's demonstrations (or those of `only`, which must all be in
/// it), read a page at a time.
pub async fn project_demonstrations(
    store: &Store,
    project_id: &str,
    only: Option<&[String]>,
) -> anyhow::Result<Vec<DemoRef>> {
    store.project(project_id).await?;
    let mut refs = Vec::new();
    let mut cursor = None;
    loop {
        let page = store
            .demonstrations(
                project_id,
                &DemonstrationFilter::default(),
                &PageRequest {
                    cursor: cursor.take(),
                    limit: Some(200),
                },
            )
            .await?;
        refs.extend(
            page.items
                .into_iter()
                .filter(|d| only.is_none_or(|ids| ids.contains(&d.id)))
                .map(|d| DemoRef {
                    id: d.id,
                    name: d.name,
                }),
        );
        match page.next_cursor {
            Some(c) => cursor = Some(c),
            None => break,
        }
    }
    for id in only.into_iter().flatten() {
        if !refs.iter().any(|r| &r.id == id) {
            refuse!("demonstration {id} is not in project {project_id}");
        }
    }
    Ok(refs)
}

/// Writes one demonstration in a per-demonstration `format` to `out`.
/// Every label tier's values over a project's demonstrations.
async fn project_vocabularies(
    store: &Store,
    project_id: &str,
) -> anyhow::Result<documents::Vocabularies> {
    let mut out = documents::Vocabularies::new();
    for demo in project_demonstrations(store, project_id, None).await? {
        let id = demo.id.as_str();
        for l in all(|p| async move { store.labels(id, None, &p).await }).await? {
            out.entry(l.tier).or_default().insert(l.value);
        }
    }
    Ok(out)
}

/// What the documents of one export share.
#[derive(Debug, Clone, Default)]
struct Shared {
    /// EAF: the project's controlled vocabularies.
    vocabularies: Option<std::sync::Arc<documents::Vocabularies>>,
    /// WebVTT/SRT of a project: a demonstration without the chosen tier gets
    /// an empty file (one demonstration alone: the request is refused).
    missing_tier_is_empty: bool,
}

async fn write_document(
    store: &Store,
    demo: &Demonstration,
    format: Format,
    options: &Options,
    out: &Path,
    notes: &mut Vec<String>,
    shared: &Shared,
) -> anyhow::Result<()> {
    let d = demo_record(store, demo).await?;
    let Shared {
        vocabularies,
        missing_tier_is_empty,
    } = shared.clone();
    let model = match format {
        Format::Rrd => parse_model(store, &demo.id).await,
        _ => None,
    };
    let (out, tier) = (out.to_path_buf(), options.tier.clone());
    let wrote = tokio::task::spawn_blocking(move || -> anyhow::Result<Vec<String>> {
        let mut notes = Vec::new();
        let text = match format {
            Format::Eaf => {
                let media = [&d.video, &d.audio]
                    .into_iter()
                    .flatten()
                    .map(|m| MediaDescriptor {
                        url: format!("file://{}", m.path.display()),
                        mime_type: m.media_type.clone(),
                        relative_url: None,
                    })
                    .collect();
                let date = chrono::Utc::now().to_rfc3339();
                documents::eaf(&d, media, &date, vocabularies.as_deref())
            }
            Format::TextGrid => documents::textgrid(&d),
            Format::Vtt | Format::Srt => {
                let lacking = tier
                    .as_deref()
                    .filter(|t| !d.labels.iter().any(|l| l.tier == *t));
                match lacking {
                    Some(t) if missing_tier_is_empty => {
                        notes.push(format!(
                            "{}: no label tier {t:?}; its file is empty",
                            d.name
                        ));
                        let none = taskstudio_datasets::transcripts::write::write_vtt(&[]);
                        if format == Format::Vtt {
                            none
                        } else {
                            String::new()
                        }
                    }
                    _ if format == Format::Vtt => {
                        documents::vtt(&d, tier.as_deref()).map_err(Refused)?
                    }
                    _ => documents::srt(&d, tier.as_deref()).map_err(Refused)?,
                }
            }
            Format::Rrd => {
                let scratch = tempfile::tempdir()?;
                let mp4 = video_mp4(&d, scratch.path(), &mut notes);
                let fps = d.video.as_ref().and_then(|v| v.fps);
                let request = RecordingRequest {
                    demonstration: d,
                    video_mp4: mp4,
                    fps,
                    model,
                };
                crate::io::recording::write(&request, &out)?;
                return Ok(notes);
            }
            _ => unreachable!("not a per-demonstration format"),
        };
        std::fs::write(&out, text).with_context(|| format!("cannot write {}", out.display()))?;
        Ok(notes)
    })
    .await
    .context("the export writer crashed")??;
    notes.extend(wrote);
    Ok(())
}

/// Exports one demonstration in a per-demonstration format to the file `out`.
pub async fn export_demonstration(
    store: &Store,
    demonstration_id: &str,
    format: Format,
    options: &Options,
    out: &Path,
) -> anyhow::Result<Report> {
    if !format.per_demonstration() {
        refuse!(
            "{} is a project format: export the project (a demonstration exports as eaf, textgrid, vtt, srt or rrd)",
            format.name()
        );
    }
    let demo = store.demonstration(demonstration_id).await?;
    let mut notes = Vec::new();
    let shared = Shared {
        vocabularies: match format {
            Format::Eaf => Some(std::sync::Arc::new(
                project_vocabularies(store, &demo.project_id).await?,
            )),
            _ => None,
        },
        missing_tier_is_empty: false,
    };
    write_document(store, &demo, format, options, out, &mut notes, &shared).await?;
    Ok(Report {
        demonstrations: 1,
        files: vec![out.display().to_string()],
        notes,
    })
}

/// The LeRobot plan of a project: a feature per stream name, the video
/// feature from the first probed video, fps from the videos (they must
/// agree) unless given.
async fn lerobot_plan(
    store: &Store,
    demos: &[DemoRef],
    options: &Options,
) -> anyhow::Result<(lerobot::Plan, Option<String>)> {
    let mut streams: BTreeMap<String, (usize, Option<Vec<String>>, String)> = BTreeMap::new();
    // Each video's probe; the first video's blob (its codec is read from it).
    let mut probes: Vec<MediaProbe> = Vec::new();
    let mut first_video = None;
    for r in demos {
        let d = store.demonstration(&r.id).await?;
        for s in &d.streams {
            let dim = s.dim as usize;
            match streams.get(&s.name) {
                Some((other, _, first)) if *other != dim => refuse!(
                    "stream {:?} has {dim} dimensions in {:?} but {other} in {first:?}: a LeRobot feature has one shape",
                    s.name,
                    d.name
                ),
                Some(_) => {}
                None => {
                    streams.insert(s.name.clone(), (dim, s.schema.clone(), d.name.clone()));
                }
            }
        }
        if let Some(video) = &d.video
            && let Some(probe) = &video.probe
        {
            first_video.get_or_insert_with(|| video.sha256.clone());
            probes.push(probe.clone());
        }
    }
    let video_fps: Vec<f64> = probes.iter().filter_map(|p| p.fps).collect();
    let fps = match options.fps {
        Some(f) => f,
        None => match video_fps.first() {
            Some(&first) => {
                if let Some(other) = video_fps.iter().find(|f| (**f - first).abs() > 1e-3) {
                    refuse!(
                        "the videos have different frame rates ({first} and {other} fps); LeRobot has one: pass --fps"
                    );
                }
                first
            }
            None => 30.0,
        },
    };
    // The codec is read from the file by the caller (it needs ffprobe).
    let video = probes.first().and_then(|p| {
        Some(lerobot::VideoFeature {
            key: "observation.images.camera".into(),
            width: p.width?,
            height: p.height?,
            codec: String::new(),
        })
    });
    let plan = lerobot::Plan {
        fps,
        streams: streams
            .into_iter()
            .map(|(name, (dim, schema, _))| lerobot::StreamFeature {
                names: schema
                    .filter(|s| s.len() == dim)
                    .unwrap_or_else(|| (0..dim).map(|i| format!("v{i}")).collect()),
                stream: name,
                dim,
            })
            .collect(),
        video,
        subtask_tier: options.subtask_tier.clone(),
        robot_type: None,
    };
    Ok((plan, first_video))
}

async fn export_lerobot(
    store: &Store,
    demos: &[DemoRef],
    options: &Options,
    out: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> anyhow::Result<Report> {
    let (mut plan, first_video) = lerobot_plan(store, demos, options).await?;
    let ffprobe = video::find_ffprobe();
    if let (Some(v), Some(ffprobe), Some(sha256)) = (&mut plan.video, &ffprobe, first_video) {
        v.codec = video::video_codec(ffprobe, &store.blobs().path(&sha256)?).unwrap_or_default();
    }
    let fps = plan.fps;
    let has_video = plan.video.is_some();
    let mut writer = Some(lerobot::LeRobotWriter::create(out, plan)?);
    let scratch = tempfile::tempdir()?;
    let mut notes = Vec::new();
    for (i, demo) in demos.iter().enumerate() {
        let d = demo_record(store, &store.demonstration(&demo.id).await?).await?;
        if let Some(v) = d.video.as_ref().and_then(|v| v.fps)
            && (v - fps).abs() > 1e-3
        {
            notes.push(format!(
                "{}: its video runs at {v} fps, the dataset at {fps}",
                d.name
            ));
        }
        let mut w = writer.take().expect("the writer comes back");
        let dir = scratch.path().to_path_buf();
        let (w, more) = tokio::task::spawn_blocking(move || -> anyhow::Result<_> {
            let mut notes = Vec::new();
            let mp4 = if has_video {
                video_mp4(&d, &dir, &mut notes)
            } else {
                None
            };
            w.add(&d, mp4.as_deref())
                .with_context(|| format!("demonstration {:?}", d.name))?;
            if let Some(p) = mp4.filter(|p| p.starts_with(&dir)) {
                let _ = std::fs::remove_file(p);
            }
            Ok((w, notes))
        })
        .await
        .context("the LeRobot writer crashed")??;
        notes.extend(more);
        writer = Some(w);
        progress(i + 1, demos.len());
    }
    let w = writer.take().expect("the writer comes back");
    let summary = tokio::task::spawn_blocking(move || w.finish())
        .await
        .context("the LeRobot writer crashed")??;
    notes.insert(
        0,
        format!(
            "{} episodes, {} frames at {fps} fps, {} tasks, {} subtasks, {} videos",
            summary.episodes, summary.frames, summary.tasks, summary.subtasks, summary.videos
        ),
    );
    Ok(Report {
        demonstrations: demos.len(),
        files: vec![out.display().to_string()],
        notes,
    })
}

async fn export_tables(
    store: &Store,
    demos: &[DemoRef],
    format: tables::TableFormat,
    out: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> anyhow::Result<Report> {
    let mut writer = Some(tables::TableWriter::create(out, format)?);
    for (i, demo) in demos.iter().enumerate() {
        let d = demo_record(store, &store.demonstration(&demo.id).await?).await?;
        let mut w = writer.take().expect("the writer comes back");
        writer = Some(
            tokio::task::spawn_blocking(move || w.add(&d).map(|()| w))
                .await
                .context("the table writer crashed")??,
        );
        progress(i + 1, demos.len());
    }
    let written = writer.take().expect("the writer comes back").finish()?;
    Ok(Report {
        demonstrations: demos.len(),
        files: written.iter().map(|(f, _)| f.clone()).collect(),
        notes: written
            .iter()
            .map(|(f, n)| format!("{f}: {n} rows"))
            .collect(),
    })
}

/// Exports a project to `out`: a folder (LeRobot, tables, or one file per
/// demonstration), or for the bundle a folder or a `.tar`.
pub async fn export_project(
    store: &Store,
    project_id: &str,
    format: Format,
    options: &Options,
    out: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> anyhow::Result<Report> {
    let only = options.demonstrations.as_deref();
    if format == Format::Bundle {
        // The bundle writer lists (and checks) the selection itself.
        let manifest = crate::io::bundle::export_selection(store, project_id, only, out).await?;
        return Ok(Report {
            demonstrations: manifest.demonstrations,
            files: vec![out.display().to_string()],
            notes: Vec::new(),
        });
    }
    let demos = project_demonstrations(store, project_id, only).await?;
    match format {
        Format::Bundle => unreachable!("exported above"),
        Format::Lerobot => export_lerobot(store, &demos, options, out, progress).await,
        Format::Csv => export_tables(store, &demos, tables::TableFormat::Csv, out, progress).await,
        Format::Jsonl => {
            export_tables(store, &demos, tables::TableFormat::Jsonl, out, progress).await
        }
        _ => {
            std::fs::create_dir_all(out)
                .with_context(|| format!("cannot create {}", out.display()))?;
            let shared = Shared {
                vocabularies: match format {
                    Format::Eaf => Some(std::sync::Arc::new(
                        project_vocabularies(store, project_id).await?,
                    )),
                    _ => None,
                },
                missing_tier_is_empty: true,
            };
            let names: Vec<&str> = demos.iter().map(|d| d.name.as_str()).collect();
            let mut files = Vec::new();
            let mut notes = Vec::new();
            for (i, (demo, name)) in demos.iter().zip(unique_names(&names)).enumerate() {
                let file = format!("{name}.{}", format.extension());
                write_document(
                    store,
                    &store.demonstration(&demo.id).await?,
                    format,
                    options,
                    &out.join(&file),
                    &mut notes,
                    &shared,
                )
                .await?;
                files.push(file);
                progress(i + 1, demos.len());
            }
            Ok(Report {
                demonstrations: demos.len(),
                files,
                notes,
            })
        }
    }
}
