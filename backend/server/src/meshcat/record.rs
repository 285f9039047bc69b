//! Recording a project's scene into a demonstration: while a recording
//! runs, every `set_transform` the scene takes (from a meshcat client over
//! ZeroMQ, or the studio's own robot) is kept with its time since the start.
//! Stopping stores one stream — each moved path's 16 matrix values per
//! sample, kind [`POSES_KIND`] — with the scene's objects beside it, so the
//! demonstration page replays the motion in meshcat's viewer in step with
//! its video (which starts when the recording did).

use super::protocol::{IDENTITY, Matrix};
use super::replay::PathPoses;
use bytes::Bytes;
use std::collections::{BTreeMap, BTreeSet};
use std::time::Instant;
use taskstudio_datasets::scene::pack_commands;
use taskstudio_learn::Samples;

/// The kind of a stream recorded from a scene.
pub const POSES_KIND: &str = "meshcat_poses";

/// A sample per 10 ms at most: the transforms of one frame (a client
/// sends a robot's links one by one) go in one sample, at the frame's end.
pub const FRAME_MS: i64 = 10;

/// The most paths one recording follows, transforms it keeps, and values
/// (samples × 16 × paths) its stream may hold; later transforms, and ones
/// whose matrix is unreadable or not finite, are counted as dropped. Ten
/// paths moving at 100 Hz reach the transform limit after about 200 s.
pub const MAX_PATHS: usize = 256;
pub const MAX_TRANSFORMS: usize = 200_000;
pub const MAX_VALUES: usize = 8_000_000;

/// Whether the stream can store the matrix (as f32, finite).
fn storable(m: &Matrix) -> bool {
    m.iter().all(|v| v.is_finite() && v.abs() < 1e30)
}

/// A recording under way.
#[derive(Debug)]
pub struct Recorder {
    pub demonstration_id: String,
    pub stream: String,
    pub started_at: chrono::DateTime<chrono::Utc>,
    started: Instant,
    /// Each path's transform when the recording started: the first sample's
    /// pose (a path that had none starts at its first recorded one).
    initial: BTreeMap<String, Matrix>,
    /// Each kept transform: its frame's end (ms), path and matrix.
    transforms: Vec<(i64, String, Matrix)>,
    moved: BTreeSet<String>,
    /// How many frames have a transform.
    frames: usize,
    pub dropped: usize,
}

/// A finished recording, ready to store.
#[derive(Debug)]
pub struct Recorded {
    pub samples: Samples,
    /// `<path>[0]` … `<path>[15]` for each path, column-major as meshcat's matrices.
    pub schema: Vec<String>,
    /// The scene's commands when the recording stopped, packed.
    pub scene: Vec<u8>,
}

impl Recorder {
    pub fn new(
        demonstration_id: String,
        stream: String,
        mut initial: BTreeMap<String, Matrix>,
    ) -> Self {
        // A path whose pose cannot be stored starts at its first recorded one.
        initial.retain(|_, m| storable(m));
        Recorder {
            demonstration_id,
            stream,
            started_at: chrono::Utc::now(),
            started: Instant::now(),
            initial,
            transforms: Vec::new(),
            moved: BTreeSet::new(),
            frames: 0,
            dropped: 0,
        }
    }

    /// Milliseconds since the recording started.
    pub fn elapsed_ms(&self) -> i64 {
        self.started.elapsed().as_millis() as i64
    }

    /// Keeps a transform of `path` (`None`: its matrix could not be read).
    pub fn transform(&mut self, path: &str, matrix: Option<Matrix>) {
        let Some(matrix) = matrix.filter(storable) else {
            self.dropped += 1;
            return;
        };
        let t = self.elapsed_ms();
        let frame_end = (t.max(1) + FRAME_MS - 1) / FRAME_MS * FRAME_MS;
        let known = self.moved.contains(path);
        let new_frame = self.transforms.last().is_none_or(|last| last.0 < frame_end);
        let paths = self.moved.len() + usize::from(!known);
        let frames = self.frames + usize::from(new_frame);
        if self.transforms.len() >= MAX_TRANSFORMS
            || paths > MAX_PATHS
            || (frames + 1) * 16 * paths > MAX_VALUES
        {
            self.dropped += 1;
            return;
        }
        if !known {
            self.moved.insert(path.to_string());
        }
        self.frames = frames;
        self.transforms.push((frame_end, path.to_string(), matrix));
    }

    /// How many transforms are kept so far.
    pub fn transforms(&self) -> usize {
        self.transforms.len()
    }

    /// The stream: a sample at 0 with each moved path's starting pose, then
    /// one at the end of each frame a transform came in, every path's latest
    /// pose. `None` when nothing moved.
    pub fn finish(self, scene: &[Bytes]) -> Option<Recorded> {
        let paths: Vec<String> = self.moved.iter().cloned().collect();
        if paths.is_empty() {
            return None;
        }
        let index: BTreeMap<&str, usize> = paths
            .iter()
            .enumerate()
            .map(|(i, p)| (p.as_str(), i))
            .collect();
        // A path the tree did not hold at the start begins at its first pose.
        let mut pose: Vec<Option<Matrix>> =
            paths.iter().map(|p| self.initial.get(p).copied()).collect();
        for (_, path, m) in &self.transforms {
            pose[index[path.as_str()]].get_or_insert(*m);
        }
        let mut pose: Vec<Matrix> = pose.into_iter().map(|m| m.unwrap_or(IDENTITY)).collect();
        let mut samples = Samples::new(16 * paths.len());
        let row = |pose: &[Matrix]| -> Vec<f32> {
            pose.iter()
                .flat_map(|m| m.iter().map(|&v| v as f32))
                .collect()
        };
        samples.push(0, &row(&pose));
        let mut k = 0;
        while k < self.transforms.len() {
            let t = self.transforms[k].0;
            // Every transform of the same frame goes in one sample.
            while k < self.transforms.len() && self.transforms[k].0 == t {
                let (_, path, m) = &self.transforms[k];
                pose[index[path.as_str()]] = *m;
                k += 1;
            }
            samples.push(t, &row(&pose));
        }
        let schema = paths
            .iter()
            .flat_map(|p| (0..16).map(move |i| format!("{p}[{i}]")))
            .collect();
        Some(Recorded {
            samples,
            schema,
            scene: pack_commands(scene),
        })
    }
}

