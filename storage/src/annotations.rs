//! What teachers and models say about a demonstration: utterances (with their
//! verb frames), alignments of utterances to state spans, and label tiers.

use crate::columns::{ALIGNMENT, LABEL, UTTERANCE};
use crate::db::{WriteTx, limit_len, new_id, now, require_name};
use crate::demonstrations::live_demonstration;
use crate::page::{Page, PageRequest, split_cursor};
use crate::types::*;
use crate::versioned::Versioned;
use crate::{Result, StorageError, Store};
use sqlx::SqliteConnection;
use taskstudio_learn::VerbFrame;

/// The longest utterance text or label value, in characters.
pub const MAX_TEXT: usize = 10_000;

#[derive(sqlx::FromRow)]
pub(crate) struct UtteranceRow {
    id: String,
    demonstration_id: String,
    start_ms: i64,
    end_ms: i64,
    text: String,
    speaker: String,
    source: UtteranceSource,
    verb_frame: Option<String>,
    proposed: bool,
    revision: i64,
    created_at: Timestamp,
    updated_at: Timestamp,
}

impl From<UtteranceRow> for Utterance {
    fn from(r: UtteranceRow) -> Self {
        Utterance {
            id: r.id,
            demonstration_id: r.demonstration_id,
            start_ms: r.start_ms,
            end_ms: r.end_ms,
            text: r.text,
            speaker: r.speaker,
            source: r.source,
            verb_frame: r.verb_frame.and_then(|s| serde_json::from_str(&s).ok()),
            proposed: r.proposed,
            revision: r.revision,
            created_at: r.created_at,
            updated_at: r.updated_at,
        }
    }
}

// Children of a deleted demonstration (or project) are not found either.
pub(crate) const LIVE_DEMONSTRATION: &str =
    "JOIN demonstration d ON d.id = x.demonstration_id AND d.deleted_at IS NULL
     JOIN project p ON p.id = d.project_id AND p.deleted_at IS NULL";

pub(crate) fn check_span(start_field: &str, start: i64, end_field: &str, end: i64) -> Result<()> {
    if start < 0 {
        return Err(StorageError::invalid(start_field, "must not be negative"));
    }
    if end < start {
        return Err(StorageError::invalid(
            end_field,
            format!("must not be before {start_field}"),
        ));
    }
    Ok(())
}

pub(crate) async fn fetch_utterance(conn: &mut SqliteConnection, id: &str) -> Result<Utterance> {
    let row: Option<UtteranceRow> = sqlx::query_as(&format!(
        "SELECT {} FROM utterance x {LIVE_DEMONSTRATION} WHERE x.id = ?1",
        UTTERANCE.columns_of("x")
    ))
    .bind(id)
    .fetch_optional(conn)
    .await?;
    row.map(Utterance::from)
        .ok_or_else(|| StorageError::not_found("utterance", id))
}

pub(crate) async fn fetch_alignment(conn: &mut SqliteConnection, id: &str) -> Result<Alignment> {
    sqlx::query_as(&format!(
        "SELECT {} FROM alignment x {LIVE_DEMONSTRATION} WHERE x.id = ?1",
        ALIGNMENT.columns_of("x")
    ))
    .bind(id)
    .fetch_optional(conn)
    .await?
    .ok_or_else(|| StorageError::not_found("alignment", id))
}

pub(crate) async fn fetch_label(conn: &mut SqliteConnection, id: &str) -> Result<Label> {
    sqlx::query_as(&format!(
        "SELECT {} FROM label x {LIVE_DEMONSTRATION} WHERE x.id = ?1",
        LABEL.columns_of("x")
    ))
    .bind(id)
    .fetch_optional(conn)
    .await?
    .ok_or_else(|| StorageError::not_found("label", id))
}

pub(crate) fn frame_json(frame: &Option<VerbFrame>) -> Option<String> {
    frame.as_ref().and_then(|f| serde_json::to_string(f).ok())
}

impl Store {
    pub async fn utterance(&self, id: &str) -> Result<Utterance> {
        fetch_utterance(&mut *self.read.acquire().await?, id).await
    }

