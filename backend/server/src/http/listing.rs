//! Reading whole lists through the storage layer's pages.

use std::future::Future;
use taskstudio_storage::{Page, PageRequest, StorageError, Store, Utterance, UtteranceFilter};

/// Reads every page of a list.
pub async fn all<T, F, Fut>(mut fetch: F) -> Result<Vec<T>, StorageError>
where
    F: FnMut(PageRequest) -> Fut,
    Fut: Future<Output = Result<Page<T>, StorageError>>,
{
    let mut out = Vec::new();
    let mut cursor = None;
    loop {
        let page = fetch(PageRequest {
            cursor: cursor.take(),
            limit: Some(500),
        })
        .await?;
        out.extend(page.items);
        match page.next_cursor {
            Some(c) => cursor = Some(c),
            None => return Ok(out),
        }
    }
}

/// Every utterance of a demonstration, by start time.
pub async fn demonstration_utterances(
    store: &Store,
    demonstration_id: &str,
) -> Result<Vec<Utterance>, StorageError> {
    let filter = UtteranceFilter::default();
    all(|p| {
        let filter = &filter;
        async move { store.utterances(demonstration_id, filter, &p).await }
    })
    .await
}

/// Every utterance of every demonstration of a project.
pub async fn project_utterances(
    store: &Store,
    project_id: &str,
) -> Result<Vec<Utterance>, StorageError> {
    let filter = Default::default();
    let demos = all(|p| {
        let filter = &filter;
        async move { store.demonstrations(project_id, filter, &p).await }
    })
    .await?;
    let mut out = Vec::new();
    for d in &demos {
        out.extend(demonstration_utterances(store, &d.id).await?);
    }
    Ok(out)
}
