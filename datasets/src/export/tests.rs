use super::documents::{self, FRAME_TIER, UTTERANCE_TIER};
use super::lerobot::{LeRobotWriter, Plan, StreamFeature};
use super::tables::{TableFormat, TableWriter};
use super::*;
use crate::transcripts::{self, Format};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random demonstration: utterances (some with frames, awkward text),
/// non-overlapping labels on two tiers, a states stream, a parse.
pub(crate) fn generated(seed: u64) -> DemoRecord {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let words = [
        "fold",
        "the",
        "left",
        "sleeve",
        "<in>",
        "half",
        "&",
        "\"quoted\"",
        "ünï",
        "it's",
    ];
    let text = |rng: &mut ChaCha8Rng| -> String {
        let n = rng.random_range(1..6);
        (0..n)
            .map(|_| words[rng.random_range(0..words.len())])
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut t = 0;
    let mut utterances = Vec::new();
    for i in 0..rng.random_range(0..8) {
        let start = t + rng.random_range(0..2000);
        let end = start + rng.random_range(1..3000);
        t = end;
        utterances.push(UtteranceRecord {
            id: format!("u{i}"),
            start_ms: start,
            end_ms: end,
            text: text(&mut rng),
            speaker: "teacher".into(),
            source: "manual".into(),
            verb_frame: rng
                .random_bool(0.5)
                .then(|| "fold(sleeve: left)".to_string()),
        });
    }
    let mut labels = Vec::new();
    for tier in ["action", "status"] {
        let mut t = 0;
        for i in 0..rng.random_range(0..6) {
            let start = t + rng.random_range(0..1500);
            let end = start + rng.random_range(1..2500);
            t = end;
            labels.push(LabelRecord {
                id: format!("{tier}{i}"),
                tier: tier.into(),
                unit: "ms".into(),
                start,
                end,
                start_ms: start,
                end_ms: end,
                value: text(&mut rng),
                source: "manual".into(),
            });
        }
    }
    let n = rng.random_range(1..20);
    let samples = taskstudio_learn::Samples {
        dim: 2,
        t_ms: (0..n).map(|i| i * 500).collect(),
        values: (0..2 * n).map(|v| v as f32 * 0.5).collect(),
    };
    let parse = vec![
        ParseNode {
            depth: 0,
            parent: None,
            label: "fold the shirt".into(),
            start_ms: 0,
            end_ms: 4000,
            confidence: Some(0.9),
        },
        ParseNode {
            depth: 1,
            parent: Some(0),
            label: "fold(sleeve: left)".into(),
            start_ms: 0,
            end_ms: 2000,
            confidence: Some(0.8),
        },
        ParseNode {
            depth: 1,
            parent: Some(0),
            label: "fold(sleeve: right)".into(),
            start_ms: 2000,
            end_ms: 4000,
            confidence: None,
        },
    ];
    DemoRecord {
        id: format!("d{seed}"),
        name: format!("demo {seed}"),
        teacher: "Ana".into(),
        utterances,
        labels,
        alignments: vec![],
        streams: vec![StreamRecord {
            name: "states".into(),
            kind: "states".into(),
            columns: vec!["a".into(), "b".into()],
            samples,
        }],
        parse,
        ..Default::default()
    }
}

#[test]
fn our_eaf_reads_back_to_the_same_utterances_frames_and_labels() {
    for seed in 0..60 {
        let d = generated(seed);
        let text = documents::eaf(&d, vec![], "2026-12-14T00:00:00Z", None);
        let t = transcripts::parse(&text, Some(Format::Eaf), None)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}\n{text}"));
        let split = t.split(None).unwrap();
        let utterances = split.utterances.expect("an utterance tier");
        assert_eq!(utterances.name, UTTERANCE_TIER);
        let got: Vec<(i64, i64, &str, &str)> = utterances
            .segments
            .iter()
            .map(|s| (s.start_ms, s.end_ms, s.text.as_str(), s.speaker.as_str()))
            .collect();
        let want: Vec<(i64, i64, &str, &str)> = d
            .utterances
            .iter()
            .map(|u| (u.start_ms, u.end_ms, u.text.as_str(), u.speaker.as_str()))
            .collect();
        assert_eq!(got, want, "seed {seed}");
        let frames: Vec<(i64, &str)> = split
            .frames
            .map(|f| {
                f.segments
                    .iter()
                    .map(|s| (s.start_ms, s.text.as_str()))
                    .collect()
            })
            .unwrap_or_default();
        let want_frames: Vec<(i64, &str)> = d
            .utterances
            .iter()
            .filter_map(|u| Some((u.start_ms, u.verb_frame.as_deref()?)))
            .collect();
        assert_eq!(frames, want_frames, "seed {seed}");
        if let Some(f) = split.frames {
            assert_eq!(f.name, FRAME_TIER);
        }
        let mut got_labels: Vec<(String, i64, i64, String)> = split
            .labels
            .iter()
            .flat_map(|t| {
                t.segments
                    .iter()
                    .map(|s| (t.name.clone(), s.start_ms, s.end_ms, s.text.clone()))
            })
            .collect();
        let mut want_labels: Vec<(String, i64, i64, String)> = d
            .labels
            .iter()
            .map(|l| (l.tier.clone(), l.start_ms, l.end_ms, l.value.clone()))
            .collect();
        got_labels.sort();
        want_labels.sort();
        assert_eq!(
            got_labels, want_labels,
            "seed {seed}: the task and parse tiers are skipped"
        );
    }
}

