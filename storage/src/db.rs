//! Opening the database, and the two ways in: [`Store`] for reads and
//! [`WriteTx`] for changes.
//!
//! SQLite allows one writer at a time, so writes go through a pool of exactly one
//! connection (each change waits its turn instead of failing with SQLITE_BUSY),
//! while reads use a separate pool and see the last committed state (WAL mode).

use crate::blobs::BlobStore;
use crate::{Result, StorageError};
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};
use sqlx::{Sqlite, SqlitePool, Transaction};
use std::path::Path;
use std::str::FromStr;
use std::time::Duration;

static MIGRATOR: sqlx::migrate::Migrator = sqlx::migrate!("./migrations");

/// The database and blob store of one data directory.
#[derive(Debug, Clone)]
pub struct Store {
    pub(crate) read: SqlitePool,
    pub(crate) write: SqlitePool,
    blobs: BlobStore,
}

/// One transaction of changes, made by `actor`. Dropping it without
/// [`WriteTx::commit`] rolls everything back.
#[derive(Debug)]
pub struct WriteTx {
    pub(crate) tx: Transaction<'static, Sqlite>,
    pub(crate) actor: String,
    /// While an undo or redo runs: the event it reverses (recorded in each event).
    pub(crate) undoes: Option<i64>,
}

impl Store {
    /// Opens (creating if needed) the database and blob store under `data_dir`,
    /// and applies any pending migrations. `database_url` overrides the default
    /// `sqlite://<data_dir>/taskstudio.db`.
    pub async fn open(data_dir: &Path, database_url: Option<&str>) -> Result<Store> {
        std::fs::create_dir_all(data_dir)?;
        let options = match database_url {
            Some(url) => SqliteConnectOptions::from_str(url)?,
            None => SqliteConnectOptions::new().filename(data_dir.join("taskstudio.db")),
        }
        .create_if_missing(true)
        .journal_mode(SqliteJournalMode::Wal)
        .synchronous(SqliteSynchronous::Normal)
        .foreign_keys(true)
        .busy_timeout(Duration::from_secs(10));
        let write = SqlitePoolOptions::new()
            .max_connections(1)
            .acquire_timeout(Duration::from_secs(60))
            .connect_with(options.clone())
            .await?;
        MIGRATOR.run(&write).await?;
        let read = SqlitePoolOptions::new()
            .max_connections(8)
            .connect_with(options)
            .await?;
        let blobs = BlobStore::open(&data_dir.join("blobs"))?;
        Ok(Store { read, write, blobs })
    }

    /// The versions of the migrations applied to this database, oldest first.
    pub async fn applied_migrations(&self) -> Result<Vec<i64>> {
        let rows: Vec<(i64,)> =
            sqlx::query_as("SELECT version FROM _sqlx_migrations WHERE success ORDER BY version")
                .fetch_all(&self.read)
                .await?;
        Ok(rows.into_iter().map(|(v,)| v).collect())
    }

    /// The migrations this build knows, as (version, description).
    pub fn known_migrations() -> Vec<(i64, String)> {
        MIGRATOR
            .iter()
            .map(|m| (m.version, m.description.to_string()))
            .collect()
    }

    pub fn blobs(&self) -> &BlobStore {
        &self.blobs
    }

    /// Starts a transaction of changes made by `actor` (recorded in each event).
    pub async fn write(&self, actor: &str) -> Result<WriteTx> {
        let tx = self.write.begin().await?;
        Ok(WriteTx {
            tx,
            actor: actor.to_string(),
            undoes: None,
        })
    }

    /// `PRAGMA integrity_check`: `Ok(())` when SQLite reports "ok".
    pub async fn integrity_check(&self) -> Result<()> {
        let rows: Vec<(String,)> = sqlx::query_as("PRAGMA integrity_check")
            .fetch_all(&self.read)
            .await?;
        match rows.as_slice() {
            [(ok,)] if ok == "ok" => Ok(()),
            _ => Err(StorageError::invalid(
                "database",
                rows.into_iter()
                    .map(|(r,)| r)
                    .collect::<Vec<_>>()
                    .join("; "),
            )),
        }
    }

    /// Every blob hash a row refers to (for the blob store's sweep).
    pub async fn referenced_blobs(&self) -> Result<std::collections::HashSet<String>> {
        let rows: Vec<(String,)> = sqlx::query_as("SELECT sha256 FROM blob")
            .fetch_all(&self.read)
            .await?;
        Ok(rows.into_iter().map(|(s,)| s).collect())
    }

    /// Closes both pools, waiting for connections to finish.
    pub async fn close(&self) {
        self.write.close().await;
        self.read.close().await;
    }
}

impl WriteTx {
    pub async fn commit(self) -> Result<()> {
        self.tx.commit().await?;
        Ok(())
    }

    pub fn actor(&self) -> &str {
        &self.actor
    }
}

/// The current time, truncated to milliseconds so it survives a JSON round trip.
pub(crate) fn now() -> crate::Timestamp {
    let t = chrono::Utc::now();
    chrono::DateTime::from_timestamp_millis(t.timestamp_millis()).unwrap_or(t)
}

/// A new opaque id: a UUIDv7, so ids sort roughly by creation time.
pub(crate) fn new_id() -> String {
    uuid::Uuid::now_v7().to_string()
}

/// Rejects empty or over-long names and names with control characters
/// (NUL, newlines, escapes), returning the trimmed value.
pub(crate) fn require_name(field: &str, value: &str) -> Result<String> {
    let v = value.trim();
    if v.is_empty() {
        return Err(StorageError::invalid(field, "must not be empty"));
    }
    // Checked before trimming, so a name is refused or taken exactly as the
    // API document's `NAME_PATTERN` says.
    if let Some(c) = value.chars().find(|c| c.is_control()) {
        return Err(StorageError::invalid(
            field,
            format!("must not contain the control character U+{:04X}", c as u32),
        ));
    }
    limit_len(field, v, 500)?;
    Ok(v.to_string())
}

/// Rejects text longer than `max` characters, or holding a NUL (which
/// other tools' formats cannot carry).
pub(crate) fn limit_len(field: &str, value: &str, max: usize) -> Result<()> {
    if value.chars().count() > max {
        return Err(StorageError::invalid(
            field,
            format!("is longer than {max} characters"),
        ));
    }
    if value.contains('\0') {
        return Err(StorageError::invalid(
            field,
            "must not contain NUL (U+0000)",
        ));
    }
    Ok(())
}

/// A `LIKE … ESCAPE '\'` pattern matching `text` anywhere, lower-cased,
/// with `%`, `_` and `\` in it taken literally.
pub(crate) fn contains_pattern(text: &str) -> String {
    let mut p = String::from("%");
    for c in text.to_lowercase().chars() {
        if matches!(c, '%' | '_' | '\\') {
            p.push('\\');
        }
        p.push(c);
    }
    p.push('%');
    p
}
