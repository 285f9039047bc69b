//! Derived facts about media: what ffprobe reads from a file (stored with
//! its blob, so the editor knows the frame rate), waveform peaks and frame
//! thumbnails (computed once, cached beside the blobs). At most
//! [`DECODERS`] ffmpeg processes decode for requests at once, and the
//! thumbnail cache keeps at most [`MAX_CACHED_THUMBNAILS`] files (the oldest
//! go first), so a flood of distinct frame requests costs neither every core
//! nor the disk.

use crate::http::error::ApiError;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use taskstudio_datasets::video;
use taskstudio_storage::{BlobWriter, MediaKind, MediaProbe, Store};
use tokio::sync::Semaphore;

/// Probes blob `sha256` with ffprobe and stores the result. Without ffprobe
/// (or for a file it cannot read) the blob stays unprobed; that is logged,
/// not an error, as the media still plays.
pub async fn probe_blob(store: &Store, sha256: &str) {
    let Some(ffprobe) = video::find_ffprobe() else {
        tracing::warn!("no ffprobe: media {sha256} is not probed (make run installs ffmpeg)");
        return;
    };
    let Ok(path) = store.blobs().path(sha256) else {
        return;
    };
    let probed = tokio::task::spawn_blocking(move || video::probe(&ffprobe, &path)).await;
    match probed {
        Ok(Ok(p)) => store_probe(store, sha256, &stored_probe(p)).await,
        Ok(Err(e)) => tracing::warn!("cannot probe media {sha256}: {e}"),
        Err(e) => tracing::warn!("probing media {sha256} crashed: {e}"),
    }
}

/// Stores a probe with its blob; a failure is logged (the media still plays).
pub async fn store_probe(store: &Store, sha256: &str, probe: &MediaProbe) {
    if let Err(e) = store.set_blob_probe(sha256, probe).await {
        tracing::warn!("cannot store the probe of {sha256}: {e}");
    }
}

fn stored_probe(p: video::Probe) -> MediaProbe {
    MediaProbe {
        browser_playable: p.browser_playable(),
        duration_ms: p.duration_ms,
        fps: p.fps,
        width: p.width,
        height: p.height,
        has_video: p.has_video,
        has_audio: p.has_audio,
        video_codec: p.video_codec,
        audio_codec: p.audio_codec,
    }
}

/// Checks an upload before it is stored: ffprobe must read the staged file
/// (through [`video::input`]'s allow-lists) and find a stream of `kind`'s
/// sort in it. `Err` says why not, in words a client may see (no paths).
/// Without ffprobe nothing can be checked: the file is taken unprobed
/// (`Ok(None)`), and that is logged.
pub async fn check_staged(
    writer: &mut BlobWriter,
    kind: MediaKind,
) -> Result<Option<MediaProbe>, MediaCheck> {
    let path = writer
        .staged()
        .await
        .map_err(|e| MediaCheck::Failed(format!("cannot stage the upload: {e}")))?
        .to_path_buf();
    let Some(ffprobe) = video::find_ffprobe() else {
        tracing::warn!("no ffprobe: an upload is stored unchecked (make run installs ffmpeg)");
        return Ok(None);
    };
    let p = tokio::task::spawn_blocking(move || video::probe(&ffprobe, &path))
        .await
        .map_err(|e| MediaCheck::Failed(format!("probing crashed: {e}")))?
        .map_err(|e| MediaCheck::NotMedia(e.to_string()))?;
    let has = match kind {
        MediaKind::Video => p.has_video,
        MediaKind::Audio => p.has_audio,
    };
    if !has {
        return Err(MediaCheck::NotMedia(format!(
            "the file has no {} stream",
            kind.as_str()
        )));
    }
    Ok(Some(stored_probe(p)))
}

/// Why [`check_staged`] refused a file.
#[derive(Debug)]
pub enum MediaCheck {
    /// The content is not media of the slot's kind (the client's doing).
    NotMedia(String),
    /// The check itself failed (the server's doing).
    Failed(String),
}

impl From<MediaCheck> for ApiError {
    fn from(c: MediaCheck) -> Self {
        match c {
            MediaCheck::NotMedia(why) => ApiError::new(
                axum::http::StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "not-media",
                why,
            ),
            MediaCheck::Failed(e) => ApiError::internal(e),
        }
    }
}

/// Probes every demonstration medium not probed yet (after an import, or
/// at start for data from an older version).
pub async fn probe_unprobed(store: &Store) {
    match store.unprobed_media().await {
        Ok(shas) => {
            for sha in shas {
                probe_blob(store, &sha).await;
            }
        }
        Err(e) => tracing::warn!("cannot list unprobed media: {e}"),
    }
}

/// ffmpeg processes decoding peaks or thumbnails at once; more requests wait.
pub const DECODERS: usize = 4;
static DECODER_SLOTS: Semaphore = Semaphore::const_new(DECODERS);

/// Thumbnails kept in the cache; past it the oldest are removed.
pub const MAX_CACHED_THUMBNAILS: usize = 5_000;
static THUMBNAILS_WRITTEN: AtomicUsize = AtomicUsize::new(0);

/// Runs one decoding on the blocking pool once a decoder slot is free.
async fn decode<T: Send + 'static>(
    what: &str,
    work: impl FnOnce() -> std::io::Result<T> + Send + 'static,
) -> Result<std::io::Result<T>, ApiError> {
    let _slot = DECODER_SLOTS
        .acquire()
        .await
        .map_err(|e| ApiError::internal(format!("no decoder: {e}")))?;
    tokio::task::spawn_blocking(work)
        .await
        .map_err(|e| ApiError::internal(format!("{what} crashed: {e}")))
}

