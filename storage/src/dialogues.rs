//! Parses of demonstrations by models, and the correction dialogues about
//! them: a dialogue's turns, each with the labelled edits it applied (their
//! event seqs are the provenance), and the dialogue's state (granularity,
//! last question) as JSON the server owns.

use crate::columns::PARSE;
use crate::db::{WriteTx, new_id, now};
use crate::events::Scope;
use crate::types::EventAction;
use crate::{Result, StorageError, Store};
use chrono::{DateTime, Utc};
use serde::{Deserialize, Serialize};
use sqlx::SqliteConnection;
use utoipa::ToSchema;

/// A stored parse: the server's JSON description of the parse tree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct StoredParse {
    pub id: String,
    pub demonstration_id: String,
    pub model_id: String,
    pub job_id: Option<String>,
    #[schema(value_type = Object)]
    pub result: serde_json::Value,
    pub created_at: DateTime<Utc>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct DialogueTurn {
    pub seq: i64,
    /// `studio` or `teacher`.
    pub speaker: String,
    pub text: String,
    /// The edits this turn applied, with their event seqs.
    #[schema(value_type = Vec<TurnEdit>)]
    pub edits: serde_json::Value,
    pub created_at: DateTime<Utc>,
}

/// One change a teacher's turn made: a label created by a correction, or a
/// change undone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct TurnEdit {
    /// `confirm`, `relabel`, `reject`, `split`, `merge`, `name` or `undo`.
    pub act: String,
    /// The label made (for an undo: the entity whose change was undone).
    pub label_id: String,
    /// The label's tier; for an undo, the kind of entity undone.
    pub tier: String,
    /// The label's value (empty for an undo).
    pub value: String,
    /// The key-state span `[i, j]` of the label (null for an undo).
    #[schema(required)]
    pub state_span: Option<(i64, i64)>,
    /// The event that recorded it (for an undo: the event reversed).
    #[schema(required)]
    pub event_seq: Option<i64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Dialogue {
    pub id: String,
    pub demonstration_id: String,
    pub model_id: String,
    /// `open` or `closed`.
    pub status: String,
    #[schema(value_type = Object)]
    pub state: serde_json::Value,
    pub turns: Vec<DialogueTurn>,
    pub created_at: DateTime<Utc>,
    pub updated_at: DateTime<Utc>,
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s).unwrap_or(serde_json::Value::Null)
}

fn parse_by_id() -> String {
    format!("SELECT {} FROM parse WHERE id = ?1", PARSE.columns())
}

type ParseRow = (
    String,
    String,
    String,
    Option<String>,
    String,
    crate::Timestamp,
);

fn parse_of(r: ParseRow) -> StoredParse {
    StoredParse {
        id: r.0,
        demonstration_id: r.1,
        model_id: r.2,
        job_id: r.3,
        result: json(&r.4),
        created_at: r.5,
    }
}

async fn fetch_dialogue(conn: &mut SqliteConnection, id: &str) -> Result<Dialogue> {
    let row: Option<(
        String,
        String,
        String,
        String,
        String,
        crate::Timestamp,
        crate::Timestamp,
    )> = sqlx::query_as(
        "SELECT id, demonstration_id, model_id, status, state, created_at, updated_at
             FROM dialogue WHERE id = ?",
    )
    .bind(id)
    .fetch_optional(&mut *conn)
    .await?;
    let r = row.ok_or_else(|| StorageError::not_found("dialogue", id))?;
    let turns: Vec<(i64, String, String, String, crate::Timestamp)> = sqlx::query_as(
        "SELECT seq, speaker, text, edits, created_at FROM dialogue_turn
         WHERE dialogue_id = ? ORDER BY seq",
    )
    .bind(id)
    .fetch_all(&mut *conn)
    .await?;
    Ok(Dialogue {
        id: r.0,
        demonstration_id: r.1,
        model_id: r.2,
        status: r.3,
        state: json(&r.4),
        created_at: r.5,
        updated_at: r.6,
        turns: turns
            .into_iter()
            .map(|t| DialogueTurn {
                seq: t.0,
                speaker: t.1,
                text: t.2,
                edits: json(&t.3),
                created_at: t.4,
            })
            .collect(),
    })
}