    /// A demonstration's utterances ordered by start time.
    pub async fn utterances(
        &self,
        demonstration_id: &str,
        filter: &UtteranceFilter,
        page: &PageRequest,
    ) -> Result<Page<Utterance>> {
        let mut conn = self.read.acquire().await?;
        live_demonstration(&mut conn, demonstration_id).await?;
        let size = page.size();
        let (after_ms, after_id) = match &page.cursor {
            Some(c) => {
                let (ms, id) = split_cursor(c)?;
                (Some(ms), Some(id.to_string()))
            }
            None => (None, None),
        };
        let rows: Vec<UtteranceRow> = sqlx::query_as(&format!(
            "SELECT {} FROM utterance WHERE demonstration_id = ?1
               AND (?2 IS NULL OR start_ms > ?2 OR (start_ms = ?2 AND id > ?3))
               AND (?4 IS NULL OR end_ms >= ?4) AND (?5 IS NULL OR start_ms <= ?5) AND (?6 IS NULL OR speaker = ?6)
             ORDER BY start_ms, id LIMIT ?7",
            UTTERANCE.columns()
        ))
        .bind(demonstration_id)
        .bind(after_ms)
        .bind(&after_id)
        .bind(filter.from_ms)
        .bind(filter.to_ms)
        .bind(&filter.speaker)
        .bind(size as i64 + 1)
        .fetch_all(&mut *conn)
        .await?;
        let items = rows.into_iter().map(Utterance::from).collect();
        Ok(Page::from_rows(items, size, |u: &Utterance| {
            format!("{}:{}", u.start_ms, u.id)
        }))
    }

    pub async fn alignment(&self, id: &str) -> Result<Alignment> {
        fetch_alignment(&mut *self.read.acquire().await?, id).await
    }

    /// A demonstration's alignments ordered by their first state.
    pub async fn alignments(
        &self,
        demonstration_id: &str,
        page: &PageRequest,
    ) -> Result<Page<Alignment>> {
        let mut conn = self.read.acquire().await?;
        live_demonstration(&mut conn, demonstration_id).await?;
        let size = page.size();
        let (after, after_id) = match &page.cursor {
            Some(c) => {
                let (n, id) = split_cursor(c)?;
                (Some(n), Some(id.to_string()))
            }
            None => (None, None),
        };
        let rows: Vec<Alignment> = sqlx::query_as(&format!(
            "SELECT {} FROM alignment WHERE demonstration_id = ?1
               AND (?2 IS NULL OR start_index > ?2 OR (start_index = ?2 AND id > ?3))
             ORDER BY start_index, id LIMIT ?4",
            ALIGNMENT.columns()
        ))
        .bind(demonstration_id)
        .bind(after)
        .bind(&after_id)
        .bind(size as i64 + 1)
        .fetch_all(&mut *conn)
        .await?;
        Ok(Page::from_rows(rows, size, |a| {
            format!("{}:{}", a.start_index, a.id)
        }))
    }

    pub async fn label(&self, id: &str) -> Result<Label> {
        fetch_label(&mut *self.read.acquire().await?, id).await
    }

    /// A demonstration's labels ordered by tier, then start; `tier` filters.
    pub async fn labels(
        &self,
        demonstration_id: &str,
        tier: Option<&str>,
        page: &PageRequest,
    ) -> Result<Page<Label>> {
        let mut conn = self.read.acquire().await?;
        live_demonstration(&mut conn, demonstration_id).await?;
        let size = page.size();
        // The cursor is "<start>:<id>" within one tier, prefixed by the tier.
        let (after_tier, after_start, after_id) = match &page.cursor {
            Some(c) => {
                let (tier, rest) = c.split_once('\u{1f}').ok_or_else(|| {
                    StorageError::invalid("cursor", "not a cursor this list handed out")
                })?;
                let (n, id) = split_cursor(rest)?;
                (Some(tier.to_string()), Some(n), Some(id.to_string()))
            }
            None => (None, None, None),
        };
        let rows: Vec<Label> = sqlx::query_as(&format!(
            "SELECT {} FROM label WHERE demonstration_id = ?1 AND (?2 IS NULL OR tier = ?2)
               AND (?3 IS NULL OR tier > ?3 OR (tier = ?3 AND (start > ?4 OR (start = ?4 AND id > ?5))))
             ORDER BY tier, start, id LIMIT ?6",
            LABEL.columns()
        ))
        .bind(demonstration_id)
        .bind(tier)
        .bind(&after_tier)
        .bind(after_start)
        .bind(&after_id)
        .bind(size as i64 + 1)
        .fetch_all(&mut *conn)
        .await?;
        Ok(Page::from_rows(rows, size, |l| {
            format!("{}\u{1f}{}:{}", l.tier, l.start, l.id)
        }))
    }
}

