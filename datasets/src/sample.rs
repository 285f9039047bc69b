//! The sample project loaded on first start: ten simulated T-shirt-folding
//! demonstrations from [`crate::cloth`] (fixed seed), each with a rendered
//! video, the key-state stream, utterances with verb frames, their
//! alignments and the ground-truth label tiers.

use crate::bundle::Manifest;
use std::path::Path;

pub const PROJECT_NAME: &str = "Sample: T-shirt folding";
/// How many demonstrations the sample has.
pub const DEMONSTRATIONS: usize = 10;
/// The simulator's seed for the sample (the one the calibration documents).
pub const SEED: u64 = 2016;

/// Writes the sample project as a bundle in `dir` (which must not exist or be
/// empty). With no `ffmpeg` the demonstrations have no video.
pub fn write_bundle(dir: &Path, ffmpeg: Option<&Path>) -> std::io::Result<Manifest> {
    crate::cloth::write_bundle(dir, ffmpeg, DEMONSTRATIONS, SEED)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cloth::features;

    #[test]
    fn the_sample_bundle_reads_back_with_streams_speech_and_labels() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("sample");
        let written = write_bundle(&root, None).unwrap();
        assert!(written.project.name.contains("Sample"));
        let b = crate::bundle::read(&root).unwrap();
        assert_eq!(b.manifest, written);
        assert_eq!(b.manifest.demonstrations.len(), DEMONSTRATIONS);
        for (d, demo) in b.manifest.demonstrations.iter().enumerate() {
            let stream = &b.streams[d][0];
            let states = &stream.samples;
            assert_eq!(states.dim, features::DIM);
            assert!(states.len() >= 3);
            // Folding leaves much less cloth in view than the flat shirt.
            let first = states.row(0)[5];
            let last = states.row(states.len() - 1)[5];
            assert!(last < 0.6 * first, "{first} -> {last}");
            assert!(!demo.utterances.is_empty());
            assert_eq!(demo.alignments.len(), demo.utterances.len());
            assert!(demo.utterances.iter().all(|u| u.verb_frame.is_some()));
            for tier in ["primitive", "status"] {
                assert!(demo.labels.iter().any(|l| l.tier == tier), "{tier}");
            }
            // One status per real state; a half-done fold seen as a state has none,
            // and such states lie strictly inside a step, never first or last.
            let labelled: Vec<i64> = demo
                .labels
                .iter()
                .filter(|l| l.tier == "status")
                .map(|l| l.start)
                .collect();
            assert!(labelled.windows(2).all(|w| w[0] < w[1]) && labelled.len() <= states.len());
            assert_eq!(labelled.first(), Some(&0));
            assert_eq!(labelled.last(), Some(&(states.len() as i64 - 1)));
            assert!(demo.labels.iter().all(|l| l.unit == "state"));
            assert!(demo.video.is_none());
        }
        assert!(
            b.manifest
                .demonstrations
                .iter()
                .any(|d| d.labels.iter().any(|l| l.tier == "complex"))
        );
    }

    /// Measures the whole sample with video (run with `--ignored`; needs ffmpeg).
    #[test]
    #[ignore]
    fn the_sample_with_video_is_quick_to_generate() {
        let Some(ffmpeg) = crate::video::find_ffmpeg() else {
            eprintln!("no ffmpeg");
            return;
        };
        let dir = tempfile::tempdir().unwrap();
        let t = std::time::Instant::now();
        let m = write_bundle(&dir.path().join("sample"), Some(&ffmpeg)).unwrap();
        let took = t.elapsed();
        eprintln!("sample with video: {took:.2?}");
        assert!(m.demonstrations.iter().all(|d| d.video.is_some()));
        assert!(took.as_secs_f64() < 20.0, "{took:?}");
    }
}