impl Store {
    pub async fn parse(&self, id: &str) -> Result<StoredParse> {
        let row: Option<ParseRow> = sqlx::query_as(&parse_by_id())
            .bind(id)
            .fetch_optional(&self.read)
            .await?;
        row.map(parse_of)
            .ok_or_else(|| StorageError::not_found("parse", id))
    }

    /// A demonstration's parses by models of `model_kind` (`aog`, `scfg`),
    /// newest first (at most `limit`).
    pub async fn parses(
        &self,
        demonstration_id: &str,
        model_kind: &str,
        limit: i64,
    ) -> Result<Vec<StoredParse>> {
        let rows: Vec<ParseRow> = sqlx::query_as(&format!(
            "SELECT {} FROM parse p JOIN model m ON m.id = p.model_id
             WHERE p.demonstration_id = ?1 AND m.kind = ?2
             ORDER BY p.created_at DESC, p.id DESC LIMIT ?3",
            PARSE.columns_of("p")
        ))
        .bind(demonstration_id)
        .bind(model_kind)
        .bind(limit)
        .fetch_all(&self.read)
        .await?;
        Ok(rows.into_iter().map(parse_of).collect())
    }

    /// The newest parse by `model_id` of every live demonstration of the
    /// project that has one, by demonstration name.
    pub async fn latest_parses(
        &self,
        project_id: &str,
        model_id: &str,
    ) -> Result<Vec<StoredParse>> {
        let rows: Vec<ParseRow> = sqlx::query_as(&format!(
            "SELECT {} FROM (
                 SELECT {}, d.name,
                        ROW_NUMBER() OVER (PARTITION BY p.demonstration_id
                                           ORDER BY p.created_at DESC, p.id DESC) AS newest
                 FROM parse p JOIN demonstration d ON d.id = p.demonstration_id
                 WHERE d.project_id = ?1 AND d.deleted_at IS NULL AND p.model_id = ?2)
             WHERE newest = 1 ORDER BY name, id",
            PARSE.columns(),
            PARSE.columns_of("p")
        ))
        .bind(project_id)
        .bind(model_id)
        .fetch_all(&self.read)
        .await?;
        Ok(rows.into_iter().map(parse_of).collect())
    }

    pub async fn dialogue(&self, id: &str) -> Result<Dialogue> {
        fetch_dialogue(&mut *self.read.acquire().await?, id).await
    }

    /// A demonstration's dialogues, newest first (at most `limit`).
    pub async fn dialogues(&self, demonstration_id: &str, limit: i64) -> Result<Vec<Dialogue>> {
        let ids: Vec<(String,)> = sqlx::query_as(
            "SELECT id FROM dialogue WHERE demonstration_id = ?
             ORDER BY created_at DESC, id DESC LIMIT ?",
        )
        .bind(demonstration_id)
        .bind(limit)
        .fetch_all(&self.read)
        .await?;
        let mut conn = self.read.acquire().await?;
        let mut out = Vec::new();
        for (id,) in ids {
            out.push(fetch_dialogue(&mut conn, &id).await?);
        }
        Ok(out)
    }
}

impl WriteTx {
    pub async fn create_parse(
        &mut self,
        demonstration_id: &str,
        model_id: &str,
        job_id: Option<&str>,
        result: &serde_json::Value,
    ) -> Result<StoredParse> {
        let id = new_id();
        sqlx::query(&PARSE.insert(&[]))
            .bind(&id)
            .bind(demonstration_id)
            .bind(model_id)
            .bind(job_id)
            .bind(result.to_string())
            .bind(now())
            .execute(&mut *self.tx)
            .await?;
        let row: ParseRow = sqlx::query_as(&parse_by_id())
            .bind(&id)
            .fetch_one(&mut *self.tx)
            .await?;
        let parse = parse_of(row);
        let scope = Scope {
            project_id: None,
            demonstration_id: Some(demonstration_id),
        };
        let summary = serde_json::json!({"id": id, "model_id": model_id, "job_id": job_id});
        self.record(
            scope,
            "parse",
            &id,
            EventAction::Create,
            None,
            Some(&summary),
        )
        .await?;
        Ok(parse)
    }

