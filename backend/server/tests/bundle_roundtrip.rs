//! The native bundle is lossless: generated demonstrations (every field
//! set, awkward text, both label units, alignments, streams with schemas)
//! written as a bundle, imported, and exported again come back the same,
//! ids apart.

mod common;

use common::TestServer;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use taskstudio_datasets::bundle::{
    self, AlignmentEntry, BundleWriter, DemonstrationEntry, FORMAT, LabelEntry, Manifest,
    ProjectEntry, StreamEntry, UtteranceEntry, VERSION,
};
use taskstudio_datasets::streams::write_csv;
use taskstudio_learn::{Samples, VerbFrame};

fn text(rng: &mut ChaCha8Rng) -> String {
    let words = [
        "fold",
        "the",
        "left",
        "sleeve",
        "in",
        "half",
        "ünïcode",
        "\"quoted\"",
        "a,b",
        "<x>",
        "it's",
    ];
    let n = rng.random_range(1..7);
    (0..n)
        .map(|_| words[rng.random_range(0..words.len())])
        .collect::<Vec<_>>()
        .join(" ")
}

/// A bundle of `n` generated demonstrations in `dir`.
fn generated_bundle(dir: &std::path::Path, seed: u64, n: usize) -> Manifest {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let w = BundleWriter::create(dir).unwrap();
    let mut demonstrations = Vec::new();
    for d in 0..n {
        let samples_n = rng.random_range(2..30);
        let dim = rng.random_range(1..5);
        let samples = Samples {
            dim,
            t_ms: (0..samples_n)
                .map(|i| i * rng.random_range(10..400))
                .scan(0, |acc, x| {
                    *acc += x + 1;
                    Some(*acc)
                })
                .collect(),
            values: (0..samples_n * dim as i64)
                .map(|_| (rng.random_range(-1000..1000) as f32) / 8.0)
                .collect(),
        };
        let schema: Vec<String> = (0..dim).map(|k| format!("dim {k}")).collect();
        let path = format!("streams/d{d}/states.csv");
        w.write_file(&path, write_csv(Some(&schema), &samples).as_bytes())
            .unwrap();
        let mut utterances = Vec::new();
        let mut t = 0;
        for u in 0..rng.random_range(0..6) {
            let start = t + rng.random_range(0..900);
            let end = start + rng.random_range(1..2000);
            t = end;
            utterances.push(UtteranceEntry {
                id: format!("u{d}-{u}"),
                start_ms: start,
                end_ms: end,
                text: text(&mut rng),
                speaker: ["", "Ana", "Ben"][rng.random_range(0..3)].to_string(),
                source: bundle::UTTERANCE_SOURCES[rng.random_range(0..4)].to_string(),
                verb_frame: rng
                    .random_bool(0.5)
                    .then(|| VerbFrame::parse("FOLD [PART: left sleeve]").unwrap()),
            });
        }
        let mut alignments = Vec::new();
        for (a, u) in utterances.iter().enumerate() {
            if !rng.random_bool(0.6) {
                continue;
            }
            let i = rng.random_range(0..samples_n - 1);
            alignments.push(AlignmentEntry {
                id: format!("a{d}-{a}"),
                utterance_id: u.id.clone(),
                stream: "states".into(),
                start_index: i,
                end_index: i + 1,
                source: "typed".into(),
            });
        }
        let labels = (0..rng.random_range(0..8))
            .map(|l| {
                let state = rng.random_bool(0.5);
                let start = rng.random_range(0..samples_n - 1);
                LabelEntry {
                    id: format!("l{d}-{l}"),
                    tier: ["action", "status", "complex"][rng.random_range(0..3)].to_string(),
                    unit: if state { "state" } else { "ms" }.into(),
                    start: if state { start } else { start * 100 },
                    end: if state {
                        start + 1
                    } else {
                        start * 100 + rng.random_range(0..500)
                    },
                    value: text(&mut rng),
                    source: ["typed", "dialogue:x#2", "imported:eaf"][rng.random_range(0..3)]
                        .to_string(),
                }
            })
            .collect();
        demonstrations.push(DemonstrationEntry {
            id: format!("d{d}"),
            name: format!("demo {d}: {}", text(&mut rng)),
            teacher: ["Ana", "", "Ben"][rng.random_range(0..3)].to_string(),
            notes: text(&mut rng),
            video: None,
            audio: None,
            streams: vec![StreamEntry {
                name: "states".into(),
                kind: "states".into(),
                path,
                scene: None,
            }],
            utterances,
            alignments,
            labels,
        });
    }
    let manifest = Manifest {
        format: FORMAT.into(),
        version: VERSION,
        project: ProjectEntry {
            id: None,
            name: format!("generated {seed}"),
            description: text(&mut rng),
        },
        demonstrations,
    };
    w.finish(&manifest).unwrap();
    manifest
}

