//! Encoding rendered RGB frames into a WebM (VP9) file with Debian's `ffmpeg`,
//! which `make run` installs when it is missing.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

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
