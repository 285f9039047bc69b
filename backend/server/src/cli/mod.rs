//! The command line: `serve`, `import`, `export` (every format of
//! [`crate::io::export`]), `stream import`, `simulate cloth`, `learn aog`, `model export`,
//! `parse pcfg`, `migrate`. Every flag can
//! also come from the environment (`TASKSTUDIO_ADDR`, `TASKSTUDIO_DATA_DIR`,
//! `TASKSTUDIO_DATABASE_URL`, …).

mod bench;
pub mod grammar;
pub mod job;
mod simulate;
mod stream;
mod transcript;
pub mod user;

use crate::app;
use crate::io::{bundle as bundle_io, sample};
use crate::methods::aog::cli as commands;
use crate::state::{AppState, ServerConfig};
use anyhow::Context;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;
use taskstudio_storage::Store;

#[derive(Debug, Parser)]
#[command(name = "taskstudio", version, about = "A teaching studio for robots")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Args)]
pub(super) struct StoreArgs {
    /// Where the database and media live.
    #[arg(
        long,
        env = "TASKSTUDIO_DATA_DIR",
        default_value = "./data",
        global = true
    )]
    data_dir: PathBuf,
    /// A database URL instead of <data-dir>/taskstudio.db (e.g. sqlite:///srv/ts.db).
    #[arg(long, env = "TASKSTUDIO_DATABASE_URL", global = true)]
    database_url: Option<String>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the studio: the API and the web UI.
    Serve {
        /// Address to listen on.
        #[arg(long, env = "TASKSTUDIO_ADDR", default_value = "127.0.0.1:8080")]
        addr: String,
        /// The built web UI.
        #[arg(long, env = "TASKSTUDIO_WEB_DIR", default_value = "web/dist")]
        web_dir: PathBuf,
        /// The Rerun web viewer, served under /rerun/ (`make rerun-viewer` unpacks it).
        #[arg(
            long,
            env = "TASKSTUDIO_RERUN_VIEWER_DIR",
            default_value = "build/rerun-viewer"
        )]
        rerun_viewer_dir: PathBuf,
        /// Largest media upload, in bytes.
        #[arg(long, env = "TASKSTUDIO_MAX_UPLOAD_BYTES", default_value_t = 2 << 30)]
        max_upload_bytes: u64,
        /// Time limit for API requests other than media transfers, in seconds.
        #[arg(long, env = "TASKSTUDIO_REQUEST_TIMEOUT_S", default_value_t = 30)]
        request_timeout_s: u64,
        /// The URL people use to reach the studio when it is not localhost
        /// (e.g. https://studio.lab.example behind a reverse proxy); requests
        /// naming another host are refused.
        #[arg(long, env = "TASKSTUDIO_PUBLIC_URL")]
        public_url: Option<String>,
        /// Do not load the sample project on first start.
        #[arg(long, env = "TASKSTUDIO_NO_SAMPLE")]
        no_sample: bool,
        /// Jobs that run at once.
        #[arg(long, env = "TASKSTUDIO_JOB_WORKERS", default_value_t = 2)]
        job_workers: usize,
        /// A job that runs longer than this, in seconds, is stopped and fails.
        #[arg(long, env = "TASKSTUDIO_JOB_MAX_SECONDS", default_value_t = 3600.0)]
        job_max_seconds: f64,
        /// A job is stopped and fails once the server's resident memory passes
        /// this many MiB while it runs.
        #[arg(long, env = "TASKSTUDIO_JOB_MAX_MEMORY_MIB", default_value_t = 4096)]
        job_max_memory_mib: u64,
        /// A Python with PocketSphinx 5.1.1, for speech recognition jobs
        /// (`make run` creates one; without it recognition jobs fail and say so).
        #[arg(long, env = "TASKSTUDIO_SPEECH_PYTHON")]
        speech_python: Option<PathBuf>,
        #[command(flatten)]
        store: StoreArgs,
    },
    /// Import a bundle or a LeRobot v3.0 dataset (a folder or a .tar), or a
    /// Label Studio JSON export, as a new project.
    Import {
        path: PathBuf,
        /// bundle, lerobot or labelstudio.
        #[arg(long, default_value = "bundle")]
        format: String,
        /// The new project's name (default: the dataset's own).
        #[arg(long)]
        name: Option<String>,
        /// labelstudio: the frame rate of its video frame ranges.
        #[arg(long)]
        fps: Option<f64>,
        #[command(flatten)]
        store: StoreArgs,
    },
    /// Export a project (or one demonstration) in a format: bundle (a
    /// directory, or a .tar if PATH ends so), lerobot (a dataset folder),
    /// csv or jsonl (a folder of tables), eaf, textgrid, vtt, srt or rrd (a
    /// folder with one file per demonstration; with --demonstration, the file).
    Export {
        /// The project to export.
        #[arg(long, required_unless_present = "demonstration")]
        project: Option<String>,
        /// Export just this demonstration: with --project, to a project
        /// format (repeatable); alone, in a per-demonstration format to the file PATH.
        #[arg(long)]
        demonstration: Vec<String>,
        #[arg(long, default_value = "bundle")]
        format: String,
        #[arg(long)]
        out: PathBuf,
        /// vtt/srt: write this label tier instead of the utterances.
        #[arg(long)]
        tier: Option<String>,
        /// lerobot: frames per second (default: the videos', else 30).
        #[arg(long)]
        fps: Option<f64>,
        /// lerobot: the label tier whose labels are the subtasks (default: the aligned utterances).
        #[arg(long)]
        subtask_tier: Option<String>,
        #[command(flatten)]
        store: StoreArgs,
    },
    /// Work with a demonstration's transcripts.
    Transcript {
        #[command(subcommand)]
        what: transcript::TranscriptCommand,
        #[command(flatten)]
        store: StoreArgs,
    },
    /// Work with a demonstration's numeric streams.
    Stream {
        #[command(subcommand)]
        what: stream::StreamCommand,
        #[command(flatten)]
        store: StoreArgs,
    },
    /// Learn a task model.
    Learn {
        #[command(subcommand)]
        what: commands::LearnCommand,
        #[command(flatten)]
        store: StoreArgs,
    },
    /// Work with learned models.
    Model {
        #[command(subcommand)]
        what: commands::ModelCommand,
        #[command(flatten)]
        store: StoreArgs,
    },
    /// Grammars as files: score one on a corpus, check an action grammar.
    Grammar {
        #[command(subcommand)]
        what: crate::cli::grammar::GrammarCommand,
    },
    /// Parse input with a grammar.
    Parse {
        #[command(subcommand)]
        what: commands::ParseCommand,
    },
    /// Queue a job on a running server and follow it with a progress bar.
    Job {
        #[command(subcommand)]
        what: crate::cli::job::JobCommand,
        /// The server's address.
        #[arg(
            long,
            global = true,
            env = "TASKSTUDIO_SERVER",
            default_value = "http://127.0.0.1:8080"
        )]
        server: String,
        /// Who is asking (sent as X-Actor; a studio with accounts ignores it).
        #[arg(long, global = true, env = "TASKSTUDIO_ACTOR", default_value = "cli")]
        actor: String,
        /// An API token (POST /api/v1/auth/tokens), for a studio with accounts.
        #[arg(long, global = true, env = "TASKSTUDIO_TOKEN", hide_env_values = true)]
        token: Option<String>,
    },
    /// Write simulated demonstrations as a bundle (for benchmarks and demos).
    Simulate {
        #[command(subcommand)]
        what: simulate::SimulateCommand,
    },
    /// Run a benchmark and print its tables.
    Bench {
        #[command(subcommand)]
        what: bench::BenchCommand,
    },
    /// Manage the accounts of a data directory.
    User {
        #[command(subcommand)]
        what: crate::cli::user::UserCommand,
        #[command(flatten)]
        store: StoreArgs,
    },
    /// Apply pending database migrations and list them.
    Migrate {
        #[command(flatten)]
        store: StoreArgs,
    },
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    if !matches!(cli.command, Command::Serve { .. }) {
        die_quietly_on_broken_pipe();
    }
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| "info,tower_http=warn,sqlx=warn".into()),
        )
        .with_writer(std::io::stderr)
        .init();
    let runtime = match tokio::runtime::Runtime::new() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: cannot start the runtime: {e}");
            return ExitCode::FAILURE;
        }
    };
    match runtime.block_on(run(cli.command)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// `taskstudio … | head` should stop quietly like any Unix tool. Rust
/// ignores SIGPIPE, so `println!` panics once the reader has gone; the house
/// forbids `unsafe` (no `signal(SIGPIPE, SIG_DFL)`), so a panic hook turns
/// exactly that panic into the exit status a SIGPIPE death would give
/// (128 + 13). Not for `serve`, whose clients may hang up at any time.
fn die_quietly_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or_default();
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info);
    }));
}

