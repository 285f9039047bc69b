//! `taskstudio import`: a bundle, LeRobot dataset or Label Studio export as a new project.

use super::*;

#[derive(Debug, Args)]
pub(super) struct ImportArgs {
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
}

pub(super) async fn run(args: ImportArgs) -> anyhow::Result<()> {
    let ImportArgs {
        path,
        format,
        name,
        fps,
        store,
    } = args;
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
