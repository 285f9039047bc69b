//! `taskstudio bench speech`: how fast the `recognise-speech` job's
//! recogniser (voice-activity detection, then PocketSphinx over each speech
//! region) runs, in seconds per second of audio, and how many words it gets
//! right, on the sample's espeak-ng speech (each demonstration on its own, as
//! the job sees it) and on one long recording made of the sample's tracks
//! end to end. Decoding the media with ffmpeg is not counted.

use crate::jobs::recogniser::{RATE, Recogniser, words_of};
use anyhow::Context;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;
use taskstudio_datasets::audio::{VadConfig, detect, read_wav_mono_path, speak, write_wav_mono};
use taskstudio_datasets::cloth::{ClothConfig, main_demonstration};

/// One row of the table.
#[derive(Debug, Serialize)]
struct SpeechRow {
    recording: String,
    audio_s: f64,
    regions: usize,
    seconds: f64,
    /// Seconds of work per second of audio (1.0: real time).
    seconds_per_audio_second: f64,
    /// 1 − (substitutions + deletions + insertions) / reference words.
    word_accuracy: f64,
    reference_words: usize,
}

/// A recording and the words said in it, in order.
struct Track {
    samples: Vec<f32>,
    reference: Vec<String>,
}

pub(super) async fn run(python: PathBuf, minutes: f64, json: Option<&Path>) -> anyhow::Result<()> {
    let espeak =
        speak::find_espeak().context("espeak-ng is not installed (make run installs it)")?;
    let ffmpeg = taskstudio_datasets::video::find_ffmpeg().context("ffmpeg is not installed")?;
    let dir = tempfile::tempdir()?;
    let config = ClothConfig::default();
    let mut tracks = Vec::new();
    eprintln!(
        "speaking the sample's {} demonstrations…",
        taskstudio_datasets::sample::DEMONSTRATIONS
    );
    for i in 0..taskstudio_datasets::sample::DEMONSTRATIONS {
        let (demo, end_ms) = main_demonstration(&config, taskstudio_datasets::sample::SEED, i);
        let said: Vec<(i64, &str)> = demo
            .utterances
            .iter()
            .map(|u| (u.start_ms, u.text.as_str()))
            .collect();
        let spoken = dir.path().join(format!("{i}.wav"));
        speak::write_track(&espeak, &said, end_ms, &spoken)?;
        let at_rate = dir.path().join(format!("{i}-16k.wav"));
        resample(&ffmpeg, &spoken, &at_rate)?;
        let (samples, _) = read_wav_mono_path(&at_rate)?;
        let reference = demo
            .utterances
            .iter()
            .flat_map(|u| words_of(&u.text).collect::<Vec<_>>())
            .collect();
        tracks.push(Track { samples, reference });
    }
    // The job's vocabulary: every word of the project's utterances.
    let vocabulary: Vec<String> = tracks
        .iter()
        .flat_map(|t| t.reference.iter().cloned())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();

    let mut rows = Vec::new();
    let mut sample = Measured::default();
    for (i, t) in tracks.iter().enumerate() {
        let wav = dir.path().join(format!("{i}-input.wav"));
        write_wav_mono(&wav, &t.samples, RATE)?;
        sample.add(
            recognise(&python, &wav, &t.samples, &vocabulary).await?,
            &t.reference,
        );
    }
    rows.push(sample.row("sample (10 demonstrations, one by one)"));

    let target = (minutes * 60.0 * f64::from(RATE)) as usize;
    let mut long = Track {
        samples: Vec::with_capacity(target),
        reference: Vec::new(),
    };
    'fill: loop {
        for t in &tracks {
            if long.samples.len() >= target {
                break 'fill;
            }
            long.samples.extend_from_slice(&t.samples);
            long.reference.extend(t.reference.iter().cloned());
        }
    }
    let wav = dir.path().join("long.wav");
    write_wav_mono(&wav, &long.samples, RATE)?;
    eprintln!(
        "recognising {:.1} minutes of speech in one recording…",
        long.samples.len() as f64 / f64::from(RATE) / 60.0
    );
    let mut one = Measured::default();
    one.add(
        recognise(&python, &wav, &long.samples, &vocabulary).await?,
        &long.reference,
    );
    rows.push(one.row(&format!(
        "{minutes:.0}-minute recording of the sample's tracks"
    )));

    println!(
        "Speech recognition (recognise-speech: voice-activity detection + PocketSphinx, vocabulary {} words)",
        vocabulary.len()
    );
    println!(
        "{:<46} {:>9} {:>8} {:>9} {:>8} {:>9}",
        "recording", "audio s", "regions", "work s", "s per s", "word acc"
    );
    for r in &rows {
        println!(
            "{:<46} {:>9.1} {:>8} {:>9.1} {:>8.3} {:>9.3}",
            r.recording,
            r.audio_s,
            r.regions,
            r.seconds,
            r.seconds_per_audio_second,
            r.word_accuracy
        );
    }
    println!("goal: at most 1.0 s per second of audio (real time) on the long recording");
    if let Some(path) = json {
        std::fs::write(path, serde_json::to_string_pretty(&rows)?)?;
    }
    Ok(())
}

