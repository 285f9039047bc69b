//! Projects: one task domain each.

use crate::db::{WriteTx, limit_len, new_id, now, require_name};
use crate::events::Scope;
use crate::page::{Page, PageRequest};
use crate::types::{EventAction, NewProject, Project, ProjectPatch};
use crate::{Result, StorageError, Store};
use sqlx::{QueryBuilder, Sqlite, SqliteConnection};

const SELECT_PROJECT: &str = "SELECT p.id, p.name, p.description, p.revision, p.created_at, p.updated_at,
        (SELECT count(*) FROM demonstration d WHERE d.project_id = p.id AND d.deleted_at IS NULL) AS demonstration_count
     FROM project p WHERE p.deleted_at IS NULL";

pub(crate) async fn fetch_project(conn: &mut SqliteConnection, id: &str) -> Result<Project> {
    sqlx::query_as(&format!("{SELECT_PROJECT} AND p.id = ?"))
        .bind(id)
        .fetch_optional(conn)
        .await?
        .ok_or_else(|| StorageError::not_found("project", id))
}

/// Fails with NotFound unless the project exists (cheaper than fetching it).
pub(crate) async fn require_project(conn: &mut SqliteConnection, id: &str) -> Result<()> {
    let found: Option<(i64,)> =
        sqlx::query_as("SELECT 1 FROM project WHERE id = ? AND deleted_at IS NULL")
            .bind(id)
            .fetch_optional(conn)
            .await?;
    found
        .map(|_| ())
        .ok_or_else(|| StorageError::not_found("project", id))
}

impl Store {
    pub async fn project(&self, id: &str) -> Result<Project> {
        fetch_project(&mut *self.read.acquire().await?, id).await
    }

    /// Projects in creation order; `q` filters by a case-insensitive substring of the name.
    pub async fn projects(&self, q: Option<&str>, page: &PageRequest) -> Result<Page<Project>> {
        let size = page.size();
        let mut query: QueryBuilder<Sqlite> = QueryBuilder::new(SELECT_PROJECT);
        if let Some(cursor) = &page.cursor {
            query.push(" AND p.id > ").push_bind(cursor.clone());
        }
        if let Some(text) = q {
            query
                .push(" AND lower(p.name) LIKE ")
                .push_bind(crate::db::contains_pattern(text))
                .push(" ESCAPE '\\'");
        }
        query
            .push(" ORDER BY p.id LIMIT ")
            .push_bind(size as i64 + 1);
        let rows: Vec<Project> = query.build_query_as().fetch_all(&self.read).await?;
        Ok(Page::from_rows(rows, size, |p| p.id.clone()))
    }
}

impl WriteTx {
    pub async fn create_project(&mut self, new: NewProject) -> Result<Project> {
        let name = require_name("name", &new.name)?;
        limit_len("description", &new.description, 10_000)?;
        let id = new_id();
        let t = now();
        sqlx::query("INSERT INTO project (id, name, description, created_at, updated_at) VALUES (?1, ?2, ?3, ?4, ?4)")
            .bind(&id)
            .bind(&name)
            .bind(&new.description)
            .bind(t)
            .execute(&mut *self.tx)
            .await?;
        let project = fetch_project(&mut self.tx, &id).await?;
        let scope = Scope {
            project_id: Some(&id),
            demonstration_id: None,
        };
        self.record(
            scope,
            "project",
            &id,
            EventAction::Create,
            None,
            Some(&project),
        )
        .await?;
        Ok(project)
    }

    pub async fn update_project(
        &mut self,
        id: &str,
        expected_revision: i64,
        patch: ProjectPatch,
    ) -> Result<Project> {
        let before: Project = self.current(id, expected_revision).await?;
        let name = match &patch.name {
            Some(n) => require_name("name", n)?,
            None => before.name.clone(),
        };
        let description = patch
            .description
            .unwrap_or_else(|| before.description.clone());
        limit_len("description", &description, 10_000)?;
        sqlx::query("UPDATE project SET name = ?, description = ?, revision = revision + 1, updated_at = ? WHERE id = ?")
            .bind(&name)
            .bind(&description)
            .bind(now())
            .bind(id)
            .execute(&mut *self.tx)
            .await?;
        self.updated(id, &before).await
    }

    /// Soft delete: the project and its demonstrations disappear from every
    /// read, but the rows stay, so the history keeps meaning something.
    pub async fn delete_project(&mut self, id: &str, expected_revision: i64) -> Result<()> {
        let before: Project = self.current(id, expected_revision).await?;
        sqlx::query("UPDATE project SET deleted_at = ?, revision = revision + 1 WHERE id = ?")
            .bind(now())
            .bind(id)
            .execute(&mut *self.tx)
            .await?;
        self.deleted(id, &before).await
    }
}

/// A project's frame grammar as the history keeps it.
#[derive(serde::Serialize)]
struct GrammarText<'a> {
    text: Option<&'a str>,
}

impl Store {
    /// The project's frame grammar text; `None` means the default grammar.
    pub async fn frame_grammar(&self, project_id: &str) -> Result<Option<String>> {
        self.project(project_id).await?;
        let (text,): (Option<String>,) =
            sqlx::query_as("SELECT frame_grammar FROM project WHERE id = ?")
                .bind(project_id)
                .fetch_one(&self.read)
                .await?;
        Ok(text)
    }
}

impl WriteTx {
    /// Replaces the project's frame grammar (`None`: back to the default).
    /// The caller has checked that the text parses.
    pub async fn set_frame_grammar(&mut self, project_id: &str, text: Option<&str>) -> Result<()> {
        fetch_project(&mut self.tx, project_id).await?;
        if text.is_some_and(|t| t.len() > 1_000_000) {
            return Err(StorageError::invalid(
                "text",
                "a frame grammar is limited to 1 MB",
            ));
        }
        let (before,): (Option<String>,) =
            sqlx::query_as("SELECT frame_grammar FROM project WHERE id = ?")
                .bind(project_id)
                .fetch_one(&mut *self.tx)
                .await?;
        sqlx::query("UPDATE project SET frame_grammar = ?, updated_at = ? WHERE id = ?")
            .bind(text)
            .bind(now())
            .bind(project_id)
            .execute(&mut *self.tx)
            .await?;
        let scope = Scope {
            project_id: Some(project_id),
            demonstration_id: None,
        };
        self.record(
            scope,
            "frame_grammar",
            project_id,
            EventAction::Update,
            Some(&GrammarText {
                text: before.as_deref(),
            }),
            Some(&GrammarText { text }),
        )
        .await
    }
}
