//! `taskstudio job …`: queue a job on a running server and follow it with a
//! progress bar (or follow one already queued), through the same HTTP API
//! the web UI uses; exits non-zero when the job fails or is cancelled.

use anyhow::{Context, bail};
use clap::Subcommand;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{Value, json};
use std::time::Duration;

#[derive(Debug, Subcommand)]
pub enum JobCommand {
    /// Queue a job and follow it to its end.
    Run {
        /// learn-aog, parse, cross-validate, detect-speech, recognise-speech, compute-peaks.
        kind: String,
        #[arg(long)]
        project: Option<String>,
        #[arg(long)]
        demonstration: Option<String>,
        /// The job's config as JSON, e.g. '{"lambda": 0.5}'.
        #[arg(long, default_value = "{}")]
        config: String,
    },
    /// Follow a job to its end.
    Watch { id: String },
    /// Cancel a job.
    Cancel { id: String },
}

/// Runs a job command against the server at `server` (e.g. `http://127.0.0.1:8080`).
pub async fn run(
    what: JobCommand,
    server: &str,
    actor: &str,
    token: Option<&str>,
) -> anyhow::Result<()> {
    let mut headers = reqwest::header::HeaderMap::new();
    if let Some(t) = token {
        let value = format!("Bearer {t}")
            .parse()
            .context("the token is not a valid header value")?;
        headers.insert(reqwest::header::AUTHORIZATION, value);
    }
    let client = reqwest::Client::builder()
        .default_headers(headers)
        .build()
        .context("cannot make an HTTP client")?;
    let base = server.trim_end_matches('/');
    let id = match what {
        JobCommand::Run {
            kind,
            project,
            demonstration,
            config,
        } => {
            let config: Value =
                serde_json::from_str(&config).context("--config is not valid JSON")?;
            let body = json!({"kind": kind, "project_id": project, "demonstration_id": demonstration, "config": config});
            let r = client
                .post(format!("{base}/api/v1/jobs"))
                .header("X-Actor", actor)
                .json(&body)
                .send()
                .await
                .with_context(|| {
                    format!("cannot reach the server at {base} (is `taskstudio serve` running?)")
                })?;
            let job = answer(r).await?;
            job["id"]
                .as_str()
                .context("the server's job has no id")?
                .to_string()
        }
        JobCommand::Watch { id } => id,
        JobCommand::Cancel { id } => {
            let r = client
                .post(format!("{base}/api/v1/jobs/{id}/cancel"))
                .header("X-Actor", actor)
                .send()
                .await?;
            let job = answer(r).await?;
            println!("job {id}: {}", job["status"].as_str().unwrap_or("?"));
            return Ok(());
        }
    };
    follow(&client, base, &id).await
}

async fn answer(r: reqwest::Response) -> anyhow::Result<Value> {
    let status = r.status();
    let body: Value = r.json().await.unwrap_or(Value::Null);
    if !status.is_success() {
        bail!(
            "the server said {status}: {}",
            body["detail"].as_str().unwrap_or("(no detail)")
        );
    }
    Ok(body)
}

/// Polls the job until it ends, drawing its progress.
async fn follow(client: &reqwest::Client, base: &str, id: &str) -> anyhow::Result<()> {
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{spinner} {prefix} [{bar:30}] {percent:>3}% {msg}")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.enable_steady_tick(Duration::from_millis(120));
    loop {
        let job = answer(
            client
                .get(format!("{base}/api/v1/jobs/{id}"))
                .send()
                .await?,
        )
        .await?;
        let status = job["status"].as_str().unwrap_or("?").to_string();
        bar.set_prefix(format!(
            "{} {}",
            job["kind"].as_str().unwrap_or("job"),
            status
        ));
        bar.set_position((job["progress"].as_f64().unwrap_or(0.0) * 1000.0) as u64);
        bar.set_message(job["message"].as_str().unwrap_or("").to_string());
        match status.as_str() {
            "queued" | "running" => tokio::time::sleep(Duration::from_millis(200)).await,
            "succeeded" => {
                bar.finish();
                println!(
                    "job {id} succeeded: {}",
                    job["message"].as_str().unwrap_or("")
                );
                if let Some(m) = job["model_id"].as_str() {
                    println!("model {m}");
                }
                println!("{}", serde_json::to_string_pretty(&job["result"])?);
                return Ok(());
            }
            other => {
                bar.abandon();
                bail!(
                    "job {id} {other}: {}",
                    job["error"]
                        .as_str()
                        .unwrap_or_else(|| job["message"].as_str().unwrap_or(""))
                );
            }
        }
    }
}
