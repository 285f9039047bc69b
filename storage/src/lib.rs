//! taskstudio's persistence: the SQLite database (through sqlx), its embedded
//! migrations, the typed repository functions, and the content-addressed blob
//! store for media files.
//!
//! This is the only crate that writes SQL. Reads go through [`Store`]; every
//! change goes through a [`WriteTx`], one SQLite transaction that also writes the
//! change's [`Event`] row (actor, entity, action, before, after), so the history
//! is complete and a failed change leaves nothing behind. Versioned rows
//! (projects, demonstrations, utterances, alignments, labels) carry a revision;
//! an update that names a stale one fails with [`StorageError::StaleRevision`].
//!
//! ```no_run
//! # async fn demo() -> Result<(), taskstudio_storage::StorageError> {
//! use taskstudio_storage::{NewProject, Store};
//! let store = Store::open(std::path::Path::new("./data"), None).await?;
//! let mut tx = store.write("teacher").await?;
//! let project = tx.create_project(NewProject { name: "T-shirt folding".into(), description: String::new() }).await?;
//! tx.commit().await?;
//! assert_eq!(store.project(&project.id).await?.revision, 1);
//! # Ok(()) }
//! ```

mod accounts;
mod annotations;
mod blobs;
mod bulk;
mod columns;
mod db;
mod demonstrations;
mod dialogues;
mod error;
mod events;
mod jobs;
mod models;
mod page;
mod projects;
mod streams;
mod types;
mod undo;
mod versioned;

pub use accounts::{
    DEFAULT_TOKEN_DAYS, MAX_TOKEN_DAYS, Member, Owned, Role, TokenInfo, User, secret_hash,
};
pub use annotations::MAX_TEXT;
pub use blobs::{BlobRef, BlobStore, BlobWriter, SweepReport};
pub use bulk::{BulkError, ROWS_PER_STATEMENT};
pub use db::{Store, WriteTx};
pub use dialogues::{Dialogue, DialogueTurn, StoredParse, TurnEdit};
pub use error::{NotFoundAsNone, StorageError};
pub use jobs::{Job, JobFilter, JobOutcome, JobStatus, MAX_JOB_RESTARTS, NewJob, Requeued};
pub use page::{Page, PageRequest};
pub use types::*;
pub use undo::{UndoDirection, UndoReport};

pub type Result<T, E = StorageError> = std::result::Result<T, E>;
