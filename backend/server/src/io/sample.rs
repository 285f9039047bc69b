//! Loading the sample projects on first start (T-shirt folding, the
//! box-handling study with its action grammar, and tactile-glove bottle
//! opening), so a new user sees real
//! demonstrations at once. "First start" means an empty history: once anything
//! has been recorded, deleting the sample does not bring it back.

use crate::io::bundle as bundle_io;
use std::path::{Path, PathBuf};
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
    let report = write_and_import(store, root, move |dir| {
        taskstudio_datasets::sample::write_bundle(dir, ffmpeg.as_deref())
    })
    .await?;
    tracing::info!(
        "loaded the sample project {:?} ({} demonstrations)",
        report.project.name,
        report.demonstrations
    );
    load_boxes(store, dir.path()).await?;
    load_glove(store, dir.path()).await?;
    Ok(Some(report.project.id))
}

/// Writes a sample's bundle into `root` on a blocking thread (simulating
/// and rendering take seconds), then imports it as the actor `sample`.
async fn write_and_import<M: Send + 'static>(
    store: &Store,
    root: PathBuf,
    write: impl FnOnce(&Path) -> std::io::Result<M> + Send + 'static,
) -> anyhow::Result<bundle_io::ImportReport> {
    let written = root.clone();
    tokio::task::spawn_blocking(move || write(&written)).await??;
    Ok(bundle_io::import(store, &root, "sample").await?)
}

/// The box-handling sample: the first participant's clips of the simulated
/// study (detectors, the object's colour, the true action and phases), and
/// the study's three action grammars as the project's first grammar.
async fn load_boxes(store: &Store, scratch: &Path) -> anyhow::Result<String> {
    let ffmpeg = taskstudio_datasets::video::find_ffmpeg();
    let report = write_and_import(store, scratch.join("boxes"), move |dir| {
        taskstudio_datasets::boxes::write_bundle(dir, BOX_CLIPS, BOX_SEED, ffmpeg.as_deref())
    })
    .await?;
    crate::methods::scfg::studio::save_grammar(
        store,
        "sample",
        &report.project.id,
        taskstudio_datasets::boxes::GRAMMAR,
        false,
        None,
    )
    .await
    .map_err(|e| anyhow::anyhow!(e.message()))?;
    tracing::info!(
        "loaded the sample project {:?} ({} demonstrations and its action grammar)",
        report.project.name,
        report.demonstrations
    );
    Ok(report.project.id)
}

/// How many clips of the box study the sample has (participant 1's ten sets).
pub const BOX_CLIPS: usize = 30;
/// The box study's seed for the sample.
pub const BOX_SEED: u64 = 2011;

/// The glove sample: three simulated demonstrations of each bottle.
async fn load_glove(store: &Store, scratch: &Path) -> anyhow::Result<String> {
    let report = write_and_import(store, scratch.join("glove"), |dir| {
        let config = taskstudio_datasets::glove::GloveConfig {
            demonstrations_per_bottle: GLOVE_PER_BOTTLE,
            ..Default::default()
        };
        let demos = taskstudio_datasets::glove::simulate(&config, GLOVE_SEED);
        taskstudio_datasets::glove::write_bundle(dir, &demos)
    })
    .await?;
    tracing::info!(
        "loaded the sample project {:?} ({} demonstrations)",
        report.project.name,
        report.demonstrations
    );
    Ok(report.project.id)
}

/// Glove demonstrations per bottle in the sample.
pub const GLOVE_PER_BOTTLE: usize = 3;
/// The glove simulator's seed for the sample (the bench's).
pub const GLOVE_SEED: u64 = 2018;
