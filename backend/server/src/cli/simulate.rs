//! `taskstudio simulate boxes | glove | cloth`: the simulators' bundles.

use anyhow::Context;
use clap::Subcommand;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub(super) enum SimulateCommand {
    /// The SCFG paper's box-handling study: per clip the seven detector
    /// probabilities per 100 ms step, the object's colour histogram, the
    /// participant's words and the true action and phases; video with --video.
    Boxes {
        /// How many clips (the study has 300: ten participants, ten sets of three actions).
        #[arg(long, default_value_t = 30)]
        clips: usize,
        #[arg(long, default_value_t = 2011)]
        seed: u64,
        /// Draw each clip's scene as a video (needs ffmpeg).
        #[arg(long)]
        video: bool,
        /// The bundle folder to write (must not exist or be empty).
        #[arg(long)]
        out: PathBuf,
    },
    /// The tactile-glove paper's bottle opening: per frame the 16 joints'
    /// IMU angles and 26 force readings, and the true primitive and bottle
    /// as label tiers.
    Glove {
        /// Demonstrations of each of the three bottles.
        #[arg(long, default_value_t = 10)]
        per_bottle: usize,
        #[arg(long, default_value_t = 2018)]
        seed: u64,
        /// The bundle folder to write (must not exist or be empty).
        #[arg(long)]
        out: PathBuf,
    },
    /// T-shirt folding (the AoG paper's domain): states, utterances with
    /// verb frames, alignments and ground-truth labels; video with --video.
    Cloth {
        #[arg(long, default_value_t = 10)]
        demonstrations: usize,
        #[arg(long, default_value_t = 2016)]
        seed: u64,
        /// Render each demonstration's video (needs ffmpeg; slow for many).
        #[arg(long)]
        video: bool,
        /// The bundle folder to write (must not exist or be empty).
        #[arg(long)]
        out: PathBuf,
    },
}

pub(super) async fn run(what: SimulateCommand) -> anyhow::Result<()> {
    match what {
        SimulateCommand::Boxes {
            clips,
            seed,
            video,
            out,
        } => {
            let ffmpeg = ffmpeg_for(video)?;
            let written = out.clone();
            let manifest = tokio::task::spawn_blocking(move || {
                taskstudio_datasets::boxes::write_bundle(&written, clips, seed, ffmpeg.as_deref())
            })
            .await??;
            println!(
                "wrote {} simulated clips of the box study to {}",
                manifest.demonstrations.len(),
                out.display()
            );
            Ok(())
        }
        SimulateCommand::Glove {
            per_bottle,
            seed,
            out,
        } => {
            let config = taskstudio_datasets::glove::GloveConfig {
                demonstrations_per_bottle: per_bottle,
                ..Default::default()
            };
            let written = out.clone();
            let manifest = tokio::task::spawn_blocking(move || {
                let demos = taskstudio_datasets::glove::simulate(&config, seed);
                taskstudio_datasets::glove::write_bundle(&written, &demos)
            })
            .await??;
            println!(
                "wrote {} simulated glove demonstrations to {}",
                manifest.demonstrations.len(),
                out.display()
            );
            Ok(())
        }
        SimulateCommand::Cloth {
            demonstrations,
            seed,
            video,
            out,
        } => {
            let ffmpeg = ffmpeg_for(video)?;
            let written = tokio::task::spawn_blocking(move || {
                taskstudio_datasets::cloth::write_bundle(
                    &out,
                    ffmpeg.as_deref(),
                    demonstrations,
                    seed,
                )
                .map(|m| (m, out))
            })
            .await??;
            println!(
                "wrote {} simulated demonstrations to {}",
                written.0.demonstrations.len(),
                written.1.display()
            );
            Ok(())
        }
    }
}

/// The ffmpeg to render with when `--video` asks for video, else none.
fn ffmpeg_for(video: bool) -> anyhow::Result<Option<PathBuf>> {
    if !video {
        return Ok(None);
    }
    taskstudio_datasets::video::find_ffmpeg()
        .context("--video needs ffmpeg on the PATH")
        .map(Some)
}
