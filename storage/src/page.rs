//! Keyset pagination: a page of items and an opaque cursor to the next one.

use serde::Serialize;

/// What page to read: after `cursor` (from the previous page), at most `limit` items.
#[derive(Debug, Clone, Default)]
pub struct PageRequest {
    pub cursor: Option<String>,
    pub limit: Option<u32>,
}

pub const DEFAULT_PAGE_SIZE: u32 = 50;
pub const MAX_PAGE_SIZE: u32 = 500;

impl PageRequest {
    /// The page size to use, clamped to 1..=MAX_PAGE_SIZE.
    pub fn size(&self) -> u32 {
        self.limit
            .unwrap_or(DEFAULT_PAGE_SIZE)
            .clamp(1, MAX_PAGE_SIZE)
    }
}

/// One page of a list; `next_cursor` is `None` on the last page.
#[derive(Debug, Clone, Serialize)]
pub struct Page<T> {
    pub items: Vec<T>,
    pub next_cursor: Option<String>,
}

impl<T> Page<T> {
    /// Builds a page from `size + 1` fetched rows: the extra row only says
    /// that there is more, and the cursor is made from the last row kept.
    pub(crate) fn from_rows(mut rows: Vec<T>, size: u32, cursor_of: impl Fn(&T) -> String) -> Self {
        let more = rows.len() > size as usize;
        rows.truncate(size as usize);
        let next_cursor = if more {
            rows.last().map(cursor_of)
        } else {
            None
        };
        Page {
            items: rows,
            next_cursor,
        }
    }

    pub fn map<U>(self, f: impl FnMut(T) -> U) -> Page<U> {
        Page {
            items: self.items.into_iter().map(f).collect(),
            next_cursor: self.next_cursor,
        }
    }
}

/// Splits a `"<number>:<id>"` cursor, as used by lists ordered by a time then an id.
pub(crate) fn split_cursor(cursor: &str) -> Result<(i64, &str), crate::StorageError> {
    cursor
        .split_once(':')
        .and_then(|(n, id)| n.parse().ok().map(|n| (n, id)))
        .ok_or_else(|| crate::StorageError::invalid("cursor", "not a cursor this list handed out"))
}
