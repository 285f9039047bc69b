//! Writing simulated glove demonstrations as a bundle the studio imports:
//! per demonstration the streams [`POSE_STREAM`] (48 columns, `wrist_roll`,
//! `wrist_pitch`, `wrist_yaw`, `thumb_proximal_roll`, …) and
//! [`FORCE_STREAM`] (26 columns, `thumb_proximal`, `thumb_distal`, …,
//! `palm_r0c0` … `palm_r3c3`), and the ground truth as two label tiers in
//! milliseconds: `primitive` (one label per run of the true primitive) and
//! `bottle` (one label over the whole demonstration, the bottle's name).

use super::forces::channel_names;
use super::hand::{AXES, JOINTS, joint_name};
use super::{GloveDemo, PROJECT_NAME};
use crate::bundle::{
    BundleWriter, DemonstrationEntry, FORMAT, LabelEntry, Manifest, ProjectEntry, StreamEntry,
    VERSION,
};
use crate::streams::write_csv;
use std::path::Path;
use taskstudio_learn::Samples;

/// The stream of the joints' Euler angles.
pub const POSE_STREAM: &str = "glove_pose";
/// The stream of the force readings.
pub const FORCE_STREAM: &str = "glove_force";

/// The pose stream's columns: `<joint>_<axis>`.
pub fn pose_names() -> Vec<String> {
    (0..JOINTS)
        .flat_map(|j| AXES.map(|a| format!("{}_{a}", joint_name(j))))
        .collect()
}

/// Writes `demos` as a bundle in `dir` (which must not exist or be empty),
/// named [`PROJECT_NAME`].
pub fn write_bundle(dir: &Path, demos: &[GloveDemo]) -> std::io::Result<Manifest> {
    let writer = BundleWriter::create(dir)?;
    let mut entries = Vec::with_capacity(demos.len());
    for demo in demos {
        entries.push(entry(&writer, demo)?);
    }
    let manifest = Manifest {
        format: FORMAT.into(),
        version: VERSION,
        project: ProjectEntry {
            id: None,
            name: PROJECT_NAME.into(),
            description: format!(
                "{} simulated tactile-glove demonstrations of opening three medicine \
                 bottles (1: twist; 2: push while twisting; 3: pinch the safety lock \
                 while twisting): per frame the 16 joints' IMU angles, 26 force \
                 readings, and the true primitive and bottle as label tiers.",
                demos.len()
            ),
        },
        demonstrations: entries,
    };
    writer.finish(&manifest)?;
    Ok(manifest)
}

fn entry(writer: &BundleWriter, demo: &GloveDemo) -> std::io::Result<DemonstrationEntry> {
    let pose_names = pose_names();
    let mut pose = Samples::new(pose_names.len());
    let force_names = channel_names();
    let mut force = Samples::new(force_names.len());
    for ((t, euler), forces) in demo.t_ms.iter().zip(&demo.euler).zip(&demo.forces) {
        let row: Vec<f32> = euler.iter().flatten().map(|&v| v as f32).collect();
        pose.push(*t, &row);
        force.push(*t, &forces.map(|v| v as f32));
    }
    let pose_path = format!("streams/{}/{POSE_STREAM}.csv", demo.id);
    writer.write_file(&pose_path, write_csv(Some(&pose_names), &pose).as_bytes())?;
    let force_path = format!("streams/{}/{FORCE_STREAM}.csv", demo.id);
    writer.write_file(
        &force_path,
        write_csv(Some(&force_names), &force).as_bytes(),
    )?;
    // The last frame lasts one frame period.
    let end_ms = match demo.t_ms.last() {
        Some(&t) => t + (1000.0 / demo.fps).round() as i64,
        None => 0,
    };
    let mut labels = vec![LabelEntry::ground_truth(
        format!("{}-bottle", demo.id),
        "bottle",
        0,
        end_ms,
        demo.bottle.name(),
    )];
    labels.extend(LabelEntry::ground_truth_runs(
        &format!("{}-p", demo.id),
        "primitive",
        &demo.truth,
        |i| demo.t_ms.get(i).copied().unwrap_or(end_ms),
    ));
    Ok(DemonstrationEntry {
        id: demo.id.clone(),
        name: demo.id.clone(),
        teacher: format!("s{:02}", demo.subject + 1),
        notes: format!(
            "Simulated: {} (bottle {}) by subject {}; {} frames at {:.1} Hz ({end_ms} ms).",
            demo.bottle.name(),
            demo.bottle.number(),
            demo.subject + 1,
            demo.len(),
            demo.fps,
        ),
        video: None,
        audio: None,
        streams: vec![
            StreamEntry {
                name: POSE_STREAM.into(),
                kind: POSE_STREAM.into(),
                path: pose_path,
                scene: None,
            },
            StreamEntry {
                name: FORCE_STREAM.into(),
                kind: FORCE_STREAM.into(),
                path: force_path,
                scene: None,
            },
        ],
        utterances: Vec::new(),
        alignments: Vec::new(),
        labels,
    })
}
