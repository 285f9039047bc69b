//! Media tools over Debian's `ffmpeg` and `ffprobe` (which `make run` installs
//! when missing): encoding rendered RGB frames into a WebM (VP9), adding an
//! audio track, probing a file's duration and frame rate, and the peaks a
//! waveform view draws.
//!
//! Every command that reads an uploaded file names it with [`input`]:
//! plain files only, in the containers of [`MEDIA_FORMATS`], so a
//! "video" that is really a playlist (HLS, concat) cannot make ffmpeg read
//! other files; and error texts say "the file", never its path.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The demuxers ffmpeg may use on uploaded media: the containers the studio
/// takes (MP4/MOV, Matroska/WebM, Ogg, WAV, MP3, FLAC, AAC, AVI, MPEG-TS).
pub const MEDIA_FORMATS: &str =
    "mov,mp4,m4a,3gp,3g2,mj2,matroska,webm,ogg,wav,mp3,flac,aac,avi,mpegts";

/// The input options and `-i FILE` for an uploaded file (ffmpeg and ffprobe both take them).
pub fn input(file: &Path) -> Vec<std::ffi::OsString> {
    let mut args: Vec<std::ffi::OsString> = [
        "-protocol_whitelist",
        "file",
        "-format_whitelist",
        MEDIA_FORMATS,
        "-i",
    ]
    .iter()
    .map(Into::into)
    .collect();
    args.push(file.as_os_str().to_owned());
    args
}

/// A tool's error output with `file`'s path replaced, for messages a client sees.
pub fn scrub(stderr: &[u8], file: &Path) -> String {
    let text = String::from_utf8_lossy(stderr);
    let path = file.display().to_string();
    // ffmpeg starts its messages with "PATH: "; the message says "the file" already.
    text.replace(&format!("{path}: "), "")
        .replace(&path, "the file")
        .trim()
        .to_string()
}

/// The `ffmpeg` to use: `$TASKSTUDIO_FFMPEG`, else the first `ffmpeg` on `PATH`.
pub fn find_ffmpeg() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("TASKSTUDIO_FFMPEG") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join("ffmpeg"))
        .find(|p| p.is_file())
}

/// Encodes `frames` (each `width*height*3` bytes of RGB) at `fps` into a VP9
/// WebM at `out`, with a key frame every second so seeking is quick.
pub fn encode_webm(
    ffmpeg: &Path,
    width: u32,
    height: u32,
    fps: u32,
    frames: impl Iterator<Item = Vec<u8>>,
    out: &Path,
) -> std::io::Result<()> {
    let mut child = Command::new(ffmpeg)
        .args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y"])
        .args(["-f", "rawvideo", "-pix_fmt", "rgb24"])
        .args([
            "-s",
            &format!("{width}x{height}"),
            "-r",
            &fps.to_string(),
            "-i",
            "-",
        ])
        .args([
            "-c:v",
            "libvpx-vp9",
            "-deadline",
            "realtime",
            "-cpu-used",
            "8",
            "-b:v",
            "300k",
        ])
        .args(["-g", &fps.to_string(), "-pix_fmt", "yuv420p"])
        .arg(out)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()?;
    let mut stderr = child.stderr.take();
    let drain = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(e) = stderr.as_mut() {
            let _ = e.read_to_string(&mut s);
        }
        s
    });
    let written = (|| -> std::io::Result<()> {
        let mut stdin = child
            .stdin
            .take()
            .ok_or_else(|| std::io::Error::other("no stdin"))?;
        for frame in frames {
            stdin.write_all(&frame)?;
        }
        Ok(())
    })();
    let status = child.wait()?;
    let log = drain.join().unwrap_or_default();
    written?;
    if !status.success() {
        return Err(std::io::Error::other(format!(
            "ffmpeg failed ({status}): {}",
            log.trim()
        )));
    }
    Ok(())
}

