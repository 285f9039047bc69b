//! Voice-activity detection: which stretches of a mono recording hold speech,
//! so long recordings can be cut to the parts worth transcribing or aligning.
//!
//! The detector looks at 20 ms frames every 10 ms (by default) and decides:
//! 1. **Loud?** A frame's level is its energy in the speech band
//!    (300–3400 Hz), so rumble, hum and hiss hardly count. The threshold
//!    adapts to the recording: the noise floor is a low percentile of the
//!    frame levels, and a frame is loud when it is `margin_db` above it (and
//!    above an absolute minimum, so near-silence never turns into speech).
//! 2. **Speech-like?** Voiced speech has little energy above 3.4 kHz, so a
//!    loud frame counts only if most of its energy between 300 Hz and 8 kHz
//!    lies inside the speech band; broadband noise (clicks, hiss bursts)
//!    spreads evenly and fails.
//! 3. **Regions.** Speech frames are grouped: short pauses are bridged,
//!    groups with too little speech (pops, coughs) are dropped, and each
//!    region is padded to keep soft onsets and word endings.
//!
//! One pass over the samples (cascaded biquad filters, O(n)), no I/O.

use std::collections::VecDeque;

/// Upper edge of the band compared against the speech band: voiced speech
/// has little energy up to here, hiss and clicks plenty. Capped below
/// Nyquist, so at 8 kHz the comparison band is almost empty and the spectral
/// check rejects next to nothing.
const ABOVE_TOP_HZ: f64 = 8000.0;
/// Filters stay below this fraction of the sample rate, where the bilinear
/// transform still behaves.
const MAX_CUTOFF: f64 = 0.45;
/// Level (dBFS) given to digital silence, which has no finite logarithm.
const SILENCE_DB: f64 = -120.0;
/// Width (dB) of the logistic that turns a frame's distance from the
/// threshold into a score in 0..1 (0.5 at the threshold, ~0.97 at +10 dB).
const SCORE_DB: f64 = 3.0;
/// Share of [`detect`]'s progress given to the filtering pass, which is
/// nearly all of the work; the rest is reported as 1.0 at the end.
const FILTER_SHARE: f64 = 0.95;

/// Settings of [`detect`]; `VadConfig::default()` suits speech recorded
/// at 8–48 kHz with a steady background.
#[derive(Debug, Clone, PartialEq)]
pub struct VadConfig {
    /// Length of an analysis frame, ms. Default 20: several pitch periods,
    /// short enough to follow syllables.
    pub frame_ms: u32,
    /// Step between frames, ms. Default 10; region edges fall on this grid.
    pub hop_ms: u32,
    /// Percentile (0–100) of the frames' speech-band levels taken as the
    /// noise floor. Default 10: right as long as at least a tenth of the
    /// recording is pauses.
    pub floor_percentile: f64,
    /// How far above the noise floor (dB) a frame must be to be loud.
    /// Default 10.
    pub margin_db: f64,
    /// Speech-band level (dBFS) below which no frame is loud, whatever the
    /// floor. Default -60, so faint noises in a silent file are ignored.
    pub min_level_db: f64,
    /// Lower edge of the speech band, Hz. Default 300.
    pub band_low_hz: f64,
    /// Upper edge of the speech band, Hz. Default 3400.
    pub band_high_hz: f64,
    /// Least share of a frame's energy between `band_low_hz` and 8 kHz that
    /// must lie in the speech band. Default 0.6: white noise scores about
    /// 0.4 (from 16 kHz up), voiced speech over 0.9. 0 turns the check off.
    pub min_band_fraction: f64,
    /// Least speech (sum of speech frames, ms) a region must hold. Default
    /// 120: shorter than a stressed syllable, longer than clicks and pops.
    pub min_speech_ms: u32,
    /// Pauses shorter than this (ms) do not split a region. Default 250:
    /// bridges the dips between syllables and words of one phrase.
    pub min_silence_ms: u32,
    /// Added before and after each region, ms. Default 50: onsets and final
    /// consonants are quieter than the threshold.
    pub padding_ms: u32,
}

impl Default for VadConfig {
    fn default() -> Self {
        VadConfig {
            frame_ms: 20,
            hop_ms: 10,
            floor_percentile: 10.0,
            margin_db: 10.0,
            min_level_db: -60.0,
            band_low_hz: 300.0,
            band_high_hz: 3400.0,
            min_band_fraction: 0.6,
            min_speech_ms: 120,
            min_silence_ms: 250,
            padding_ms: 50,
        }
    }
}

