//! Jobs over HTTP: queue, progress, result, event stream, cancellation, and
//! the speech detector's proposals on synthetic audio with known speech (whose
//! upload also checks the media probe and the waveform peaks).

mod common;

use common::TestServer;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

/// 5 s of 16 kHz audio: faint noise, with voiced bursts (harmonics of
/// 150 Hz under a 4 Hz syllable envelope) at 1.0–2.0 s and 3.0–4.2 s.
fn speechy_wav() -> Vec<u8> {
    let rate = 16_000u32;
    let mut out = std::io::Cursor::new(Vec::new());
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: rate,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::new(&mut out, spec).unwrap();
    let mut seed = 12345u32;
    for i in 0..5 * rate {
        let t = i as f64 / rate as f64;
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        let noise = ((seed >> 8) as f64 / (1u32 << 24) as f64 - 0.5) * 0.002;
        let voiced = (1.0..2.0).contains(&t) || (3.0..4.2).contains(&t);
        let speech = if voiced {
            let envelope = 0.6 + 0.4 * (2.0 * std::f64::consts::PI * 4.0 * t).sin().abs();
            envelope
                * (1..=12)
                    .map(|h| (2.0 * std::f64::consts::PI * 150.0 * h as f64 * t).sin() / h as f64)
                    .sum::<f64>()
                * 0.1
        } else {
            0.0
        };
        w.write_sample(((speech + noise) * 32767.0) as i16).unwrap();
    }
    w.finalize().unwrap();
    out.into_inner()
}

async fn wait_for(s: &TestServer, id: &str) -> Value {
    let start = Instant::now();
    loop {
        let job = s.get(&format!("/api/v1/jobs/{id}")).await.json();
        if ["succeeded", "failed", "cancelled"].contains(&job["status"].as_str().unwrap()) {
            return job;
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "job {id} did not finish: {job}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

async fn utterances(s: &TestServer, path: &str) -> Vec<Value> {
    s.get(path).await.json()["items"]
        .as_array()
        .unwrap()
        .clone()
}

#[tokio::test]
async fn detect_speech_proposes_the_spoken_regions() {
    let s = TestServer::start().await;
    let (_, did) = s.project_with_demonstration().await;

    let no_media = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "detect-speech", "demonstration_id": did}),
        )
        .await;
    assert_eq!(no_media.status, 202, "{}", no_media.text());
    let failed = wait_for(&s, no_media.json()["id"].as_str().unwrap()).await;
    assert_eq!(failed["status"], "failed");
    assert!(
        failed["error"].as_str().unwrap().contains("no audio"),
        "{failed}"
    );

    let put = s
        .put(
            &format!("/api/v1/demonstrations/{did}/media/audio"),
            "audio/wav",
            speechy_wav(),
        )
        .await;
    assert_eq!(put.status, 200, "{}", put.text());
    // Probed at upload; the waveform comes from the server.
    let probe = &put.json()["audio"]["probe"];
    assert_eq!(
        (probe["has_audio"].as_bool(), probe["has_video"].as_bool()),
        (Some(true), Some(false)),
        "{probe}"
    );
    assert!(
        (probe["duration_ms"].as_i64().unwrap() - 5000).abs() <= 20,
        "{probe}"
    );
    let peaks = s
        .get(&format!(
            "/api/v1/demonstrations/{did}/media/audio/peaks?per_second=10"
        ))
        .await
        .json();
    let peaks: Vec<f64> = peaks["peaks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_f64().unwrap())
        .collect();
    assert_eq!(peaks.len(), 50);
    assert!(
        peaks[2..8].iter().all(|&p| p < 0.01) && peaks[12..18].iter().all(|&p| p > 0.1),
        "{peaks:?}"
    );
    assert_eq!(
        s.get(&format!("/api/v1/demonstrations/{did}/media/video/peaks"))
            .await
            .status,
        404
    );
    let queued = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "detect-speech", "demonstration_id": did}),
        )
        .await
        .json();
    assert_eq!(queued["status"], "queued");
    let done = wait_for(&s, queued["id"].as_str().unwrap()).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    assert_eq!(done["progress"], 1.0);
    let regions: Vec<(i64, i64)> = done["result"]["regions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["start_ms"].as_i64().unwrap(),
                r["end_ms"].as_i64().unwrap(),
            )
        })
        .collect();
    assert_eq!(regions.len(), 2, "{regions:?}");
    for ((start, end), (want_start, want_end)) in regions.iter().zip([(1000, 2000), (3000, 4200)]) {
        assert!(
            (start - want_start).abs() <= 100 && (end - want_end).abs() <= 100,
            "{regions:?}"
        );
    }
    let list_path = format!("/api/v1/demonstrations/{did}/utterances");
    let proposed = utterances(&s, &list_path).await;
    assert_eq!(proposed.len(), 2);
    assert!(
        proposed
            .iter()
            .all(|u| u["proposed"] == true && u["source"] == "speech_detector")
    );

    // Accept one; a new run replaces only the proposals nobody accepted.
    let first = &proposed[0];
    let accepted = s
        .patch(
            &format!("/api/v1/utterances/{}", first["id"].as_str().unwrap()),
            Some(&format!("\"{}\"", first["revision"])),
            json!({"proposed": false, "text": "fold the right sleeve"}),
        )
        .await;
    assert_eq!(accepted.status, 200, "{}", accepted.text());
    let again = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "detect-speech", "demonstration_id": did, "config": {"padding_ms": 20}}),
        )
        .await
        .json();
    assert_eq!(
        wait_for(&s, again["id"].as_str().unwrap()).await["status"],
        "succeeded"
    );
    let after = utterances(&s, &list_path).await;
    assert_eq!(after.len(), 3, "the accepted one stays, two new proposals");
    assert_eq!(after.iter().filter(|u| u["proposed"] == true).count(), 2);

    // The event stream of a finished job: its state, then the end.
    let events = s
        .get(&format!(
            "/api/v1/jobs/{}/events",
            again["id"].as_str().unwrap()
        ))
        .await;
    assert_eq!(events.status, 200);
    let text = events.text();
    assert!(text.starts_with("event: job\ndata: {"), "{text}");
    assert!(text.contains("\"status\":\"succeeded\""), "{text}");

    let listed = s
        .get(&format!("/api/v1/jobs?demonstration_id={did}"))
        .await
        .json();
    let kinds: Vec<&str> = listed["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["kind"].as_str().unwrap())
        .collect();
    assert_eq!(
        kinds.iter().filter(|k| **k == "detect-speech").count(),
        3,
        "{kinds:?}"
    );
    assert_eq!(
        kinds.iter().filter(|k| **k == "compute-peaks").count(),
        1,
        "the upload queued the waveform: {kinds:?}"
    );
}

