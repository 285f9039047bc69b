//! Loading the sample project on first start, so a new user sees a real
//! demonstration at once. "First start" means an empty history: once anything
//! has been recorded, deleting the sample does not bring it back.

use crate::bundle_io;
use taskstudio_storage::Store;

/// Loads the sample project if the database has never held anything.
/// Returns the project's id when it did.
pub async fn load_if_first_start(store: &Store) -> anyhow::Result<Option<String>> {
    if store.event_count().await? > 0 {
        return Ok(None);
    }
    let dir = tempfile::tempdir()?;
    let root = dir.path().join("sample");
    let ffmpeg = taskstudio_datasets::video::find_ffmpeg();
    if ffmpeg.is_none() {
        tracing::warn!(
            "ffmpeg not found: the sample demonstrations will have no video (make run installs it)"
        );
    }
    let written = root.clone();
    tokio::task::spawn_blocking(move || {
        taskstudio_datasets::sample::write_bundle(&written, ffmpeg.as_deref())
    })
    .await??;
    let report = bundle_io::import(store, &root, "sample").await?;
    tracing::info!(
        "loaded the sample project {:?} ({} demonstrations)",
        report.project.name,
        report.demonstrations
    );
    Ok(Some(report.project.id))
}