/// A stretch of speech, padded, within the recording's bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeechRegion {
    /// First millisecond, from the start of the recording.
    pub start_ms: i64,
    /// End (exclusive), ms.
    pub end_ms: i64,
    /// Mean frame score over the unpadded region, 0..1: 0.5 for frames right
    /// at the threshold, near 1 for frames well above it, 0 for frames that
    /// are quiet or not speech-like (pauses bridged inside the region).
    pub confidence: f64,
}

/// Finds the speech in `samples` (mono, in -1..1) recorded at `sample_rate`.
///
/// `progress` gets fractions in 0..1, non-decreasing, about a hundred times,
/// and 1.0 last. Input shorter than one frame, or a zero sample rate, gives
/// no regions; non-finite samples are read as 0.
pub fn detect(
    samples: &[f32],
    sample_rate: u32,
    config: &VadConfig,
    progress: &mut dyn FnMut(f64),
) -> Vec<SpeechRegion> {
    progress(0.0);
    let regions = if sample_rate == 0 {
        Vec::new()
    } else {
        find_regions(samples, f64::from(sample_rate), config, progress)
    };
    progress(1.0);
    regions
}

fn find_regions(
    samples: &[f32],
    sr: f64,
    config: &VadConfig,
    progress: &mut dyn FnMut(f64),
) -> Vec<SpeechRegion> {
    let to_samples = |ms: u32| ((f64::from(ms) * sr / 1000.0).round() as usize).max(1);
    let (frame_len, hop) = (to_samples(config.frame_ms), to_samples(config.hop_ms));
    let frames = frame_features(samples, sr, frame_len, hop, config, progress);
    if frames.is_empty() {
        return Vec::new();
    }
    let levels = frames.iter().map(|f| f.level_db).collect();
    let floor = percentile(levels, config.floor_percentile);
    let threshold = (floor + config.margin_db).max(config.min_level_db);
    let speech_like = |f: &Frame| f.fraction >= config.min_band_fraction;
    let is_speech: Vec<bool> = frames
        .iter()
        .map(|f| speech_like(f) && f.level_db > threshold)
        .collect();

    // Group speech frames into (first, last, speech frame count). A pause
    // the padding would close anyway is bridged too, so regions never overlap.
    let hop_ms = hop as f64 * 1000.0 / sr;
    let bridged = config
        .padding_ms
        .saturating_mul(2)
        .max(config.min_silence_ms);
    let bridge_ms = f64::from(bridged);
    let mut groups: Vec<(usize, usize, usize)> = Vec::new();
    for i in (0..frames.len()).filter(|&i| is_speech[i]) {
        match groups.last_mut() {
            Some(g) if (i - g.1 - 1) as f64 * hop_ms < bridge_ms => {
                g.1 = i;
                g.2 += 1;
            }
            _ => groups.push((i, i, 1)),
        }
    }

    // Frame i stands for its central hop: samples iH + (N-H)/2 .. + H.
    let offset = (frame_len as f64 - hop as f64) / 2.0;
    let ms = |sample: f64| sample * 1000.0 / sr;
    let total_ms = ms(samples.len() as f64);
    let pad = f64::from(config.padding_ms);
    groups
        .into_iter()
        .filter(|&(_, _, n)| n as f64 * hop_ms >= f64::from(config.min_speech_ms))
        .map(|(first, last, _)| {
            let start = ms((first * hop) as f64 + offset) - pad;
            let end = ms(((last + 1) * hop) as f64 + offset) + pad;
            let logistic = |f: &Frame| 1.0 / (1.0 + ((threshold - f.level_db) / SCORE_DB).exp());
            let scores = frames[first..=last]
                .iter()
                .map(|f| if speech_like(f) { logistic(f) } else { 0.0 });
            SpeechRegion {
                start_ms: start.max(0.0).round() as i64,
                end_ms: end.min(total_ms).round() as i64,
                confidence: scores.sum::<f64>() / (last - first + 1) as f64,
            }
        })
        .collect()
}

/// What the decision needs to know about one frame.
#[derive(Debug, Clone, Copy)]
struct Frame {
    /// Mean-square energy of the speech band, dBFS.
    level_db: f64,
    /// Speech-band energy over speech-band plus above-band energy.
    fraction: f64,
}

