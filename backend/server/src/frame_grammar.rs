//! Verb frames from utterance text: each project has a frame grammar (its
//! own, or the default cloth-folding one), and utterances get their frame
//! from it when they are created or their text changes, unless a frame is
//! given with them (imported, or corrected by hand).

use crate::http::error::ApiError;
use axum::http::StatusCode;
use taskstudio_learn::VerbFrame;
use taskstudio_learn::frames::{FrameGrammar, GrammarError, default_cloth_grammar};
use taskstudio_storage::Store;

impl From<GrammarError> for ApiError {
    fn from(e: GrammarError) -> Self {
        ApiError::new(StatusCode::BAD_REQUEST, "bad-grammar", e.message.clone())
            .with_position(e.line as u64, Some(e.column as u64))
    }
}

/// A grammar's text parsed off the async workers (a long or deeply nested
/// text must not stall other requests).
pub async fn parse_grammar(text: String) -> Result<FrameGrammar, ApiError> {
    crate::http::blocking::off_runtime(move || FrameGrammar::parse(&text).map_err(ApiError::from))
        .await
}

/// The grammar a project parses with.
pub async fn project_grammar(store: &Store, project_id: &str) -> Result<FrameGrammar, ApiError> {
    match store.frame_grammar(project_id).await? {
        Some(text) => parse_grammar(text).await,
        None => Ok(default_cloth_grammar()),
    }
}

/// The grammar of a demonstration's project.
pub async fn demonstration_grammar(
    store: &Store,
    demonstration_id: &str,
) -> Result<FrameGrammar, ApiError> {
    let demo = store.demonstration(demonstration_id).await?;
    project_grammar(store, &demo.project_id).await
}

/// The frame of `text`, or `None` when the grammar cannot parse it (or the
/// text is longer than the matcher reads, see `frames::MAX_UTTERANCE_WORDS`).
pub fn frame_of(grammar: &FrameGrammar, text: &str) -> Option<VerbFrame> {
    grammar.parse_utterance(text).map(|p| p.frame)
}
