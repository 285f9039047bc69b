//! `taskstudio stream import`: a CSV or JSON stream into a demonstration.

use super::{StoreArgs, open};
use anyhow::Context;
use clap::Subcommand;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub(super) enum StreamCommand {
    /// Import a stream from CSV (`t_ms,<dimension names…>`) or JSON (by the
    /// file's extension), replacing a stream of that name.
    Import {
        #[arg(long)]
        demonstration: String,
        /// The stream's name (default: the file name without its extension).
        #[arg(long)]
        name: Option<String>,
        /// What it holds (`states`, `joints`, `glove_force`, …; default: the name).
        #[arg(long)]
        kind: Option<String>,
        file: PathBuf,
    },
}

pub(super) async fn run(what: StreamCommand, store: &StoreArgs) -> anyhow::Result<()> {
    match what {
        StreamCommand::Import {
            demonstration,
            name,
            kind,
            file,
        } => {
            let bytes =
                std::fs::read(&file).with_context(|| format!("cannot read {}", file.display()))?;
            let json = file
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json"));
            let parsed = match json {
                true => taskstudio_datasets::streams::parse_json(&bytes),
                false => taskstudio_datasets::streams::parse_csv(&bytes),
            }
            .map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
            let name = name
                .or_else(|| file.file_stem().map(|s| s.to_string_lossy().into_owned()))
                .context("name the stream with --name")?;
            let kind = kind.or(parsed.kind).unwrap_or_else(|| name.clone());
            let db = open(store).await?;
            let mut tx = db.write("cli").await?;
            let summary = tx
                .put_stream(
                    &demonstration,
                    &name,
                    &kind,
                    parsed.schema,
                    &parsed.samples,
                    None,
                )
                .await?;
            tx.commit().await?;
            db.close().await;
            println!(
                "imported stream {:?} ({}): {} samples × {}",
                summary.name, summary.kind, summary.n_samples, summary.dim
            );
            Ok(())
        }
    }
}
