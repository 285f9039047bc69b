//! The one error type of the storage layer; the server maps each variant to an
//! HTTP status.

/// Why a storage operation failed.
#[derive(Debug, thiserror::Error)]
pub enum StorageError {
    #[error("{entity} {id} not found")]
    NotFound { entity: &'static str, id: String },
    #[error("{entity} {id} is at revision {current}, not {expected}")]
    StaleRevision {
        entity: &'static str,
        id: String,
        expected: i64,
        current: i64,
    },
    /// Input that breaks a rule of the domain; `field` names the offending part.
    #[error("{field}: {message}")]
    Invalid { field: String, message: String },
    #[error("database: {0}")]
    Database(#[from] sqlx::Error),
    #[error("migration: {0}")]
    Migrate(#[from] sqlx::migrate::MigrateError),
    #[error("blob store: {0}")]
    Io(#[from] std::io::Error),
}

impl StorageError {
    pub(crate) fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        StorageError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    pub(crate) fn not_found(entity: &'static str, id: &str) -> Self {
        StorageError::NotFound {
            entity,
            id: id.to_string(),
        }
    }
}

/// Reads "not found" as "none": for what may be absent (a demonstration's
/// optional stream) without matching on the error at every call.
pub trait NotFoundAsNone<T> {
    fn not_found_as_none(self) -> Result<Option<T>, StorageError>;
}

impl<T> NotFoundAsNone<T> for Result<T, StorageError> {
    fn not_found_as_none(self) -> Result<Option<T>, StorageError> {
        match self {
            Ok(v) => Ok(Some(v)),
            Err(StorageError::NotFound { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    }
}

/// Fails with `StaleRevision` unless the caller saw the current revision.
pub(crate) fn check_revision(
    entity: &'static str,
    id: &str,
    expected: i64,
    current: i64,
) -> Result<(), StorageError> {
    if expected == current {
        Ok(())
    } else {
        Err(StorageError::StaleRevision {
            entity,
            id: id.to_string(),
            expected,
            current,
        })
    }
}
