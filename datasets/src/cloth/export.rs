//! Writing simulated demonstrations as a bundle the studio imports: video,
//! the `states` stream, utterances with verb frames, Δ as alignments, and
//! the ground truth as label tiers (`primitive`, `complex`, `status`, all in
//! state units).

use super::demo::Recording;
use super::render::{self, FPS, HEIGHT, WIDTH};
use super::{ClothConfig, ClothDemonstration, main_demo, status_name};
use crate::audio::speak::{find_espeak, write_track};
use crate::bundle::{
    AlignmentEntry, BundleWriter, DemonstrationEntry, FORMAT, LabelEntry, Manifest, MediaEntry,
    ProjectEntry, StreamEntry, UtteranceEntry, VERSION,
};
use crate::streams::write_csv;
use crate::video::{encode_webm, mux_audio};
use std::path::Path;

/// Writes the first `demonstrations` demonstrations of the default
/// simulation with `seed` as a bundle in `dir` (which must not exist or be
/// empty), named [`crate::sample::PROJECT_NAME`]. With no `ffmpeg` the
/// demonstrations have no video; with `espeak-ng` as well, each video has
/// an audio track in which every utterance is spoken at its time.
pub fn write_bundle(
    dir: &Path,
    ffmpeg: Option<&Path>,
    demonstrations: usize,
    seed: u64,
) -> std::io::Result<Manifest> {
    let config = ClothConfig::default();
    let writer = BundleWriter::create(dir)?;
    let demos: Vec<(ClothDemonstration, Recording)> = (0..demonstrations)
        .map(|i| main_demo(&config, seed, i))
        .collect();
    let espeak = find_espeak();
    let mut entries = Vec::new();
    for (demo, recording) in &demos {
        let video = match ffmpeg {
            Some(ffmpeg) => {
                let path = format!("media/{}.webm", demo.id);
                std::fs::create_dir_all(dir.join("media"))?;
                let target = dir.join(&path);
                match &espeak {
                    // The teacher's words, spoken at their times, as the video's audio.
                    Some(espeak) => {
                        let scratch = tempfile::tempdir()?;
                        let silent = scratch.path().join("silent.webm");
                        let speech = scratch.path().join("speech.wav");
                        encode_webm(
                            ffmpeg,
                            WIDTH,
                            HEIGHT,
                            FPS,
                            render::frames(recording),
                            &silent,
                        )?;
                        let said: Vec<(i64, &str)> = demo
                            .utterances
                            .iter()
                            .map(|u| (u.start_ms, u.text.as_str()))
                            .collect();
                        write_track(espeak, &said, recording.end_ms, &speech)?;
                        mux_audio(ffmpeg, &silent, &speech, &target)?;
                    }
                    None => encode_webm(
                        ffmpeg,
                        WIDTH,
                        HEIGHT,
                        FPS,
                        render::frames(recording),
                        &target,
                    )?,
                }
                Some(MediaEntry {
                    path,
                    media_type: "video/webm".into(),
                    sha256: None,
                })
            }
            None => None,
        };
        entries.push(entry(&writer, demo, video)?);
    }
    let manifest = Manifest {
        format: FORMAT.into(),
        version: VERSION,
        project: ProjectEntry {
            id: None,
            name: crate::sample::PROJECT_NAME.into(),
            description: format!(
                "{demonstrations} simulated T-shirt-folding demonstrations by six teachers \
                 (seed {seed}): key visual states measured from the folded outline, speech \
                 aligned to them by timing, and the ground truth as label tiers."
            ),
        },
        demonstrations: entries,
    };
    writer.finish(&manifest)?;
    Ok(manifest)
}

fn entry(
    writer: &BundleWriter,
    demo: &ClothDemonstration,
    video: Option<MediaEntry>,
) -> std::io::Result<DemonstrationEntry> {
    let stream_path = format!("streams/{}/states.csv", demo.id);
    writer.write_file(
        &stream_path,
        write_csv(Some(&demo.feature_names), &demo.states).as_bytes(),
    )?;
    let mut utterances = Vec::new();
    let mut alignments = Vec::new();
    for (k, u) in demo.utterances.iter().enumerate() {
        let id = format!("{}-u{k}", demo.id);
        utterances.push(UtteranceEntry {
            id: id.clone(),
            start_ms: u.start_ms,
            end_ms: u.end_ms,
            text: u.text.clone(),
            speaker: demo.teacher.clone(),
            source: "typed".into(),
            verb_frame: Some(u.frame.clone()),
        });
        alignments.push(AlignmentEntry {
            id: format!("{id}-a"),
            utterance_id: id,
            stream: "states".into(),
            start_index: u.span.0 as i64,
            end_index: u.span.1 as i64,
            source: "timing".into(),
        });
    }
    let label = |id: String, tier: &str, (start, end): (usize, usize), value: String| LabelEntry {
        id,
        tier: tier.into(),
        unit: "state".into(),
        start: start as i64,
        end: end as i64,
        value,
        source: "ground_truth".into(),
    };
    let mut labels = Vec::new();
    for (k, a) in demo.primitive_actions.iter().enumerate() {
        labels.push(label(
            format!("{}-p{k}", demo.id),
            "primitive",
            a.span,
            a.frame.to_string(),
        ));
    }
    for (k, a) in demo.complex_actions.iter().enumerate() {
        labels.push(label(
            format!("{}-c{k}", demo.id),
            "complex",
            a.span,
            a.frame.to_string(),
        ));
    }
    // A half-done fold seen as a key state has no status: it gets no label.
    for (i, &s) in demo
        .true_status
        .iter()
        .enumerate()
        .filter(|(_, s)| **s != super::SPURIOUS)
    {
        labels.push(label(
            format!("{}-s{i}", demo.id),
            "status",
            (i, i),
            status_name(s),
        ));
    }
    Ok(DemonstrationEntry {
        id: demo.id.clone(),
        name: format!("{} ({})", demo.strategy, demo.teacher),
        teacher: demo.teacher.clone(),
        notes: format!("Simulated: {} by {}.", demo.strategy, demo.teacher),
        video,
        audio: None,
        streams: vec![StreamEntry {
            name: "states".into(),
            kind: "states".into(),
            path: stream_path,
            scene: None,
        }],
        utterances,
        alignments,
        labels,
    })
}
