//! Request extractors that turn bad input into problem responses: JSON bodies
//! with line/column/field errors, query strings, `If-Match`, the acting user.

use crate::http::error::ApiError;
use axum::extract::{FromRequest, FromRequestParts, Query, Request};
use axum::http::request::Parts;
use axum::http::{StatusCode, header};
use serde::Deserialize;
use serde::de::DeserializeOwned;
use taskstudio_storage::PageRequest;
use utoipa::IntoParams;

/// A JSON object as the body; malformed JSON, another JSON value or a wrong
/// field is a 400 naming where.
#[derive(Debug)]
pub struct ApiJson<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequest<S> for ApiJson<T> {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, ApiError> {
        let is_json = req
            .headers()
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .map(|v| {
                let v = v.trim().to_ascii_lowercase();
                v.starts_with("application/json")
                    || (v.starts_with("application/") && v.contains("+json"))
            })
            .unwrap_or(false);
        if !is_json {
            return Err(ApiError::new(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "unsupported-media-type",
                "send the body as JSON with Content-Type: application/json",
            ));
        }
        let bytes = axum::body::Bytes::from_request(req, state)
            .await
            .map_err(|e| ApiError::new(e.status(), "body", e.body_text()))?;
        // Every body the API takes is an object; serde would also read a
        // struct from an array of its fields (`[null, null]`), which the
        // document does not allow.
        if let Some(&first) = bytes.iter().find(|b| !b.is_ascii_whitespace())
            && first != b'{'
        {
            return Err(ApiError::bad_request("the body must be a JSON object"));
        }
        let de = &mut serde_json::Deserializer::from_slice(&bytes);
        serde_path_to_error::deserialize(de)
            .map(ApiJson)
            .map_err(|e| taskstudio_datasets::FormatError::from_json(e).into())
    }
}

/// A query string; a bad parameter is a 400.
#[derive(Debug)]
pub struct ApiQuery<T>(pub T);

impl<T: DeserializeOwned, S: Send + Sync> FromRequestParts<S> for ApiQuery<T> {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, state: &S) -> Result<Self, ApiError> {
        Query::<T>::from_request_parts(parts, state)
            .await
            .map(|Query(q)| ApiQuery(q))
            .map_err(|e| ApiError::bad_request(e.body_text()))
    }
}

/// Reads an optional count and refuses one outside `MIN..=MAX`, so an
/// out-of-range `limit` is the 400 the API document promises, not clamped.
pub fn count_in<'de, D, const MIN: u32, const MAX: u32>(d: D) -> Result<Option<u32>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    use serde::de::Error;
    match Option::<u32>::deserialize(d)? {
        Some(n) if !(MIN..=MAX).contains(&n) => Err(D::Error::custom(format!(
            "must be from {MIN} to {MAX}, not {n}"
        ))),
        v => Ok(v),
    }
}

/// The cursor and page size every list takes.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct Paging {
    /// The `next_cursor` of the previous page.
    pub cursor: Option<String>,
    /// Items per page, 1-500 (default 50).
    #[serde(default, deserialize_with = "count_in::<_, 1, 500>")]
    #[param(minimum = 1, maximum = 500)]
    pub limit: Option<u32>,
}

impl Paging {
    pub fn request(&self) -> PageRequest {
        PageRequest {
            cursor: self.cursor.clone(),
            limit: self.limit,
        }
    }
}

fn parse_revision(value: &str) -> Option<i64> {
    let v = value.trim();
    let v = v.strip_prefix("W/").unwrap_or(v);
    v.trim_matches('"').parse().ok()
}

fn if_match(parts: &Parts) -> Result<Option<i64>, ApiError> {
    match parts.headers.get(header::IF_MATCH) {
        None => Ok(None),
        Some(v) => v
            .to_str()
            .ok()
            .and_then(parse_revision)
            .map(Some)
            .ok_or_else(|| {
                ApiError::bad_request("If-Match must be the ETag you were given, e.g. \"3\"")
                    .with_field("If-Match")
            }),
    }
}

/// `If-Match: "<revision>"`, required: without it a change is refused with 428,
/// so no writer overwrites what it has not seen.
#[derive(Debug, Clone, Copy)]
pub struct IfMatch(pub i64);

impl<S: Send + Sync> FromRequestParts<S> for IfMatch {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, ApiError> {
        if_match(parts)?.map(IfMatch).ok_or_else(|| {
            ApiError::new(
                StatusCode::PRECONDITION_REQUIRED,
                "if-match-required",
                "send If-Match with the ETag of the version you are changing",
            )
            .with_field("If-Match")
        })
    }
}

/// `If-Match` where it is optional (replacing media or a stream).
#[derive(Debug, Clone, Copy)]
pub struct OptionalIfMatch(pub Option<i64>);

impl<S: Send + Sync> FromRequestParts<S> for OptionalIfMatch {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, ApiError> {
        if_match(parts).map(OptionalIfMatch)
    }
}

/// Who is making the change: the signed-in user; in open single-user mode
/// the `X-Actor` header, else "anonymous".
#[derive(Debug, Clone)]
pub struct Actor(pub String);

impl<S: Send + Sync> FromRequestParts<S> for Actor {
    type Rejection = ApiError;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, ApiError> {
        if let Some(user) = parts
            .extensions
            .get::<crate::auth::Principal>()
            .and_then(|p| p.username())
        {
            return Ok(Actor(user.to_string()));
        }
        let name = parts
            .headers
            .get("x-actor")
            .and_then(|v| v.to_str().ok())
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .unwrap_or("anonymous");
        if name.len() > 200 {
            return Err(
                ApiError::bad_request("X-Actor is longer than 200 bytes").with_field("X-Actor")
            );
        }
        Ok(Actor(name.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::parse_revision;

    #[test]
    fn revisions_parse_from_etags() {
        assert_eq!(parse_revision("\"3\""), Some(3));
        assert_eq!(parse_revision("W/\"12\""), Some(12));
        assert_eq!(parse_revision("7"), Some(7));
        assert_eq!(parse_revision("\"abc\""), None);
    }
}
