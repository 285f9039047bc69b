//! `taskstudio parse scfg` through the real binary: detector probabilities
//! from a stream CSV (the paper's Table II) and token strings, the JSON the
//! issue asks for, and errors that name the file, line and column.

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

/// Table I of the paper, as printed there (⇒, alternatives on indented lines).
const TABLE_I: &str = "BEGIN\t⇒\tDROP\t\t[1.0]
DROP\t⇒\tAOBJ CONTACT ABOX LOBJ OGONE\t[1.0]
AOBJ\t⇒\tAOBJ aobj\t[0.5]
\t\taobj\t\t[0.4]
\t\tSKIP aobj\t[0.1]
ABOX\t⇒\tABOX abox\t[0.5]
\t\tabox\t\t[0.4]
\t\tSKIP abox\t[0.1]
CONTACT\t⇒\tCONTACT contact\t[0.5]
\t\tcontact\t\t[0.4]
\t\tSKIP contact\t[0.1]
LOBJ\t⇒\tLOBJ lobj\t[0.5]
\t\tlobj\t\t[0.4]
\t\tSKIP lobj\t[0.1]
OGONE\t⇒\tOGONE ogone\t[0.5]
\t\togone\t\t[0.4]
\t\tSKIP ogone\t[0.1]
";

const TABLE_II: &str = "t_ms,abox,lbox,aobj,lobj,contact,ogone,hgone
0,0.1174,0.1426,0.6868,0.0532,0.0000,0.1800,0.1985
100,0.5284,0.0136,0.0336,0.4245,0.0000,0.3826,0.1726
200,0.4796,0.0216,0.0512,0.4476,0.0000,0.3627,0.2095
300,0.2098,0.0640,0.6849,0.0413,0.0000,0.3103,0.2053
400,0.1590,0.0681,0.7359,0.0370,0.0000,0.3186,0.3366
500,0.1598,0.0654,0.7477,0.0270,0.0001,0.1427,0.5125
600,0.1208,0.0930,0.7614,0.0248,0.0013,0.2728,0.5846
700,0.3048,0.0277,0.6464,0.0210,1.0000,0.2159,0.6022
800,0.3261,0.0254,0.6296,0.0189,1.0000,0.1977,0.6196
900,0.2905,0.2511,0.1193,0.3392,0.0000,0.8438,0.2689
1000,0.3092,0.2697,0.1366,0.2846,0.0000,0.8446,0.2708
1100,0.4722,0.4753,0.0328,0.0197,0.0000,0.8549,0.2335
";

