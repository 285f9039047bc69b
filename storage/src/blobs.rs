//! The content-addressed blob store: media files stored once by SHA-256 under
//! `<data-dir>/blobs/<first two hex digits>/<sha256>`.
//!
//! A write streams into `blobs/tmp/<uuid>.part`, hashing as it goes, and is
//! renamed into place only once complete, flushed and hashed, so a crash
//! mid-upload never leaves a file under a hash name. The writer holds an
//! exclusive lock on its `.part` file: [`BlobStore::sweep`] deletes only the
//! `.part` files it can lock, i.e. those whose writer has died.

use crate::{Result, StorageError};
use sha2::{Digest, Sha256};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};
use tokio::io::AsyncWriteExt;

/// A stored blob: its hash and size.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BlobRef {
    pub sha256: String,
    pub size_bytes: u64,
}

#[derive(Debug, Clone)]
pub struct BlobStore {
    root: PathBuf,
}

/// An in-progress write. Dropping it unfinished deletes the partial file.
#[derive(Debug)]
pub struct BlobWriter {
    file: Option<tokio::fs::File>,
    tmp_path: PathBuf,
    root: PathBuf,
    hasher: Sha256,
    size: u64,
}

/// What a sweep removed.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct SweepReport {
    pub partial_files: usize,
    pub orphan_blobs: usize,
}

fn is_sha256(s: &str) -> bool {
    s.len() == 64
        && s.bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

impl BlobStore {
    pub fn open(root: &Path) -> Result<BlobStore> {
        std::fs::create_dir_all(root.join("tmp"))?;
        Ok(BlobStore {
            root: root.to_path_buf(),
        })
    }

    /// A directory beside the blobs for files derived from them (waveform
    /// peaks, thumbnails) that can always be made again.
    pub fn cache_dir(&self) -> PathBuf {
        self.root
            .parent()
            .map_or_else(|| self.root.join("cache"), |p| p.join("cache"))
    }

    /// Where a blob lives; fails for anything that is not a SHA-256 hex digest.
    pub fn path(&self, sha256: &str) -> Result<PathBuf> {
        if !is_sha256(sha256) {
            return Err(StorageError::invalid("sha256", "not a SHA-256 hex digest"));
        }
        Ok(self.root.join(&sha256[..2]).join(sha256))
    }

    pub async fn begin(&self) -> Result<BlobWriter> {
        let tmp_path = self
            .root
            .join("tmp")
            .join(format!("{}.part", uuid::Uuid::now_v7()));
        let std_file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp_path)?;
        std_file.lock()?;
        Ok(BlobWriter {
            file: Some(tokio::fs::File::from_std(std_file)),
            tmp_path,
            root: self.root.clone(),
            hasher: Sha256::new(),
            size: 0,
        })
    }

    /// Copies a file into a writer and leaves it unfinished, so the copy can
    /// be checked (its hash, its content) before [`BlobWriter::finish`]
    /// stores it; dropping the writer discards the copy.
    pub async fn stage_file(&self, source: &Path) -> Result<BlobWriter> {
        use tokio::io::AsyncReadExt;
        let mut input = tokio::fs::File::open(source).await?;
        let mut w = self.begin().await?;
        let mut buf = vec![0u8; 1 << 16];
        loop {
            let n = input.read(&mut buf).await?;
            if n == 0 {
                break;
            }
            w.write(&buf[..n]).await?;
        }
        Ok(w)
    }

    /// Removes `.part` files whose writer is gone, and blob files that no row
    /// refers to and that are older than `orphan_age` (a younger one may belong
    /// to a transaction that has not committed yet).
    pub fn sweep(&self, referenced: &HashSet<String>, orphan_age: Duration) -> Result<SweepReport> {
        let mut report = SweepReport::default();
        for entry in std::fs::read_dir(self.root.join("tmp"))? {
            let path = entry?.path();
            let Ok(file) = std::fs::OpenOptions::new().write(true).open(&path) else {
                continue;
            };
            if file.try_lock().is_ok() {
                std::fs::remove_file(&path)?;
                report.partial_files += 1;
            }
        }
        let now = SystemTime::now();
        for dir in std::fs::read_dir(&self.root)? {
            let dir = dir?;
            if dir.file_name() == "tmp" || !dir.file_type()?.is_dir() {
                continue;
            }
            for entry in std::fs::read_dir(dir.path())? {
                let entry = entry?;
                let name = entry.file_name().to_string_lossy().to_string();
                if !is_sha256(&name) || referenced.contains(&name) {
                    continue;
                }
                let age = entry
                    .metadata()?
                    .modified()
                    .ok()
                    .and_then(|m| now.duration_since(m).ok())
                    .unwrap_or_default();
                if age >= orphan_age {
                    std::fs::remove_file(entry.path())?;
                    report.orphan_blobs += 1;
                }
            }
        }
        Ok(report)
    }

    /// Paths of the `.part` files present now (for tests and diagnostics).
    pub fn partial_files(&self) -> Result<Vec<PathBuf>> {
        Ok(std::fs::read_dir(self.root.join("tmp"))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect())
    }
}

impl BlobWriter {
    pub async fn write(&mut self, chunk: &[u8]) -> Result<()> {
        let file = self
            .file
            .as_mut()
            .ok_or_else(|| StorageError::invalid("blob", "writer already finished"))?;
        file.write_all(chunk).await?;
        self.hasher.update(chunk);
        self.size += chunk.len() as u64;
        Ok(())
    }