/// Without accounts anyone who reaches the port can change everything, so
/// with no users the studio listens only on loopback addresses.
async fn refuse_open_network(addr: &str, has_users: bool) -> anyhow::Result<()> {
    let resolved: Vec<std::net::SocketAddr> = tokio::net::lookup_host(addr)
        .await
        .with_context(|| format!("cannot resolve the address {addr}"))?
        .collect();
    match resolved.iter().find(|a| !a.ip().is_loopback()) {
        Some(open) if !has_users => anyhow::bail!(
            "refusing to listen on {open}: this data directory has no user accounts, so anyone \
             who reaches the studio could change everything. Create the first user with \
             `taskstudio user add NAME --admin --password-stdin` (same --data-dir), or listen \
             on loopback (127.0.0.1) only"
        ),
        _ => Ok(()),
    }
}

pub(super) async fn open(store: &StoreArgs) -> anyhow::Result<Store> {
    Store::open(&store.data_dir, store.database_url.as_deref())
        .await
        .with_context(|| {
            format!(
                "cannot open the data directory {}",
                store.data_dir.display()
            )
        })
}

async fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Serve {
            addr,
            web_dir,
            rerun_viewer_dir,
            max_upload_bytes,
            request_timeout_s,
            public_url,
            no_sample,
            job_workers,
            job_max_seconds,
            job_max_memory_mib,
            speech_python,
            store,
        } => {
            let db = open(&store).await?;
            refuse_open_network(&addr, db.has_users().await?).await?;
            let (scratch, left) = crate::io::housekeeping::prepare_scratch(&store.data_dir)
                .context("preparing the scratch folder")?;
            if left > 0 {
                tracing::info!("removed {left} scratch folder(s) a previous run left");
            }
            crate::io::housekeeping::sweep(&db, &scratch).await?;
            crate::io::housekeeping::spawn(db.clone(), scratch);
            if !no_sample {
                sample::load_if_first_start(&db)
                    .await
                    .context("loading the sample project")?;
            }
            // Media stored by an older version has no probe yet.
            let probing = db.clone();
            tokio::spawn(async move { crate::io::media_probe::probe_unprobed(&probing).await });
            if !web_dir.join("index.html").is_file() {
                tracing::warn!("no UI at {} (build it with `make web`)", web_dir.display());
            }
            let listener = tokio::net::TcpListener::bind(&addr)
                .await
                .with_context(|| format!("cannot listen on {addr}"))?;
            let bound = listener.local_addr()?;
            let config = ServerConfig {
                max_upload_bytes,
                request_timeout: Duration::from_secs(request_timeout_s),
                web_dir: Some(web_dir),
                rerun_viewer_dir: Some(rerun_viewer_dir),
                public_url,
                bound_addr: Some(bound),
                ..ServerConfig::default()
            };
            tracing::info!("taskstudio listening on http://{}", listener.local_addr()?);
            let runner = crate::jobs::RunnerConfig {
                workers: job_workers,
                speech_python,
                budget: crate::jobs::JobBudget {
                    max_seconds: job_max_seconds,
                    max_memory_bytes: job_max_memory_mib << 20,
                },
            };
            let state = AppState::new(db.clone(), config, runner);
            state.jobs.start().await?;
            app::serve(listener, state).await?;
            db.close().await;
            Ok(())
        }
        Command::Import {
            path,
            format,
            name,
            fps,
            store,
        } => {
            let format = bundle_io::ImportFormat::from_name(&format).map_err(anyhow::Error::msg)?;
            let db = open(&store).await?;
            let options = bundle_io::ImportOptions { name, fps };
            let (report, notes) = bundle_io::import_as(&db, format, &path, "cli", &options).await?;
            println!(
                "imported project {} {:?}: {} demonstrations, {} utterances, {} media files",
                report.project.id,
                report.project.name,
                report.demonstrations,
                report.utterances,
                report.media_files
            );
            for note in notes {
                println!("  {note}");
            }
            db.close().await;
            Ok(())
        }
        Command::Transcript { what, store } => transcript::run(what, &store).await,
        Command::Export {
            project,
            demonstration,
            format,
            out,
            tier,
            fps,
            subtask_tier,
            store,
        } => {
            let format =
                crate::io::export::Format::from_name(&format).map_err(anyhow::Error::msg)?;
            let db = open(&store).await?;
            let options = crate::io::export::Options {
                tier,
                fps,
                subtask_tier,
                demonstrations: (!demonstration.is_empty()).then(|| demonstration.clone()),
            };
            let report = match &project {
                Some(project) => {
                    let bar = indicatif::ProgressBar::new(0);
                    let progress = |done: usize, total: usize| {
                        bar.set_length(total as u64);
                        bar.set_position(done as u64);
                    };
                    let report = crate::io::export::export_project(
                        &db, project, format, &options, &out, &progress,
                    )
                    .await;
                    bar.finish_and_clear();
                    report?
                }
                None => {
                    let [one] = demonstration.as_slice() else {
                        anyhow::bail!("without --project, name exactly one --demonstration");
                    };
                    crate::io::export::export_demonstration(&db, one, format, &options, &out)
                        .await?
                }
            };
            println!(
                "exported {} demonstration(s) as {} to {}",
                report.demonstrations,
                format.name(),
                out.display()
            );
            for note in &report.notes {
                println!("  {note}");
            }
            db.close().await;
            Ok(())
        }
        Command::Learn { what, store } => {
            let commands::LearnCommand::Aog(a) = &what;
            let db = match a.project {
                Some(_) => Some(open(&store).await?),
                None => None,
            };
            commands::learn(what, db.as_ref()).await
        }
        Command::Model { what, store } => {
            let commands::ModelCommand::Export { model, .. } = &what;
            let db = match model {
                Some(_) => Some(open(&store).await?),
                None => None,
            };
            commands::export_model(what, db.as_ref()).await
        }
        Command::Parse { what } => commands::parse(what),
        Command::Grammar { what } => crate::cli::grammar::run(what),
        Command::Job {
            what,
            server,
            actor,
            token,
        } => crate::cli::job::run(what, &server, &actor, token.as_deref()).await,
        Command::Stream { what, store } => stream::run(what, &store).await,
        Command::Simulate { what } => simulate::run(what).await,
        Command::Bench { what } => bench::run(what).await,
        Command::User { what, store } => {
            let db = open(&store).await?;
            let done = crate::cli::user::run(&db, what).await;
            db.close().await;
            done
        }
        Command::Migrate { store } => {
            let db = open(&store).await?;
            let applied = db.applied_migrations().await?;
            for (version, description) in Store::known_migrations() {
                let state = if applied.contains(&version) {
                    "applied"
                } else {
                    "pending"
                };
                println!("{version} {description}: {state}");
            }
            db.close().await;
            Ok(())
        }
    }
}
