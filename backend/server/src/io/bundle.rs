//! Moving projects in and out as bundles (see `taskstudio_datasets::bundle`).
//!
//! Import checks the whole bundle first, copies its media into the blob store,
//! then creates everything in one transaction: a bad bundle, or a crash half
//! way, leaves nothing behind (media copied before a failed commit are
//! unreferenced and swept later). Export writes what the studio holds now.

use crate::failpoint;
use crate::http::error::ApiError;
use crate::http::listing::all;
use anyhow::Context;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use taskstudio_datasets::bundle::{
    self, AlignmentEntry, BundleWriter, DemonstrationEntry, LabelEntry, MediaEntry, ProjectEntry,
    StreamEntry, UtteranceEntry, extension_for,
};
use taskstudio_datasets::streams::write_csv;
use taskstudio_storage::*;

/// What an import made.
#[derive(Debug, Clone)]
pub struct ImportReport {
    pub project: Project,
    pub demonstrations: usize,
    pub utterances: usize,
    pub media_files: usize,
}

/// Why an import failed: the bundle is bad, or the studio is.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error(transparent)]
    Bundle(#[from] bundle::BundleError),
    #[error("{location}: {problem}")]
    Rejected {
        location: String,
        problem: StorageError,
    },
    #[error(transparent)]
    Storage(#[from] StorageError),
    #[error(transparent)]
    Other(#[from] anyhow::Error),
}

impl From<ImportError> for ApiError {
    fn from(e: ImportError) -> Self {
        match e {
            ImportError::Bundle(b) => b.into(),
            ImportError::Rejected { location, problem } => {
                ApiError::bad_request(format!("{location}: {problem}")).with_field(location)
            }
            ImportError::Storage(s) => s.into(),
            ImportError::Other(o) => o.into(),
        }
    }
}

fn parse_enum<T: serde::de::DeserializeOwned>(value: &str) -> Option<T> {
    serde_json::from_value(serde_json::Value::String(value.to_string())).ok()
}

/// Imports a bundle directory or `.tar` as a new project.
pub async fn import(store: &Store, path: &Path, actor: &str) -> Result<ImportReport, ImportError> {
    let owned = path.to_path_buf();
    let b = tokio::task::spawn_blocking(move || bundle::read(&owned))
        .await
        .context("bundle reader")??;
    // Media first, outside the transaction: copying gigabytes must not hold
    // the write lock. Each file is checked (its hash, that it is media of its
    // slot's kind) before it is stored.
    let mut blobs: HashMap<String, BlobRef> = HashMap::new();
    // What the check read of each file, stored with its blob after the commit.
    let mut probes = Vec::new();
    for (d, demo) in b.manifest.demonstrations.iter().enumerate() {
        for (kind, media) in [
            (MediaKind::Video, &demo.video),
            (MediaKind::Audio, &demo.audio),
        ] {
            let Some(media) = media else { continue };
            let at = format!("demonstrations[{d}].{}", kind.as_str());
            let mut staged = store.blobs().stage_file(&b.file(&media.path)).await?;
            let sha256 = staged.sha256();
            if let Some(expected) = &media.sha256
                && *expected != sha256
            {
                return Err(ImportError::Rejected {
                    location: format!("{at}.sha256"),
                    problem: StorageError::Invalid {
                        field: "sha256".into(),
                        message: format!(
                            "the file hashes to {sha256}, the manifest says {expected}"
                        ),
                    },
                });
            }
            match crate::io::media_probe::check_staged(&mut staged, kind).await {
                Ok(probe) => probes.extend(probe.map(|p| (sha256.clone(), p))),
                Err(crate::io::media_probe::MediaCheck::NotMedia(why)) => {
                    return Err(ImportError::Rejected {
                        location: format!("{at}.path"),
                        problem: StorageError::Invalid {
                            field: "path".into(),
                            message: why,
                        },
                    });
                }
                Err(crate::io::media_probe::MediaCheck::Failed(e)) => {
                    return Err(ImportError::Other(anyhow::anyhow!(e)));
                }
            }
            blobs.insert(media.path.clone(), staged.finish().await?);
        }
    }
    let m = &b.manifest;
    let mut tx = store.write(actor).await?;
    let project = tx
        .create_project(NewProject {
            name: m.project.name.clone(),
            description: m.project.description.clone(),
        })
        .await
        .map_err(|e| rejected("project", e))?;
    let mut utterance_count = 0;
    for (d, demo) in m.demonstrations.iter().enumerate() {
        let at = format!("demonstrations[{d}]");
        let created = tx
            .create_demonstration(
                &project.id,
                NewDemonstration {
                    name: demo.name.clone(),
                    teacher: demo.teacher.clone(),
                    notes: demo.notes.clone(),
                },
            )
            .await
            .map_err(|e| rejected(&at, e))?;
        for (kind, media) in [
            (MediaKind::Video, &demo.video),
            (MediaKind::Audio, &demo.audio),
        ] {
            if let Some(media) = media {
                let blob = &blobs[&media.path];
                tx.attach_media(&created.id, kind, blob, &media.media_type, None)
                    .await
                    .map_err(|e| rejected(&format!("{at}.{}", kind.as_str()), e))?;
            }
        }
        for (s, (entry, parsed)) in demo.streams.iter().zip(&b.streams[d]).enumerate() {
            tx.put_stream(
                &created.id,
                &entry.name,
                &entry.kind,
                parsed.schema.clone(),
                &parsed.samples,
                None,
            )
            .await
            .map_err(|e| rejected(&format!("{at}.streams[{s}]"), e))?;
            if let Some(scene) = &b.scenes[d][s] {
                tx.put_stream_scene(&created.id, &entry.name, scene)
                    .await
                    .map_err(|e| rejected(&format!("{at}.streams[{s}].scene"), e))?;
            }
        }
        let new_utterances = demo
            .utterances
            .iter()
            .map(|entry| NewUtterance {
                start_ms: entry.start_ms,
                end_ms: entry.end_ms,
                text: entry.text.clone(),
                speaker: entry.speaker.clone(),
                source: parse_enum(&entry.source).unwrap_or_default(),
                verb_frame: entry.verb_frame.clone(),
                proposed: false,
            })
            .collect();
        let made = tx
            .create_utterances(&created.id, new_utterances)
            .await
            .map_err(|e| bulk_rejected(&at, "utterances", e))?;
        let utterance_ids: HashMap<&str, String> = demo
            .utterances
            .iter()
            .zip(made)
            .map(|(entry, u)| (entry.id.as_str(), u.id))
            .collect();
        utterance_count += demo.utterances.len();
        for (a, entry) in demo.alignments.iter().enumerate() {
            tx.create_alignment(
                &created.id,
                NewAlignment {
                    utterance_id: utterance_ids[entry.utterance_id.as_str()].clone(),
                    stream: entry.stream.clone(),
                    start_index: entry.start_index,
                    end_index: entry.end_index,
                    source: entry.source.clone(),
                },
            )
            .await
            .map_err(|e| rejected(&format!("{at}.alignments[{a}]"), e))?;
        }
        let new_labels = demo
            .labels
            .iter()
            .map(|entry| NewLabel {
                tier: entry.tier.clone(),
                unit: parse_enum(&entry.unit).unwrap_or_default(),
                start: entry.start,
                end: entry.end,
                value: entry.value.clone(),
                source: entry.source.clone(),
            })
            .collect();
        tx.create_labels(&created.id, new_labels)
            .await
            .map_err(|e| bulk_rejected(&at, "labels", e))?;
    }
    failpoint::hit("import.before_commit").await;
    tx.commit().await?;
    for (sha256, probe) in &probes {
        crate::io::media_probe::store_probe(store, sha256, probe).await;
    }
    // Whatever the check could not read (no ffprobe) stays for the start-up probe.
    crate::io::media_probe::probe_unprobed(store).await;
    Ok(ImportReport {
        project: store.project(&project.id).await?,
        demonstrations: m.demonstrations.len(),
        utterances: utterance_count,
        media_files: blobs.len(),
    })
}

/// A bulk write's error, located at the item it names (or the whole list).
fn bulk_rejected(at: &str, list: &str, e: taskstudio_storage::BulkError) -> ImportError {
    let location = match e.index {
        Some(i) => format!("{at}.{list}[{i}]"),
        None => format!("{at}.{list}"),
    };
    rejected(&location, e.error)
}

fn rejected(location: &str, problem: StorageError) -> ImportError {
    match problem {
        StorageError::Invalid { .. } | StorageError::NotFound { .. } => ImportError::Rejected {
            location: location.to_string(),
            problem,
        },
        other => ImportError::Storage(other),
    }
}

/// What an export wrote.
#[derive(Debug, Clone)]
pub struct ExportSummary {
    pub project: ProjectEntry,
    pub demonstrations: usize,
}

/// Exports a project to `out`: a directory, or a `.tar` when the name ends so.
pub async fn export(store: &Store, project_id: &str, out: &Path) -> anyhow::Result<ExportSummary> {
    export_selection(store, project_id, None, out).await
}

/// Exports a project's demonstrations `only` (all when `None`) to `out`.
pub async fn export_selection(
    store: &Store,
    project_id: &str,
    only: Option<&[String]>,
    out: &Path,
) -> anyhow::Result<ExportSummary> {
    let as_tar = out.extension().is_some_and(|e| e == "tar");
    let staging = if as_tar {
        Some(tempfile::tempdir()?)
    } else {
        None
    };
    let root = staging
        .as_ref()
        .map(|t| t.path().join("bundle"))
        .unwrap_or_else(|| out.to_path_buf());
    let mut writer =
        BundleWriter::create(&root).with_context(|| format!("cannot write {}", root.display()))?;
    let project = store.project(project_id).await?;
    let demonstrations = crate::io::export::project_demonstrations(store, project_id, only).await?;
    for (d, listed) in demonstrations.iter().enumerate() {
        // One demonstration in memory at a time, whatever the project's size.
        let demo = &store.demonstration(&listed.id).await?;
        let media_entry = |media: &Option<Media>| -> anyhow::Result<Option<MediaEntry>> {
            let Some(media) = media else { return Ok(None) };
            let path = format!(
                "media/{}.{}",
                media.sha256,
                extension_for(&media.media_type)
            );
            writer.copy_file(&path, &store.blobs().path(&media.sha256)?)?;
            Ok(Some(MediaEntry {
                path,
                media_type: media.media_type.clone(),
                sha256: Some(media.sha256.clone()),
            }))
        };
        let (video, audio) = (media_entry(&demo.video)?, media_entry(&demo.audio)?);
        let mut streams = Vec::new();
        for summary in &demo.streams {
            let (summary, samples) = store.stream(&demo.id, &summary.name).await?;
            let path = format!("streams/d{d}/{}.csv", summary.name);
            writer.write_file(
                &path,
                write_csv(summary.schema.as_deref(), &samples).as_bytes(),
            )?;
            let scene = match store.stream_scene(&demo.id, &summary.name).await? {
                Some(bytes) => {
                    let scene_path = format!("streams/d{d}/{}.scene", summary.name);
                    writer.write_file(&scene_path, &bytes)?;
                    Some(scene_path)
                }
                None => None,
            };
            streams.push(StreamEntry {
                name: summary.name,
                kind: summary.kind,
                path,
                scene,
            });
        }
        let utterances = all(|p| async move {
            store
                .utterances(&demo.id, &UtteranceFilter::default(), &p)
                .await
        })
        .await?;
        let alignments = all(|p| async move { store.alignments(&demo.id, &p).await }).await?;
        let labels = all(|p| async move { store.labels(&demo.id, None, &p).await }).await?;
        writer.push_demonstration(&DemonstrationEntry {
            id: demo.id.clone(),
            name: demo.name.clone(),
            teacher: demo.teacher.clone(),
            notes: demo.notes.clone(),
            video,
            audio,
            streams,
            utterances: utterances
                .into_iter()
                .map(|u| UtteranceEntry {
                    id: u.id,
                    start_ms: u.start_ms,
                    end_ms: u.end_ms,
                    text: u.text,
                    speaker: u.speaker,
                    source: crate::enum_text(&u.source),
                    verb_frame: u.verb_frame,
                })
                .collect(),
            alignments: alignments
                .into_iter()
                .map(|a| AlignmentEntry {
                    id: a.id,
                    utterance_id: a.utterance_id,
                    stream: a.stream,
                    start_index: a.start_index,
                    end_index: a.end_index,
                    source: a.source,
                })
                .collect(),
            labels: labels
                .into_iter()
                .map(|l| LabelEntry {
                    id: l.id,
                    tier: l.tier,
                    unit: crate::enum_text(&l.unit),
                    start: l.start,
                    end: l.end,
                    value: l.value,
                    source: l.source,
                })
                .collect(),
        })?;
    }
    let project = ProjectEntry {
        id: Some(project.id.clone()),
        name: project.name.clone(),
        description: project.description.clone(),
    };
    let (root, count) = writer.finish_streamed(&project)?;
    if as_tar {
        bundle::pack_tar(&root, out).with_context(|| format!("cannot write {}", out.display()))?;
    }
    Ok(ExportSummary {
        project,
        demonstrations: count,
    })
}

/// What a project can be imported from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImportFormat {
    /// Our bundle (a folder or a `.tar`).
    Bundle,
    /// A LeRobot v3.0 dataset (a folder or a `.tar` of one).
    Lerobot,
    /// A Label Studio JSON export.
    LabelStudio,
}

impl ImportFormat {
    pub fn from_name(name: &str) -> Result<ImportFormat, String> {
        match name.to_ascii_lowercase().as_str() {
            "bundle" => Ok(ImportFormat::Bundle),
            "lerobot" => Ok(ImportFormat::Lerobot),
            "labelstudio" | "label-studio" => Ok(ImportFormat::LabelStudio),
            other => Err(format!(
                "cannot import {other:?} as a project: use bundle, lerobot or labelstudio \
                 (transcripts import into a demonstration)"
            )),
        }
    }
}

/// Choices of an import of another tool's data.
#[derive(Debug, Clone, Default)]
pub struct ImportOptions {
    /// The new project's name (default: from the file or folder).
    pub name: Option<String>,
    /// Label Studio: the video frame rate of its frame ranges (default 24).
    pub fps: Option<f64>,
}

/// The folder of a LeRobot dataset inside `dir`: `dir` itself or its one
/// subfolder holding `meta/info.json` (a tar of our export has one).
fn dataset_root(dir: &Path) -> PathBuf {
    if dir.join("meta/info.json").is_file() {
        return dir.to_path_buf();
    }
    let inner: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("meta/info.json").is_file())
        .collect();
    match inner.as_slice() {
        [one] => one.clone(),
        _ => dir.to_path_buf(),
    }
}