    /// Bytes written so far.
    pub fn size(&self) -> u64 {
        self.size
    }

    /// The SHA-256 of what was written so far, as lowercase hex.
    pub fn sha256(&self) -> String {
        hex::encode(self.hasher.clone().finalize())
    }

    /// Flushes what was written and returns the partial file's path, so a
    /// caller can read the content (probe it) before it is stored under its
    /// hash. The file stays the writer's: it is gone if the writer is dropped.
    pub async fn staged(&mut self) -> Result<&Path> {
        let file = self
            .file
            .as_mut()
            .ok_or_else(|| StorageError::invalid("blob", "writer already finished"))?;
        file.flush().await?;
        Ok(&self.tmp_path)
    }

    /// Flushes, hashes and moves the file into place (dropping it if the same
    /// content is already stored).
    pub async fn finish(mut self) -> Result<BlobRef> {
        let mut file = self
            .file
            .take()
            .ok_or_else(|| StorageError::invalid("blob", "writer already finished"))?;
        file.flush().await?;
        file.sync_all().await?;
        drop(file);
        let sha256 = hex::encode(std::mem::take(&mut self.hasher).finalize());
        let dir = self.root.join(&sha256[..2]);
        tokio::fs::create_dir_all(&dir).await?;
        let target = dir.join(&sha256);
        if tokio::fs::try_exists(&target).await? {
            tokio::fs::remove_file(&self.tmp_path).await?;
        } else {
            tokio::fs::rename(&self.tmp_path, &target).await?;
            if let Ok(d) = std::fs::File::open(&dir) {
                let _ = d.sync_all();
            }
        }
        self.tmp_path = PathBuf::new();
        Ok(BlobRef {
            sha256,
            size_bytes: self.size,
        })
    }
}

impl Drop for BlobWriter {
    fn drop(&mut self) {
        if !self.tmp_path.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.tmp_path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn stores_once_by_hash() {
        let dir = tempfile::tempdir().unwrap();
        let store = BlobStore::open(dir.path()).unwrap();
        let mut w = store.begin().await.unwrap();
        w.write(b"hello ").await.unwrap();
        w.write(b"world").await.unwrap();
        let a = w.finish().await.unwrap();
        assert_eq!(
            a.sha256,
            "b94d27b9934d3e08a52e52d7da7dabfac484efe37a5380ee9088f7ace2efcde9"
        );
        assert_eq!(a.size_bytes, 11);
        let mut w = store.begin().await.unwrap();
        w.write(b"hello world").await.unwrap();
        assert_eq!(w.finish().await.unwrap(), a);
        assert_eq!(
            std::fs::read(store.path(&a.sha256).unwrap()).unwrap(),
            b"hello world"
        );
        assert!(store.partial_files().unwrap().is_empty());
    }

    #[tokio::test]
    async fn a_staged_copy_can_be_read_and_is_gone_when_dropped() {
        let dir = tempfile::tempdir().unwrap();
        let store = BlobStore::open(dir.path()).unwrap();
        let source = dir.path().join("source.bin");
        std::fs::write(&source, b"hello world").unwrap();
        let mut w = store.stage_file(&source).await.unwrap();
        assert_eq!(
            w.sha256(),
            "b94d27b9934d3e08a52e52d7da7dabfac484efe37a5380ee9088f7ace2efcde9"
        );
        let staged = w.staged().await.unwrap().to_path_buf();
        assert_eq!(std::fs::read(&staged).unwrap(), b"hello world");
        drop(w);
        assert!(!staged.exists());
        assert!(store.partial_files().unwrap().is_empty());
    }

    #[tokio::test]
    async fn a_dropped_writer_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let store = BlobStore::open(dir.path()).unwrap();
        let mut w = store.begin().await.unwrap();
        w.write(b"partial").await.unwrap();
        assert_eq!(store.partial_files().unwrap().len(), 1);
        drop(w);
        assert!(store.partial_files().unwrap().is_empty());
    }

    #[tokio::test]
    async fn sweep_spares_live_writers_and_referenced_blobs() {
        let dir = tempfile::tempdir().unwrap();
        let store = BlobStore::open(dir.path()).unwrap();
        let mut live = store.begin().await.unwrap();
        live.write(b"in progress").await.unwrap();
        // A dead writer's leftover: a .part file nobody holds a lock on.
        std::fs::write(dir.path().join("tmp").join("dead.part"), b"x").unwrap();
        let mut w = store.begin().await.unwrap();
        w.write(b"kept").await.unwrap();
        let kept = w.finish().await.unwrap();
        let mut w = store.begin().await.unwrap();
        w.write(b"orphan").await.unwrap();
        let orphan = w.finish().await.unwrap();
        let referenced: HashSet<String> = [kept.sha256.clone()].into();
        let report = store.sweep(&referenced, Duration::ZERO).unwrap();
        assert_eq!(
            report,
            SweepReport {
                partial_files: 1,
                orphan_blobs: 1
            }
        );
        assert!(store.path(&kept.sha256).unwrap().exists());
        assert!(!store.path(&orphan.sha256).unwrap().exists());
        assert_eq!(
            store.partial_files().unwrap().len(),
            1,
            "the live writer's file stays"
        );
        live.write(b"!").await.unwrap();
        live.finish().await.unwrap();
    }

    #[test]
    fn paths_only_for_hashes() {
        let dir = tempfile::tempdir().unwrap();
        let store = BlobStore::open(dir.path()).unwrap();
        assert!(store.path("../../etc/passwd").is_err());
    }
}