/// Filters the signal once, sample by sample, keeping the filtered squares
/// of the last frame in a ring, so memory is one frame whatever the length.
fn frame_features(
    samples: &[f32],
    sr: f64,
    frame_len: usize,
    hop: usize,
    config: &VadConfig,
    progress: &mut dyn FnMut(f64),
) -> Vec<Frame> {
    if samples.len() < frame_len {
        return Vec::new();
    }
    let count = (samples.len() - frame_len) / hop + 1;
    let report_every = (count / 100).max(1);
    let mut bands = Bands::new(sr, config.band_low_hz, config.band_high_hz);
    let mut window: VecDeque<(f64, f64)> = VecDeque::with_capacity(frame_len + 1);
    let mut next = 0;
    let mut frames = Vec::with_capacity(count);
    for i in 0..count {
        // Every sample goes through the filters, even when hop > frame, so
        // their state stays continuous.
        let end = i * hop + frame_len;
        for &x in &samples[next..end] {
            let x = if x.is_finite() { f64::from(x) } else { 0.0 };
            window.push_back(bands.process(x));
            if window.len() > frame_len {
                window.pop_front();
            }
        }
        next = end;
        let (speech, above) = window
            .iter()
            .fold((0.0, 0.0), |(s, a), &(x, y)| (s + x, a + y));
        let level_db = (10.0 * (speech / frame_len as f64).log10()).max(SILENCE_DB);
        let total = speech + above;
        let fraction = if total > 0.0 { speech / total } else { 1.0 };
        frames.push(Frame { level_db, fraction });
        if i % report_every == 0 {
            progress(FILTER_SHARE * i as f64 / count as f64);
        }
    }
    frames
}

/// The `p`-th percentile (0–100, nearest rank) in O(n).
fn percentile(mut values: Vec<f64>, p: f64) -> f64 {
    let rank = (p.clamp(0.0, 100.0) / 100.0 * (values.len() - 1) as f64).round() as usize;
    *values.select_nth_unstable_by(rank, f64::total_cmp).1
}

/// The speech band and the band above it (up to 8 kHz), each a 4th-order
/// Butterworth high-pass followed by a 4th-order low-pass: steep enough that
/// a low voice's fundamental does not leak into the level.
#[derive(Debug)]
struct Bands {
    speech: [Biquad; 4],
    /// None where the sample rate leaves no room above the speech band.
    above: Option<[Biquad; 4]>,
}

impl Bands {
    fn new(sr: f64, low_hz: f64, high_hz: f64) -> Self {
        let cap = MAX_CUTOFF * sr;
        // max/min rather than clamp: no panic on a NaN setting.
        let low = low_hz.max(1.0).min(cap);
        let high = high_hz.max(low).min(cap);
        let band = |lo: f64, hi: f64| {
            let [a, b] = butterworth4(Pass::High, lo, sr);
            let [c, d] = butterworth4(Pass::Low, hi, sr);
            [a, b, c, d]
        };
        let top = ABOVE_TOP_HZ.min(cap);
        Bands {
            speech: band(low, high),
            above: (top > high * 1.05).then(|| band(high, top)),
        }
    }

    /// Squared outputs of the two bands for the next sample.
    #[inline]
    fn process(&mut self, x: f64) -> (f64, f64) {
        let run = |chain: &mut [Biquad; 4]| chain.iter_mut().fold(x, |y, f| f.process(y));
        let s = run(&mut self.speech);
        let a = self.above.as_mut().map_or(0.0, run);
        (s * s, a * a)
    }
}

#[derive(Debug, Clone, Copy)]
enum Pass {
    Low,
    High,
}

/// A 4th-order Butterworth section pair: the two Q values of its poles.
fn butterworth4(pass: Pass, freq: f64, sr: f64) -> [Biquad; 2] {
    let q = |k: f64| 1.0 / (2.0 * (k * std::f64::consts::PI / 8.0).cos());
    [
        Biquad::new(pass, freq, q(1.0), sr),
        Biquad::new(pass, freq, q(3.0), sr),
    ]
}

/// A second-order filter (RBJ cookbook), transposed direct form II in f64:
/// f32 state is too coarse for a 300 Hz corner at 48 kHz.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    z: [f64; 2],
}

impl Biquad {
    fn new(pass: Pass, freq: f64, q: f64, sr: f64) -> Self {
        let w0 = 2.0 * std::f64::consts::PI * freq / sr;
        let (sin, cos) = w0.sin_cos();
        let alpha = sin / (2.0 * q);
        let a0 = 1.0 + alpha;
        let b = match pass {
            Pass::Low => [(1.0 - cos) / 2.0, 1.0 - cos, (1.0 - cos) / 2.0],
            Pass::High => [(1.0 + cos) / 2.0, -(1.0 + cos), (1.0 + cos) / 2.0],
        };
        Biquad {
            b: b.map(|v| v / a0),
            a: [-2.0 * cos / a0, (1.0 - alpha) / a0],
            z: [0.0; 2],
        }
    }

    #[inline]
    fn process(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.z[0];
        self.z[0] = self.b[1] * x - self.a[0] * y + self.z[1];
        self.z[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}
