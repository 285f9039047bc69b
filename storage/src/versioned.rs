//! The versioned change every editable entity shares (projects,
//! demonstrations, utterances, alignments, labels): read the row, check the
//! revision the caller last saw (`StaleRevision`, 412 over HTTP), change it,
//! read it back, and record the event with the row before and after. Each
//! entity says how it is read and where its events belong ([`Versioned`]);
//! its `update_…` and `delete_…` keep only what is their own: the checks and
//! the statement.

use crate::Result;
use crate::annotations::{fetch_alignment, fetch_label, fetch_utterance};
use crate::db::WriteTx;
use crate::demonstrations::fetch_demonstration;
use crate::error::check_revision;
use crate::events::Scope;
use crate::projects::fetch_project;
use crate::types::{Alignment, Demonstration, EventAction, Label, Project, Utterance};
use sqlx::SqliteConnection;

/// Where an entity's events belong.
pub(crate) enum Owner<'a> {
    /// A project's own row.
    Project(&'a str),
    /// A demonstration's own row, in its project.
    Demonstration { project_id: &'a str, id: &'a str },
    /// A part of a demonstration (its project is looked up).
    PartOf(&'a str),
}

/// An entity edited under a revision.
pub(crate) trait Versioned: serde::Serialize + Sized {
    /// Its name in errors and events, and its table.
    const ENTITY: &'static str;
    fn revision(&self) -> i64;
    fn owner(&self) -> Owner<'_>;
    /// Reads the live row `id` (NotFound when there is none).
    fn fetch(conn: &mut SqliteConnection, id: &str) -> impl Future<Output = Result<Self>> + Send;
}

impl WriteTx {
    /// The row `id`, if the caller saw its current revision.
    pub(crate) async fn current<T: Versioned>(&mut self, id: &str, expected: i64) -> Result<T> {
        let row = T::fetch(&mut self.tx, id).await?;
        check_revision(T::ENTITY, id, expected, row.revision())?;
        Ok(row)
    }

    /// After `id` was updated: the row as it is now, with the change from
    /// `before` recorded.
    pub(crate) async fn updated<T: Versioned>(&mut self, id: &str, before: &T) -> Result<T> {
        let after = T::fetch(&mut self.tx, id).await?;
        self.record_change(id, EventAction::Update, before, Some(&after))
            .await?;
        Ok(after)
    }

    /// After `id` was deleted (softly or not): the delete recorded, with the
    /// row as it was.
    pub(crate) async fn deleted<T: Versioned>(&mut self, id: &str, before: &T) -> Result<()> {
        self.record_change(id, EventAction::Delete, before, None)
            .await
    }

    async fn record_change<T: Versioned>(
        &mut self,
        id: &str,
        action: EventAction,
        before: &T,
        after: Option<&T>,
    ) -> Result<()> {
        let scope = match before.owner() {
            Owner::Project(project_id) => Scope {
                project_id: Some(project_id),
                demonstration_id: None,
            },
            Owner::Demonstration { project_id, id } => Scope {
                project_id: Some(project_id),
                demonstration_id: Some(id),
            },
            Owner::PartOf(demonstration_id) => {
                return self
                    .record_child(demonstration_id, T::ENTITY, id, action, Some(before), after)
                    .await;
            }
        };
        self.record(scope, T::ENTITY, id, action, Some(before), after)
            .await
    }
}

impl Versioned for Project {
    const ENTITY: &'static str = "project";
    fn revision(&self) -> i64 {
        self.revision
    }
    fn owner(&self) -> Owner<'_> {
        Owner::Project(&self.id)
    }
    fn fetch(conn: &mut SqliteConnection, id: &str) -> impl Future<Output = Result<Self>> + Send {
        fetch_project(conn, id)
    }
}

impl Versioned for Demonstration {
    const ENTITY: &'static str = "demonstration";
    fn revision(&self) -> i64 {
        self.revision
    }
    fn owner(&self) -> Owner<'_> {
        Owner::Demonstration {
            project_id: &self.project_id,
            id: &self.id,
        }
    }
    fn fetch(conn: &mut SqliteConnection, id: &str) -> impl Future<Output = Result<Self>> + Send {
        fetch_demonstration(conn, id)
    }
}

/// The parts of a demonstration, whose events carry its id.
macro_rules! part {
    ($type:ty, $entity:literal, $fetch:path) => {
        impl Versioned for $type {
            const ENTITY: &'static str = $entity;
            fn revision(&self) -> i64 {
                self.revision
            }
            fn owner(&self) -> Owner<'_> {
                Owner::PartOf(&self.demonstration_id)
            }
            fn fetch(
                conn: &mut SqliteConnection,
                id: &str,
            ) -> impl Future<Output = Result<Self>> + Send {
                $fetch(conn, id)
            }
        }
    };
}

part!(Utterance, "utterance", fetch_utterance);
part!(Alignment, "alignment", fetch_alignment);
part!(Label, "label", fetch_label);
