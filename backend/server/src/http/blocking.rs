//! CPU-bound work of a request (parsing an upload or a grammar, matching
//! text) runs on the blocking pool, so one slow or hostile input never
//! stalls the async workers that answer everyone else.

use crate::http::error::ApiError;

/// Runs `work` on the blocking pool; a panic inside it is a 500, not a
/// dead worker.
pub async fn off_runtime<T: Send + 'static>(
    work: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    tokio::task::spawn_blocking(work)
        .await
        .map_err(|e| ApiError::internal(format!("the work crashed: {e}")))?
}