#[tokio::test]
async fn bad_job_requests_are_refused_and_cancelling_is_safe() {
    let s = TestServer::start().await;
    let (pid, did) = s.project_with_demonstration().await;
    let unknown = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "bake", "demonstration_id": did}),
        )
        .await;
    assert_eq!(
        (unknown.status, unknown.json()["field"].as_str()),
        (400, Some("kind"))
    );
    assert!(
        unknown.json()["detail"]
            .as_str()
            .unwrap()
            .contains("detect-speech")
    );
    let no_demo = s
        .post("/api/v1/jobs", json!({"kind": "detect-speech"}))
        .await;
    assert_eq!(no_demo.status, 400);
    let missing = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "detect-speech", "demonstration_id": "nope"}),
        )
        .await;
    assert_eq!(missing.status, 404);
    // Settings are checked at the door, not when a worker reaches the job.
    let bad_config = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "detect-speech", "demonstration_id": did, "config": {"margin": 3}}),
        )
        .await;
    assert_eq!(
        (bad_config.status, bad_config.json()["field"].as_str()),
        (400, Some("config"))
    );
    assert!(
        bad_config.json()["detail"]
            .as_str()
            .unwrap()
            .contains("margin")
    );
    // The probe's request: it grew to 21 GB in two minutes before ranges were checked.
    let greedy = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "learn-aog", "project_id": pid,
                   "config": {"beam": 1000000, "min_support": 1, "threshold": -1e9}}),
        )
        .await;
    assert_eq!(greedy.status, 400);
    assert!(
        greedy.json()["detail"]
            .as_str()
            .unwrap()
            .contains("must be between"),
        "{}",
        greedy.text()
    );
    let oversized = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "compute-peaks", "demonstration_id": did,
                   "config": {"pad": "x".repeat(100_000)}}),
        )
        .await;
    assert_eq!(oversized.status, 400);
    // A job that fails on its own (the demonstration has no audio).
    let no_audio = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "detect-speech", "demonstration_id": did}),
        )
        .await
        .json();
    let failed = wait_for(&s, no_audio["id"].as_str().unwrap()).await;
    assert_eq!(failed["status"], "failed", "{failed}");
    let cancel = s
        .post(
            &format!("/api/v1/jobs/{}/cancel", failed["id"].as_str().unwrap()),
            json!({}),
        )
        .await;
    assert_eq!(
        (cancel.status, cancel.json()["status"].as_str()),
        (200, Some("failed")),
        "finished stays finished"
    );
    assert_eq!(s.get("/api/v1/jobs/nope").await.status, 404);
    assert_eq!(s.get("/api/v1/jobs/nope/events").await.status, 404);
}

