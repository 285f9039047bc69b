//! Audio for datasets with speech: reading WAV files as mono samples
//! ([`wav`]) and finding where someone speaks in them ([`vad`]), so a long
//! recording can be cut to its speech before transcription or alignment.
//!
//! The detector is pure computation on a sample slice: a frame is speech
//! when its 300–3400 Hz energy stands a margin above the recording's own
//! noise floor and that energy is not spread evenly like broadband noise;
//! speech frames then become padded regions, bridging short pauses and
//! dropping blips. The tests below build synthetic scenes with known speech.
//! [`speak`] makes speech tracks for simulated demonstrations with espeak-ng.

pub mod speak;
pub mod vad;
pub mod wav;

pub use vad::{SpeechRegion, VadConfig, detect};
pub use wav::{WavError, read_wav_mono, read_wav_mono_path, write_wav_mono};

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;

    /// Level of every synthetic speech burst, dBFS (RMS).
    const SPEECH_DB: f64 = -20.0;

    #[derive(Debug, Clone, Copy)]
    enum Noise {
        White,
        Pink,
    }

    use crate::random::normal;

    fn scale_to_db(x: &mut [f32], db: f64) {
        let rms = (x.iter().map(|&v| f64::from(v).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
        let gain = 10f64.powf(db / 20.0) / rms.max(1e-30);
        x.iter_mut()
            .for_each(|v| *v = (f64::from(*v) * gain) as f32);
    }

    /// `n` samples of noise at `db` dBFS RMS; pink by Paul Kellet's
    /// economy filter (-3 dB/octave within a dB or so).
    fn noise(rng: &mut impl Rng, kind: Noise, n: usize, db: f64) -> Vec<f32> {
        let mut b = [0.0f64; 3];
        let mut out: Vec<f32> = (0..n)
            .map(|_| {
                let w = normal(rng);
                match kind {
                    Noise::White => w as f32,
                    Noise::Pink => {
                        b[0] = 0.99765 * b[0] + w * 0.099_046;
                        b[1] = 0.963 * b[1] + w * 0.296_516_4;
                        b[2] = 0.57 * b[2] + w * 1.052_691_3;
                        (b[0] + b[1] + b[2] + w * 0.1848) as f32
                    }
                }
            })
            .collect();
        scale_to_db(&mut out, db);
        out
    }

    /// Speech-like burst: harmonics (1/k) of a gliding `f0` up to 4 kHz,
    /// a 4 Hz syllable envelope, breath noise 20 dB down, 10 ms fades.
    fn burst(rng: &mut impl Rng, sr: u32, secs: f64, f0: f64, db: f64) -> Vec<f32> {
        let sr_f = f64::from(sr);
        let n = (secs * sr_f) as usize;
        let fade = 0.01 * sr_f;
        let mut phase = 0.0;
        let mut out: Vec<f32> = (0..n)
            .map(|i| {
                let t = i as f64 / sr_f;
                let f = f0 * (1.0 + 0.08 * (2.0 * PI * 0.7 * t).sin());
                phase += 2.0 * PI * f / sr_f;
                let top = 4000f64.min(0.45 * sr_f);
                let harmonics = (1..)
                    .take_while(|&k| f64::from(k) * f < top)
                    .map(|k| (f64::from(k) * phase).sin() / f64::from(k))
                    .sum::<f64>();
                let env = 0.2 + 0.8 * (PI * 4.0 * t + PI / 6.0).sin().powi(2);
                let edge = (i as f64 / fade).min((n - i) as f64 / fade).min(1.0);
                ((harmonics + 0.1 * normal(rng)) * env * edge) as f32
            })
            .collect();
        scale_to_db(&mut out, db);
        out
    }

    /// `total` seconds of background with speech bursts `(start s, length s,
    /// f0 Hz)` added; returns the samples and the true regions in ms.
    fn scene(
        sr: u32,
        total: f64,
        bursts: &[(f64, f64, f64)],
        kind: Noise,
        noise_db: f64,
        seed: u64,
    ) -> (Vec<f32>, Vec<(i64, i64)>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut x = noise(&mut rng, kind, (total * f64::from(sr)) as usize, noise_db);
        let mut truth = Vec::new();
        for &(start, secs, f0) in bursts {
            let at = (start * f64::from(sr)) as usize;
            let b = burst(&mut rng, sr, secs, f0, SPEECH_DB);
            x[at..at + b.len()]
                .iter_mut()
                .zip(&b)
                .for_each(|(x, b)| *x += b);
            truth.push((
                (start * 1000.0).round() as i64,
                ((start + secs) * 1000.0).round() as i64,
            ));
        }
        (x, truth)
    }

    fn run(x: &[f32], sr: u32) -> Vec<SpeechRegion> {
        detect(x, sr, &VadConfig::default(), &mut |_| {})
    }

    fn assert_matches(found: &[SpeechRegion], truth: &[(i64, i64)], what: &str) {
        assert_eq!(
            found.len(),
            truth.len(),
            "{what}: found {found:?}, want {truth:?}"
        );
        for (r, &(start, end)) in found.iter().zip(truth) {
            let close = (r.start_ms - start).abs() <= 100 && (r.end_ms - end).abs() <= 100;
            assert!(
                close,
                "{what}: {r:?} is not within 100 ms of {start}..{end}"
            );
            assert!(r.confidence > 0.5 && r.confidence <= 1.0, "{what}: {r:?}");
        }
    }

    const THREE: [(f64, f64, f64); 3] = [(0.7, 0.8, 120.0), (2.3, 1.3, 220.0), (4.4, 0.6, 170.0)];

    #[test]
    fn finds_bursts_in_quiet_white_noise_at_any_rate() {
        for sr in [8000, 16_000, 48_000] {
            let (x, truth) = scene(sr, 5.5, &THREE, Noise::White, -40.0, 1);
            assert_matches(&run(&x, sr), &truth, &format!("white -40 dB, {sr} Hz"));
        }
    }

    #[test]
    fn finds_bursts_in_quiet_pink_noise() {
        for sr in [16_000, 44_100] {
            let (x, truth) = scene(sr, 5.5, &THREE, Noise::Pink, -40.0, 2);
            assert_matches(&run(&x, sr), &truth, &format!("pink -40 dB, {sr} Hz"));
        }
    }

    #[test]
    fn finds_bursts_at_15_db_snr() {
        for (sr, kind) in [
            (16_000, Noise::White),
            (44_100, Noise::White),
            (44_100, Noise::Pink),
        ] {
            let (x, truth) = scene(sr, 5.5, &THREE, kind, SPEECH_DB - 15.0, 3);
            assert_matches(
                &run(&x, sr),
                &truth,
                &format!("{kind:?} at 15 dB SNR, {sr} Hz"),
            );
        }
    }

    #[test]
    fn background_alone_is_not_speech() {
        for (kind, db) in [
            (Noise::White, -40.0),
            (Noise::Pink, -40.0),
            (Noise::White, -20.0),
        ] {
            let (x, _) = scene(16_000, 4.0, &[], kind, db, 4);
            assert_eq!(run(&x, 16_000), vec![], "{kind:?} at {db} dB");
        }
        assert_eq!(run(&vec![0.0; 32_000], 16_000), vec![], "digital silence");
        let (faint, _) = scene(16_000, 4.0, &[(1.0, 1.0, 150.0)], Noise::White, -90.0, 5);
        let faint: Vec<f32> = faint.iter().map(|v| v * 1e-3).collect();
        assert_eq!(
            run(&faint, 16_000),
            vec![],
            "speech at -80 dBFS is below min_level_db"
        );
    }

    #[test]
    fn clicks_pops_and_hiss_bursts_are_not_speech() {
        for sr in [16_000, 44_100] {
            let (mut x, truth) = scene(sr, 6.0, &[(4.5, 0.8, 150.0)], Noise::White, -40.0, 6);
            let mut rng = ChaCha8Rng::seed_from_u64(7);
            let at = |s: f64| (s * f64::from(sr)) as usize;
            // A 2 ms full-scale broadband click.
            for v in &mut x[at(0.5)..at(0.502)] {
                *v = rng.random_range(-0.9..0.9);
            }
            // A 30 ms pop of speech-like sound, louder than the speech.
            let pop = burst(&mut rng, sr, 0.03, 150.0, -10.0);
            x[at(1.5)..at(1.5) + pop.len()]
                .iter_mut()
                .zip(&pop)
                .for_each(|(x, p)| *x += p);
            // A 400 ms hiss burst: loud and long, but broadband.
            let hiss = noise(&mut rng, Noise::White, at(0.4), SPEECH_DB);
            x[at(2.5)..at(2.9)]
                .iter_mut()
                .zip(&hiss)
                .for_each(|(x, h)| *x += h);
            assert_matches(
                &run(&x, sr),
                &truth,
                &format!("click, pop and hiss at {sr} Hz"),
            );
        }
    }

    #[test]
    fn a_500_ms_pause_splits_a_100_ms_pause_does_not() {
        let apart = [(0.5, 0.8, 140.0), (1.8, 0.8, 190.0)];
        let (x, truth) = scene(16_000, 3.2, &apart, Noise::White, -40.0, 8);
        assert_matches(&run(&x, 16_000), &truth, "500 ms apart");
        let close = [(0.5, 0.8, 140.0), (1.4, 0.8, 190.0)];
        let (x, _) = scene(16_000, 3.2, &close, Noise::White, -40.0, 9);
        assert_matches(&run(&x, 16_000), &[(500, 2200)], "100 ms apart");
    }

    #[test]
    fn progress_is_monotone_and_ends_at_one() {
        let (x, _) = scene(16_000, 10.0, &THREE, Noise::Pink, -40.0, 10);
        let mut seen = Vec::new();
        detect(&x, 16_000, &VadConfig::default(), &mut |p| seen.push(p));
        assert!(
            seen.len() > 20,
            "progress reported only {} times",
            seen.len()
        );
        assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");
        assert!(seen.iter().all(|p| (0.0..=1.0).contains(p)), "{seen:?}");
        assert_eq!(seen.last(), Some(&1.0));
        // Degenerate input still finishes the progress bar.
        for (x, sr) in [(&[][..], 16_000), (&[0.1f32; 100][..], 16_000), (&x[..], 0)] {
            let mut last = None;
            assert_eq!(
                detect(x, sr, &VadConfig::default(), &mut |p| last = Some(p)),
                vec![]
            );
            assert_eq!(last, Some(1.0));
        }
    }

    /// 30 minutes at 16 kHz; run with `--release -- --ignored` to check speed.
    #[test]
    #[ignore = "slow in debug builds"]
    fn thirty_minutes_at_16k_is_fast() {
        let sr = 16_000;
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut x: Vec<f32> = (0..30 * 60 * sr)
            .map(|_| rng.random_range(-0.017..0.017))
            .collect();
        let b = burst(&mut rng, sr, 1.0, 150.0, SPEECH_DB);
        for minute in 0..30 {
            let at = (minute * 60 + 20) * sr as usize;
            x[at..at + b.len()]
                .iter_mut()
                .zip(&b)
                .for_each(|(x, b)| *x += b);
        }
        let started = std::time::Instant::now();
        let found = run(&x, sr);
        let took = started.elapsed();
        assert_eq!(found.len(), 30, "{found:?}");
        eprintln!("30 min at 16 kHz: {took:?}");
        if !cfg!(debug_assertions) {
            assert!(took.as_secs_f64() < 2.0, "took {took:?}");
        }
    }
}
