//! Speech for simulated demonstrations: each utterance spoken by Debian's
//! `espeak-ng` at its time, mixed into one track, so the sample project
//! exercises the speech jobs (detection, recognition) end to end.

use super::read_wav_mono_path;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// `espeak-ng` from `TASKSTUDIO_ESPEAK` or the `PATH`.
pub fn find_espeak() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("TASKSTUDIO_ESPEAK") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join("espeak-ng"))
        .find(|p| p.is_file())
}

/// One utterance spoken by `espeak` (American English, 150 words a minute):
/// its samples and their rate.
pub fn speak(espeak: &Path, text: &str) -> std::io::Result<(Vec<f32>, u32)> {
    // A file, not --stdout: the streamed header has no data length.
    let dir = tempfile::tempdir()?;
    let wav = dir.path().join("utterance.wav");
    let out = Command::new(espeak)
        .args(["-v", "en-us", "-s", "150", "-w"])
        .arg(&wav)
        .arg("--")
        .arg(text)
        .stdin(Stdio::null())
        .stderr(Stdio::piped())
        .output()?;
    if !out.status.success() {
        return Err(std::io::Error::other(format!(
            "espeak-ng failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    read_wav_mono_path(&wav).map_err(|e| std::io::Error::other(e.to_string()))
}

/// A mono 16-bit WAV of `duration_ms` at `out` with each `(start_ms, text)`
/// spoken from its start (overlapping speech is mixed), over faint room
/// noise so the track is never digital silence.
pub fn write_track(
    espeak: &Path,
    utterances: &[(i64, &str)],
    duration_ms: i64,
    out: &Path,
) -> std::io::Result<()> {
    let mut rate = 22_050;
    let mut spoken = Vec::with_capacity(utterances.len());
    for &(start_ms, text) in utterances {
        let (samples, r) = speak(espeak, text)?;
        rate = r;
        spoken.push((start_ms, samples));
    }
    let len = (duration_ms.max(0) as u64 * rate as u64 / 1000) as usize;
    let mut track = vec![0.0f32; len];
    for (start_ms, samples) in spoken {
        let at = (start_ms.max(0) as u64 * rate as u64 / 1000) as usize;
        if at + samples.len() > track.len() {
            track.resize(at + samples.len(), 0.0);
        }
        for (t, s) in track[at..].iter_mut().zip(samples) {
            *t += s;
        }
    }
    // Deterministic low-level noise (a linear congruential generator).
    let mut seed = 2016u32;
    for t in &mut track {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        *t += ((seed >> 8) as f32 / (1u32 << 24) as f32 - 0.5) * 0.001;
    }
    super::write_wav_mono(out, &track, rate).map_err(std::io::Error::other)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::audio::{VadConfig, detect};

    #[test]
    fn a_spoken_track_has_speech_where_the_utterances_are() {
        let Some(espeak) = find_espeak() else {
            // make test installs espeak-ng; a bare `cargo test` may not have it.
            eprintln!("espeak-ng is not installed; skipping");
            return;
        };
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("track.wav");
        write_track(
            &espeak,
            &[(1000, "fold the right sleeve"), (5000, "now in half")],
            8000,
            &out,
        )
        .unwrap();
        let (samples, rate) = crate::audio::read_wav_mono_path(&out).unwrap();
        assert_eq!(samples.len() as u32, 8 * rate);
        let regions = detect(&samples, rate, &VadConfig::default(), &mut |_| {});
        assert_eq!(regions.len(), 2, "{regions:?}");
        assert!((regions[0].start_ms - 1000).abs() < 150, "{regions:?}");
        assert!((regions[1].start_ms - 5000).abs() < 150, "{regions:?}");
    }
}
