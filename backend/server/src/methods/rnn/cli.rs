//! `taskstudio rnn …`: the flag and bell tasks' situations counted by the
//! paper's types, a model file's open-loop outputs for given inputs, and a
//! stored `rnn` model written out as a model file.

use super::studio::{RNN_KIND, RnnBody};
use anyhow::Context;
use clap::{Subcommand, ValueEnum};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::PathBuf;
use taskstudio_datasets::logic_words::{self, bell, flag};
use taskstudio_learn::rnn::{Lstm, ModelFile};

/// The task, as the command line names it (`logic_words::Task`'s keys).
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Task {
    Flag,
    Bell,
}

impl From<Task> for logic_words::Task {
    fn from(t: Task) -> Self {
        match t {
            Task::Flag => logic_words::Task::Flag,
            Task::Bell => logic_words::Task::Bell,
        }
    }
}

#[derive(Debug, Subcommand)]
pub enum RnnCommand {
    /// Count every situation of a task by the paper's types (flag: one, and,
    /// or_unique, or_ambiguous; bell: one, and, or, not).
    Situations {
        #[arg(long, value_enum)]
        task: Task,
        /// Print `{"task", "total", "by_type"}` instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// A model file's open-loop outputs for inputs given one time step per
    /// CSV row (input_size numbers, no header), from the zero state.
    Forward {
        #[arg(long)]
        model: PathBuf,
        #[arg(long)]
        input: PathBuf,
        /// Print `{"outputs": [[…], …]}` instead of CSV rows.
        #[arg(long)]
        json: bool,
    },
    /// Write a stored `rnn` model (a train-rnn job's) as a model file, the
    /// format `rnn forward --model` reads.
    Export {
        /// The model's id.
        #[arg(long)]
        model: String,
        /// Where to write it (default: standard output).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        store: crate::cli::StoreArgs,
    },
}

pub async fn run(what: RnnCommand) -> anyhow::Result<()> {
    match what {
        RnnCommand::Situations { task, json } => {
            let name = logic_words::Task::from(task).key();
            let by_type: BTreeMap<&str, usize> = match task {
                Task::Flag => flag::count_by_type(&flag::situations()),
                Task::Bell => bell::count_by_type(&bell::situations()),
            };
            let total: usize = by_type.values().sum();
            if json {
                println!(
                    "{}",
                    json!({"task": name, "total": total, "by_type": by_type})
                );
            } else {
                println!("{name} task: {total} situations");
                for (kind, n) in &by_type {
                    println!("  {kind:<13} {n:>4}");
                }
            }
            Ok(())
        }
        RnnCommand::Forward { model, input, json } => {
            let text = std::fs::read_to_string(&model)
                .with_context(|| format!("cannot read {}", model.display()))?;
            let file: ModelFile = serde_json::from_str(&text)
                .with_context(|| format!("{} is not a model file", model.display()))?;
            let lstm =
                Lstm::try_from(&file).map_err(|e| anyhow::anyhow!("{}: {e}", model.display()))?;
            let rows = crate::cli::numbers::read_rows(&input, Some(lstm.input_size))?;
            // The model computes in f32: a value beyond its range is refused like a non-number.
            let rows = crate::cli::numbers::as_f32(&input, rows)?;
            let xs: Vec<f32> = rows.concat();
            let y = lstm.forward(&xs, rows.len(), 1).y;
            let outputs: Vec<&[f32]> = y.chunks(lstm.output_size).collect();
            if json {
                println!("{}", json!({"outputs": outputs}));
            } else {
                for row in outputs {
                    let cells: Vec<String> = row.iter().map(f32::to_string).collect();
                    println!("{}", cells.join(","));
                }
            }
            Ok(())
        }
        RnnCommand::Export { model, out, store } => {
            let db = crate::cli::open(&store).await?;
            let stored = db.model(&model).await?;
            anyhow::ensure!(
                stored.summary.kind == RNN_KIND,
                "model {model} is a {} model, not an {RNN_KIND} one",
                stored.summary.kind
            );
            let (body, _) =
                RnnBody::of(&stored).map_err(|e| anyhow::anyhow!(e.message().to_string()))?;
            let text = serde_json::to_string_pretty(&body.model)? + "\n";
            match out {
                Some(path) => std::fs::write(&path, text)
                    .with_context(|| format!("cannot write {}", path.display()))?,
                None => print!("{text}"),
            }
            db.close().await;
            Ok(())
        }
    }
}