    pub async fn create_dialogue(
        &mut self,
        demonstration_id: &str,
        model_id: &str,
        state: &serde_json::Value,
    ) -> Result<Dialogue> {
        let id = new_id();
        let at = now();
        sqlx::query(
            "INSERT INTO dialogue (id, demonstration_id, model_id, status, state, created_at, updated_at)
             VALUES (?1, ?2, ?3, 'open', ?4, ?5, ?5)",
        )
        .bind(&id)
        .bind(demonstration_id)
        .bind(model_id)
        .bind(state.to_string())
        .bind(at)
        .execute(&mut *self.tx)
        .await?;
        let scope = Scope {
            project_id: None,
            demonstration_id: Some(demonstration_id),
        };
        let summary = serde_json::json!({"id": id, "model_id": model_id});
        self.record(
            scope,
            "dialogue",
            &id,
            EventAction::Create,
            None,
            Some(&summary),
        )
        .await?;
        fetch_dialogue(&mut self.tx, &id).await
    }

    /// Appends a turn; returns its seq.
    pub async fn add_turn(
        &mut self,
        dialogue_id: &str,
        speaker: &str,
        text: &str,
        edits: &serde_json::Value,
    ) -> Result<i64> {
        let (seq,): (i64,) = sqlx::query_as(
            "SELECT COALESCE(MAX(seq), 0) + 1 FROM dialogue_turn WHERE dialogue_id = ?",
        )
        .bind(dialogue_id)
        .fetch_one(&mut *self.tx)
        .await?;
        sqlx::query(
            "INSERT INTO dialogue_turn (dialogue_id, seq, speaker, text, edits, created_at)
             VALUES (?, ?, ?, ?, ?, ?)",
        )
        .bind(dialogue_id)
        .bind(seq)
        .bind(speaker)
        .bind(text)
        .bind(edits.to_string())
        .bind(now())
        .execute(&mut *self.tx)
        .await?;
        Ok(seq)
    }

    /// Sets a turn's edits (known only after the turn's seq named their source).
    pub async fn set_turn_edits(
        &mut self,
        dialogue_id: &str,
        seq: i64,
        edits: &serde_json::Value,
    ) -> Result<()> {
        sqlx::query("UPDATE dialogue_turn SET edits = ? WHERE dialogue_id = ? AND seq = ?")
            .bind(edits.to_string())
            .bind(dialogue_id)
            .bind(seq)
            .execute(&mut *self.tx)
            .await?;
        Ok(())
    }

    /// Stores a dialogue's state and status.
    pub async fn update_dialogue(
        &mut self,
        id: &str,
        status: &str,
        state: &serde_json::Value,
    ) -> Result<Dialogue> {
        sqlx::query("UPDATE dialogue SET status = ?, state = ?, updated_at = ? WHERE id = ?")
            .bind(status)
            .bind(state.to_string())
            .bind(now())
            .bind(id)
            .execute(&mut *self.tx)
            .await?;
        fetch_dialogue(&mut self.tx, id).await
    }

    /// The newest event seq about an entity (the provenance of an edit).
    pub async fn last_event_seq(&mut self, entity_id: &str) -> Result<Option<i64>> {
        let (seq,): (Option<i64>,) =
            sqlx::query_as("SELECT MAX(seq) FROM event WHERE entity_id = ?")
                .bind(entity_id)
                .fetch_one(&mut *self.tx)
                .await?;
        Ok(seq)
    }
}