impl WriteTx {
    /// Deletes one row of a demonstration's part table (`utterance`,
    /// `alignment`, `label`) if the caller saw its current revision; the
    /// event keeps the row as it was.
    async fn delete_part<T: Versioned>(&mut self, id: &str, expected_revision: i64) -> Result<()> {
        let before: T = self.current(id, expected_revision).await?;
        sqlx::query(&format!("DELETE FROM {} WHERE id = ?", T::ENTITY))
            .bind(id)
            .execute(&mut *self.tx)
            .await?;
        self.deleted(id, &before).await
    }

    pub async fn create_utterance(
        &mut self,
        demonstration_id: &str,
        new: NewUtterance,
    ) -> Result<Utterance> {
        let demonstration_id = live_demonstration(&mut self.tx, demonstration_id).await?;
        check_span("start_ms", new.start_ms, "end_ms", new.end_ms)?;
        limit_len("text", &new.text, MAX_TEXT)?;
        limit_len("speaker", &new.speaker, 500)?;
        let id = new_id();
        let t = now();
        sqlx::query(&UTTERANCE.insert_new())
            .bind(&id)
            .bind(&demonstration_id)
            .bind(new.start_ms)
            .bind(new.end_ms)
            .bind(&new.text)
            .bind(new.speaker.trim())
            .bind(new.source)
            .bind(frame_json(&new.verb_frame))
            .bind(new.proposed)
            .bind(t)
            .execute(&mut *self.tx)
            .await?;
        let u = fetch_utterance(&mut self.tx, &id).await?;
        self.record_child(
            &demonstration_id,
            "utterance",
            &id,
            EventAction::Create,
            None,
            Some(&u),
        )
        .await?;
        Ok(u)
    }

    pub async fn update_utterance(
        &mut self,
        id: &str,
        expected_revision: i64,
        patch: UtterancePatch,
    ) -> Result<Utterance> {
        let before: Utterance = self.current(id, expected_revision).await?;
        let start_ms = patch.start_ms.unwrap_or(before.start_ms);
        let end_ms = patch.end_ms.unwrap_or(before.end_ms);
        check_span("start_ms", start_ms, "end_ms", end_ms)?;
        let text = patch.text.unwrap_or_else(|| before.text.clone());
        let speaker = patch
            .speaker
            .map(|s| s.trim().to_string())
            .unwrap_or_else(|| before.speaker.clone());
        limit_len("text", &text, MAX_TEXT)?;
        limit_len("speaker", &speaker, 500)?;
        let frame = patch
            .verb_frame
            .unwrap_or_else(|| before.verb_frame.clone());
        let proposed = patch.proposed.unwrap_or(before.proposed);
        sqlx::query(
            "UPDATE utterance SET start_ms = ?, end_ms = ?, text = ?, speaker = ?, verb_frame = ?,
               proposed = ?, revision = revision + 1, updated_at = ? WHERE id = ?",
        )
        .bind(start_ms)
        .bind(end_ms)
        .bind(&text)
        .bind(&speaker)
        .bind(frame_json(&frame))
        .bind(proposed)
        .bind(now())
        .bind(id)
        .execute(&mut *self.tx)
        .await?;
        self.updated(id, &before).await
    }

    /// Deletes an utterance and (by cascade) its alignments; the event keeps the row.
    pub async fn delete_utterance(&mut self, id: &str, expected_revision: i64) -> Result<()> {
        self.delete_part::<Utterance>(id, expected_revision).await
    }

