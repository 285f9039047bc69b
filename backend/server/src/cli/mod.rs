//! The command line: `serve`, `import`, `export` (every format of
//! [`crate::io::export`]), `stream import`, `simulate cloth`, `learn aog`, `model export`,
//! `parse pcfg`, `migrate`. Every flag can
//! also come from the environment (`TASKSTUDIO_ADDR`, `TASKSTUDIO_DATA_DIR`,
//! `TASKSTUDIO_DATABASE_URL`, …).

mod bench;
mod bench_speech;
mod export;
pub mod grammar;
mod import;
pub mod job;
pub(crate) mod numbers;
mod serve;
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
pub struct StoreArgs {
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
    Serve(serve::ServeArgs),
    /// Import a bundle or a LeRobot v3.0 dataset (a folder or a .tar), or a
    /// Label Studio JSON export, as a new project.
    Import(import::ImportArgs),
    /// Export a project (or one demonstration) in a format: bundle (a
    /// directory, or a .tar if PATH ends so), lerobot (a dataset folder),
    /// csv or jsonl (a folder of tables), eaf, textgrid, vtt, srt or rrd (a
    /// folder with one file per demonstration; with --demonstration, the file).
    Export(export::ExportArgs),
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
    /// The logic-words tasks and LSTM models: count situations, run a model file, export a stored model.
    Rnn {
        #[command(subcommand)]
        what: crate::methods::rnn::cli::RnnCommand,
    },
    /// Cluster points in a CSV file (the learned-symbols method's DBSCAN).
    Cluster {
        #[command(subcommand)]
        what: crate::methods::symbols::cli::ClusterCommand,
    },
    /// Classify points in a CSV file (the learned-symbols method's one-class SVM).
    Classify {
        #[command(subcommand)]
        what: crate::methods::symbols::cli::ClassifyCommand,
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
    if !matches!(cli.command, Command::Serve(_)) {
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

pub(crate) async fn open(store: &StoreArgs) -> anyhow::Result<Store> {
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
        Command::Serve(args) => serve::run(args).await,
        Command::Import(args) => import::run(args).await,
        Command::Transcript { what, store } => transcript::run(what, &store).await,
        Command::Export(args) => export::run(args).await,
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
        Command::Rnn { what } => crate::methods::rnn::cli::run(what).await,
        Command::Cluster { what } => crate::methods::symbols::cli::cluster(what),
        Command::Classify { what } => crate::methods::symbols::cli::classify(what),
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