/// A manifest with ids replaced by positions, everything in a fixed order.
fn normalised(m: &Manifest) -> serde_json::Value {
    let mut demos: Vec<serde_json::Value> = m
        .demonstrations
        .iter()
        .map(|d| {
            let position = |id: &str| d.utterances.iter().position(|u| u.id == id);
            let mut utterances: Vec<_> = d
                .utterances
                .iter()
                .map(|u| serde_json::json!([u.start_ms, u.end_ms, u.text, u.speaker, u.source, u.verb_frame.as_ref().map(|f| f.to_string())]))
                .collect();
            utterances.sort_by_key(|v| v.to_string());
            let mut alignments: Vec<_> = d
                .alignments
                .iter()
                .map(|a| {
                    let u = &d.utterances[position(&a.utterance_id).unwrap()];
                    serde_json::json!([u.start_ms, u.text, a.stream, a.start_index, a.end_index, a.source])
                })
                .collect();
            alignments.sort_by_key(|v| v.to_string());
            let mut labels: Vec<_> = d
                .labels
                .iter()
                .map(|l| serde_json::json!([l.tier, l.unit, l.start, l.end, l.value, l.source]))
                .collect();
            labels.sort_by_key(|v| v.to_string());
            serde_json::json!({"name": d.name, "teacher": d.teacher, "notes": d.notes,
                "streams": d.streams.iter().map(|s| [s.name.clone(), s.kind.clone()]).collect::<Vec<_>>(),
                "utterances": utterances, "alignments": alignments, "labels": labels})
        })
        .collect();
    demos.sort_by_key(|v| v["name"].to_string());
    serde_json::json!({"project": [m.project.name, m.project.description], "demonstrations": demos})
}

#[tokio::test]
async fn generated_projects_survive_bundle_export_and_import() {
    let s = TestServer::start().await;
    for seed in 0..6 {
        let dir = tempfile::tempdir().unwrap();
        let written = generated_bundle(&dir.path().join("in"), seed, 4);
        let report = taskstudio::io::bundle::import(&s.state.store, &dir.path().join("in"), "test")
            .await
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let out = dir.path().join("out");
        taskstudio::io::bundle::export(&s.state.store, &report.project.id, &out)
            .await
            .unwrap();
        let back = bundle::read(&out).unwrap();
        assert_eq!(
            normalised(&back.manifest),
            normalised(&written),
            "seed {seed}"
        );
        // The samples too, value for value.
        let original = bundle::read(&dir.path().join("in")).unwrap();
        let by_name = |b: &bundle::Bundle| {
            let mut v: Vec<(String, Vec<i64>, Vec<f32>)> = b
                .manifest
                .demonstrations
                .iter()
                .zip(&b.streams)
                .map(|(d, s)| {
                    (
                        d.name.clone(),
                        s[0].samples.t_ms.clone(),
                        s[0].samples.values.clone(),
                    )
                })
                .collect();
            v.sort_by(|a, b| a.0.cmp(&b.0));
            v
        };
        assert_eq!(by_name(&back), by_name(&original), "seed {seed}");
        assert_eq!(
            back.streams[0][0].schema.as_ref().map(|s| s[0].as_str()),
            Some("dim 0")
        );
    }
}
