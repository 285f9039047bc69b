//! Reading WAV files (with `hound`) as mono `f32` samples in -1..1, the
//! input [`super::vad::detect`] wants: channels are averaged, integer PCM of
//! any width is scaled by its full range, 32-bit float is taken as is; and
//! writing mono samples as 16-bit PCM.

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use hound::{SampleFormat, WavReader};

/// Why a WAV file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum WavError {
    #[error("cannot open {}: {source}", path.display())]
    Open {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Not a WAV file, truncated, or unreadable (from `hound`).
    #[error("not a readable WAV file: {0}")]
    Format(#[from] hound::Error),
    /// A sample format `hound` parses but this reader does not convert.
    #[error("unsupported WAV sample format: {bits}-bit {format}")]
    Unsupported { bits: u16, format: &'static str },
}

/// Writes mono samples (clamped to -1..1) as a 16-bit PCM WAV file.
pub fn write_wav_mono(
    path: impl AsRef<Path>,
    samples: &[f32],
    sample_rate: u32,
) -> Result<(), WavError> {
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate,
        bits_per_sample: 16,
        sample_format: SampleFormat::Int,
    };
    let mut w = hound::WavWriter::create(path, spec)?;
    for &s in samples {
        w.write_sample((s.clamp(-1.0, 1.0) * 32767.0) as i16)?;
    }
    Ok(w.finalize()?)
}

/// Reads a whole WAV file held in memory; returns `(samples, sample_rate)`.
pub fn read_wav_mono(bytes: &[u8]) -> Result<(Vec<f32>, u32), WavError> {
    read_wav_mono_from(bytes)
}

/// Reads the WAV file at `path`; returns `(samples, sample_rate)`.
pub fn read_wav_mono_path(path: impl AsRef<Path>) -> Result<(Vec<f32>, u32), WavError> {
    let path = path.as_ref();
    let file = File::open(path).map_err(|source| WavError::Open {
        path: path.to_path_buf(),
        source,
    })?;
    read_wav_mono_from(BufReader::new(file))
}

/// Reads a WAV stream; returns `(samples, sample_rate)`. Float samples
/// outside -1..1 are kept, and a trailing incomplete multi-channel frame is
/// dropped.
pub fn read_wav_mono_from<R: Read>(reader: R) -> Result<(Vec<f32>, u32), WavError> {
    let mut reader = WavReader::new(reader)?;
    let spec = reader.spec();
    let channels = usize::from(spec.channels);
    let bits = spec.bits_per_sample;
    let mono = match spec.sample_format {
        SampleFormat::Float if bits == 32 => downmix(reader.samples::<f32>(), channels)?,
        SampleFormat::Int if (1..=32).contains(&bits) => {
            // hound sign-extends every width (and recentres 8-bit unsigned
            // PCM) into i32, so one scale per width maps full range to ±1.
            let scale = 1.0 / f64::from(1u32 << (bits - 1));
            let samples = reader
                .samples::<i32>()
                .map(|s| s.map(|v| (f64::from(v) * scale) as f32));
            downmix(samples, channels)?
        }
        SampleFormat::Float => {
            return Err(WavError::Unsupported {
                bits,
                format: "float",
            });
        }
        SampleFormat::Int => {
            return Err(WavError::Unsupported {
                bits,
                format: "integer",
            });
        }
    };
    Ok((mono, spec.sample_rate))
}

/// Averages interleaved channels while reading, so a long stereo file never
/// sits in memory twice.
fn downmix(
    samples: impl Iterator<Item = Result<f32, hound::Error>>,
    channels: usize,
) -> Result<Vec<f32>, WavError> {
    let channels = channels.max(1);
    let (lower, _) = samples.size_hint();
    let mut mono = Vec::with_capacity(lower / channels);
    let (mut sum, mut count) = (0.0f32, 0);
    for sample in samples {
        sum += sample?;
        count += 1;
        if count == channels {
            mono.push(sum / channels as f32);
            (sum, count) = (0.0, 0);
        }
    }
    Ok(mono)
}

#[cfg(test)]
mod tests {
    use std::io::Cursor;

    use hound::{WavSpec, WavWriter};

    use super::*;

    fn spec(channels: u16, bits: u16, format: SampleFormat) -> WavSpec {
        WavSpec {
            channels,
            sample_rate: 22_050,
            bits_per_sample: bits,
            sample_format: format,
        }
    }

    /// Writes with hound into memory, calling `write` for the samples.
    fn wav_bytes(
        spec: WavSpec,
        write: impl FnOnce(&mut WavWriter<&mut Cursor<Vec<u8>>>),
    ) -> Vec<u8> {
        let mut cursor = Cursor::new(Vec::new());
        let mut writer = WavWriter::new(&mut cursor, spec).unwrap();
        write(&mut writer);
        writer.finalize().unwrap();
        cursor.into_inner()
    }

    #[test]
    fn stereo_i16_round_trip_downmixes() {
        let pairs = [(0i16, 0i16), (16_384, 0), (-32_768, -32_768), (1000, -1000)];
        let bytes = wav_bytes(spec(2, 16, SampleFormat::Int), |w| {
            for (l, r) in pairs {
                w.write_sample(l).unwrap();
                w.write_sample(r).unwrap();
            }
        });
        let (mono, rate) = read_wav_mono(&bytes).unwrap();
        assert_eq!(rate, 22_050);
        assert_eq!(mono, vec![0.0, 0.25, -1.0, 0.0]);
    }

    #[test]
    fn float_mono_round_trip_is_exact() {
        let samples = [0.0f32, 0.5, -0.125, 1.0, -1.0, 0.3];
        let bytes = wav_bytes(spec(1, 32, SampleFormat::Float), |w| {
            samples.iter().for_each(|&s| w.write_sample(s).unwrap());
        });
        assert_eq!(read_wav_mono(&bytes).unwrap().0, samples);
    }

    #[test]
    fn int_widths_scale_to_unit_range() {
        let cases: [(u16, i32); 3] = [(8, 64), (24, 1 << 22), (32, -(1 << 30))];
        for (bits, value) in cases {
            let bytes = wav_bytes(spec(1, bits, SampleFormat::Int), |w| {
                if bits == 8 {
                    w.write_sample(value as i8).unwrap();
                } else {
                    w.write_sample(value).unwrap();
                }
            });
            let expected = if value > 0 { 0.5 } else { -0.5 };
            assert_eq!(
                read_wav_mono(&bytes).unwrap().0,
                vec![expected],
                "{bits}-bit"
            );
        }
    }

    #[test]
    fn reads_from_a_path() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("tone.wav");
        let mut writer = WavWriter::create(&path, spec(3, 16, SampleFormat::Int)).unwrap();
        for s in [300i16, 600, 900] {
            writer.write_sample(s).unwrap();
        }
        writer.finalize().unwrap();
        let (mono, _) = read_wav_mono_path(&path).unwrap();
        assert_eq!(mono, vec![600.0 / 32_768.0]);
    }

    #[test]
    fn errors_name_the_problem() {
        let err = read_wav_mono(b"RIFF\x04\0\0\0nope").unwrap_err();
        assert!(matches!(err, WavError::Format(_)), "{err}");
        let err = read_wav_mono_path("/nonexistent/dir/x.wav").unwrap_err();
        assert!(matches!(err, WavError::Open { .. }), "{err}");
        assert!(err.to_string().contains("/nonexistent/dir/x.wav"), "{err}");
    }
}