/// A stream of [`POSES_KIND`] read back: each path's matrices (the schema
/// names the paths), or `None` when the schema is not one a recording wrote.
pub fn poses_of(schema: &[String], samples: &Samples) -> Option<Vec<PathPoses>> {
    if samples.dim == 0 || !samples.dim.is_multiple_of(16) || schema.len() != samples.dim {
        return None;
    }
    let mut out = Vec::new();
    for (p, names) in schema.chunks(16).enumerate() {
        let path = names[0].strip_suffix("[0]")?.to_string();
        let matrices = samples
            .values
            .chunks(samples.dim)
            .map(|row| std::array::from_fn(|i| f64::from(row[16 * p + i])))
            .collect();
        out.push(PathPoses { path, matrices });
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::meshcat::protocol::{rotation_y, translation};

    #[test]
    fn a_recording_holds_every_moved_path_forward_filled_and_reads_back() {
        let mut initial = BTreeMap::new();
        initial.insert("/meshcat/a".to_string(), translation([0.0, 0.0, 1.0]));
        let mut r = Recorder::new("d".into(), "meshcat".into(), initial);
        r.transform("/meshcat/b", Some(rotation_y(0.5, [0.0; 3])));
        std::thread::sleep(std::time::Duration::from_millis(2 * FRAME_MS as u64));
        r.transform("/meshcat/a", Some(translation([2.0, 0.0, 0.0])));
        let rec = r.finish(&[Bytes::from_static(b"obj")]).unwrap();
        assert_eq!(rec.samples.dim, 32);
        // The start, then one sample per frame with transforms, at its end.
        assert_eq!(rec.samples.len(), 3);
        assert_eq!(rec.samples.t_ms[0], 0);
        assert!(rec.samples.t_ms.windows(2).all(|w| w[0] < w[1]));
        assert!(rec.samples.t_ms.iter().all(|t| t % FRAME_MS == 0));
        let poses = poses_of(&rec.schema, &rec.samples).unwrap();
        assert_eq!(poses[0].path, "/meshcat/a");
        // a starts where the tree had it, then moves; b keeps its turn.
        assert_eq!(poses[0].matrices[0][14], 1.0);
        assert_eq!(poses[0].matrices[2][12], 2.0);
        // b was not in the tree: it starts at its first recorded pose.
        assert_eq!(poses[1].matrices[0], poses[1].matrices[1]);
        assert!((poses[1].matrices[2][0] - 0.5f64.cos()).abs() < 1e-6);
        assert!(!rec.scene.is_empty());
    }

    #[test]
    fn nothing_moved_is_no_recording_and_the_limits_count_what_is_dropped() {
        let r = Recorder::new("d".into(), "meshcat".into(), BTreeMap::new());
        assert!(r.finish(&[]).is_none());
        let mut r = Recorder::new("d".into(), "meshcat".into(), BTreeMap::new());
        for p in 0..MAX_PATHS + 3 {
            r.transform(&format!("/p{p}"), Some(IDENTITY));
        }
        assert_eq!(r.transforms(), MAX_PATHS);
        assert_eq!(r.dropped, 3);
        // A path already followed still records.
        r.transform("/p0", Some(IDENTITY));
        assert_eq!(r.transforms(), MAX_PATHS + 1);
        // Unreadable and non-finite matrices are dropped.
        let mut bad = IDENTITY;
        bad[3] = f64::NAN;
        r.transform("/p0", Some(bad));
        r.transform("/p0", None);
        assert_eq!((r.transforms(), r.dropped), (MAX_PATHS + 1, 5));
        // Frames × 16 × paths is bounded: with 256 paths, about 1,950 frames.
        let mut r = Recorder::new("d".into(), "meshcat".into(), BTreeMap::new());
        r.transforms.push((10, "/p".into(), IDENTITY));
        r.moved.insert("/p".into());
        r.frames = MAX_VALUES / 16 - 1;
        r.started -= std::time::Duration::from_secs(1);
        r.transform("/p", Some(IDENTITY));
        assert_eq!((r.transforms(), r.dropped), (1, 1));
    }

    #[test]
    fn a_starting_pose_the_stream_cannot_store_gives_way_to_the_first_recorded_one() {
        let mut bad = IDENTITY;
        bad[12] = f64::INFINITY;
        let initial = BTreeMap::from([("/a".to_string(), bad)]);
        let mut r = Recorder::new("d".into(), "meshcat".into(), initial);
        r.transform("/a", Some(translation([1.0, 0.0, 0.0])));
        let rec = r.finish(&[]).unwrap();
        assert!(rec.samples.values.iter().all(|v| v.is_finite()));
        assert_eq!(rec.samples.values[12], 1.0);
    }

    #[test]
    fn a_schema_not_of_a_recording_is_refused() {
        let mut s = Samples::new(16);
        s.push(0, &[0.0; 16]);
        assert!(poses_of(&vec!["x".to_string(); 16], &s).is_none());
        assert!(poses_of(&vec!["x".to_string(); 2], &s).is_none());
    }
}
