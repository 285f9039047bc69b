//! `make bench`: the foundation's load figures, printed as a table.
//!
//! Starts the release `taskstudio` binary on a free loopback port over a
//! temporary data directory, seeds 10,000 demonstrations, then drives it with
//! 50 concurrent clients: listing a page of 50 demonstrations, and saving an
//! utterance edit (PATCH with If-Match). Reports the server's own time (its
//! `Server-Timing` header) and the client's round trip, p50 and p99. Finally
//! streams a 1 GiB upload and reports throughput and the server's peak RSS.
//! A benchmark, not a test: it asserts nothing and prints what it measured.

use futures_util::StreamExt;
use serde_json::json;
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_taskstudio");
const CLIENTS: usize = 50;
const DEMONSTRATIONS: usize = 10_000;
const REQUESTS_PER_CLIENT: usize = 100;
const UPLOAD_BYTES: u64 = 1 << 30;

struct Sample {
    server_ms: f64,
    client_ms: f64,
}

fn server_ms(r: &reqwest::Response) -> f64 {
    r.headers()
        .get("server-timing")
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.split("dur=").nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn row(name: &str, samples: &[Sample], wall: Duration) {
    let mut server: Vec<f64> = samples.iter().map(|s| s.server_ms).collect();
    let mut client: Vec<f64> = samples.iter().map(|s| s.client_ms).collect();
    server.sort_by(f64::total_cmp);
    client.sort_by(f64::total_cmp);
    println!(
        "| {name} | {} | {:.0} | {:.2} | {:.2} | {:.2} | {:.2} |",
        samples.len(),
        samples.len() as f64 / wall.as_secs_f64(),
        percentile(&server, 0.5),
        percentile(&server, 0.99),
        percentile(&client, 0.5),
        percentile(&client, 0.99)
    );
}

fn rss_kib(pid: u32, field: &str) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(field))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse().ok())
        })
        .unwrap_or(0)
}