    /// Checks an alignment's indices against the stream's length, when the stream exists.
    async fn check_alignment(
        &mut self,
        demonstration_id: &str,
        stream: &str,
        start: i64,
        end: i64,
    ) -> Result<()> {
        check_span("start_index", start, "end_index", end)?;
        let n: Option<(i64,)> =
            sqlx::query_as("SELECT n_samples FROM stream WHERE demonstration_id = ? AND name = ?")
                .bind(demonstration_id)
                .bind(stream)
                .fetch_optional(&mut *self.tx)
                .await?;
        if let Some((n,)) = n
            && end >= n
        {
            return Err(StorageError::invalid(
                "end_index",
                format!(
                    "stream {stream} has {n} samples, so indices run 0..={}",
                    n - 1
                ),
            ));
        }
        Ok(())
    }

    pub async fn create_alignment(
        &mut self,
        demonstration_id: &str,
        new: NewAlignment,
    ) -> Result<Alignment> {
        let demonstration_id = live_demonstration(&mut self.tx, demonstration_id).await?;
        let u = fetch_utterance(&mut self.tx, &new.utterance_id)
            .await
            .map_err(|e| match e {
                StorageError::NotFound { .. } => {
                    StorageError::invalid("utterance_id", "no such utterance")
                }
                e => e,
            })?;
        if u.demonstration_id != demonstration_id {
            return Err(StorageError::invalid(
                "utterance_id",
                "the utterance belongs to another demonstration",
            ));
        }
        let stream = require_name("stream", &new.stream)?;
        self.check_alignment(&demonstration_id, &stream, new.start_index, new.end_index)
            .await?;
        let id = new_id();
        let t = now();
        sqlx::query(&ALIGNMENT.insert_new())
            .bind(&id)
            .bind(&demonstration_id)
            .bind(&new.utterance_id)
            .bind(&stream)
            .bind(new.start_index)
            .bind(new.end_index)
            .bind(require_name("source", &new.source)?)
            .bind(t)
            .execute(&mut *self.tx)
            .await?;
        let a = fetch_alignment(&mut self.tx, &id).await?;
        self.record_child(
            &demonstration_id,
            "alignment",
            &id,
            EventAction::Create,
            None,
            Some(&a),
        )
        .await?;
        Ok(a)
    }

    pub async fn update_alignment(
        &mut self,
        id: &str,
        expected_revision: i64,
        patch: AlignmentPatch,
    ) -> Result<Alignment> {
        let before: Alignment = self.current(id, expected_revision).await?;
        let start = patch.start_index.unwrap_or(before.start_index);
        let end = patch.end_index.unwrap_or(before.end_index);
        self.check_alignment(&before.demonstration_id, &before.stream, start, end)
            .await?;
        sqlx::query(
            "UPDATE alignment SET start_index = ?, end_index = ?, revision = revision + 1, updated_at = ? WHERE id = ?",
        )
        .bind(start)
        .bind(end)
        .bind(now())
        .bind(id)
        .execute(&mut *self.tx)
        .await?;
        self.updated(id, &before).await
    }

    pub async fn delete_alignment(&mut self, id: &str, expected_revision: i64) -> Result<()> {
        self.delete_part::<Alignment>(id, expected_revision).await
    }

    pub async fn create_label(&mut self, demonstration_id: &str, new: NewLabel) -> Result<Label> {
        let demonstration_id = live_demonstration(&mut self.tx, demonstration_id).await?;
        let tier = require_name("tier", &new.tier)?;
        check_span("start", new.start, "end", new.end)?;
        limit_len("value", &new.value, MAX_TEXT)?;
        let id = new_id();
        let t = now();
        sqlx::query(&LABEL.insert_new())
            .bind(&id)
            .bind(&demonstration_id)
            .bind(&tier)
            .bind(new.unit)
            .bind(new.start)
            .bind(new.end)
            .bind(&new.value)
            .bind(require_name("source", &new.source)?)
            .bind(t)
            .execute(&mut *self.tx)
            .await?;
        let l = fetch_label(&mut self.tx, &id).await?;
        self.record_child(
            &demonstration_id,
            "label",
            &id,
            EventAction::Create,
            None,
            Some(&l),
        )
        .await?;
        Ok(l)
    }

