//! `taskstudio transcript import`: a transcript file into a demonstration.

use super::{StoreArgs, open};
use clap::Subcommand;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub(super) enum TranscriptCommand {
    /// Import a WebVTT, SRT, ELAN (.eaf) or Praat TextGrid file into a
    /// demonstration as utterances and label tiers (all or nothing).
    Import {
        #[arg(long)]
        demonstration: String,
        file: PathBuf,
        /// auto (from the content, then the extension), vtt, srt, eaf or textgrid.
        #[arg(long, default_value = "auto")]
        format: String,
        /// The tier to take as utterances.
        #[arg(long)]
        tier: Option<String>,
    },
}

pub(super) async fn run(what: TranscriptCommand, store: &StoreArgs) -> anyhow::Result<()> {
    match what {
        TranscriptCommand::Import {
            demonstration,
            file,
            format,
            tier,
        } => {
            let bytes = std::fs::read(&file)
                .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", file.display()))?;
            let options = crate::io::transcript_import::ImportOptions {
                format: taskstudio_datasets::transcripts::Format::from_name(&format)
                    .map_err(anyhow::Error::msg)?,
                file_name: file.file_name().map(|n| n.to_string_lossy().into_owned()),
                utterance_tier: tier,
            };
            let db = open(store).await?;
            let result =
                crate::io::transcript_import::import(&db, "cli", &demonstration, &bytes, &options)
                    .await;
            db.close().await;
            let r = result.map_err(|e| anyhow::anyhow!("{}: {}", file.display(), e.message()))?;
            println!(
                "imported {} ({}): {} utterances ({} with verb frames), {} labels; tiers {:?}",
                file.display(),
                r.format,
                r.utterances,
                r.frames,
                r.labels,
                r.tiers
            );
            Ok(())
        }
    }
}
