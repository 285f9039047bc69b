//! The tactile-glove studio: a glove demonstration read back from its
//! `glove_pose` and `glove_force` streams, the view the browser draws
//! (heat maps and the reconstructed hand), the label tiers the T-AOG jobs
//! write, T-AOG models (kind `taog`) as And-Or graphs for the inspector,
//! and importing jAOG corpora and grammars as models.

use crate::http::error::ApiError;
use crate::http::listing::all;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use std::collections::HashMap;
use taskstudio_datasets::glove::forces::{FINGER_SENSORS, channel_names, finger_channel};
use taskstudio_datasets::glove::hand::{JOINTS, apply, forward_kinematics, joint};
use taskstudio_datasets::glove::{FORCE_CHANNELS, FORCE_STREAM, FeatureSet, POSE_STREAM};
use taskstudio_learn::grammar::Scfg;
use taskstudio_learn::parse::{CorpusScore, score_corpus};
use taskstudio_learn::taog::jaog::JaogGrammar;
use taskstudio_storage::{
    Label, ModelSummary, NewLabel, NewModel, NotFoundAsNone, StorageError, Store,
};
use utoipa::ToSchema;

/// The model kind of a temporal And-Or grammar.
pub const TAOG_KIND: &str = "taog";
/// The tier the unsupervised segmentation writes (values `e0` … `e{k-1}`).
pub const EVENTS_TIER: &str = "events";
/// The tier the T-AOG's inference writes.
pub const REFINED_TIER: &str = "events_taog";
/// The ground-truth tier of a glove bundle, when it has one.
pub const TRUTH_TIER: &str = "primitive";

/// A glove demonstration as its streams hold it.
#[derive(Debug, Clone)]
pub struct Recording {
    pub t_ms: Vec<i64>,
    pub euler: Vec<[[f64; 3]; JOINTS]>,
    pub forces: Vec<[f64; FORCE_CHANNELS]>,
}

impl Recording {
    /// The median gap between frames, ms (at least 1).
    pub fn frame_ms(&self) -> i64 {
        let mut gaps: Vec<i64> = self.t_ms.windows(2).map(|w| w[1] - w[0]).collect();
        gaps.sort_unstable();
        gaps.get(gaps.len() / 2).copied().unwrap_or(33).max(1)
    }

    /// Frames per window so that windows come at about `rate_hz`.
    pub fn window(&self, rate_hz: f64) -> usize {
        ((1000.0 / self.frame_ms() as f64 / rate_hz.max(0.1)).round() as usize).max(1)
    }

    pub fn features(&self, set: FeatureSet) -> Vec<Vec<f64>> {
        taskstudio_datasets::glove::features(&self.euler, &self.forces, set)
    }

    /// When window `w` (of `window` frames) starts, ms; past the end, the end.
    pub fn window_start_ms(&self, w: usize, window: usize) -> i64 {
        self.t_ms
            .get(w * window)
            .copied()
            .unwrap_or_else(|| self.end_ms())
    }

    /// One frame past the last frame's time.
    pub fn end_ms(&self) -> i64 {
        self.t_ms.last().map_or(0, |t| t + self.frame_ms())
    }
}

/// The demonstration's glove recording; `None` when it has no `glove_pose`
/// stream (a missing force stream reads as zeros).
pub async fn read_recording(store: &Store, demo_id: &str) -> Result<Option<Recording>, ApiError> {
    let Some((_, pose)) = store
        .stream(demo_id, POSE_STREAM)
        .await
        .not_found_as_none()?
    else {
        return Ok(None);
    };
    if pose.dim != 3 * JOINTS {
        return Err(ApiError::bad_request(format!(
            "the {POSE_STREAM} stream has {} columns; a glove has {} (16 joints × roll, pitch, yaw)",
            pose.dim,
            3 * JOINTS
        )));
    }
    let force = store
        .stream(demo_id, FORCE_STREAM)
        .await
        .not_found_as_none()?;
    if let Some((_, f)) = &force
        && f.dim != FORCE_CHANNELS
    {
        return Err(ApiError::bad_request(format!(
            "the {FORCE_STREAM} stream has {} columns; a glove has {FORCE_CHANNELS}",
            f.dim
        )));
    }
    let n = match &force {
        Some((_, f)) => pose.len().min(f.len()),
        None => pose.len(),
    };
    let euler = (0..n)
        .map(|i| {
            let row = pose.row(i);
            std::array::from_fn(|j| std::array::from_fn(|a| f64::from(row[3 * j + a])))
        })
        .collect();
    let forces = (0..n)
        .map(|i| match &force {
            Some((_, f)) => {
                let row = f.row(i);
                std::array::from_fn(|c| f64::from(row[c]))
            }
            None => [0.0; FORCE_CHANNELS],
        })
        .collect();
    Ok(Some(Recording {
        t_ms: pose.t_ms[..n].to_vec(),
        euler,
        forces,
    }))
}