/// Removes the oldest thumbnails once the cache holds more than its bound
/// (checked every hundred writes; a scan costs a directory listing).
fn prune_thumbnails(dir: &Path, limit: usize) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut files: Vec<(std::time::SystemTime, PathBuf)> = entries
        .flatten()
        .filter_map(|e| {
            let modified = e.metadata().ok()?.modified().ok()?;
            Some((modified, e.path()))
        })
        .collect();
    if files.len() <= limit {
        return;
    }
    files.sort();
    let excess = files.len() - limit * 9 / 10;
    for (_, path) in files.into_iter().take(excess) {
        let _ = std::fs::remove_file(path);
    }
}

/// The rate the editor asks for (and the `compute-peaks` job caches).
pub const EDITOR_PEAKS_PER_SECOND: u32 = 100;

/// The waveform peaks of blob `sha256` at `per_second` buckets a second,
/// from the cache or decoded now (and cached).
pub async fn peaks(store: &Store, sha256: &str, per_second: u32) -> Result<Vec<f32>, ApiError> {
    let source = store.blobs().path(sha256)?;
    let cache: PathBuf = store
        .blobs()
        .cache_dir()
        .join("peaks")
        .join(format!("{sha256}-{per_second}.json"));
    if let Ok(bytes) = tokio::fs::read(&cache).await
        && let Ok(p) = serde_json::from_slice::<Vec<f32>>(&bytes)
    {
        return Ok(p);
    }
    let ffmpeg = video::find_ffmpeg().ok_or_else(|| {
        ApiError::new(
            axum::http::StatusCode::SERVICE_UNAVAILABLE,
            "no-ffmpeg",
            "ffmpeg is not installed, so the server cannot read audio (make run installs it)",
        )
    })?;
    let computed = decode("decoding", move || {
        video::peaks(&ffmpeg, &source, per_second)
    })
    .await?
    .map_err(|e| {
        ApiError::new(
            axum::http::StatusCode::UNPROCESSABLE_ENTITY,
            "no-audio",
            e.to_string(),
        )
    })?;
    // Written whole, then renamed, so a reader never sees half a file.
    if let Some(dir) = cache.parent() {
        let tmp = cache.with_extension("part");
        let body = serde_json::to_vec(&computed).unwrap_or_default();
        if tokio::fs::create_dir_all(dir).await.is_ok()
            && tokio::fs::write(&tmp, body).await.is_ok()
        {
            let _ = tokio::fs::rename(&tmp, &cache).await;
        }
    }
    Ok(computed)
}

/// A JPEG of the video's frame at `t_ms`, `width` px wide, from the cache or made now.
pub async fn thumbnail(
    store: &Store,
    sha256: &str,
    t_ms: i64,
    width: u32,
) -> Result<Vec<u8>, ApiError> {
    let source = store.blobs().path(sha256)?;
    let cache = store
        .blobs()
        .cache_dir()
        .join("thumbnails")
        .join(format!("{sha256}-{t_ms}-{width}.jpg"));
    if let Ok(bytes) = tokio::fs::read(&cache).await {
        return Ok(bytes);
    }
    let ffmpeg = video::find_ffmpeg().ok_or_else(|| {
        ApiError::new(
            axum::http::StatusCode::SERVICE_UNAVAILABLE,
            "no-ffmpeg",
            "ffmpeg is not installed, so the server cannot read frames (make run installs it)",
        )
    })?;
    let jpeg = decode("thumbnailing", move || {
        video::thumbnail(&ffmpeg, &source, t_ms, width)
    })
    .await?
    .map_err(|e| {
        ApiError::new(
            axum::http::StatusCode::UNPROCESSABLE_ENTITY,
            "no-frame",
            e.to_string(),
        )
    })?;
    if let Some(dir) = cache.parent() {
        let tmp = cache.with_extension("part");
        if tokio::fs::create_dir_all(dir).await.is_ok()
            && tokio::fs::write(&tmp, &jpeg).await.is_ok()
        {
            let _ = tokio::fs::rename(&tmp, &cache).await;
        }
        if THUMBNAILS_WRITTEN.fetch_add(1, Ordering::Relaxed) % 100 == 99 {
            let dir = dir.to_path_buf();
            tokio::task::spawn_blocking(move || prune_thumbnails(&dir, MAX_CACHED_THUMBNAILS));
        }
    }
    Ok(jpeg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thumbnail_cache_keeps_the_newest() {
        let dir = tempfile::tempdir().unwrap();
        let base = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
        for i in 0..30u64 {
            let path = dir.path().join(format!("t{i:02}.jpg"));
            std::fs::write(&path, b"x").unwrap();
            let f = std::fs::File::options().write(true).open(&path).unwrap();
            f.set_modified(base + std::time::Duration::from_secs(i))
                .unwrap();
        }
        prune_thumbnails(dir.path(), 40);
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            30,
            "under the bound"
        );
        prune_thumbnails(dir.path(), 20);
        let mut left: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().to_string())
            .collect();
        left.sort();
        assert_eq!(left.len(), 18, "down to 90 % of the bound");
        assert_eq!(
            left.first().map(String::as_str),
            Some("t12.jpg"),
            "the oldest went"
        );
    }
}
