//! `taskstudio rnn` through the real binary: the situation counts the issue
//! fixes, and a model file's open-loop outputs against the learner's own
//! forward pass, with errors that name the field, line and column.

use rand::SeedableRng;
use serde_json::Value;
use std::process::Command;
use taskstudio_learn::rnn::{Cell, Lstm, ModelFile};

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
fn situations_are_counted_by_the_papers_types() {
    let (ok, out, err) = run(&["rnn", "situations", "--task", "flag", "--json"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["task"], "flag");
    assert_eq!(v["total"], 576);
    assert_eq!(
        v["by_type"],
        serde_json::json!({"one": 192, "and": 192, "or_unique": 144, "or_ambiguous": 48})
    );
    let (ok, out, _) = run(&["rnn", "situations", "--task", "bell", "--json"]);
    assert!(ok);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["total"], 432);
    assert_eq!(
        v["by_type"],
        serde_json::json!({"one": 72, "and": 144, "or": 144, "not": 72})
    );
}

#[test]
fn forward_gives_the_models_open_loop_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(18);
    let model = Lstm::new(Cell::Peephole, 3, 5, 2, &mut rng);
    let model_path = dir.path().join("model.json");
    std::fs::write(
        &model_path,
        serde_json::to_string(&ModelFile::from(&model)).unwrap(),
    )
    .unwrap();
    let rows = [
        [0.8f32, 0.0, -0.8],
        [0.0, 0.8, 0.0],
        [0.1, -0.2, 0.3],
        [0.0, 0.0, 0.0],
    ];
    let csv: String = rows
        .iter()
        .map(|r| format!("{},{},{}\n", r[0], r[1], r[2]))
        .collect();
    let input = dir.path().join("x.csv");
    std::fs::write(&input, csv).unwrap();
    let (ok, out, err) = run(&[
        "rnn",
        "forward",
        "--model",
        model_path.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let outputs = v["outputs"].as_array().unwrap();
    assert_eq!(outputs.len(), 4);
    let want = model.forward(&rows.concat(), 4, 1).y;
    for (t, row) in outputs.iter().enumerate() {
        for (k, y) in row.as_array().unwrap().iter().enumerate() {
            assert!(
                (y.as_f64().unwrap() - f64::from(want[t * 2 + k])).abs() < 1e-6,
                "{out}"
            );
        }
    }

    // A row of the wrong width, a cell that is no number, a model of the wrong shape.
    std::fs::write(&input, "0.1,0.2,0.3\n0.1,0.2\n").unwrap();
    let (ok, _, err) = run(&[
        "rnn",
        "forward",
        "--model",
        model_path.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("x.csv:2: 2 values where 3 are expected"),
        "{err}"
    );
    std::fs::write(&input, "0.1,oops,0.3\n").unwrap();
    let (ok, _, err) = run(&[
        "rnn",
        "forward",
        "--model",
        model_path.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("x.csv:1: column 2"), "{err}");
    let mut file = ModelFile::from(&model);
    file.b_out.push(0.0);
    std::fs::write(&model_path, serde_json::to_string(&file).unwrap()).unwrap();
    let (ok, _, err) = run(&[
        "rnn",
        "forward",
        "--model",
        model_path.to_str().unwrap(),
        "--input",
        input.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("b_out has 3 values; it needs 2"),
        "{err}"
    );
}
