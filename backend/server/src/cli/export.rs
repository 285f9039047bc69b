//! `taskstudio export`: a project or a demonstration in one of the export formats.

use super::*;

#[derive(Debug, Args)]
pub(super) struct ExportArgs {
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
}

pub(super) async fn run(args: ExportArgs) -> anyhow::Result<()> {
    let ExportArgs {
        project,
        demonstration,
        format,
        out,
        tier,
        fps,
        subtask_tier,
        store,
    } = args;
    let format = crate::io::export::Format::from_name(&format).map_err(anyhow::Error::msg)?;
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
            let report =
                crate::io::export::export_project(&db, project, format, &options, &out, &progress)
                    .await;
            bar.finish_and_clear();
            report?
        }
        None => {
            let [one] = demonstration.as_slice() else {
                anyhow::bail!("without --project, name exactly one --demonstration");
            };
            crate::io::export::export_demonstration(&db, one, format, &options, &out).await?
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