/// Channel-major values of `rows` at the frames `at`.
fn channels<const N: usize>(rows: &[[f64; N]], at: &[usize]) -> Vec<Vec<f64>> {
    (0..N)
        .map(|c| at.iter().map(|&i| round(rows[i][c])).collect())
        .collect()
}

fn round(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// The hand's points (the 16 joints, then the 5 fingertips), bones as
/// point pairs, and the force channel each bone carries.
fn skeleton() -> (Vec<[usize; 2]>, Vec<Option<usize>>) {
    let mut bones = Vec::new();
    let mut sensor = Vec::new();
    for f in 0..5 {
        let chain = [0, joint(f, 0), joint(f, 1), joint(f, 2), JOINTS + f];
        for (s, pair) in chain.windows(2).enumerate() {
            bones.push([pair[0], pair[1]]);
            sensor.push(match s {
                1 => Some(finger_channel(f, false)),
                3 => Some(finger_channel(f, true)),
                _ => None,
            });
        }
    }
    (bones, sensor)
}

/// What the glove view draws: frames at about `rate_hz`, the pose and
/// force channels over them, and the hand's points per frame in the room.
/// Named channels over the frames: `values[channel][t]`.
#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct GloveChannels {
    pub names: Vec<String>,
    pub values: Vec<Vec<f64>>,
}

/// The hand skeleton the pose puts in the room, frame by frame.
#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct GloveHand {
    /// `points[t][p] = [x, y, z]`, metres, room frame: 0 wrist, 1..15
    /// phalanx joints, 16..20 fingertips.
    pub points: Vec<Vec<[f64; 3]>>,
    /// Point-index pairs drawn as bones.
    pub bones: Vec<[usize; 2]>,
    /// Per bone: the index into `force.names` of the sensor on it, or null.
    pub bone_sensor: Vec<Option<usize>>,
    /// The 16 force indices of palm_r0c0..palm_r3c3, row-major.
    pub palm_sensors: Vec<usize>,
}

/// A glove demonstration's channels over time and its hand, resampled.
#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct GloveView {
    /// Frame times, ms.
    pub t_ms: Vec<i64>,
    /// Euler angles, radians (48 channels).
    pub pose: GloveChannels,
    /// Normalised force, 0..1 (26 channels).
    pub force: GloveChannels,
    pub hand: GloveHand,
}

pub fn glove_view(rec: &Recording, rate_hz: f64) -> GloveView {
    let stride = rec.window(rate_hz);
    let at: Vec<usize> = (0..rec.t_ms.len()).step_by(stride).collect();
    let pose_rows: Vec<[f64; 3 * JOINTS]> = rec
        .euler
        .iter()
        .map(|e| std::array::from_fn(|k| e[k / 3][k % 3]))
        .collect();
    let points: Vec<Vec<[f64; 3]>> = at
        .iter()
        .map(|&i| {
            let pose = forward_kinematics(&rec.euler[i]);
            pose.position
                .iter()
                .chain(&pose.tips)
                .map(|&p| apply(&pose.wrist_in_room, p).map(round))
                .collect()
        })
        .collect();
    let (bones, bone_sensor) = skeleton();
    GloveView {
        t_ms: at.iter().map(|&i| rec.t_ms[i]).collect(),
        pose: GloveChannels {
            names: taskstudio_datasets::glove::export::pose_names(),
            values: channels(&pose_rows, &at),
        },
        force: GloveChannels {
            names: channel_names(),
            values: channels(&rec.forces, &at),
        },
        hand: GloveHand {
            points,
            bones,
            bone_sensor,
            palm_sensors: (FINGER_SENSORS..FORCE_CHANNELS).collect(),
        },
    }
}

/// A demonstration's labels on `tier`, by start.
pub async fn tier_labels(
    store: &Store,
    demo_id: &str,
    tier: &str,
) -> Result<Vec<Label>, StorageError> {
    let mut labels = all(|p| async move { store.labels(demo_id, Some(tier), &p).await }).await?;
    labels.sort_by_key(|l| (l.start, l.end));
    Ok(labels)
}

