//! Undo and redo of a teacher's edits to a demonstration's annotations
//! (utterances, alignments, labels), built on the event history so they work
//! across reloads and restarts.
//!
//! Each event an undo or redo writes names the event it reverses (`undoes`).
//! Replaying an actor's events on a demonstration, oldest first, gives two
//! stacks: `done` (edits in effect) and `undone` (undo events that a redo
//! would reverse). A plain edit pushes onto `done` and clears `undone`; an
//! event reversing the top of `done` is an undo (pop, push it onto
//! `undone`); an event reversing the top of `undone` is a redo (pop, push it
//! onto `done`). Undo reverses the top of `done`, redo the top of `undone`.
//!
//! Reversing checks that nobody else changed the item since: the item's
//! latest event must be this actor's, or the undo fails as a stale revision
//! and changes nothing. A deleted row comes back with its id (and a higher
//! revision). Deleting an utterance also deletes its alignments, which an
//! undo of that delete does not bring back.

use crate::annotations::restore_row;
use crate::db::WriteTx;
use crate::types::*;
use crate::{Result, StorageError};
use serde::Serialize;
use utoipa::ToSchema;

/// Which way.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum UndoDirection {
    Undo,
    Redo,
}

/// What an undo or redo did.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct UndoReport {
    pub direction: UndoDirection,
    /// The event reversed.
    pub reversed_seq: i64,
    pub entity: String,
    pub entity_id: String,
    /// What the reversal did to the item: created it again, changed it back, or deleted it.
    pub action: EventAction,
}

const UNDOABLE: [&str; 3] = ["utterance", "alignment", "label"];

#[derive(sqlx::FromRow)]
struct Row {
    seq: i64,
    entity: String,
    entity_id: String,
    action: EventAction,
    before: Option<String>,
    after: Option<String>,
    undoes: Option<i64>,
}

fn parse<T: serde::de::DeserializeOwned>(json: &Option<String>, what: &str) -> Result<T> {
    json.as_deref()
        .and_then(|s| serde_json::from_str(s).ok())
        .ok_or_else(|| StorageError::invalid("event", format!("the event has no readable {what}")))
}

fn revision_of(json: &Option<String>) -> Result<i64> {
    let v: serde_json::Value = parse(json, "after")?;
    v["revision"]
        .as_i64()
        .ok_or_else(|| StorageError::invalid("event", "the event's entity has no revision"))
}

impl WriteTx {
    /// Undoes (or redoes) this transaction's actor's last edit on the
    /// demonstration's annotations; `None` when there is nothing to undo (redo).
    pub async fn undo(
        &mut self,
        demonstration_id: &str,
        direction: UndoDirection,
    ) -> Result<Option<UndoReport>> {
        let rows: Vec<Row> = sqlx::query_as(
            "SELECT seq, entity, entity_id, action, before, after, undoes FROM event
             WHERE demonstration_id = ? AND actor = ? AND entity IN ('utterance', 'alignment', 'label')
             ORDER BY seq",
        )
        .bind(demonstration_id)
        .bind(&self.actor)
        .fetch_all(&mut *self.tx)
        .await?;
        let (mut done, mut undone): (Vec<usize>, Vec<usize>) = (Vec::new(), Vec::new());
        let index_of = |seq: i64| rows.iter().position(|r| r.seq == seq);
        for (i, r) in rows.iter().enumerate() {
            match r.undoes.and_then(index_of) {
                Some(t) if done.last() == Some(&t) => {
                    done.pop();
                    undone.push(i);
                }
                Some(t) if undone.last() == Some(&t) => {
                    undone.pop();
                    done.push(i);
                }
                // An edit, or a reversal out of order (from before this scheme): an edit.
                _ => {
                    done.push(i);
                    undone.clear();
                }
            }
        }
        let target = match direction {
            UndoDirection::Undo => done.last(),
            UndoDirection::Redo => undone.last(),
        };
        let Some(&t) = target else {
            return Ok(None);
        };
        let ev = &rows[t];
        debug_assert!(UNDOABLE.contains(&ev.entity.as_str()));
        self.undoes = Some(ev.seq);
        let action = self.reverse(ev).await;
        self.undoes = None;
        Ok(Some(UndoReport {
            direction,
            reversed_seq: ev.seq,
            entity: ev.entity.clone(),
            entity_id: ev.entity_id.clone(),
            action: action?,
        }))
    }

    /// The revision the item is at now, if nobody but this actor touched it
    /// since `ev` (this actor's later events on it are reversals already on
    /// the stacks); a stale-revision error naming someone else's change otherwise.
    async fn revision_to_reverse(&mut self, ev: &Row) -> Result<i64> {
        let table = match ev.entity.as_str() {
            "utterance" => "utterance",
            "alignment" => "alignment",
            _ => "label",
        };
        let latest: (String, Option<String>) = sqlx::query_as(
            "SELECT actor, after FROM event WHERE entity = ? AND entity_id = ? ORDER BY seq DESC LIMIT 1",
        )
        .bind(&ev.entity)
        .bind(&ev.entity_id)
        .fetch_one(&mut *self.tx)
        .await?;
        let current: Option<(i64,)> =
            sqlx::query_as(&format!("SELECT revision FROM {table} WHERE id = ?"))
                .bind(&ev.entity_id)
                .fetch_optional(&mut *self.tx)
                .await?;
        let Some((current,)) = current else {
            return Err(StorageError::not_found(table, &ev.entity_id));
        };
        if latest.0 != self.actor {
            return Err(StorageError::StaleRevision {
                entity: table,
                id: ev.entity_id.clone(),
                expected: revision_of(&ev.after).unwrap_or(current),
                current,
            });
        }
        Ok(current)
    }

    /// Applies the opposite of event `ev`; returns what that did.
    async fn reverse(&mut self, ev: &Row) -> Result<EventAction> {
        let id = ev.entity_id.as_str();
        match ev.action {
            EventAction::Create => {
                let revision = self.revision_to_reverse(ev).await?;
                match ev.entity.as_str() {
                    "utterance" => self.delete_utterance(id, revision).await?,
                    "alignment" => self.delete_alignment(id, revision).await?,
                    _ => self.delete_label(id, revision).await?,
                }
                Ok(EventAction::Delete)
            }
            EventAction::Update => {
                let revision = self.revision_to_reverse(ev).await?;
                match ev.entity.as_str() {
                    "utterance" => {
                        let b: Utterance = parse(&ev.before, "before")?;
                        let patch = UtterancePatch {
                            start_ms: Some(b.start_ms),
                            end_ms: Some(b.end_ms),
                            text: Some(b.text),
                            speaker: Some(b.speaker),
                            verb_frame: Some(b.verb_frame),
                            proposed: Some(b.proposed),
                        };
                        self.update_utterance(id, revision, patch).await?;
                    }
                    "alignment" => {
                        let b: Alignment = parse(&ev.before, "before")?;
                        let patch = AlignmentPatch {
                            start_index: Some(b.start_index),
                            end_index: Some(b.end_index),
                        };
                        self.update_alignment(id, revision, patch).await?;
                    }
                    _ => {
                        let b: Label = parse(&ev.before, "before")?;
                        let patch = LabelPatch {
                            tier: Some(b.tier),
                            start: Some(b.start),
                            end: Some(b.end),
                            value: Some(b.value),
                        };
                        self.update_label(id, revision, patch).await?;
                    }
                }
                Ok(EventAction::Update)
            }
            EventAction::Delete => {
                let before: serde_json::Value = parse(&ev.before, "before")?;
                restore_row(self, &ev.entity, before).await?;
                Ok(EventAction::Create)
            }
        }
    }
}
