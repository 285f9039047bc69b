//! The CLI behind a reader that has gone (`taskstudio … | head`): it stops
//! with SIGPIPE's exit status and no panic, as Unix tools do.

use std::io::Read;
use std::process::{Command, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_taskstudio");

#[test]
fn a_closed_pipe_ends_the_command_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let grammar = dir.path().join("g.scfg");
    std::fs::write(&grammar, "S -> a S [0.5] | a [0.5]\n").unwrap();
    let mut child = Command::new(BIN)
        .args(["parse", "scfg", "--grammar"])
        .arg(&grammar)
        .args(["--tokens", "a a a"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the read end before the command writes anything.
    drop(child.stdout.take());
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(141), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
