//! `taskstudio-rrd OUT.rrd`: writes one demonstration as a Rerun recording
//! (rerun 0.36.3). It reads a `RecordingRequest` as JSON on standard input
//! (the demonstration, its video as MP4, the model's graph), writes `OUT.rrd`
//! and exits 0; on failure it says why on standard error and exits 1.
//!
//! The server and the CLI run it as a child process: the Rerun SDK is most of
//! the build, so keeping it in its own binary lets the studio build and serve
//! first and the recording writer follow (see docs/benchmarks.md).

use std::io::Read;
use std::path::PathBuf;
use std::process::ExitCode;
use taskstudio_datasets::export::{RecordingRequest, rrd};

fn run() -> Result<(), String> {
    let mut args = std::env::args_os().skip(1);
    let (Some(out), None) = (args.next(), args.next()) else {
        return Err("usage: taskstudio-rrd OUT.rrd < request.json".into());
    };
    let out = PathBuf::from(out);
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| format!("cannot read the request: {e}"))?;
    let request: RecordingRequest =
        serde_json::from_str(&text).map_err(|e| format!("unreadable request: {e}"))?;
    rrd::write(
        &request.demonstration,
        request.video_mp4.as_deref(),
        request.fps,
        request.model.as_ref(),
        &out,
    )
    .map_err(|e| format!("cannot write the recording: {e}"))
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("taskstudio-rrd: {e}");
            ExitCode::FAILURE
        }
    }
}