#[test]
fn textgrid_vtt_and_srt_read_back_what_they_can_hold() {
    for seed in 0..40 {
        let d = generated(seed);
        let want: Vec<(i64, i64, String)> = d
            .utterances
            .iter()
            .map(|u| (u.start_ms, u.end_ms, u.text.clone()))
            .collect();
        let grid =
            transcripts::parse(&documents::textgrid(&d), Some(Format::TextGrid), None).unwrap();
        let tier = grid
            .tiers
            .iter()
            .find(|t| t.name == UTTERANCE_TIER)
            .unwrap();
        let got: Vec<(i64, i64, String)> = tier
            .segments
            .iter()
            .map(|s| (s.start_ms, s.end_ms, s.text.clone()))
            .collect();
        assert_eq!(got, want, "seed {seed} (TextGrid)");
        let action = grid.tiers.iter().find(|t| t.name == "action");
        assert_eq!(
            action.map_or(0, |t| t.segments.len()),
            d.labels.iter().filter(|l| l.tier == "action").count()
        );
        let vtt = transcripts::parse(&documents::vtt(&d, None).unwrap(), Some(Format::Vtt), None)
            .unwrap();
        let got: Vec<(i64, i64, String)> = vtt.tiers[0]
            .segments
            .iter()
            .map(|s| (s.start_ms, s.end_ms, s.text.clone()))
            .collect();
        assert_eq!(got, want, "seed {seed} (WebVTT)");
        assert!(vtt.tiers[0].segments.iter().all(|s| s.speaker == "teacher"));
        if !d.labels.iter().any(|l| l.tier == "status") {
            continue;
        }
        // SRT drops anything that looks like a tag; the times survive.
        let srt = documents::srt(&d, Some("status")).unwrap();
        let srt = transcripts::parse(&srt, Some(Format::Srt), None).unwrap();
        let want_status: Vec<(i64, i64)> = d
            .labels
            .iter()
            .filter(|l| l.tier == "status")
            .map(|l| (l.start_ms, l.end_ms))
            .collect();
        let got_status: Vec<(i64, i64)> = srt.tiers[0]
            .segments
            .iter()
            .map(|s| (s.start_ms, s.end_ms))
            .collect();
        assert_eq!(got_status, want_status, "seed {seed} (SRT)");
    }
    assert!(
        documents::vtt(&generated(1), Some("nope"))
            .unwrap_err()
            .contains("no label tier")
    );
}

#[test]
fn overlapping_labels_become_extra_textgrid_tiers() {
    let mut d = generated(3);
    d.labels = vec![
        LabelRecord {
            id: "a".into(),
            tier: "action".into(),
            unit: "ms".into(),
            start: 0,
            end: 1000,
            start_ms: 0,
            end_ms: 1000,
            value: "x".into(),
            source: String::new(),
        },
        LabelRecord {
            id: "b".into(),
            tier: "action".into(),
            unit: "ms".into(),
            start: 500,
            end: 1500,
            start_ms: 500,
            end_ms: 1500,
            value: "y".into(),
            source: String::new(),
        },
    ];
    let grid = transcripts::parse(&documents::textgrid(&d), Some(Format::TextGrid), None).unwrap();
    let names: Vec<&str> = grid.tiers.iter().map(|t| t.name.as_str()).collect();
    assert!(
        names.contains(&"action") && names.contains(&"action (2)"),
        "{names:?}"
    );
}

