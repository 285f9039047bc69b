//! The writer as the server runs it: a request on standard input, a
//! recording out; a bad request fails with a reason. (Having this test also
//! makes `cargo test` build the binary the server's tests run.)

use std::io::Write;
use std::process::{Command, Stdio};
use taskstudio_datasets::export::{DemoRecord, GraphSpec, RecordingRequest, StreamRecord};
use taskstudio_learn::Samples;

fn states() -> Samples {
    let mut s = Samples::new(2);
    for (t, row) in [(0, [0.0, 1.0]), (100, [0.5, 0.5]), (200, [1.0, 0.0])] {
        s.push(t, &row);
    }
    s
}

fn run(input: &[u8], out: &std::path::Path) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_taskstudio-rrd"))
        .arg(out)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn a_request_becomes_a_recording_and_a_bad_one_a_reason() {
    let dir = tempfile::tempdir().unwrap();
    let request = RecordingRequest {
        demonstration: DemoRecord {
            name: "fold".into(),
            streams: vec![StreamRecord {
                name: "states".into(),
                kind: "states".into(),
                columns: vec!["a".into(), "b".into()],
                samples: states(),
            }],
            ..DemoRecord::default()
        },
        model: Some(GraphSpec {
            nodes: vec![("0".into(), "S".into()), ("1".into(), "fold".into())],
            edges: vec![("0".into(), "1".into())],
        }),
        ..RecordingRequest::default()
    };
    let out = dir.path().join("fold.rrd");
    let done = run(&serde_json::to_vec(&request).unwrap(), &out);
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let bytes = std::fs::read(&out).unwrap();
    // An .rrd file starts with Rerun's "RRF" stream header.
    assert!(
        bytes.len() > 100 && bytes.starts_with(b"RRF"),
        "{} bytes",
        bytes.len()
    );

    let bad = run(b"{\"demonstration\": 3}", &dir.path().join("bad.rrd"));
    assert!(!bad.status.success());
    let reason = String::from_utf8_lossy(&bad.stderr);
    assert!(reason.contains("unreadable request"), "{reason}");
}