    pub async fn update_label(
        &mut self,
        id: &str,
        expected_revision: i64,
        patch: LabelPatch,
    ) -> Result<Label> {
        let before: Label = self.current(id, expected_revision).await?;
        let tier = match &patch.tier {
            Some(t) => require_name("tier", t)?,
            None => before.tier.clone(),
        };
        let start = patch.start.unwrap_or(before.start);
        let end = patch.end.unwrap_or(before.end);
        check_span("start", start, "end", end)?;
        let value = patch.value.unwrap_or_else(|| before.value.clone());
        limit_len("value", &value, MAX_TEXT)?;
        sqlx::query(
            "UPDATE label SET tier = ?, start = ?, end = ?, value = ?, revision = revision + 1, updated_at = ? WHERE id = ?",
        )
        .bind(&tier)
        .bind(start)
        .bind(end)
        .bind(&value)
        .bind(now())
        .bind(id)
        .execute(&mut *self.tx)
        .await?;
        self.updated(id, &before).await
    }

    pub async fn delete_label(&mut self, id: &str, expected_revision: i64) -> Result<()> {
        self.delete_part::<Label>(id, expected_revision).await
    }
}

/// Puts back a deleted utterance, alignment or label (`before` is its JSON
/// as the delete event kept it) with its id and the next revision, and
/// records the re-creation. For undo.
pub(crate) async fn restore_row(
    tx: &mut WriteTx,
    entity: &str,
    before: serde_json::Value,
) -> Result<()> {
    let bad = |e: serde_json::Error| StorageError::invalid("event", e.to_string());
    match entity {
        "utterance" => {
            let u: Utterance = serde_json::from_value(before).map_err(bad)?;
            sqlx::query(&UTTERANCE.insert(&[]))
                .bind(&u.id)
                .bind(&u.demonstration_id)
                .bind(u.start_ms)
                .bind(u.end_ms)
                .bind(&u.text)
                .bind(&u.speaker)
                .bind(u.source)
                .bind(frame_json(&u.verb_frame))
                .bind(u.proposed)
                .bind(u.revision + 1)
                .bind(u.created_at)
                .bind(now())
                .execute(&mut *tx.tx)
                .await
                .map_err(|e| restore_failed("utterance", &u.id, e))?;
            let after = fetch_utterance(&mut tx.tx, &u.id).await?;
            tx.record_child(
                &u.demonstration_id,
                "utterance",
                &u.id,
                EventAction::Create,
                None,
                Some(&after),
            )
            .await
        }
        "alignment" => {
            let a: Alignment = serde_json::from_value(before).map_err(bad)?;
            sqlx::query(&ALIGNMENT.insert(&[]))
                .bind(&a.id)
                .bind(&a.demonstration_id)
                .bind(&a.utterance_id)
                .bind(&a.stream)
                .bind(a.start_index)
                .bind(a.end_index)
                .bind(&a.source)
                .bind(a.revision + 1)
                .bind(a.created_at)
                .bind(now())
                .execute(&mut *tx.tx)
                .await
                .map_err(|e| restore_failed("alignment", &a.id, e))?;
            let after = fetch_alignment(&mut tx.tx, &a.id).await?;
            tx.record_child(
                &a.demonstration_id,
                "alignment",
                &a.id,
                EventAction::Create,
                None,
                Some(&after),
            )
            .await
        }
        _ => {
            let l: Label = serde_json::from_value(before).map_err(bad)?;
            sqlx::query(&LABEL.insert(&[]))
                .bind(&l.id)
                .bind(&l.demonstration_id)
                .bind(&l.tier)
                .bind(l.unit)
                .bind(l.start)
                .bind(l.end)
                .bind(&l.value)
                .bind(&l.source)
                .bind(l.revision + 1)
                .bind(l.created_at)
                .bind(now())
                .execute(&mut *tx.tx)
                .await
                .map_err(|e| restore_failed("label", &l.id, e))?;
            let after = fetch_label(&mut tx.tx, &l.id).await?;
            tx.record_child(
                &l.demonstration_id,
                "label",
                &l.id,
                EventAction::Create,
                None,
                Some(&after),
            )
            .await
        }
    }
}

/// A restore that SQLite refused: the id came back meanwhile, or what the
/// row belonged to (its utterance, its demonstration) is gone.
fn restore_failed(entity: &'static str, id: &str, e: sqlx::Error) -> StorageError {
    StorageError::invalid(
        entity,
        format!(
            "{entity} {id} cannot be put back (it exists again, or what it belonged to was deleted): {e}"
        ),
    )
}