#[cfg(feature = "rrd")]
#[test]
fn tree_layout_centres_parents_over_their_children() {
    // 0 → (1, 2), 2 → (3, 4)
    let pos = rrd::tree_layout(&[None, Some(0), Some(0), Some(2), Some(2)], 10.0);
    assert_eq!(pos[1], [0.0, 10.0]);
    assert_eq!(pos[3], [10.0, 20.0]);
    assert_eq!(pos[4], [20.0, 20.0]);
    assert_eq!(pos[2], [15.0, 10.0]);
    assert_eq!(pos[0], [7.5, 0.0]);
}

#[cfg(feature = "rrd")]
#[test]
fn a_recording_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d.rrd");
    let graph = super::GraphSpec {
        nodes: vec![
            ("0".into(), "root".into()),
            ("1".into(), "a".into()),
            ("2".into(), "b".into()),
        ],
        edges: vec![
            ("0".into(), "1".into()),
            ("0".into(), "2".into()),
            ("1".into(), "2".into()),
        ],
    };
    rrd::write(&generated(5), None, None, Some(&graph), &out).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    assert!(
        bytes.len() > 100 && bytes.starts_with(b"RRF"),
        "{:?}",
        &bytes[..8.min(bytes.len())]
    );
}

#[test]
fn tables_have_a_row_per_record() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (generated(1), generated(2));
    for format in [TableFormat::Csv, TableFormat::Jsonl] {
        let mut w = TableWriter::create(dir.path(), format).unwrap();
        w.add(&a).unwrap();
        w.add(&b).unwrap();
        let written: std::collections::BTreeMap<String, usize> =
            w.finish().unwrap().into_iter().collect();
        let ext = if format == TableFormat::Csv {
            "csv"
        } else {
            "jsonl"
        };
        assert_eq!(
            written[&format!("utterances.{ext}")],
            a.utterances.len() + b.utterances.len()
        );
        assert_eq!(
            written[&format!("states.{ext}")],
            a.streams[0].samples.t_ms.len() + b.streams[0].samples.t_ms.len()
        );
        let text = std::fs::read_to_string(dir.path().join(format!("labels.{ext}"))).unwrap();
        let header = usize::from(format == TableFormat::Csv);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(text.as_bytes());
        let rows = if format == TableFormat::Csv {
            reader.records().count()
        } else {
            text.lines().count()
        };
        assert_eq!(rows, a.labels.len() + b.labels.len() + header);
    }
    let mut w = TableWriter::create(dir.path(), TableFormat::Csv).unwrap();
    w.add(&a).unwrap();
    let mut wider = b.clone();
    wider.streams[0].samples = taskstudio_learn::Samples {
        dim: 3,
        t_ms: vec![0],
        values: vec![0.0; 3],
    };
    assert!(
        w.add(&wider)
            .unwrap_err()
            .to_string()
            .contains("3 dimensions")
    );
}

#[test]
fn lerobot_frames_follow_the_frame_clock() {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let dir = tempfile::tempdir().unwrap();
    let plan = Plan {
        fps: 10.0,
        streams: vec![StreamFeature {
            stream: "states".into(),
            dim: 2,
            names: vec!["a".into(), "b".into()],
        }],
        video: None,
        subtask_tier: Some("action".into()),
        robot_type: None,
    };
    let mut w = LeRobotWriter::create(dir.path(), plan).unwrap();
    let demos: Vec<DemoRecord> = (0..3).map(generated).collect();
    for d in &demos {
        w.add(d, None).unwrap();
    }
    let summary = w.finish().unwrap();
    let want: usize = demos
        .iter()
        .map(|d| ((d.duration_ms() as f64 / 100.0).round() as usize).max(1))
        .sum();
    assert_eq!((summary.episodes, summary.frames), (3, want));
    let file = std::fs::File::open(dir.path().join("data/chunk-000/file-000.parquet")).unwrap();
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let rows: usize = reader.map(|b| b.unwrap().num_rows()).sum();
    assert_eq!(rows, want);
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("meta/info.json")).unwrap())
            .unwrap();
    assert_eq!(info["codebase_version"], "v3.0");
    assert_eq!(info["total_frames"], want);
    assert_eq!(
        info["features"]["observation.states"]["shape"],
        serde_json::json!([2])
    );
}

#[test]
fn slugs_are_safe_and_unique() {
    assert_eq!(slug("Fold the T-shirt #3!"), "fold-the-t-shirt-3");
    assert_eq!(slug("../.."), "untitled");
    assert_eq!(
        unique_names(&["a", "a", "a-2", "A"]),
        vec!["a", "a-2", "a-2-2", "a-3"]
    );
}