/// Copies the video of `video` and adds `audio` as an Opus track, at `out`.
pub fn mux_audio(ffmpeg: &Path, video: &Path, audio: &Path, out: &Path) -> std::io::Result<()> {
    let output = Command::new(ffmpeg)
        .args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-i"])
        .arg(video)
        .arg("-i")
        .arg(audio)
        .args([
            "-map", "0:v", "-map", "1:a", "-c:v", "copy", "-c:a", "libopus", "-b:a", "48k",
        ])
        .arg(out)
        .stdin(Stdio::null())
        .output()?;
    if !output.status.success() {
        return Err(std::io::Error::other(format!(
            "ffmpeg could not add the audio track: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        )));
    }
    Ok(())
}

/// `ffprobe` beside `ffmpeg`, from `TASKSTUDIO_FFPROBE`, or on the `PATH`.
pub fn find_ffprobe() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("TASKSTUDIO_FFPROBE") {
        return Some(PathBuf::from(p));
    }
    if let Some(beside) = find_ffmpeg().and_then(|f| f.parent().map(|d| d.join("ffprobe")))
        && beside.is_file()
    {
        return Some(beside);
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join("ffprobe"))
        .find(|p| p.is_file())
}

/// Copies the first video track of `src` into an MP4 at `dst` without
/// re-encoding (VP9, AV1 and H.264 all fit MP4), for LeRobot and Rerun,
/// which read MP4 only. The audio is left out.
pub fn remux_mp4(ffmpeg: &Path, src: &Path, dst: &Path) -> std::io::Result<()> {
    let out = Command::new(ffmpeg)
        .args(["-nostdin", "-y", "-loglevel", "error"])
        .args(input(src))
        .args([
            "-map",
            "0:v:0",
            "-c:v",
            "copy",
            "-an",
            "-movflags",
            "+faststart",
            "-f",
            "mp4",
        ])
        .arg(dst)
        .stdin(Stdio::null())
        .output()?;
    if !out.status.success() {
        return Err(std::io::Error::other(format!(
            "ffmpeg cannot copy the video into an MP4: {}",
            scrub(&out.stderr, src)
        )));
    }
    Ok(())
}

/// The codec of a file's first video track (`vp9`, `h264`, `av1`, …).
pub fn video_codec(ffprobe: &Path, file: &Path) -> Option<String> {
    let out = Command::new(ffprobe)
        .args([
            "-v",
            "error",
            "-select_streams",
            "v:0",
            "-show_entries",
            "stream=codec_name",
            "-of",
            "csv=p=0",
        ])
        .args(input(file))
        .stdin(Stdio::null())
        .output()
        .ok()?;
    let codec = String::from_utf8_lossy(&out.stdout).trim().to_string();
    (out.status.success() && !codec.is_empty()).then_some(codec)
}

/// What ffprobe says about a media file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Probe {
    pub duration_ms: Option<i64>,
    pub fps: Option<f64>,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub has_video: bool,
    pub has_audio: bool,
    /// ffprobe's name of the container (`mov,mp4,m4a,3gp,3g2,mj2`, `matroska,webm`, …).
    pub container: Option<String>,
    /// The first video and audio tracks' codecs (`h264`, `vp9`, `hevc`; `aac`, `opus`, …).
    pub video_codec: Option<String>,
    pub audio_codec: Option<String>,
}

/// Containers and codecs every current browser plays in a `<video>` element
/// (Chromium, Firefox, Safari all take MP4/H.264/AAC; the others all but
/// Safari's oldest): what the studio can show without converting.
const BROWSER_CONTAINERS: &[&str] = &[
    "mp4", "mov", "webm", "matroska", "ogg", "wav", "mp3", "flac",
];
const BROWSER_VIDEO: &[&str] = &["h264", "vp8", "vp9", "av1", "theora"];
const BROWSER_AUDIO: &[&str] = &[
    "aac",
    "mp3",
    "opus",
    "vorbis",
    "flac",
    "pcm_s16le",
    "pcm_s24le",
    "pcm_f32le",
    "pcm_u8",
];

impl Probe {
    /// Whether a browser can play the file, as far as its container and
    /// codecs say; `None` when ffprobe did not name them.
    pub fn browser_playable(&self) -> Option<bool> {
        let container = self.container.as_deref()?;
        let in_list = |list: &[&str], name: &str| list.contains(&name);
        let container_ok = container.split(',').any(|c| in_list(BROWSER_CONTAINERS, c));
        let video_ok = self
            .video_codec
            .as_deref()
            .is_none_or(|c| in_list(BROWSER_VIDEO, c));
        let audio_ok = self
            .audio_codec
            .as_deref()
            .is_none_or(|c| in_list(BROWSER_AUDIO, c));
        Some(container_ok && video_ok && audio_ok)
    }
}

/// `"30000/1001"` → 29.97.
fn rate(s: &str) -> Option<f64> {
    let (n, d) = s.split_once('/').unwrap_or((s, "1"));
    let (n, d): (f64, f64) = (n.parse().ok()?, d.parse().ok()?);
    (d > 0.0 && n > 0.0).then_some(n / d)
}

/// Reads a file's duration, frame rate, size and tracks with `ffprobe`.
pub fn probe(ffprobe: &Path, file: &Path) -> std::io::Result<Probe> {
    let out = Command::new(ffprobe)
        .args([
            "-v",
            "error",
            "-print_format",
            "json",
            "-show_format",
            "-show_streams",
        ])
        .args(input(file))
        .stdin(Stdio::null())
        .output()?;
    if !out.status.success() {
        return Err(std::io::Error::other(format!(
            "ffprobe cannot read the file: {}",
            scrub(&out.stderr, file)
        )));
    }
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(std::io::Error::other)?;
    let streams = v["streams"].as_array().cloned().unwrap_or_default();
    let video = streams.iter().find(|s| s["codec_type"] == "video");
    let seconds = |x: &serde_json::Value| x.as_str().and_then(|s| s.parse::<f64>().ok());
    Ok(Probe {
        duration_ms: seconds(&v["format"]["duration"])
            .or_else(|| video.and_then(|s| seconds(&s["duration"])))
            .map(|s| (s * 1000.0).round() as i64),
        fps: video.and_then(|s| {
            s["avg_frame_rate"]
                .as_str()
                .and_then(rate)
                .or_else(|| s["r_frame_rate"].as_str().and_then(rate))
        }),
        width: video.and_then(|s| s["width"].as_u64()).map(|w| w as u32),
        height: video.and_then(|s| s["height"].as_u64()).map(|h| h as u32),
        has_video: video.is_some(),
        has_audio: streams.iter().any(|s| s["codec_type"] == "audio"),
        container: v["format"]["format_name"].as_str().map(str::to_string),
        video_codec: video
            .and_then(|s| s["codec_name"].as_str())
            .map(str::to_string),
        audio_codec: streams
            .iter()
            .find(|s| s["codec_type"] == "audio")
            .and_then(|s| s["codec_name"].as_str())
            .map(str::to_string),
    })
}

/// The audio's loudest absolute sample in each `1 / per_second` s bucket
/// (0..1), decoded with ffmpeg at 8 kHz mono: what a waveform view draws,
/// computed once by the server so long media never decodes in a browser.
pub fn peaks(ffmpeg: &Path, file: &Path, per_second: u32) -> std::io::Result<Vec<f32>> {
    const RATE: u32 = 8000;
    let mut child = Command::new(ffmpeg)
        .args(["-hide_banner", "-loglevel", "error", "-nostdin"])
        .args(input(file))
        .args([
            "-vn",
            "-ac",
            "1",
            "-ar",
            &RATE.to_string(),
            "-f",
            "s16le",
            "-",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()?;
    let bucket = (RATE / per_second.clamp(1, RATE)) as usize;
    let mut out = Vec::new();
    let (mut max, mut n) = (0i32, 0usize);
    let mut stdout = child
        .stdout
        .take()
        .ok_or_else(|| std::io::Error::other("no stdout"))?;
    let mut buf = vec![0u8; 1 << 16];
    // A read may end inside a sample: its first byte waits for the next read.
    let mut pending: Vec<u8> = Vec::with_capacity(buf.len() + 1);
    loop {
        let read = stdout.read(&mut buf)?;
        if read == 0 {
            break;
        }
        pending.extend_from_slice(&buf[..read]);
        let whole = pending.len() / 2 * 2;
        for c in pending[..whole].chunks_exact(2) {
            max = max.max((i16::from_le_bytes([c[0], c[1]]) as i32).abs());
            n += 1;
            if n == bucket {
                out.push(max as f32 / 32768.0);
                (max, n) = (0, 0);
            }
        }
        pending.drain(..whole);
    }
    if n > 0 {
        out.push(max as f32 / 32768.0);
    }
    let status = child.wait()?;
    if !status.success() {
        let mut err = String::new();
        if let Some(mut e) = child.stderr.take() {
            let _ = e.read_to_string(&mut err);
        }
        return Err(std::io::Error::other(format!(
            "ffmpeg cannot decode the audio: {}",
            scrub(err.as_bytes(), file)
        )));
    }
    Ok(out)
}

/// One frame of `file` at `t_ms` as a JPEG `width` pixels wide (height to
/// scale), for the editor's thumbnail strip.
pub fn thumbnail(ffmpeg: &Path, file: &Path, t_ms: i64, width: u32) -> std::io::Result<Vec<u8>> {
    let out = Command::new(ffmpeg)
        .args(["-hide_banner", "-loglevel", "error", "-nostdin", "-ss"])
        .arg(format!("{:.3}", t_ms.max(0) as f64 / 1000.0))
        .args(input(file))
        .args(["-frames:v", "1", "-vf"])
        .arg(format!("scale={width}:-2"))
        .args(["-f", "image2", "-c:v", "mjpeg", "-q:v", "5", "pipe:1"])
        .stdin(Stdio::null())
        .output()?;
    if !out.status.success() || out.stdout.is_empty() {
        return Err(std::io::Error::other(format!(
            "ffmpeg made no frame at {t_ms} ms: {}",
            scrub(&out.stderr, file)
        )));
    }
    Ok(out.stdout)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_rates_read_as_ffprobe_writes_them() {
        assert_eq!(rate("25/1"), Some(25.0));
        assert!((rate("30000/1001").unwrap() - 29.97).abs() < 0.01);
        assert_eq!(rate("0/0"), None);
    }

    #[test]
    fn browsers_play_mp4_h264_and_webm_vp9_but_not_hevc_or_avi() {
        let probe = |container: &str, video: Option<&str>, audio: Option<&str>| Probe {
            container: Some(container.into()),
            video_codec: video.map(str::to_string),
            audio_codec: audio.map(str::to_string),
            ..Probe::default()
        };
        let mp4 = "mov,mp4,m4a,3gp,3g2,mj2";
        assert_eq!(
            probe(mp4, Some("h264"), Some("aac")).browser_playable(),
            Some(true)
        );
        assert_eq!(
            probe("matroska,webm", Some("vp9"), Some("opus")).browser_playable(),
            Some(true)
        );
        assert_eq!(
            probe(mp4, Some("hevc"), Some("aac")).browser_playable(),
            Some(false)
        );
        assert_eq!(
            probe("avi", Some("mpeg4"), Some("mp3")).browser_playable(),
            Some(false)
        );
        assert_eq!(
            probe(mp4, Some("h264"), Some("ac3")).browser_playable(),
            Some(false)
        );
        assert_eq!(
            probe("wav", None, Some("pcm_s16le")).browser_playable(),
            Some(true)
        );
        assert_eq!(Probe::default().browser_playable(), None);
    }

    #[test]
    fn error_texts_never_name_the_file() {
        let file = Path::new("/srv/data/blobs/tmp/1234.part");
        let stderr = b"/srv/data/blobs/tmp/1234.part: Invalid data found\nsee /srv/data/blobs/tmp/1234.part\n";
        assert_eq!(scrub(stderr, file), "Invalid data found\nsee the file");
    }

    #[test]
    fn probe_and_peaks_of_a_generated_clip() {
        let (Some(ffmpeg), Some(ffprobe)) = (find_ffmpeg(), find_ffprobe()) else {
            eprintln!("ffmpeg is not installed; skipping");
            return;
        };
        let dir = tempfile::tempdir().unwrap();
        let clip = dir.path().join("clip.webm");
        // 2 s of 25 fps video; a tone only in the second second.
        let status = Command::new(&ffmpeg)
            .args([
                "-loglevel",
                "error",
                "-y",
                "-f",
                "lavfi",
                "-i",
                "testsrc=duration=2:size=160x120:rate=25",
            ])
            .args([
                "-f",
                "lavfi",
                "-i",
                "aevalsrc=0.5*sin(2*PI*440*t)*gte(t\\,1):s=8000:d=2",
            ])
            .args(["-c:v", "libvpx-vp9", "-c:a", "libopus", "-shortest"])
            .arg(&clip)
            .status()
            .unwrap();
        assert!(status.success());
        let p = probe(&ffprobe, &clip).unwrap();
        assert_eq!(
            (p.width, p.height, p.has_video, p.has_audio),
            (Some(160), Some(120), true, true)
        );
        assert_eq!(p.fps, Some(25.0));
        assert!((p.duration_ms.unwrap() - 2000).abs() < 100, "{p:?}");
        let w = peaks(&ffmpeg, &clip, 10).unwrap();
        assert!((19..=21).contains(&w.len()), "{}", w.len());
        assert!(w[2..8].iter().all(|&x| x < 0.05), "{w:?}");
        assert!(w[12..18].iter().all(|&x| x > 0.3), "{w:?}");
        let jpeg = thumbnail(&ffmpeg, &clip, 1500, 64).unwrap();
        assert_eq!(&jpeg[..2], &[0xFF, 0xD8], "a JPEG");
        let missing = dir.path().join("missing.webm");
        let e = thumbnail(&ffmpeg, &missing, 0, 64).unwrap_err().to_string();
        assert!(!e.contains(&dir.path().display().to_string()), "{e}");
    }

    /// A playlist uploaded as a video is not followed to the files it names
    /// (before, ffprobe read the `file://` entries of an HLS playlist).
    #[test]
    fn playlists_and_paths_stay_out() {
        let Some(ffprobe) = find_ffprobe() else {
            eprintln!("ffmpeg is not installed; skipping");
            return;
        };
        let dir = tempfile::tempdir().unwrap();
        let secret = dir.path().join("secret.ts");
        std::fs::write(&secret, [0x47u8; 188 * 4]).unwrap();
        let playlist = dir.path().join("upload.webm");
        let text = format!(
            "#EXTM3U\n#EXT-X-TARGETDURATION:10\n#EXTINF:10,\nfile://{}\n#EXT-X-ENDLIST\n",
            secret.display()
        );
        std::fs::write(&playlist, text).unwrap();
        let e = probe(&ffprobe, &playlist).unwrap_err().to_string();
        assert!(e.contains("not on whitelist"), "{e}");
        assert!(!e.contains(&dir.path().display().to_string()), "{e}");
        assert!(video_codec(&ffprobe, &playlist).is_none());
    }
}
