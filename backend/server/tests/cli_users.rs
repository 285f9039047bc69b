//! `taskstudio user …` and `serve`'s refusal to listen beyond loopback
//! while the data directory has no users.

use std::io::Write;
use std::process::{Command, Output, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_taskstudio");

fn run(dir: &std::path::Path, args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .arg("--data-dir")
        .arg(dir)
        .env("RUST_LOG", "warn")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn users_are_managed_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    // No users: listening on every interface is refused before anything starts.
    let open = run(
        dir.path(),
        &["serve", "--addr", "0.0.0.0:0", "--no-sample"],
        "",
    );
    assert!(!open.status.success());
    let said = text(&open);
    assert!(
        said.contains("refusing to listen on 0.0.0.0") && said.contains("taskstudio user add"),
        "{said}"
    );

    let added = run(
        dir.path(),
        &["user", "add", "ada", "--admin", "--password-stdin"],
        "ada-secret-1\n",
    );
    assert!(added.status.success(), "{}", text(&added));
    assert!(text(&added).contains("added administrator ada"));
    let short = run(
        dir.path(),
        &["user", "add", "bo", "--password-stdin"],
        "short\n",
    );
    assert!(!short.status.success());
    assert!(
        text(&short).contains("at least 8 characters"),
        "{}",
        text(&short)
    );
    let no_flag = run(dir.path(), &["user", "add", "cy"], "cy-secret-1\n");
    assert!(
        !no_flag.status.success(),
        "the password comes on stdin only"
    );
    let again = run(
        dir.path(),
        &["user", "add", "ADA", "--password-stdin"],
        "ada-secret-2\n",
    );
    assert!(text(&again).contains("taken"), "{}", text(&again));
    let added = run(
        dir.path(),
        &["user", "add", "bo", "--password-stdin"],
        "bo-secret-12\n",
    );
    assert!(added.status.success(), "{}", text(&added));
    let listed = run(dir.path(), &["user", "list"], "");
    assert_eq!(String::from_utf8_lossy(&listed.stdout), "ada (admin)\nbo\n");
    let passwd = run(
        dir.path(),
        &["user", "passwd", "bo", "--password-stdin"],
        "bo-secret-34\n",
    );
    assert!(passwd.status.success(), "{}", text(&passwd));
    let last = run(dir.path(), &["user", "remove", "ada"], "");
    assert!(!last.status.success());
    assert!(
        text(&last).contains("last administrator"),
        "{}",
        text(&last)
    );
    let removed = run(dir.path(), &["user", "remove", "bo"], "");
    assert!(removed.status.success());
    let gone = run(dir.path(), &["user", "remove", "bo"], "");
    assert!(!gone.status.success());
    let listed = run(dir.path(), &["user", "list"], "");
    assert_eq!(String::from_utf8_lossy(&listed.stdout), "ada (admin)\n");
}
