//! The one error type of the HTTP layer. Every failure leaves as
//! `application/problem+json` (RFC 9457): `type`, `title`, `status`, `detail`,
//! and where it helps the offending `field`, `line`, `column` or the
//! `current_revision` a stale writer should reload. Internal errors are logged,
//! never sent.

use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use taskstudio_datasets::FormatError;
use taskstudio_datasets::bundle::BundleError;
use taskstudio_storage::StorageError;
use utoipa::ToSchema;

/// The body of every error response.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Problem {
    /// A URI reference naming the kind of problem, e.g. `/problems/stale-revision`.
    #[serde(rename = "type")]
    pub kind: String,
    pub title: String,
    pub status: u16,
    pub detail: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub column: Option<u64>,
    /// On 412: the revision the resource is at now.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub current_revision: Option<i64>,
}

#[derive(Debug)]
pub struct ApiError {
    status: StatusCode,
    // Boxed so that `Result<T, ApiError>` stays small on the happy path.
    problem: Box<Problem>,
    /// What really went wrong, for a failure of the server's own: never
    /// answered over HTTP, but kept for the log, the CLI and a job's error.
    cause: Option<Box<str>>,
}

pub type ApiResult<T> = Result<T, ApiError>;

impl ApiError {
    pub fn new(status: StatusCode, slug: &str, detail: impl Into<String>) -> Self {
        ApiError {
            status,
            problem: Box::new(Problem {
                kind: format!("/problems/{slug}"),
                title: status.canonical_reason().unwrap_or("Error").to_string(),
                status: status.as_u16(),
                detail: detail.into(),
                field: None,
                line: None,
                column: None,
                current_revision: None,
            }),
            cause: None,
        }
    }

    pub fn bad_request(detail: impl Into<String>) -> Self {
        Self::new(StatusCode::BAD_REQUEST, "bad-request", detail)
    }

    pub fn not_found(detail: impl Into<String>) -> Self {
        Self::new(StatusCode::NOT_FOUND, "not-found", detail)
    }

    pub fn conflict(detail: impl Into<String>) -> Self {
        Self::new(StatusCode::CONFLICT, "conflict", detail)
    }

    /// A part of the studio that is not there yet (the recording writer
    /// while it builds): try again later.
    pub fn unavailable(detail: impl Into<String>) -> Self {
        Self::new(StatusCode::SERVICE_UNAVAILABLE, "unavailable", detail)
    }

    pub fn with_field(mut self, field: impl Into<String>) -> Self {
        self.problem.field = Some(field.into());
        self
    }

    /// Where in an uploaded file the problem is (1-based line and column).
    pub fn with_position(mut self, line: u64, column: Option<u64>) -> Self {
        self.problem.line = Some(line);
        self.problem.column = column;
        self
    }

    pub fn status(&self) -> StatusCode {
        self.status
    }

    /// The problem as a person reads it: the detail, with the line and
    /// column where there are some, and the cause of a server failure (for
    /// the CLI and a job's error; HTTP answers leave the cause out).
    pub fn message(&self) -> String {
        if let Some(cause) = &self.cause {
            return format!("the server failed: {cause}");
        }
        match (self.problem.line, self.problem.column) {
            (Some(l), Some(c)) => format!("{} (line {l}, column {c})", self.problem.detail),
            (Some(l), None) => format!("{} (line {l})", self.problem.detail),
            _ => self.problem.detail.clone(),
        }
    }

    /// A failure of the server's own: logged, and answered without details.
    pub fn internal(e: impl std::fmt::Display) -> Self {
        let cause = e.to_string();
        tracing::error!("internal error: {cause}");
        let mut error = Self::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            "internal",
            "the server failed; the log has the details",
        );
        error.cause = Some(cause.into());
        error
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = serde_json::to_vec(&self.problem).unwrap_or_default();
        (
            self.status,
            [(header::CONTENT_TYPE, "application/problem+json")],
            body,
        )
            .into_response()
    }
}

impl From<StorageError> for ApiError {
    fn from(e: StorageError) -> Self {
        match e {
            StorageError::NotFound { .. } => ApiError::not_found(e.to_string()),
            StorageError::StaleRevision { current, .. } => {
                let mut err = ApiError::new(
                    StatusCode::PRECONDITION_FAILED,
                    "stale-revision",
                    format!("{e}; reload it and apply the change again"),
                );
                err.problem.current_revision = Some(current);
                err
            }
            StorageError::Invalid {
                ref field,
                ref message,
            } => ApiError::new(
                StatusCode::BAD_REQUEST,
                "invalid",
                format!("{field}: {message}"),
            )
            .with_field(field.clone()),
            e => ApiError::internal(e),
        }
    }
}

impl From<FormatError> for ApiError {
    fn from(e: FormatError) -> Self {
        let mut err = ApiError::new(StatusCode::BAD_REQUEST, "malformed", e.to_string());
        err.problem.field = e.field;
        err.problem.line = e.line;
        err.problem.column = e.column;
        err
    }
}

impl From<BundleError> for ApiError {
    fn from(e: BundleError) -> Self {
        let mut err = ApiError::new(StatusCode::BAD_REQUEST, "bad-bundle", e.to_string());
        if let [p] = e.problems.as_slice() {
            err.problem.field = Some(p.location.clone());
            err.problem.line = p.line;
            err.problem.column = p.column;
        }
        err
    }
}

impl From<std::io::Error> for ApiError {
    fn from(e: std::io::Error) -> Self {
        ApiError::internal(e)
    }
}

impl From<anyhow::Error> for ApiError {
    fn from(e: anyhow::Error) -> Self {
        ApiError::internal(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A failure of the server's own keeps its cause for the log, the CLI
    /// and a job's error, and never sends it to the client (before, a job
    /// that failed inside the server recorded only "the server failed").
    #[tokio::test]
    async fn a_server_failure_keeps_its_cause_but_does_not_answer_with_it() {
        let e = ApiError::internal("disk full writing /srv/data/blobs/tmp/x.part");
        assert_eq!(
            e.message(),
            "the server failed: disk full writing /srv/data/blobs/tmp/x.part"
        );
        let response = e.into_response();
        assert_eq!(response.status(), StatusCode::INTERNAL_SERVER_ERROR);
        let body = axum::body::to_bytes(response.into_body(), usize::MAX)
            .await
            .unwrap();
        let text = String::from_utf8(body.to_vec()).unwrap();
        assert!(text.contains("the log has the details"), "{text}");
        assert!(!text.contains("disk full"), "{text}");
        assert_eq!(
            ApiError::bad_request("tier: must not be empty").message(),
            "tier: must not be empty"
        );
    }
}
