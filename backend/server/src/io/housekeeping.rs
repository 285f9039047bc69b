//! What a running server clears up after itself and after crashes: unfinished
//! uploads and unreferenced blobs (swept at start and then every
//! [`SWEEP_EVERY`]), and the scratch folder under the data directory where
//! uploads are unpacked and converted (emptied at start, its entries older
//! than [`SCRATCH_MAX_AGE`] removed on each sweep). Scratch lives in the data
//! directory, not the system's temporary folder, so a crash mid-import leaves
//! nothing behind once the server is back.

use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};
use taskstudio_storage::Store;

/// How often a running server sweeps.
pub const SWEEP_EVERY: Duration = Duration::from_secs(15 * 60);
/// A blob no row refers to is removed once it is this old (a younger one
/// may belong to a transaction that has not committed yet).
pub const ORPHAN_AGE: Duration = Duration::from_secs(3600);
/// Scratch entries older than this belong to no import still running.
pub const SCRATCH_MAX_AGE: Duration = Duration::from_secs(6 * 3600);

/// `<data_dir>/scratch`, emptied of what a previous run left; every
/// temporary folder the server makes is created there from now on.
pub fn prepare_scratch(data_dir: &Path) -> std::io::Result<(PathBuf, usize)> {
    let scratch = data_dir.join("scratch");
    std::fs::create_dir_all(&scratch)?;
    let removed = remove_older_than(&scratch, Duration::ZERO)?;
    if tempfile::env::override_temp_dir(&scratch).is_err() {
        tracing::warn!("temporary folders were already placed elsewhere");
    }
    Ok((scratch, removed))
}

/// Removes the entries of `dir` last modified at least `age` ago; how many.
pub fn remove_older_than(dir: &Path, age: Duration) -> std::io::Result<usize> {
    let now = SystemTime::now();
    let mut removed = 0;
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let modified = entry.metadata()?.modified().unwrap_or(now);
        if now.duration_since(modified).unwrap_or_default() < age {
            continue;
        }
        let path = entry.path();
        let gone = match entry.file_type()?.is_dir() {
            true => std::fs::remove_dir_all(&path),
            false => std::fs::remove_file(&path),
        };
        match gone {
            Ok(()) => removed += 1,
            Err(e) => tracing::warn!("cannot remove {}: {e}", path.display()),
        }
    }
    Ok(removed)
}

/// One sweep of the blob store and the scratch folder.
pub async fn sweep(store: &Store, scratch: &Path) -> anyhow::Result<()> {
    let referenced = store.referenced_blobs().await?;
    let (blobs, scratch) = (store.blobs().clone(), scratch.to_path_buf());
    let (swept, old) = tokio::task::spawn_blocking(move || {
        let swept = blobs.sweep(&referenced, ORPHAN_AGE)?;
        let old = remove_older_than(&scratch, SCRATCH_MAX_AGE)?;
        anyhow::Ok((swept, old))
    })
    .await??;
    if swept.partial_files + swept.orphan_blobs + old > 0 {
        tracing::info!(
            "removed {} unfinished upload(s), {} unreferenced blob(s) and {old} stale scratch folder(s)",
            swept.partial_files,
            swept.orphan_blobs
        );
    }
    Ok(())
}

/// Sweeps every [`SWEEP_EVERY`] for as long as the server runs.
pub fn spawn(store: Store, scratch: PathBuf) {
    tokio::spawn(async move {
        let mut every = tokio::time::interval(SWEEP_EVERY);
        every.tick().await; // the first tick is now; start-up swept already
        loop {
            every.tick().await;
            if let Err(e) = sweep(&store, &scratch).await {
                tracing::warn!("sweeping failed: {e:#}");
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn old_scratch_goes_and_new_scratch_stays() {
        let dir = tempfile::tempdir().unwrap();
        let old = dir.path().join("old-import");
        std::fs::create_dir(&old).unwrap();
        std::fs::write(old.join("upload.tar"), b"x").unwrap();
        let stamp = SystemTime::now() - Duration::from_secs(7 * 3600);
        std::fs::File::open(&old)
            .unwrap()
            .set_modified(stamp)
            .unwrap();
        std::fs::write(dir.path().join("new.part"), b"x").unwrap();
        assert_eq!(remove_older_than(dir.path(), SCRATCH_MAX_AGE).unwrap(), 1);
        assert!(!old.exists());
        assert!(dir.path().join("new.part").exists());
        assert_eq!(remove_older_than(dir.path(), Duration::ZERO).unwrap(), 1);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