/// A job over its time or memory budget is stopped and fails with the reason
/// (the budgets here are ones any job exceeds at once).
#[tokio::test]
async fn a_job_over_its_budget_fails_with_the_reason() {
    use taskstudio::jobs::JobBudget;
    for (budget, reason) in [
        (
            JobBudget {
                max_seconds: 0.0,
                ..JobBudget::default()
            },
            "time budget of 0 s",
        ),
        (
            JobBudget {
                max_memory_bytes: 1 << 20,
                ..JobBudget::default()
            },
            "past the job budget of 1 MiB",
        ),
    ] {
        let s = TestServer::start_with_budget(taskstudio::ServerConfig::default(), budget).await;
        let pid = s.import_sample().await;
        let job = s
            .post(
                "/api/v1/jobs",
                json!({"kind": "learn-aog", "project_id": pid}),
            )
            .await;
        assert_eq!(job.status, 202, "{}", job.text());
        let done = wait_for(&s, job.json()["id"].as_str().unwrap()).await;
        assert_eq!(done["status"], "failed", "{done}");
        assert!(done["error"].as_str().unwrap().contains(reason), "{done}");
        assert!(done["model_id"].is_null(), "nothing is stored: {done}");
    }
}

/// A queued job says how many run before it, and the count falls as jobs
/// ahead of it leave the queue; a started job has no place.
#[tokio::test]
async fn a_queued_job_knows_its_place_in_the_queue() {
    let s = TestServer::start_without_workers().await;
    let (pid, _) = s.project_with_demonstration().await;
    let mut ids = Vec::new();
    for _ in 0..3 {
        let r = s
            .post(
                "/api/v1/jobs",
                json!({"kind": "learn-aog", "project_id": pid}),
            )
            .await;
        assert_eq!(r.status, 202, "{}", r.text());
        ids.push(r.json()["id"].as_str().unwrap().to_string());
    }
    let place = |j: &Value| j["queue_position"].as_u64();
    let third = s.get(&format!("/api/v1/jobs/{}", ids[2])).await.json();
    assert_eq!(place(&third), Some(2), "{third}");
    let listed = s
        .get(&format!("/api/v1/jobs?project_id={pid}"))
        .await
        .json();
    let places: Vec<Option<u64>> = listed["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(place)
        .collect();
    assert_eq!(
        places,
        [Some(2), Some(1), Some(0)],
        "newest first: {listed}"
    );

    // The first leaves the queue (cancelled), the next starts (claimed).
    let r = s
        .post(&format!("/api/v1/jobs/{}/cancel", ids[0]), json!({}))
        .await;
    assert_eq!(r.status, 200, "{}", r.text());
    assert_eq!(r.json()["queue_position"], Value::Null, "{}", r.text());
    let third = s.get(&format!("/api/v1/jobs/{}", ids[2])).await.json();
    assert_eq!(place(&third), Some(1), "{third}");
    let started = s.state.store.claim_next_job().await.unwrap().unwrap();
    assert_eq!(started.id, ids[1]);
    assert_eq!(started.queue_position, None);
    let third = s.get(&format!("/api/v1/jobs/{}", ids[2])).await.json();
    assert_eq!(place(&third), Some(0), "{third}");
}

/// The queue has a cap: past it `POST /jobs` answers 429 and queues nothing.
#[tokio::test]
async fn a_full_queue_refuses_more_jobs() {
    let s = TestServer::start_without_workers().await;
    let (pid, _) = s.project_with_demonstration().await;
    for _ in 0..taskstudio::jobs::settings::MAX_QUEUED {
        s.state
            .store
            .create_job(taskstudio_storage::NewJob {
                kind: "learn-aog".into(),
                project_id: Some(pid.clone()),
                ..Default::default()
            })
            .await
            .unwrap();
    }
    let r = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "learn-aog", "project_id": pid}),
        )
        .await;
    assert_eq!(r.status, 429, "{}", r.text());
    assert_eq!(
        s.state.store.queued_job_count().await.unwrap(),
        taskstudio::jobs::settings::MAX_QUEUED
    );
}