#[tokio::main]
async fn main() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let mut child = Command::new(BIN)
        .args([
            "serve",
            "--no-sample",
            "--addr",
            &format!("127.0.0.1:{port}"),
            "--data-dir",
        ])
        .arg(dir.path())
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .spawn()
        .expect("the taskstudio binary");
    let pid = child.id();
    let base = format!("http://127.0.0.1:{port}");
    let http = reqwest::Client::builder()
        .pool_max_idle_per_host(CLIENTS)
        .build()
        .unwrap();
    let started = Instant::now();
    while http.get(format!("{base}/healthz")).send().await.is_err() {
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "the server did not start"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }

    let project: serde_json::Value = http
        .post(format!("{base}/api/v1/projects"))
        .json(&json!({"name": "bench"}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let pid_s = project["id"].as_str().unwrap().to_string();
    let seed_start = Instant::now();
    let demos: Vec<String> = futures_util::stream::iter(0..DEMONSTRATIONS)
        .map(|i| {
            let (http, base, pid_s) = (http.clone(), base.clone(), pid_s.clone());
            async move {
                let d: serde_json::Value = http
                    .post(format!("{base}/api/v1/projects/{pid_s}/demonstrations"))
                    .json(&json!({"name": format!("demonstration {i}"), "teacher": format!("teacher {}", i % 6)}))
                    .send()
                    .await
                    .unwrap()
                    .json()
                    .await
                    .unwrap();
                d["id"].as_str().unwrap().to_string()
            }
        })
        .buffer_unordered(CLIENTS)
        .collect()
        .await;
    let seed_time = seed_start.elapsed();

    // Cursors for pages spread through the list, so clients read all of it.
    let mut cursors: Vec<Option<String>> = vec![None];
    let mut cursor: Option<String> = None;
    loop {
        let url = match &cursor {
            Some(c) => format!("{base}/api/v1/projects/{pid_s}/demonstrations?limit=50&cursor={c}"),
            None => format!("{base}/api/v1/projects/{pid_s}/demonstrations?limit=50"),
        };
        let page: serde_json::Value = http.get(url).send().await.unwrap().json().await.unwrap();
        match page["next_cursor"].as_str() {
            Some(c) => {
                cursor = Some(c.to_string());
                cursors.push(cursor.clone());
            }
            None => break,
        }
    }
    let cursors = Arc::new(cursors);

    let list_start = Instant::now();
    let list: Vec<Sample> = futures_util::stream::iter(0..CLIENTS * REQUESTS_PER_CLIENT)
        .map(|i| {
            let (http, base, pid_s, cursors) =
                (http.clone(), base.clone(), pid_s.clone(), cursors.clone());
            async move {
                let url = match &cursors[i % cursors.len()] {
                    Some(c) => {
                        format!("{base}/api/v1/projects/{pid_s}/demonstrations?limit=50&cursor={c}")
                    }
                    None => format!("{base}/api/v1/projects/{pid_s}/demonstrations?limit=50"),
                };
                let t = Instant::now();
                let r = http.get(url).send().await.unwrap();
                let server_ms = server_ms(&r);
                assert!(!r.bytes().await.unwrap().is_empty());
                Sample {
                    server_ms,
                    client_ms: t.elapsed().as_secs_f64() * 1000.0,
                }
            }
        })
        .buffer_unordered(CLIENTS)
        .collect()
        .await;
    let list_time = list_start.elapsed();

    // Each client edits its own utterance, carrying the ETag forward.
    let edit_start = Instant::now();
    let clients: Vec<_> = (0..CLIENTS)
        .map(|c| {
            let (http, base, demo) = (http.clone(), base.clone(), demos[c].clone());
            tokio::spawn(async move {
                let r = http
                    .post(format!("{base}/api/v1/demonstrations/{demo}/utterances"))
                    .json(&json!({"start_ms": 0, "end_ms": 1000, "text": "fold the sleeve"}))
                    .send()
                    .await
                    .unwrap();
                let mut etag = r.headers()["etag"].to_str().unwrap().to_string();
                let id = r.json::<serde_json::Value>().await.unwrap()["id"]
                    .as_str()
                    .unwrap()
                    .to_string();
                let mut samples = Vec::new();
                for i in 0..REQUESTS_PER_CLIENT {
                    let t = Instant::now();
                    let r = http
                        .patch(format!("{base}/api/v1/utterances/{id}"))
                        .header("if-match", &etag)
                        .json(&json!({"text": format!("fold the sleeve, take {i}")}))
                        .send()
                        .await
                        .unwrap();
                    assert_eq!(r.status(), 200);
                    samples.push(Sample {
                        server_ms: server_ms(&r),
                        client_ms: t.elapsed().as_secs_f64() * 1000.0,
                    });
                    etag = r.headers()["etag"].to_str().unwrap().to_string();
                    let _ = r.bytes().await;
                }
                samples
            })
        })
        .collect();
    let mut edits = Vec::new();
    for c in clients {
        edits.extend(c.await.unwrap());
    }
    let edit_time = edit_start.elapsed();

    // A 1 GiB upload from a generated stream, sampling the server's RSS meanwhile.
    let rss_before = rss_kib(pid, "VmRSS:");
    let sampling = Arc::new(std::sync::atomic::AtomicBool::new(true));
    let sampler = {
        let sampling = sampling.clone();
        tokio::spawn(async move {
            let mut peak = 0;
            while sampling.load(std::sync::atomic::Ordering::Relaxed) {
                peak = peak.max(rss_kib(pid, "VmRSS:"));
                tokio::time::sleep(Duration::from_millis(20)).await;
            }
            peak
        })
    };
    let chunk = bytes::Bytes::from(
        (0..1u32 << 20)
            .map(|i| (i.wrapping_mul(2654435761) >> 24) as u8)
            .collect::<Vec<u8>>(),
    );
    let body = futures_util::stream::iter(
        (0..UPLOAD_BYTES >> 20).map(move |_| Ok::<_, std::io::Error>(chunk.clone())),
    );
    let upload_start = Instant::now();
    let r = http
        .put(format!(
            "{base}/api/v1/demonstrations/{}/media/video",
            demos[0]
        ))
        .header("content-type", "video/mp4")
        .header("content-length", UPLOAD_BYTES.to_string())
        .body(reqwest::Body::wrap_stream(body))
        .send()
        .await
        .unwrap();
    let upload_status = r.status();
    let _ = r.bytes().await;
    let upload_time = upload_start.elapsed();
    sampling.store(false, std::sync::atomic::Ordering::Relaxed);
    let peak_during = sampler.await.unwrap();
    let hwm = rss_kib(pid, "VmHWM:");

    println!(
        "\n## taskstudio API under load ({CLIENTS} concurrent clients on loopback, release build)\n"
    );
    println!(
        "Seeded {DEMONSTRATIONS} demonstrations in {:.1} s ({:.0}/s).\n",
        seed_time.as_secs_f64(),
        DEMONSTRATIONS as f64 / seed_time.as_secs_f64()
    );
    println!(
        "| operation | requests | req/s | server p50 ms | server p99 ms | client p50 ms | client p99 ms |"
    );
    println!("|---|---|---|---|---|---|---|");
    row("list 50 of 10,000 demonstrations", &list, list_time);
    row(
        "save an utterance edit (PATCH + If-Match)",
        &edits,
        edit_time,
    );
    println!(
        "\n| upload | bytes | status | seconds | MiB/s | server RSS before | peak RSS during | VmHWM |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    println!(
        "| PUT media/video, streamed | {UPLOAD_BYTES} | {} | {:.2} | {:.0} | {:.1} MiB | {:.1} MiB | {:.1} MiB |",
        upload_status.as_u16(),
        upload_time.as_secs_f64(),
        (UPLOAD_BYTES >> 20) as f64 / upload_time.as_secs_f64(),
        rss_before as f64 / 1024.0,
        peak_during as f64 / 1024.0,
        hwm as f64 / 1024.0
    );
    println!(
        "\n(\"server\" is the server's own Server-Timing; \"client\" includes loopback and client queueing.)"
    );
    let _ = Command::new("kill").arg(pid.to_string()).status();
    let _ = child.wait();
}
