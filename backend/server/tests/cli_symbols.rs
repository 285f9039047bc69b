//! `taskstudio cluster dbscan` and `taskstudio classify one-class-svm`
//! through the real binary: the JSON the issue fixes, the learner's own
//! answers on the same points, and errors that name the line or the flag.

use serde_json::Value;
use std::process::Command;
use taskstudio_learn::symbols::{Kernel, OneClassSvm, dbscan};

const BIN: &str = env!("CARGO_BIN_EXE_taskstudio");

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).to_string(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

fn points() -> Vec<Vec<f64>> {
    (0..40)
        .map(|i| {
            vec![
                (i % 7) as f64 * 0.4 + if i < 20 { 0.0 } else { 9.0 },
                (i % 5) as f64 * 0.3,
            ]
        })
        .collect()
}

fn write(dir: &std::path::Path, name: &str, rows: &[Vec<f64>]) -> String {
    let text: String = rows
        .iter()
        .map(|r| {
            r.iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(",")
                + "\n"
        })
        .collect();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn dbscan_labels_every_row_as_the_learner_does() {
    let dir = tempfile::tempdir().unwrap();
    let mut rows = points();
    rows.push(vec![50.0, 50.0]);
    let input = write(dir.path(), "p.csv", &rows);
    let (ok, out, err) = run(&[
        "cluster",
        "dbscan",
        "--eps",
        "1.0",
        "--min-samples",
        "4",
        "--input",
        &input,
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let labels: Vec<i64> = v["labels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_i64().unwrap())
        .collect();
    assert_eq!(labels, dbscan(&rows, 1.0, 4).unwrap());
    assert_eq!(labels.len(), rows.len());
    assert_eq!(*labels.last().unwrap(), -1);
    assert!(labels.contains(&0) && labels.contains(&1));
}

#[test]
fn one_class_svm_decides_each_test_row_with_libsvms_sign() {
    let dir = tempfile::tempdir().unwrap();
    let train = write(dir.path(), "a.csv", &points()[..20]);
    let test_rows = vec![vec![1.0, 0.5], vec![30.0, -4.0]];
    let test = write(dir.path(), "b.csv", &test_rows);
    let (ok, out, err) = run(&[
        "classify",
        "one-class-svm",
        "--kernel",
        "rbf",
        "--nu",
        "0.2",
        "--gamma",
        "0.5",
        "--train",
        &train,
        "--test",
        &test,
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["inlier"], serde_json::json!([true, false]));
    let model = OneClassSvm::fit(&points()[..20], Kernel::Rbf { gamma: 0.5 }, 0.2).unwrap();
    for (d, row) in v["decision"].as_array().unwrap().iter().zip(&test_rows) {
        assert!((d.as_f64().unwrap() - model.decision(row)).abs() < 1e-12);
    }
    // The sigmoid kernel with γ from the data runs too.
    let (ok, out, err) = run(&[
        "classify",
        "one-class-svm",
        "--kernel",
        "sigmoid",
        "--nu",
        "0.1",
        "--gamma",
        "scale",
        "--coef0",
        "0.5",
        "--train",
        &train,
        "--test",
        &test,
        "--json",
    ]);
    assert!(ok, "{err}");
    assert_eq!(
        serde_json::from_str::<Value>(&out).unwrap()["decision"]
            .as_array()
            .unwrap()
            .len(),
        2
    );
}

#[test]
fn bad_input_names_the_line_or_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let ragged = dir.path().join("ragged.csv");
    std::fs::write(&ragged, "1,2\n3\n").unwrap();
    let nan = dir.path().join("nan.csv");
    std::fs::write(&nan, "1,2\n3,NaN\n").unwrap();
    let good = write(dir.path(), "good.csv", &points());
    let cases: Vec<(Vec<&str>, String)> = vec![
        (
            vec![
                "cluster",
                "dbscan",
                "--eps",
                "1",
                "--min-samples",
                "2",
                "--input",
                ragged.to_str().unwrap(),
            ],
            "ragged.csv:2: 1 value where 2 are expected".into(),
        ),
        (
            vec![
                "cluster",
                "dbscan",
                "--eps",
                "1",
                "--min-samples",
                "2",
                "--input",
                nan.to_str().unwrap(),
            ],
            "nan.csv:2: column 2: \"NaN\" is not a finite number".into(),
        ),
        (
            vec![
                "cluster",
                "dbscan",
                "--eps",
                "0",
                "--min-samples",
                "2",
                "--input",
                &good,
            ],
            "--eps must be a finite number above 0, not 0".into(),
        ),
        (
            vec![
                "cluster",
                "dbscan",
                "--eps",
                "-1",
                "--min-samples",
                "2",
                "--input",
                &good,
            ],
            "--eps must be a finite number above 0".into(),
        ),
        (
            vec![
                "cluster",
                "dbscan",
                "--eps",
                "1",
                "--min-samples",
                "0",
                "--input",
                &good,
            ],
            "--min-samples must be at least 1".into(),
        ),
        (
            vec![
                "classify",
                "one-class-svm",
                "--kernel",
                "rbf",
                "--nu",
                "0",
                "--gamma",
                "1",
                "--train",
                &good,
                "--test",
                &good,
            ],
            "--nu must be above 0 and at most 1, not 0".into(),
        ),
        (
            vec![
                "classify",
                "one-class-svm",
                "--kernel",
                "rbf",
                "--nu",
                "0.5",
                "--gamma",
                "-2",
                "--train",
                &good,
                "--test",
                &good,
            ],
            "--gamma must be a finite number above 0, not -2".into(),
        ),
        (
            vec![
                "classify",
                "one-class-svm",
                "--kernel",
                "rbf",
                "--nu",
                "0.5",
                "--gamma",
                "wide",
                "--train",
                &good,
                "--test",
                &good,
            ],
            "--gamma must be a number above 0 or `scale`".into(),
        ),
        (
            vec![
                "classify",
                "one-class-svm",
                "--kernel",
                "rbf",
                "--nu",
                "0.5",
                "--gamma",
                "1",
                "--train",
                &good,
                "--test",
                ragged.to_str().unwrap(),
            ],
            "ragged.csv:2: 1 value where 2 are expected".into(),
        ),
    ];
    // A flag's error comes first, whatever the files are.
    let (ok, _, err) = run(&[
        "classify",
        "one-class-svm",
        "--kernel",
        "rbf",
        "--nu",
        "1.5",
        "--gamma",
        "1",
        "--train",
        "missing.csv",
        "--test",
        "missing.csv",
    ]);
    assert!(
        !ok && err.contains("error: --nu must be above 0 and at most 1, not 1.5"),
        "{err}"
    );
    for (args, message) in cases {
        let (ok, _, err) = run(&args);
        assert!(!ok && err.contains(&message), "{args:?}: {err}");
    }
}
