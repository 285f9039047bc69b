//! The learning commands end to end through the real binary: `learn aog` from a
//! bundle and from a project, `model export` in every format, `parse pcfg`.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_taskstudio");

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).to_string(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

#[test]
fn parse_pcfg_prints_the_natural_log_and_the_tree() {
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("g.pcfg");
    std::fs::write(
        &g,
        "S -> A B [1.0]\nA -> 'a' [0.25] | A A [0.75]\nB -> 'b' [1.0]\n",
    )
    .unwrap();
    let g = g.to_str().unwrap();
    let (ok, out, err) = run(&[
        "parse",
        "pcfg",
        "--grammar",
        g,
        "--tokens",
        "a a b",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["tree"], "(S (A (A a) (A a)) (B b))");
    assert!((v["logprob"].as_f64().unwrap() - (0.75f64 * 0.25 * 0.25).ln()).abs() < 1e-12);
    let (ok, out, _) = run(&["parse", "pcfg", "--grammar", g, "--tokens", "b a", "--json"]);
    assert!(ok);
    assert_eq!(out.trim(), r#"{"logprob":null,"tree":null}"#);
    std::fs::write(dir.path().join("bad.pcfg"), "S -> 'a' [0.5]\n").unwrap();
    let (ok, _, err) = run(&[
        "parse",
        "pcfg",
        "--grammar",
        dir.path().join("bad.pcfg").to_str().unwrap(),
        "--tokens",
        "a",
    ]);
    assert!(!ok && err.contains("line 1"), "{err}");
}

#[test]
fn learn_aog_writes_a_model_that_exports_and_parses() {
    let dir = tempfile::tempdir().unwrap();
    let bundle = dir.path().join("sample");
    taskstudio_datasets::sample::write_bundle(&bundle, None).unwrap();
    let model = dir.path().join("m.json");
    let (ok, out, err) = run(&[
        "learn",
        "aog",
        "--bundle",
        bundle.to_str().unwrap(),
        "--out",
        model.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("learned an AoG from"), "{out}");
    let m = model.to_str().unwrap();
    let (ok, pcfg, err) = run(&["model", "export", "--file", m, "--format", "pcfg"]);
    assert!(ok, "{err}");
    let (ok, dot, _) = run(&["model", "export", "--file", m, "--format", "dot"]);
    assert!(ok && dot.starts_with("digraph aog"));
    let (ok, json, _) = run(&["model", "export", "--file", m, "--format", "json"]);
    assert!(ok);
    let g: taskstudio_learn::aog::AndOrGraph = serde_json::from_str(&json).unwrap();
    // The first training demonstration's changes are a sentence of the exported grammar.
    let b = taskstudio_datasets::bundle::read(&bundle).unwrap();
    let states = &b.streams[0][0].samples;
    let symbols: Vec<usize> = (0..states.len())
        .map(|i| g.states.nearest(states.row(i)))
        .collect();
    let tokens: Vec<String> = symbols
        .windows(2)
        .map(|w| format!("{}>{}", w[0], w[1]))
        .collect();
    let grammar = dir.path().join("m.pcfg");
    std::fs::write(&grammar, pcfg).unwrap();
    let (ok, out, err) = run(&[
        "parse",
        "pcfg",
        "--grammar",
        grammar.to_str().unwrap(),
        "--tokens",
        &tokens.join(" "),
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["logprob"].is_f64(), "{out}");

    // From a project in the database, the model is stored.
    let data = dir.path().join("data");
    let (ok, out, err) = run(&[
        "import",
        bundle.to_str().unwrap(),
        "--data-dir",
        data.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let project = out.split_whitespace().nth(2).unwrap().to_string();
    let (ok, out, err) = run(&[
        "learn",
        "aog",
        "--project",
        &project,
        "--data-dir",
        data.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let id = out
        .lines()
        .find_map(|l| l.strip_prefix("stored model "))
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .to_string();
    let (ok, out, err) = run(&[
        "model",
        "export",
        "--model",
        &id,
        "--format",
        "pcfg",
        "--data-dir",
        data.to_str().unwrap(),
    ]);
    assert!(ok && out.contains("->"), "{err}");
    // The learned similarity trains on a bundle's `status` tier (here the same sample).
    let (ok, out, err) = run(&[
        "learn",
        "aog",
        "--bundle",
        bundle.to_str().unwrap(),
        "--similarity",
        "learned",
        "--similarity-from",
        bundle.to_str().unwrap(),
        "--out",
        m,
    ]);
    assert!(ok && out.contains("learned an AoG"), "{err}");
    // Parsing a demonstration with the model: a tree with spans in states and ms.
    let (ok, out, err) = run(&[
        "parse",
        "aog",
        "--model",
        m,
        "--bundle",
        bundle.to_str().unwrap(),
        "--k",
        "5",
    ]);
    assert!(ok, "{err}");
    let p: serde_json::Value = serde_json::from_str(&out).unwrap();
    let tree = &p["trees"][0];
    assert_eq!(tree["state_span"][0], 0);
    assert!(tree["time_span_ms"][1].as_i64().unwrap() > 0, "{tree}");
    assert!(tree["confidence"].as_f64().unwrap() > 0.0);
    assert!(p["primitive"].is_array() && p["complex"].is_array());
    let (ok, _, err) = run(&[
        "parse",
        "aog",
        "--model",
        m,
        "--bundle",
        bundle.to_str().unwrap(),
        "--demonstration",
        "nope",
    ]);
    assert!(!ok && err.contains("no demonstration"), "{err}");
    // Learned similarity without a status-labelled set is refused with a reason.
    let (ok, _, err) = run(&[
        "learn",
        "aog",
        "--bundle",
        bundle.to_str().unwrap(),
        "--similarity",
        "learned",
        "--out",
        m,
    ]);
    assert!(!ok && err.contains("separate set"), "{err}");
}

#[test]
fn transcript_import_takes_a_file_whole_or_says_which_line_is_wrong() {
    use taskstudio_storage::{NewDemonstration, NewProject, Store};
    let dir = tempfile::tempdir().unwrap();
    let rt = tokio::runtime::Runtime::new().unwrap();
    let demonstration = rt.block_on(async {
        let store = Store::open(dir.path(), None).await.unwrap();
        let mut tx = store.write("test").await.unwrap();
        let p = tx
            .create_project(NewProject {
                name: "p".into(),
                description: String::new(),
            })
            .await
            .unwrap();
        let d = tx
            .create_demonstration(
                &p.id,
                NewDemonstration {
                    name: "d".into(),
                    teacher: String::new(),
                    notes: String::new(),
                },
            )
            .await
            .unwrap();
        tx.commit().await.unwrap();
        store.close().await;
        d.id
    });
    let data = dir.path().to_str().unwrap();
    let grid = dir.path().join("words.TextGrid");
    std::fs::write(
        &grid,
        "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0\n2\n<exists>\n1\n\"IntervalTier\"\n\"speech\"\n0\n2\n2\n0\n1\n\"fold it\"\n1\n2\n\"\"\n",
    )
    .unwrap();
    let args = |file: &str| {
        [
            "transcript",
            "import",
            "--demonstration",
            &demonstration,
            "--data-dir",
            data,
            file,
        ]
        .map(str::to_owned)
    };
    let (ok, out, err) = run(&args(grid.to_str().unwrap()).each_ref().map(String::as_str));
    assert!(ok, "{err}");
    assert!(out.contains("(textgrid): 1 utterances"), "{out}");
    let bad = dir.path().join("bad.srt");
    std::fs::write(&bad, "1\n00:00:01,000 --> 00:00:02,000\nok\n\nx\n").unwrap();
    let (ok, _, err) = run(&args(bad.to_str().unwrap()).each_ref().map(String::as_str));
    assert!(!ok && err.contains("line 5"), "{err}");
}
