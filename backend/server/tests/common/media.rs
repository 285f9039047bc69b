//! Real media for upload tests: the server probes every upload and refuses
//! what is not audio or video, so tests send files ffprobe can read.
#![allow(dead_code)] // each test binary uses a different part

/// A mono 16 kHz WAV of `samples` samples (2 bytes each, plus a 44-byte
/// header): a tone whose pitch depends on `seed`, so different seeds give
/// different files.
pub fn wav(samples: u32, seed: u32) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: 16_000,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::new(&mut out, spec).unwrap();
    let step = 0.01 + (seed % 97) as f64 * 0.001;
    for i in 0..samples {
        w.write_sample(((i as f64 * step).sin() * 3000.0) as i16)
            .unwrap();
    }
    w.finalize().unwrap();
    out.into_inner()
}

/// A one-second WebM with a video and an audio track, made with ffmpeg.
/// Without ffmpeg the server has no ffprobe to check with either, so any
/// bytes pass; a fixed pattern stands in.
pub fn webm_with_audio() -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("clip.webm");
    let made = std::process::Command::new("ffmpeg")
        .args(["-y", "-loglevel", "error", "-f", "lavfi", "-i"])
        .arg("testsrc=duration=1:size=64x48:rate=10")
        .args(["-f", "lavfi", "-i", "sine=frequency=440:duration=1"])
        .args([
            "-c:v",
            "libvpx",
            "-b:v",
            "50k",
            "-c:a",
            "libopus",
            "-shortest",
        ])
        .arg(&file)
        .status()
        .is_ok_and(|s| s.success());
    if made {
        std::fs::read(&file).unwrap()
    } else {
        (0..5000u32).map(|i| (i % 251) as u8).collect()
    }
}