/// Every job kind's settings are checked at the door: a mistyped value, an
/// unknown setting and a value out of its range each answer 400 with the
/// setting named in the detail, and no job is stored.
#[tokio::test]
async fn every_kind_refuses_bad_settings_at_the_door() {
    let s = TestServer::start_without_workers().await;
    let (pid, did) = s.project_with_demonstration().await;
    // (kind, runs on a project?, a setting, a value out of its range)
    let kinds: [(&str, bool, &str, Value); 10] = [
        ("detect-speech", false, "margin_db", json!(61.0)),
        ("recognise-speech", false, "padding_ms", json!(20_000)),
        ("compute-peaks", false, "", json!(null)),
        ("learn-aog", true, "lambda", json!(7)),
        ("parse", false, "k", json!(51)),
        ("cross-validate", true, "folds", json!(1)),
        (
            "recognise-actions",
            false,
            "min_logprob_per_step",
            json!(1.0),
        ),
        ("estimate-scfg", true, "iterations", json!(201)),
        ("segment-glove", true, "k", json!(13)),
        ("learn-taog", true, "restarts", json!(51)),
    ];
    for (kind, on_project, setting, out_of_range) in kinds {
        let mut bad: Vec<(serde_json::Map<String, Value>, String)> = vec![(
            json!({"no_such_setting": 1}).as_object().unwrap().clone(),
            "config.no_such_setting: unknown field".to_string(),
        )];
        if !setting.is_empty() {
            bad.push((
                json!({ setting: "many" }).as_object().unwrap().clone(),
                format!("config.{setting}: invalid type"),
            ));
            bad.push((
                json!({ setting: out_of_range })
                    .as_object()
                    .unwrap()
                    .clone(),
                format!("config.{setting} must be between"),
            ));
        }
        for (config, says) in bad {
            let mut config = config;
            if matches!(kind, "parse" | "recognise-actions" | "estimate-scfg") {
                // Their one required setting, so the bad one is what is refused.
                config.insert("model_id".into(), json!("some-model"));
            }
            let mut body = json!({"kind": kind, "config": config});
            if on_project {
                body["project_id"] = json!(pid);
            } else {
                body["demonstration_id"] = json!(did);
            }
            let r = s.post("/api/v1/jobs", body).await;
            assert_eq!(r.status, 400, "{kind} {config:?}: {}", r.text());
            let detail = r.json()["detail"].as_str().unwrap().to_string();
            assert!(detail.starts_with(&says), "{kind}: {detail}");
            assert_eq!(r.json()["field"], "config", "{kind}");
        }
    }
    let missing = s
        .post(
            "/api/v1/jobs",
            json!({"kind": "parse", "demonstration_id": did, "config": {}}),
        )
        .await;
    assert_eq!(missing.status, 400);
    assert!(
        missing.json()["detail"]
            .as_str()
            .unwrap()
            .starts_with("config.model_id: missing field"),
        "{}",
        missing.text()
    );
    let listed = s.get("/api/v1/jobs").await.json();
    assert_eq!(listed["items"], json!([]), "no job was stored");
}
