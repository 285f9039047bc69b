//! Rerun recordings through the recording writer, `taskstudio-rrd`: a
//! separate binary (backend/rrd) that holds the Rerun SDK, so that the server
//! builds and serves without it and the writer can build afterwards (`make
//! run` builds it in the background). The writer is looked for in
//! `TASKSTUDIO_RRD_WRITER`, then beside this executable (and one folder up,
//! where test binaries live); until it is there, a recording is
//! [`WriterMissing`] (the API answers 503).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use taskstudio_datasets::export::RecordingRequest;

/// The writer's file name.
pub const WRITER: &str = "taskstudio-rrd";

/// The recording writer is not built (yet).
#[derive(Debug, thiserror::Error)]
#[error(
    "the Rerun recording writer ({WRITER}) is not built yet: `make run` builds it in the background \
     after the server starts (see build/rrd-writer.log), or run `cargo build --release -p taskstudio-rrd`"
)]
pub struct WriterMissing;

/// Where the writer is, if it is anywhere this server looks.
pub fn writer() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("TASKSTUDIO_RRD_WRITER") {
        return Some(PathBuf::from(path)).filter(|p| p.is_file());
    }
    let exe = std::env::current_exe().ok()?;
    let dir = exe.parent()?;
    let name = format!("{WRITER}{}", std::env::consts::EXE_SUFFIX);
    [Some(dir), dir.parent()]
        .into_iter()
        .flatten()
        .map(|d| d.join(&name))
        .find(|p| p.is_file())
}

/// Writes `request` as a recording at `out` (blocking: run it off the async
/// runtime).
pub fn write(request: &RecordingRequest, out: &Path) -> anyhow::Result<()> {
    let writer = writer().ok_or(WriterMissing)?;
    let mut child = Command::new(&writer)
        .arg(out)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| anyhow::anyhow!("cannot start {}: {e}", writer.display()))?;
    let sent = child
        .stdin
        .take()
        .map(|mut stdin| {
            serde_json::to_writer(&mut stdin, request)?;
            stdin.flush().map_err(serde_json::Error::io)
        })
        .transpose();
    let done = child.wait_with_output()?;
    if !done.status.success() {
        let reason = String::from_utf8_lossy(&done.stderr);
        anyhow::bail!("the recording writer failed: {}", reason.trim());
    }
    sent.map_err(|e| anyhow::anyhow!("cannot hand the demonstration to the writer: {e}"))?;
    Ok(())
}
