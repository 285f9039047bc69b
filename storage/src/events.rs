//! The event history: one row per change, written inside the change's own
//! transaction, holding the entity as it was before and after.

use crate::db::{WriteTx, now};
use crate::page::{Page, PageRequest};
use crate::types::{Event, EventAction, Timestamp};
use crate::{Result, StorageError, Store};
use serde::Serialize;

/// Where an event belongs, so histories can be read per project or demonstration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scope<'a> {
    pub project_id: Option<&'a str>,
    pub demonstration_id: Option<&'a str>,
}

#[derive(sqlx::FromRow)]
struct EventRow {
    seq: i64,
    at: Timestamp,
    actor: String,
    entity: String,
    entity_id: String,
    action: EventAction,
    before: Option<String>,
    after: Option<String>,
}

impl WriteTx {
    /// Writes the event of one change. `before`/`after` are the entity's JSON.
    pub(crate) async fn record<T: Serialize>(
        &mut self,
        scope: Scope<'_>,
        entity: &str,
        entity_id: &str,
        action: EventAction,
        before: Option<&T>,
        after: Option<&T>,
    ) -> Result<()> {
        let json = |v: Option<&T>| -> Result<Option<String>> {
            v.map(serde_json::to_string)
                .transpose()
                .map_err(|e| StorageError::invalid(entity, e.to_string()))
        };
        sqlx::query(
            "INSERT INTO event (at, actor, project_id, demonstration_id, entity, entity_id, action, before, after, undoes)
             VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        )
        .bind(now())
        .bind(&self.actor)
        .bind(scope.project_id)
        .bind(scope.demonstration_id)
        .bind(entity)
        .bind(entity_id)
        .bind(action)
        .bind(json(before)?)
        .bind(json(after)?)
        .bind(self.undoes)
        .execute(&mut *self.tx)
        .await?;
        Ok(())
    }
}

impl WriteTx {
    /// Records a change to a part of a demonstration (utterance, label, …).
    pub(crate) async fn record_child<T: Serialize>(
        &mut self,
        demonstration_id: &str,
        entity: &str,
        entity_id: &str,
        action: EventAction,
        before: Option<&T>,
        after: Option<&T>,
    ) -> Result<()> {
        let (project_id,): (String,) =
            sqlx::query_as("SELECT project_id FROM demonstration WHERE id = ?")
                .bind(demonstration_id)
                .fetch_one(&mut *self.tx)
                .await?;
        let scope = Scope {
            project_id: Some(&project_id),
            demonstration_id: Some(demonstration_id),
        };
        self.record(scope, entity, entity_id, action, before, after)
            .await
    }
}

impl Store {
    /// The history of one demonstration (its own changes and its children's),
    /// oldest first unless `newest_first`.
    pub async fn demonstration_events(
        &self,
        demonstration_id: &str,
        newest_first: bool,
        page: &PageRequest,
    ) -> Result<Page<Event>> {
        let size = page.size();
        let after: Option<i64> = match &page.cursor {
            Some(c) => Some(c.parse().map_err(|_| {
                StorageError::invalid("cursor", "not a cursor this list handed out")
            })?),
            None => None,
        };
        let sql = if newest_first {
            "SELECT seq, at, actor, entity, entity_id, action, before, after FROM event
             WHERE demonstration_id = ?1 AND (?2 IS NULL OR seq < ?2) ORDER BY seq DESC LIMIT ?3"
        } else {
            "SELECT seq, at, actor, entity, entity_id, action, before, after FROM event
             WHERE demonstration_id = ?1 AND (?2 IS NULL OR seq > ?2) ORDER BY seq ASC LIMIT ?3"
        };
        let rows: Vec<EventRow> = sqlx::query_as(sql)
            .bind(demonstration_id)
            .bind(after)
            .bind(size as i64 + 1)
            .fetch_all(&self.read)
            .await?;
        let events = rows
            .into_iter()
            .map(|r| {
                let parse = |s: Option<String>| s.and_then(|s| serde_json::from_str(&s).ok());
                Event {
                    seq: r.seq,
                    at: r.at,
                    actor: r.actor,
                    entity: r.entity,
                    entity_id: r.entity_id,
                    action: r.action,
                    before: parse(r.before),
                    after: parse(r.after),
                }
            })
            .collect();
        Ok(Page::from_rows(events, size, |e| e.seq.to_string()))
    }

    /// How many events the whole database holds (for tests and diagnostics).
    pub async fn event_count(&self) -> Result<i64> {
        let (n,): (i64,) = sqlx::query_as("SELECT count(*) FROM event")
            .fetch_one(&self.read)
            .await?;
        Ok(n)
    }
}
