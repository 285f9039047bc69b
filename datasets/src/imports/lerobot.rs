//! LeRobot v3.0 datasets as a bundle: one demonstration per episode.
//!
//! - Every numeric feature that is not one of the index columns becomes a
//!   stream (named without its `observation.` prefix), one sample per frame
//!   at `timestamp`, dimension names from the feature's `names`.
//! - The first video key's file becomes the demonstration's video; when an
//!   episode is a window of a longer file, that window is cut out with
//!   ffmpeg (stream copy: the cut falls on the keyframe at or before it).
//! - Runs of frames with one `task_index` become utterances (the task's
//!   text, over the run's time), and runs with one `subtask_index` (our
//!   extension) labels on the tier `subtask`.
//!
//! Nothing is trusted: the header's counts must match what the files hold
//! (and stay under [`MAX_EPISODES`] and [`MAX_FRAMES`]), every declared
//! feature must be a column of the declared type, every frame must belong
//! to its episode's range, and an episode must fit its video window.

use super::bad;
use super::columns::{int_column, names_table, numeric_rows, read_parquet};
use crate::bundle::{
    BundleError, BundleWriter, DemonstrationEntry, FORMAT, LabelEntry, Manifest, MediaEntry,
    ProjectEntry, StreamEntry, UtteranceEntry, VERSION, confine,
};
use crate::streams::write_csv;
use serde_json::Value;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use taskstudio_learn::Samples;

/// Headers claiming more than this are refused before anything is read.
pub const MAX_EPISODES: u64 = 1_000_000;
pub const MAX_FRAMES: u64 = 10_000_000_000;

const INDEX_COLUMNS: [&str; 6] = [
    "timestamp",
    "frame_index",
    "episode_index",
    "index",
    "task_index",
    "subtask_index",
];

#[derive(Debug, Clone)]
struct Episode {
    index: i64,
    length: i64,
    from: i64,
    to: i64,
    data_file: (i64, i64),
    video: Option<(i64, i64, f64, f64)>,
}

/// One episode's frames as read: times, task and subtask indices, and each
/// feature's values (row-major).
#[derive(Debug, Default)]
struct EpisodeRows {
    t_ms: Vec<i64>,
    task: Vec<i64>,
    subtask: Vec<i64>,
    values: Vec<Vec<f64>>,
}

/// A numeric feature read into a stream.
#[derive(Debug, Clone)]
struct Feature {
    key: String,
    dim: usize,
    names: Vec<String>,
}

fn template(t: &str, key: Option<&str>, chunk: i64, file: i64) -> String {
    t.replace("{video_key}", key.unwrap_or_default())
        .replace("{chunk_index:03d}", &format!("{chunk:03}"))
        .replace("{file_index:03d}", &format!("{file:03}"))
}

/// A file of the dataset named by `name` (a fixed name or one expanded from
/// the header's templates), confined to the dataset's folder.
fn dataset_file(dataset: &Path, name: &str) -> Result<PathBuf, BundleError> {
    confine(dataset, name).map_err(|m| bad(name, m))
}

fn runs(values: &[i64], times: &[i64], frame_ms: i64) -> Vec<(i64, i64, i64)> {
    let mut out: Vec<(i64, i64, i64)> = Vec::new();
    for (i, &v) in values.iter().enumerate() {
        match out.last_mut() {
            Some(last) if last.0 == v => last.2 = times[i] + frame_ms,
            _ => out.push((v, times[i], times[i] + frame_ms)),
        }
    }
    out
}