#[test]
fn detections_parse_to_the_action_path_and_tree() {
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("drop.scfg");
    let csv = dir.path().join("detections.csv");
    std::fs::write(&g, TABLE_I).unwrap();
    std::fs::write(&csv, TABLE_II).unwrap();
    let (g, csv) = (g.to_str().unwrap(), csv.to_str().unwrap());
    let (ok, out, err) = run(&["parse", "scfg", "--grammar", g, "--input", csv, "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["action"], "DROP");
    let path: Vec<&str> = v["path"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    assert_eq!(path.len(), 12);
    assert_eq!(path[..3], ["aobj", "aobj", "aobj"]);
    let viterbi = v["viterbi_logprob"].as_f64().unwrap();
    let inside = v["inside_logprob"].as_f64().unwrap();
    assert!(viterbi < 0.0 && viterbi <= inside, "{v}");
    assert_eq!(v["tree"]["label"], "BEGIN");
    assert_eq!(v["tree"]["children"][0]["label"], "DROP");
    assert_eq!(v["tree"]["end"], 12);

    // The text form says the same.
    let (ok, text, _) = run(&["parse", "scfg", "--grammar", g, "--input", csv]);
    assert!(ok);
    assert!(
        text.starts_with("recognised as DROP\npath: aobj aobj aobj"),
        "{text}"
    );

    // A token string; and one with no parse: nulls.
    let tokens = "aobj contact contact abox lobj ogone";
    let (ok, out, _) = run(&[
        "parse",
        "scfg",
        "--grammar",
        g,
        "--tokens",
        tokens,
        "--json",
    ]);
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["action"], "DROP");
    assert_eq!(
        v["path"],
        serde_json::json!(tokens.split(' ').collect::<Vec<_>>())
    );
    let expected = (0.4f64 * 0.4 * 0.5 * 0.4 * 0.4 * 0.4).ln();
    assert!(
        (v["viterbi_logprob"].as_f64().unwrap() - expected).abs() < 1e-12,
        "{v}"
    );
    let (ok, out, _) = run(&[
        "parse",
        "scfg",
        "--grammar",
        g,
        "--tokens",
        "ogone",
        "--json",
    ]);
    assert!(ok);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in [
        "action",
        "path",
        "viterbi_logprob",
        "inside_logprob",
        "tree",
    ] {
        assert!(v[key].is_null(), "{key}: {v}");
    }
}

#[test]
fn bad_grammars_and_detections_are_refused_with_where() {
    let dir = tempfile::tempdir().unwrap();
    let g = dir.path().join("bad.scfg");
    std::fs::write(&g, "BEGIN -> DROP [1.0]\nDROP -> aobj [0.5] | contact\n").unwrap();
    let g = g.to_str().unwrap();
    let (ok, _, err) = run(&["parse", "scfg", "--grammar", g, "--tokens", "aobj"]);
    assert!(!ok);
    assert!(
        err.contains("bad.scfg") && err.contains("line 2, column 29"),
        "{err}"
    );

    let good = dir.path().join("drop.scfg");
    std::fs::write(&good, TABLE_I).unwrap();
    let good = good.to_str().unwrap();
    let csv = dir.path().join("few.csv");
    std::fs::write(&csv, "t_ms,aobj,contact\n0,0.5,0.5\n").unwrap();
    let (ok, _, err) = run(&[
        "parse",
        "scfg",
        "--grammar",
        good,
        "--input",
        csv.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(err.contains("abox") && err.contains("no column"), "{err}");
    std::fs::write(&csv, TABLE_II.replace("0.6868", "1.6868")).unwrap();
    let (ok, _, err) = run(&[
        "parse",
        "scfg",
        "--grammar",
        good,
        "--input",
        csv.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(
        err.contains("sample 1") && err.contains("aobj") && err.contains("[0, 1]"),
        "{err}"
    );
    let (ok, _, err) = run(&["parse", "scfg", "--grammar", good]);
    assert!(!ok, "needs --input or --tokens");
    assert!(err.contains("--input") || err.contains("--tokens"), "{err}");
}

#[test]
fn grammar_score_reads_every_format_and_agrees() {
    let data = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../datasets/fixtures/openbottle"
    );
    let file = |name: &str| format!("{data}/{name}");
    let score = |args: &[&str]| -> serde_json::Value {
        let (ok, out, err) = run(args);
        assert!(ok, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let (grammar, corpus) = (file("grammar.txt"), file("sentences.txt"));
    let jaog = score(&[
        "grammar",
        "score",
        "--grammar",
        &grammar,
        "--format",
        "jaog",
        "--corpus",
        &corpus,
        "--json",
    ]);
    for key in [
        "loglik",
        "parsed",
        "total",
        "and_nodes",
        "or_nodes",
        "rhs_symbols",
    ] {
        assert!(!jaog[key].is_null(), "{key}: {jaog}");
    }
    assert_eq!(
        (jaog["parsed"].as_u64(), jaog["total"].as_u64()),
        (Some(65), Some(65))
    );
    assert_eq!(
        (jaog["and_nodes"].as_u64(), jaog["or_nodes"].as_u64()),
        (Some(12), Some(25))
    );
    let (pcfg, names) = (
        file("parser_input.txt"),
        file("annotation_mapping_iros2017.txt"),
    );
    let nltk = score(&[
        "grammar",
        "score",
        "--grammar",
        &pcfg,
        "--format",
        "pcfg",
        "--corpus",
        &corpus,
        "--names",
        &names,
        "--json",
    ]);
    let (a, b) = (
        jaog["loglik"].as_f64().unwrap(),
        nltk["loglik"].as_f64().unwrap(),
    );
    assert!(a < 0.0 && (a - b).abs() < 1e-6, "{a} vs {b}");
    assert_eq!(jaog["rhs_symbols"], nltk["rhs_symbols"]);
    // Names for ids forgotten: said, not a silent zero.
    let (ok, _, err) = run(&[
        "grammar",
        "score",
        "--grammar",
        &pcfg,
        "--format",
        "pcfg",
        "--corpus",
        &corpus,
    ]);
    assert!(!ok);
    assert!(err.contains("--names"), "{err}");
}