/// Replaces every label on `tier` of the demonstration by `spans`
/// (`(start_ms, end_ms, value)`), in one transaction, as `actor`.
pub async fn replace_tier(
    store: &Store,
    actor: &str,
    demo_id: &str,
    tier: &str,
    source: &str,
    spans: &[(i64, i64, String)],
) -> Result<(), StorageError> {
    let old = tier_labels(store, demo_id, tier).await?;
    let mut tx = store.write(actor).await?;
    for l in &old {
        tx.delete_label(&l.id, l.revision).await?;
    }
    for (start, end, value) in spans {
        tx.create_label(
            demo_id,
            NewLabel {
                tier: tier.into(),
                unit: Default::default(),
                start: *start,
                end: *end,
                value: value.clone(),
                source: source.into(),
            },
        )
        .await?;
    }
    tx.commit().await
}

/// The label of each window (of `window` frames) of `rec` under `labels`
/// (the one covering the window's first frame), as an index into `names`,
/// which grows as new values are seen.
pub fn window_classes(
    rec: &Recording,
    window: usize,
    windows: usize,
    labels: &[Label],
    names: &mut Vec<String>,
) -> Option<Vec<usize>> {
    if labels.is_empty() {
        return None;
    }
    let mut out = Vec::with_capacity(windows);
    for w in 0..windows {
        let t = rec.window_start_ms(w, window);
        let value = labels
            .iter()
            .find(|l| l.start <= t && t < l.end)
            .map_or("", |l| l.value.as_str());
        let index = match names.iter().position(|n| n == value) {
            Some(i) => i,
            None => {
                names.push(value.to_string());
                names.len() - 1
            }
        };
        out.push(index);
    }
    Some(out)
}

/// The body of a `taog` model: the grammar as text and as rules, and the
/// training strings it was induced from (absent in the oldest models).
#[derive(Debug, Clone, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TaogBody {
    pub text: String,
    pub grammar: Scfg,
    #[serde(default)]
    pub corpus: Vec<Vec<String>>,
}

/// A T-AOG model's grammar (its body's `grammar`).
pub fn taog_grammar(body: &Value) -> Result<Scfg, ApiError> {
    serde_json::from_value(body["grammar"].clone())
        .map_err(|e| ApiError::internal(format!("a taog model without a grammar: {e}")))
}

/// A T-AOG model's training strings (its body's `corpus`), if any.
pub fn taog_corpus(body: &Value) -> Vec<Vec<String>> {
    serde_json::from_value(body["corpus"].clone()).unwrap_or_default()
}

/// What a T-AOG model's metrics hold: the corpus score and the rule count.
#[derive(Debug, Serialize)]
pub struct TaogMetrics {
    #[serde(flatten)]
    pub score: CorpusScore,
    pub rules: usize,
}

/// Scores `g` on `corpus` for a model's metrics.
pub fn metrics(g: &Scfg, corpus: &[Vec<String>]) -> Result<TaogMetrics, String> {
    Ok(TaogMetrics {
        score: score_corpus(g, corpus)?,
        rules: g.rules.len(),
    })
}

/// Stores a T-AOG as the project's next `taog` model.
pub async fn save_taog(
    store: &Store,
    actor: &str,
    project_id: &str,
    grammar: &Scfg,
    corpus: &[Vec<String>],
    config: Value,
    training_data: Value,
) -> Result<ModelSummary, ApiError> {
    let m = metrics(grammar, corpus).map_err(ApiError::bad_request)?;
    let mut tx = store.write(actor).await?;
    let model = tx
        .create_model(
            project_id,
            NewModel {
                kind: TAOG_KIND.into(),
                parent_id: None,
                config,
                body: serde_json::to_value(TaogBody {
                    text: grammar.to_text(),
                    grammar: grammar.clone(),
                    corpus: corpus.to_vec(),
                })
                .map_err(ApiError::internal)?,
                metrics: serde_json::to_value(&m).map_err(ApiError::internal)?,
                training_data,
                occurrences: json!([]),
            },
        )
        .await?;
    tx.commit().await?;
    Ok(model)
}

/// A jAOG grammar text as an SCFG; terminals keep their patterns unless
/// `names` maps them.
pub fn jaog_to_scfg(text: &str, names: &HashMap<String, String>) -> Result<Scfg, ApiError> {
    let g = JaogGrammar::parse(text).map_err(|e| {
        ApiError::bad_request(format!("grammar: {e}"))
            .with_position(e.line as u64, Some(e.column as u64))
    })?;
    Ok(g.to_scfg(&|p| names.get(p).cloned().unwrap_or_else(|| p.to_string())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hand_has_four_bones_per_finger_and_sensors_on_two() {
        let (bones, sensor) = skeleton();
        assert_eq!(bones.len(), 20);
        assert_eq!(sensor.iter().flatten().count(), 10);
        assert!(bones.iter().flatten().all(|&p| p < JOINTS + 5));
    }
}