/// Reads the dataset at `dataset` and writes it as a bundle into `out` (an
/// empty or missing folder). `ffmpeg` cuts episode windows out of shared
/// video files; without it such videos are left out (a note says so).
pub fn to_bundle(
    dataset: &Path,
    out: &Path,
    project_name: &str,
    ffmpeg: Option<&Path>,
) -> Result<(Manifest, Vec<String>), BundleError> {
    let mut notes = Vec::new();
    let info_path = dataset_file(dataset, "meta/info.json")?;
    let info: Value = serde_json::from_slice(
        &std::fs::read(&info_path)
            .map_err(|e| bad("meta/info.json", format!("cannot read: {e}")))?,
    )
    .map_err(|e| {
        bad(
            "meta/info.json",
            format!("line {} column {}: not JSON: {e}", e.line(), e.column()),
        )
    })?;
    let version = info["codebase_version"].as_str().unwrap_or_default();
    if version != "v3.0" {
        return Err(bad(
            "meta/info.json",
            format!("codebase_version {version:?}: only LeRobot v3.0 datasets can be read"),
        ));
    }
    let fps = info["fps"]
        .as_f64()
        .filter(|f| f.is_finite() && *f > 0.0 && *f <= 10_000.0)
        .ok_or_else(|| bad("meta/info.json", "fps must be a positive number"))?;
    let count = |key: &str, max: u64| -> Result<u64, BundleError> {
        let n = info[key]
            .as_u64()
            .ok_or_else(|| bad("meta/info.json", format!("{key} must be a count")))?;
        if n > max {
            return Err(bad(
                "meta/info.json",
                format!("{key} {n} is more than this importer takes ({max})"),
            ));
        }
        Ok(n)
    };
    let total_episodes = count("total_episodes", MAX_EPISODES)?;
    let total_frames = count("total_frames", MAX_FRAMES)?;
    let data_path = info["data_path"]
        .as_str()
        .unwrap_or("data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet");
    let video_path = info["video_path"]
        .as_str()
        .unwrap_or("videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4");
    let features = info["features"]
        .as_object()
        .ok_or_else(|| bad("meta/info.json", "features must be an object"))?;
    let mut numeric = Vec::new();
    let mut video_keys = Vec::new();
    for (key, f) in features {
        let dtype = f["dtype"].as_str().unwrap_or_default();
        let shape: Vec<u64> = f["shape"]
            .as_array()
            .map(|s| s.iter().filter_map(Value::as_u64).collect())
            .unwrap_or_default();
        match dtype {
            "video" => video_keys.push(key.clone()),
            "float32" | "float64" | "int64" | "int32" | "bool"
                if !INDEX_COLUMNS.contains(&key.as_str()) =>
            {
                let dim: u64 = shape.iter().product();
                if shape.is_empty() || dim == 0 || dim > 100_000 {
                    return Err(bad(
                        "meta/info.json",
                        format!(
                            "feature {key:?} has shape {shape:?}: streams need a small flat shape"
                        ),
                    ));
                }
                let names: Vec<String> = match &f["names"] {
                    Value::Array(n) => n
                        .iter()
                        .filter_map(Value::as_str)
                        .map(str::to_owned)
                        .collect(),
                    Value::Object(o) => o
                        .values()
                        .flat_map(|v| v.as_array().cloned().unwrap_or_default())
                        .filter_map(|v| v.as_str().map(str::to_owned))
                        .collect(),
                    _ => Vec::new(),
                };
                let dim = dim as usize;
                numeric.push(Feature {
                    key: key.clone(),
                    dim,
                    names: if names.len() == dim {
                        names
                    } else {
                        (0..dim).map(|i| format!("v{i}")).collect()
                    },
                });
            }
            _ => {}
        }
    }
    let tasks = names_table(
        &dataset_file(dataset, "meta/tasks.parquet")?,
        "meta/tasks.parquet",
        "task_index",
        "task",
    )?;
    let subtasks_path = dataset_file(dataset, "meta/subtasks.parquet")?;
    let subtasks = if subtasks_path.is_file() {
        names_table(
            &subtasks_path,
            "meta/subtasks.parquet",
            "subtask_index",
            "subtask",
        )?
    } else {
        HashMap::new()
    };

    // The episode table.
    let mut episode_files: Vec<PathBuf> = Vec::new();
    let chunks = std::fs::read_dir(dataset_file(dataset, "meta/episodes")?)
        .map_err(|e| bad("meta/episodes", format!("cannot list: {e}")))?;
    // DirEntry::file_type does not follow links, so a linked chunk or file is skipped.
    for chunk in chunks
        .flatten()
        .filter(|c| c.file_type().is_ok_and(|t| t.is_dir()))
    {
        for file in std::fs::read_dir(chunk.path())
            .into_iter()
            .flatten()
            .flatten()
        {
            let plain = file.file_type().is_ok_and(|t| t.is_file());
            if plain && file.path().extension().is_some_and(|e| e == "parquet") {
                episode_files.push(file.path());
            }
        }
    }
    episode_files.sort();
    let mut episodes: Vec<Episode> = Vec::new();
    let first_video = video_keys.first().cloned();
    for path in &episode_files {
        let name = path
            .strip_prefix(dataset)
            .unwrap_or(path)
            .display()
            .to_string();
        for batch in read_parquet(path, &name)? {
            let col = |c: &str| int_column(&batch, c, &name);
            let (index, length, from, to) = (
                col("episode_index")?,
                col("length")?,
                col("dataset_from_index")?,
                col("dataset_to_index")?,
            );
            let (chunk, file) = (col("data/chunk_index")?, col("data/file_index")?);
            let video = match &first_video {
                Some(key) => {
                    let times = |c: &str| -> Result<Vec<f64>, BundleError> {
                        let column = batch
                            .column_by_name(&format!("videos/{key}/{c}"))
                            .ok_or_else(|| bad(&name, format!("has no column videos/{key}/{c}")))?;
                        numeric_rows(column, 1)
                            .map_err(|e| bad(&name, format!("videos/{key}/{c}: {e}")))
                    };
                    let (vc, vf) = (
                        col(&format!("videos/{key}/chunk_index"))?,
                        col(&format!("videos/{key}/file_index"))?,
                    );
                    let (vfrom, vto) = (times("from_timestamp")?, times("to_timestamp")?);
                    (0..batch.num_rows())
                        .map(|i| Some((vc[i], vf[i], vfrom[i], vto[i])))
                        .collect()
                }
                None => vec![None; batch.num_rows()],
            };
            for i in 0..batch.num_rows() {
                if length[i] < 0 || to[i] - from[i] != length[i] {
                    return Err(bad(
                        &name,
                        format!(
                            "episode {}: length {} but rows {}..{}",
                            index[i], length[i], from[i], to[i]
                        ),
                    ));
                }
                episodes.push(Episode {
                    index: index[i],
                    length: length[i],
                    from: from[i],
                    to: to[i],
                    data_file: (chunk[i], file[i]),
                    video: video[i],
                });
            }
        }
    }
    episodes.sort_by_key(|e| e.index);
    if episodes.len() as u64 != total_episodes {
        return Err(bad(
            "meta/info.json",
            format!(
                "total_episodes is {total_episodes}, the episode table has {}",
                episodes.len()
            ),
        ));
    }
    let frames: i64 = episodes.iter().map(|e| e.length).sum();
    if frames as u64 != total_frames {
        return Err(bad(
            "meta/info.json",
            format!("total_frames is {total_frames}, the episodes hold {frames}"),
        ));
    }
    for e in &episodes {
        if let Some((_, _, from, to)) = e.video {
            let needed = e.length as f64 / fps;
            if !(to >= from && needed <= to - from + 1.5 / fps) {
                return Err(bad(
                    "meta/episodes",
                    format!(
                        "episode {}: {} frames at {fps} fps need {needed:.3} s of video; its window is {from:.3}–{to:.3} s",
                        e.index, e.length
                    ),
                ));
            }
        }
    }

    let writer = BundleWriter::create(out).map_err(|e| {
        bad(
            &out.display().to_string(),
            format!("cannot write the bundle: {e}"),
        )
    })?;
    let by_index: HashMap<i64, usize> = episodes
        .iter()
        .enumerate()
        .map(|(i, e)| (e.index, i))
        .collect();
    let mut entries: Vec<Option<DemonstrationEntry>> = vec![None; episodes.len()];
    let mut data_files: Vec<(i64, i64)> = episodes.iter().map(|e| e.data_file).collect();
    data_files.sort();
    data_files.dedup();
    let frame_ms = (1000.0 / fps).round() as i64;
    for (chunk, file) in data_files {
        let name = template(data_path, None, chunk, file);
        let batches = read_parquet(&dataset_file(dataset, &name)?, &name)?;
        let mut rows: BTreeMap<i64, EpisodeRows> = BTreeMap::new();
        for batch in &batches {
            for f in &numeric {
                if batch.column_by_name(&f.key).is_none() {
                    return Err(bad(
                        &name,
                        format!(
                            "the feature {:?} declared in meta/info.json is not a column (schema mismatch)",
                            f.key
                        ),
                    ));
                }
            }
            let episode = int_column(batch, "episode_index", &name)?;
            let index = int_column(batch, "index", &name)?;
            let frame = int_column(batch, "frame_index", &name)?;
            let task = int_column(batch, "task_index", &name)?;
            let subtask = match batch.column_by_name("subtask_index") {
                Some(_) => int_column(batch, "subtask_index", &name)?,
                None => vec![-1; batch.num_rows()],
            };
            let timestamp = numeric_rows(
                batch
                    .column_by_name("timestamp")
                    .ok_or_else(|| bad(&name, "has no column \"timestamp\""))?,
                1,
            )
            .map_err(|e| bad(&name, format!("column \"timestamp\": {e}")))?;
            let mut values = Vec::new();
            for f in &numeric {
                let column = batch.column_by_name(&f.key).expect("checked above");
                values.push(numeric_rows(column, f.dim).map_err(|e| {
                    bad(&name, format!("feature {:?} (schema mismatch): {e}", f.key))
                })?);
            }
            for r in 0..batch.num_rows() {
                let e = by_index
                    .get(&episode[r])
                    .map(|&i| &episodes[i])
                    .ok_or_else(|| {
                        bad(
                            &name,
                            format!(
                                "row {r}: episode {} is not in the episode table",
                                episode[r]
                            ),
                        )
                    })?;
                if index[r] < e.from || index[r] >= e.to || frame[r] < 0 || frame[r] >= e.length {
                    return Err(bad(
                        &name,
                        format!(
                            "row {r}: frame {} (index {}) is outside episode {} (frames 0..{}, rows {}..{})",
                            frame[r], index[r], e.index, e.length, e.from, e.to
                        ),
                    ));
                }
                if !tasks.contains_key(&task[r]) {
                    return Err(bad(
                        &name,
                        format!(
                            "row {r}: task_index {} is not in meta/tasks.parquet",
                            task[r]
                        ),
                    ));
                }
                let t = timestamp[r];
                if !t.is_finite() || t < 0.0 {
                    return Err(bad(&name, format!("row {r}: timestamp {t}")));
                }
                let entry = rows.entry(e.index).or_insert_with(|| EpisodeRows {
                    values: vec![Vec::new(); numeric.len()],
                    ..Default::default()
                });
                entry.t_ms.push((t * 1000.0).round() as i64);
                entry.task.push(task[r]);
                entry.subtask.push(subtask[r]);
                for (k, f) in numeric.iter().enumerate() {
                    entry.values[k].extend_from_slice(&values[k][r * f.dim..(r + 1) * f.dim]);
                }
            }
        }
        for (
            episode,
            EpisodeRows {
                t_ms: times,
                task,
                subtask,
                values,
            },
        ) in rows
        {
            let at = by_index[&episode];
            let e = &episodes[at];
            if times.len() as i64 != e.length {
                return Err(bad(
                    &name,
                    format!(
                        "episode {episode} has {} rows here, its length is {}",
                        times.len(),
                        e.length
                    ),
                ));
            }
            let mut streams = Vec::new();
            for (k, f) in numeric.iter().enumerate() {
                let stream = f
                    .key
                    .strip_prefix("observation.")
                    .unwrap_or(&f.key)
                    .to_string();
                let path = format!("streams/e{episode}/{}.csv", crate::export::slug(&stream));
                let samples = Samples {
                    dim: f.dim,
                    t_ms: times.clone(),
                    values: values[k].iter().map(|&v| v as f32).collect(),
                };
                writer
                    .write_file(&path, write_csv(Some(&f.names), &samples).as_bytes())
                    .map_err(|e| bad(&path, e.to_string()))?;
                streams.push(StreamEntry {
                    name: stream,
                    kind: "features".into(),
                    path,
                    scene: None,
                });
            }
            let utterances = runs(&task, &times, frame_ms)
                .into_iter()
                .enumerate()
                .map(|(i, (t, start, end))| UtteranceEntry {
                    id: format!("e{episode}-t{i}"),
                    start_ms: start,
                    end_ms: end,
                    text: tasks[&t].clone(),
                    speaker: String::new(),
                    source: "imported".into(),
                    verb_frame: None,
                })
                .collect();
            let mut labels = Vec::new();
            for (i, (s, start, end)) in runs(&subtask, &times, frame_ms).into_iter().enumerate() {
                if s < 0 {
                    continue;
                }
                let value = subtasks.get(&s).ok_or_else(|| {
                    bad(
                        &name,
                        format!(
                            "episode {episode}: subtask_index {s} is not in meta/subtasks.parquet"
                        ),
                    )
                })?;
                labels.push(LabelEntry {
                    id: format!("e{episode}-s{i}"),
                    tier: "subtask".into(),
                    unit: "ms".into(),
                    start,
                    end,
                    value: value.clone(),
                    source: "imported:lerobot".into(),
                });
            }
            let video = match (e.video, &first_video) {
                (Some((chunk, file, from, to)), Some(key)) => {
                    let src_name = template(video_path, Some(key), chunk, file);
                    let src = dataset_file(dataset, &src_name)?;
                    if !src.is_file() {
                        return Err(bad(
                            &src_name,
                            format!("episode {episode}'s video file is missing"),
                        ));
                    }
                    let dst = format!("media/e{episode}.mp4");
                    let shared = episodes
                        .iter()
                        .filter(|o| o.video.is_some_and(|v| (v.0, v.1) == (chunk, file)))
                        .count()
                        > 1;
                    if !shared && from <= 1.0 / fps {
                        writer
                            .copy_file(&dst, &src)
                            .map_err(|e| bad(&src_name, e.to_string()))?;
                        Some(dst)
                    } else if let Some(ffmpeg) = ffmpeg {
                        let target = out.join(&dst);
                        if let Some(p) = target.parent() {
                            std::fs::create_dir_all(p).map_err(|e| bad(&dst, e.to_string()))?;
                        }
                        let status = std::process::Command::new(ffmpeg)
                            .args([
                                "-nostdin",
                                "-y",
                                "-loglevel",
                                "error",
                                "-ss",
                                &format!("{from:.3}"),
                                "-to",
                                &format!("{to:.3}"),
                            ])
                            .args(crate::video::input(&src))
                            .args(["-c", "copy", "-an"])
                            .arg(&target)
                            .status()
                            .map_err(|e| bad(&src_name, format!("cannot run ffmpeg: {e}")))?;
                        if !status.success() {
                            return Err(bad(
                                &src_name,
                                format!(
                                    "ffmpeg could not cut episode {episode}'s window {from}–{to} s"
                                ),
                            ));
                        }
                        Some(dst)
                    } else {
                        notes.push(format!("episode {episode}: its video is a window of {src_name} and there is no ffmpeg to cut it; left out"));
                        None
                    }
                }
                _ => None,
            };
            entries[at] = Some(DemonstrationEntry {
                id: format!("episode-{episode}"),
                name: format!("episode {episode}"),
                teacher: String::new(),
                notes: String::new(),
                video: video.map(|path| MediaEntry {
                    path,
                    media_type: "video/mp4".into(),
                    sha256: None,
                }),
                audio: None,
                streams,
                utterances,
                alignments: Vec::new(),
                labels,
            });
        }
    }
    let mut demonstrations = Vec::with_capacity(entries.len());
    for (e, entry) in episodes.iter().zip(entries) {
        demonstrations.push(entry.ok_or_else(|| {
            bad(
                "data",
                format!("episode {} has no rows in its data file", e.index),
            )
        })?);
    }
    if video_keys.len() > 1 {
        notes.push(format!(
            "only the first video key ({}) is imported; {} other(s) left out",
            video_keys[0],
            video_keys.len() - 1
        ));
    }
    let manifest = Manifest {
        format: FORMAT.into(),
        version: VERSION,
        project: ProjectEntry {
            id: None,
            name: project_name.to_string(),
            description: "Imported from a LeRobot v3.0 dataset".into(),
        },
        demonstrations,
    };
    writer
        .finish(&manifest)
        .map_err(|e| bad("manifest.json", e.to_string()))?;
    Ok((manifest, notes))
}
