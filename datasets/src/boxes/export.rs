//! Writing simulated clips as a bundle the studio imports: per clip a
//! demonstration with the `detectors` stream (the seven terminals, in
//! [`TERMINALS`] order), the learned colour histogram of the object as the
//! one-sample stream `object_colour`, the participant's words as an utterance over the
//! whole clip with its verb frame, and the ground truth as two label tiers
//! in milliseconds: `action` (one label, the action's name) and `event`
//! (one label per run of the true phase). With ffmpeg, a video of the
//! scene drawn from the trackers ([`super::render`]).

use super::render::{FPS, HEIGHT, WIDTH};
use super::{
    Clip, PROJECT_NAME, STEP_MS, StudyConfig, TERMINALS, first_clips, participants,
    train_detectors, verb_frame,
};
use crate::bundle::{
    BundleWriter, DemonstrationEntry, FORMAT, LabelEntry, Manifest, MediaEntry, ProjectEntry,
    StreamEntry, UtteranceEntry, VERSION,
};
use crate::streams::write_csv;
use crate::video::encode_webm;
use std::path::Path;
use taskstudio_learn::Samples;

/// The stream with the object's learned colour histogram (32 hue bins).
pub const OBJECT_COLOUR_STREAM: &str = "object_colour";

/// Writes the first `clips` clips of the default study with `seed` as a
/// bundle in `dir` (which must not exist or be empty), named
/// [`PROJECT_NAME`]; with `ffmpeg`, each clip has a video of the scene
/// ([`super::render`]).
pub fn write_bundle(
    dir: &Path,
    clips: usize,
    seed: u64,
    ffmpeg: Option<&Path>,
) -> std::io::Result<Manifest> {
    let config = StudyConfig::default();
    let writer = BundleWriter::create(dir)?;
    let detectors = train_detectors(&config, seed);
    let who = participants(&config, seed);
    let clips = first_clips(&config, &detectors, &who, seed, clips);
    let mut entries = Vec::with_capacity(clips.len());
    for clip in &clips {
        let mut e = entry(&writer, clip)?;
        if let Some(ffmpeg) = ffmpeg {
            let path = format!("media/{}.webm", clip.id);
            std::fs::create_dir_all(dir.join("media"))?;
            let frames = super::render::frames(clip, &config);
            encode_webm(ffmpeg, WIDTH, HEIGHT, FPS, frames, &dir.join(&path))?;
            e.video = Some(MediaEntry {
                path,
                media_type: "video/webm".into(),
                sha256: None,
            });
        }
        entries.push(e);
    }
    let manifest = Manifest {
        format: FORMAT.into(),
        version: VERSION,
        project: ProjectEntry {
            id: None,
            name: PROJECT_NAME.into(),
            description: format!(
                "{} simulated clips of the box-handling study (seed {seed}): participants \
                 drop objects into a box, place them in it or set them down beside it; \
                 per 100 ms step the seven low-level detectors (abox, lbox, aobj, lobj, \
                 contact, ogone, hgone), the participant's words, and the true action and \
                 phases as label tiers.",
                clips.len()
            ),
        },
        demonstrations: entries,
    };
    writer.finish(&manifest)?;
    Ok(manifest)
}

fn entry(writer: &BundleWriter, clip: &Clip) -> std::io::Result<DemonstrationEntry> {
    let names: Vec<String> = TERMINALS.iter().map(|s| s.to_string()).collect();
    let mut samples = Samples::new(TERMINALS.len());
    for (t, row) in clip.t_ms.iter().zip(&clip.detectors) {
        samples.push(*t, &row.map(|v| v as f32));
    }
    let stream_path = format!("streams/{}/detectors.csv", clip.id);
    writer.write_file(&stream_path, write_csv(Some(&names), &samples).as_bytes())?;
    // The object's description as the system learned it (§III-D): one
    // sample of the colour histogram, to associate the action with.
    let bins: Vec<String> = (0..clip.learned_histogram.len())
        .map(|i| format!("hue{i:02}"))
        .collect();
    let mut colour = Samples::new(bins.len());
    let histogram: Vec<f32> = clip.learned_histogram.iter().map(|&v| v as f32).collect();
    colour.push(0, &histogram);
    let colour_path = format!("streams/{}/object_colour.csv", clip.id);
    writer.write_file(&colour_path, write_csv(Some(&bins), &colour).as_bytes())?;
    let end_ms = clip.truth.len() as i64 * STEP_MS;
    let speaker = format!("p{:02}", clip.participant + 1);
    let mut labels = vec![LabelEntry::ground_truth(
        format!("{}-action", clip.id),
        "action",
        0,
        end_ms,
        clip.action.name(),
    )];
    labels.extend(LabelEntry::ground_truth_runs(
        &format!("{}-e", clip.id),
        "event",
        &clip.truth,
        |i| i as i64 * STEP_MS,
    ));
    let c = &clip.conditions;
    let mut notes = format!(
        "Simulated: {} with the {} by participant {}, set {}; {} steps of {STEP_MS} ms ({end_ms} ms).",
        clip.action.name(),
        clip.object.name,
        clip.participant + 1,
        clip.set + 1,
        clip.truth.len(),
    );
    for (flag, what) in [
        (c.tracker_error, " Wrong object patch learned."),
        (c.reflection, " Reflections on the object."),
        (c.hand_occlusion_ms.is_some(), " The hand is occluded once."),
        (c.extreme.is_some(), " Extreme pace."),
    ] {
        if flag {
            notes.push_str(what);
        }
    }
    Ok(DemonstrationEntry {
        id: clip.id.clone(),
        name: clip.id.clone(),
        teacher: speaker.clone(),
        notes,
        video: None,
        audio: None,
        streams: vec![
            StreamEntry {
                name: "detectors".into(),
                kind: "detectors".into(),
                path: stream_path,
                scene: None,
            },
            StreamEntry {
                name: OBJECT_COLOUR_STREAM.into(),
                kind: "histogram".into(),
                path: colour_path,
                scene: None,
            },
        ],
        utterances: vec![UtteranceEntry {
            id: format!("{}-u0", clip.id),
            start_ms: 0,
            end_ms,
            text: clip.utterance.clone(),
            speaker,
            source: "typed".into(),
            verb_frame: Some(verb_frame(clip.action, &clip.object)),
        }],
        alignments: Vec::new(),
        labels,
    })
}