/// What one recognition took and heard.
struct Heard {
    audio_s: f64,
    regions: usize,
    seconds: f64,
    words: Vec<String>,
}

#[derive(Default)]
struct Measured {
    audio_s: f64,
    regions: usize,
    seconds: f64,
    errors: usize,
    reference_words: usize,
}

impl Measured {
    fn add(&mut self, heard: Heard, reference: &[String]) {
        self.audio_s += heard.audio_s;
        self.regions += heard.regions;
        self.seconds += heard.seconds;
        self.errors += word_errors(reference, &heard.words);
        self.reference_words += reference.len();
    }

    fn row(&self, name: &str) -> SpeechRow {
        SpeechRow {
            recording: name.to_string(),
            audio_s: self.audio_s,
            regions: self.regions,
            seconds: self.seconds,
            seconds_per_audio_second: self.seconds / self.audio_s.max(f64::MIN_POSITIVE),
            word_accuracy: 1.0 - self.errors as f64 / self.reference_words.max(1) as f64,
            reference_words: self.reference_words,
        }
    }
}

/// Detection and recognition over one recording, as the job runs them.
async fn recognise(
    python: &Path,
    wav: &Path,
    samples: &[f32],
    vocabulary: &[String],
) -> anyhow::Result<Heard> {
    let started = Instant::now();
    let found = detect(samples, RATE, &VadConfig::default(), &mut |_| {});
    let regions: Vec<[i64; 2]> = found.iter().map(|r| [r.start_ms, r.end_ms]).collect();
    let mut recogniser =
        Recogniser::start(python, wav, &regions, vocabulary).map_err(anyhow::Error::msg)?;
    let mut words = Vec::new();
    while let Some(heard) = recogniser.next().await.map_err(anyhow::Error::msg)? {
        words.extend(heard.words.words.into_iter().map(|w| w.word));
    }
    recogniser.finish().await.map_err(anyhow::Error::msg)?;
    Ok(Heard {
        audio_s: samples.len() as f64 / f64::from(RATE),
        regions: regions.len(),
        seconds: started.elapsed().as_secs_f64(),
        words,
    })
}

/// The word-level edit distance between what was said and what was heard.
fn word_errors(reference: &[String], heard: &[String]) -> usize {
    let mut row: Vec<usize> = (0..=heard.len()).collect();
    for (i, r) in reference.iter().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, h) in heard.iter().enumerate() {
            let replaced = diagonal + usize::from(r != h);
            diagonal = row[j + 1];
            row[j + 1] = replaced.min(row[j] + 1).min(row[j + 1] + 1);
        }
    }
    row[heard.len()]
}

fn resample(ffmpeg: &Path, from: &Path, to: &Path) -> anyhow::Result<()> {
    let out = std::process::Command::new(ffmpeg)
        .args(["-y", "-loglevel", "error", "-i"])
        .arg(from)
        .args(["-ac", "1", "-ar", &RATE.to_string()])
        .arg(to)
        .output()?;
    anyhow::ensure!(
        out.status.success(),
        "ffmpeg: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::word_errors;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_string).collect()
    }

    #[test]
    fn word_errors_count_substitutions_deletions_and_insertions() {
        let said = words("fold the left sleeve");
        assert_eq!(word_errors(&said, &said), 0);
        assert_eq!(word_errors(&said, &words("fold the right sleeve")), 1);
        assert_eq!(word_errors(&said, &words("fold left sleeve")), 1);
        assert_eq!(word_errors(&said, &words("fold the left sleeve now")), 1);
        assert_eq!(word_errors(&said, &[]), 4);
        assert_eq!(word_errors(&[], &words("fold")), 1);
    }
}
