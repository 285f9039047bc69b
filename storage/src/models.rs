//! Learned models: immutable, versioned rows (kind, config, body, metrics, the
//! exact training data, parent). A new version is a new row; deleting is soft.

use crate::columns::MODEL;
use crate::db::{WriteTx, new_id, now, require_name};
use crate::events::Scope;
use crate::page::{Page, PageRequest};
use crate::projects::require_project;
use crate::types::{EventAction, Model, ModelSummary, NewModel};
use crate::{Result, StorageError, Store};
use sqlx::SqliteConnection;

#[derive(sqlx::FromRow)]
struct ModelRow {
    id: String,
    project_id: String,
    kind: String,
    version: i64,
    parent_id: Option<String>,
    config: String,
    body: String,
    metrics: String,
    training_data: String,
    occurrences: String,
    created_at: crate::Timestamp,
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s).unwrap_or(serde_json::Value::Null)
}

impl From<ModelRow> for Model {
    fn from(r: ModelRow) -> Self {
        Model {
            summary: ModelSummary {
                id: r.id,
                project_id: r.project_id,
                kind: r.kind,
                version: r.version,
                parent_id: r.parent_id,
                config: json(&r.config),
                metrics: json(&r.metrics),
                training_data: json(&r.training_data),
                created_at: r.created_at,
            },
            body: json(&r.body),
            occurrences: json(&r.occurrences),
        }
    }
}

async fn fetch_model(conn: &mut SqliteConnection, id: &str) -> Result<Model> {
    let row: Option<ModelRow> = sqlx::query_as(&format!(
        "SELECT {} FROM model WHERE id = ?1 AND deleted_at IS NULL",
        MODEL.columns()
    ))
    .bind(id)
    .fetch_optional(conn)
    .await?;
    row.map(Model::from)
        .ok_or_else(|| StorageError::not_found("model", id))
}

impl Store {
    pub async fn model(&self, id: &str) -> Result<Model> {
        fetch_model(&mut *self.read.acquire().await?, id).await
    }

    /// A project's models, newest first, without their bodies.
    pub async fn models(&self, project_id: &str, page: &PageRequest) -> Result<Page<ModelSummary>> {
        let mut conn = self.read.acquire().await?;
        require_project(&mut conn, project_id).await?;
        let size = page.size();
        // Without the bodies, which can be large.
        let rows: Vec<ModelRow> = sqlx::query_as(&format!(
            "SELECT {} FROM model WHERE project_id = ?1 AND deleted_at IS NULL AND (?2 IS NULL OR id < ?2)
             ORDER BY id DESC LIMIT ?3",
            MODEL.columns_with(&[("body", "''"), ("occurrences", "''")])
        ))
        .bind(project_id)
        .bind(&page.cursor)
        .bind(size as i64 + 1)
        .fetch_all(&mut *conn)
        .await?;
        let items = rows.into_iter().map(|r| Model::from(r).summary).collect();
        Ok(Page::from_rows(items, size, |m: &ModelSummary| {
            m.id.clone()
        }))
    }
}

impl WriteTx {
    /// Stores a new model as the next version of its kind in the project.
    pub async fn create_model(&mut self, project_id: &str, new: NewModel) -> Result<ModelSummary> {
        require_project(&mut self.tx, project_id).await?;
        let kind = require_name("kind", &new.kind)?;
        if let Some(parent) = &new.parent_id {
            fetch_model(&mut self.tx, parent)
                .await
                .map_err(|_| StorageError::invalid("parent_id", "no such model"))?;
        }
        let (version,): (i64,) = sqlx::query_as(
            "SELECT COALESCE(MAX(version), 0) + 1 FROM model WHERE project_id = ?1 AND kind = ?2",
        )
        .bind(project_id)
        .bind(&kind)
        .fetch_one(&mut *self.tx)
        .await?;
        let id = new_id();
        sqlx::query(&MODEL.insert(&[]))
            .bind(&id)
            .bind(project_id)
            .bind(&kind)
            .bind(version)
            .bind(&new.parent_id)
            .bind(new.config.to_string())
            .bind(new.body.to_string())
            .bind(new.metrics.to_string())
            .bind(new.training_data.to_string())
            .bind(new.occurrences.to_string())
            .bind(now())
            .execute(&mut *self.tx)
            .await?;
        let summary = fetch_model(&mut self.tx, &id).await?.summary;
        let scope = Scope {
            project_id: Some(project_id),
            demonstration_id: None,
        };
        self.record(
            scope,
            "model",
            &id,
            EventAction::Create,
            None,
            Some(&summary),
        )
        .await?;
        Ok(summary)
    }

    /// Soft-deletes a model: it leaves the listings and can no longer be
    /// read, but models, parses and dialogues that refer to it keep their rows.
    pub async fn delete_model(&mut self, id: &str) -> Result<()> {
        let before = fetch_model(&mut self.tx, id).await?.summary;
        sqlx::query("UPDATE model SET deleted_at = ? WHERE id = ?")
            .bind(now())
            .bind(id)
            .execute(&mut *self.tx)
            .await?;
        let scope = Scope {
            project_id: Some(&before.project_id),
            demonstration_id: None,
        };
        self.record(scope, "model", id, EventAction::Delete, Some(&before), None)
            .await
    }
}