/// Imports `path` in `format` as a new project: other tools' data is turned
/// into a bundle first, so every format gets the bundle's checks and its one
/// transaction. Returns what was made and notes on what was left out.
pub async fn import_as(
    store: &Store,
    format: ImportFormat,
    path: &Path,
    actor: &str,
    options: &ImportOptions,
) -> Result<(ImportReport, Vec<String>), ImportError> {
    if format == ImportFormat::Bundle {
        return Ok((import(store, path, actor).await?, Vec::new()));
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().to_string())
        .filter(|s| !s.is_empty() && s != "upload");
    let (owned, options) = (path.to_path_buf(), options.clone());
    let converted = tokio::task::spawn_blocking(
        move || -> Result<(tempfile::TempDir, Vec<String>), bundle::BundleError> {
            let scratch = tempfile::tempdir().map_err(|e| {
                bundle::BundleError::one("scratch", format!("no temporary space: {e}"))
            })?;
            let out = scratch.path().join("bundle");
            let notes = match format {
                ImportFormat::Lerobot => {
                    let unpacked = match owned.is_dir() {
                        true => None,
                        false => Some(bundle::unpack_tar(&owned)?),
                    };
                    let dir = unpacked
                        .as_ref()
                        .map_or(owned.clone(), |t| t.path().to_path_buf());
                    let name = options
                        .name
                        .or(stem)
                        .unwrap_or_else(|| "LeRobot dataset".into());
                    let ffmpeg = taskstudio_datasets::video::find_ffmpeg();
                    let (_, notes) = taskstudio_datasets::imports::lerobot::to_bundle(
                        &dataset_root(&dir),
                        &out,
                        &name,
                        ffmpeg.as_deref(),
                    )?;
                    notes
                }
                ImportFormat::LabelStudio => {
                    let json = std::fs::read(&owned).map_err(|e| {
                        bundle::BundleError::one(
                            owned.display().to_string(),
                            format!("cannot read: {e}"),
                        )
                    })?;
                    let name = options
                        .name
                        .or(stem)
                        .unwrap_or_else(|| "Label Studio export".into());
                    let fps = options
                        .fps
                        .unwrap_or(taskstudio_datasets::imports::labelstudio::DEFAULT_FPS);
                    let manifest =
                        taskstudio_datasets::imports::labelstudio::to_manifest(&json, &name, fps)?;
                    let w = BundleWriter::create(&out).and_then(|w| w.finish(&manifest));
                    w.map_err(|e| bundle::BundleError::one("bundle", e.to_string()))?;
                    Vec::new()
                }
                ImportFormat::Bundle => unreachable!("imported above"),
            };
            Ok((scratch, notes))
        },
    )
    .await
    .context("the converter crashed")??;
    let (scratch, notes) = converted;
    let report = import(store, &scratch.path().join("bundle"), actor).await?;
    Ok((report, notes))
}
