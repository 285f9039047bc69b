//! Demonstrations: their fields, their media slots, and the summaries of their
//! streams and utterances that the API shows with them.

use crate::blobs::BlobRef;
use crate::db::{WriteTx, limit_len, new_id, now, require_name};
use crate::error::check_revision;
use crate::events::Scope;
use crate::page::{Page, PageRequest};
use crate::projects::{fetch_project, require_project};
use crate::streams::summaries_for;
use crate::types::*;
use crate::{Result, StorageError, Store};
use sqlx::{QueryBuilder, Sqlite, SqliteConnection};

const SELECT_DEMONSTRATION: &str =
    "SELECT d.id, d.project_id, d.name, d.teacher, d.notes, d.revision,
        d.created_at, d.updated_at,
        d.video_sha256, d.video_type, vb.size_bytes AS video_size, vb.probe AS video_probe,
        d.audio_sha256, d.audio_type, ab.size_bytes AS audio_size, ab.probe AS audio_probe,
        (SELECT count(*) FROM utterance u WHERE u.demonstration_id = d.id) AS utterance_count
     FROM demonstration d
     JOIN project p ON p.id = d.project_id AND p.deleted_at IS NULL
     LEFT JOIN blob vb ON vb.sha256 = d.video_sha256
     LEFT JOIN blob ab ON ab.sha256 = d.audio_sha256
     WHERE d.deleted_at IS NULL";

#[derive(sqlx::FromRow)]
struct DemonstrationRow {
    id: String,
    project_id: String,
    name: String,
    teacher: String,
    notes: String,
    revision: i64,
    created_at: Timestamp,
    updated_at: Timestamp,
    video_sha256: Option<String>,
    video_type: Option<String>,
    video_size: Option<i64>,
    video_probe: Option<String>,
    audio_sha256: Option<String>,
    audio_type: Option<String>,
    audio_size: Option<i64>,
    audio_probe: Option<String>,
    utterance_count: i64,
}

fn media(
    id: &str,
    kind: MediaKind,
    sha: Option<String>,
    media_type: Option<String>,
    size: Option<i64>,
    probe: Option<String>,
) -> Option<Media> {
    Some(Media {
        probe: probe.and_then(|p| serde_json::from_str(&p).ok()),
        sha256: sha?,
        size_bytes: size.unwrap_or(0),
        media_type: media_type.unwrap_or_else(|| "application/octet-stream".into()),
        url: format!("/api/v1/demonstrations/{id}/media/{}", kind.as_str()),
    })
}

impl DemonstrationRow {
    fn into_demonstration(self, streams: Vec<StreamSummary>) -> Demonstration {
        Demonstration {
            video: media(
                &self.id,
                MediaKind::Video,
                self.video_sha256,
                self.video_type,
                self.video_size,
                self.video_probe,
            ),
            audio: media(
                &self.id,
                MediaKind::Audio,
                self.audio_sha256,
                self.audio_type,
                self.audio_size,
                self.audio_probe,
            ),
            id: self.id,
            project_id: self.project_id,
            name: self.name,
            teacher: self.teacher,
            notes: self.notes,
            revision: self.revision,
            created_at: self.created_at,
            updated_at: self.updated_at,
            streams,
            utterance_count: self.utterance_count,
        }
    }
}

pub(crate) async fn fetch_demonstration(
    conn: &mut SqliteConnection,
    id: &str,
) -> Result<Demonstration> {
    let row: DemonstrationRow = sqlx::query_as(&format!("{SELECT_DEMONSTRATION} AND d.id = ?"))
        .bind(id)
        .fetch_optional(&mut *conn)
        .await?
        .ok_or_else(|| StorageError::not_found("demonstration", id))?;
    let mut streams = summaries_for(conn, std::slice::from_ref(&row.id)).await?;
    Ok(row.into_demonstration(streams.remove(id).unwrap_or_default()))
}

/// The id of a live demonstration (not deleted, in a live project), or
/// NotFound: the check before a child row is read or written. Unlike
/// [`fetch_demonstration`] it counts nothing, so writing n utterances costs
/// O(n), not O(n²) (a 40k-row import took 83 s in a debug build before).
pub(crate) async fn live_demonstration(conn: &mut SqliteConnection, id: &str) -> Result<String> {
    let row: Option<(String,)> = sqlx::query_as(
        "SELECT d.id FROM demonstration d
         JOIN project p ON p.id = d.project_id AND p.deleted_at IS NULL
         WHERE d.deleted_at IS NULL AND d.id = ?",
    )
    .bind(id)
    .fetch_optional(&mut *conn)
    .await?;
    row.map(|(id,)| id)
        .ok_or_else(|| StorageError::not_found("demonstration", id))
}

fn scope(d: &Demonstration) -> Scope<'_> {
    Scope {
        project_id: Some(&d.project_id),
        demonstration_id: Some(&d.id),
    }
}

impl Store {
    pub async fn demonstration(&self, id: &str) -> Result<Demonstration> {
        fetch_demonstration(&mut *self.read.acquire().await?, id).await
    }

    /// A project's demonstrations in creation order.
    pub async fn demonstrations(
        &self,
        project_id: &str,
        filter: &DemonstrationFilter,
        page: &PageRequest,
    ) -> Result<Page<Demonstration>> {
        let mut conn = self.read.acquire().await?;
        require_project(&mut conn, project_id).await?;
        let size = page.size();
        // Only the filters in use go into the SQL, so a cursor is an index seek
        // on (project_id, id) rather than a scan from the first row.
        let mut q: QueryBuilder<Sqlite> = QueryBuilder::new(SELECT_DEMONSTRATION);
        q.push(" AND d.project_id = ").push_bind(project_id);
        if let Some(cursor) = &page.cursor {
            q.push(" AND d.id > ").push_bind(cursor.clone());
        }
        if let Some(teacher) = &filter.teacher {
            q.push(" AND d.teacher = ").push_bind(teacher.clone());
        }
        if let Some(text) = &filter.q {
            q.push(" AND lower(d.name) LIKE ")
                .push_bind(crate::db::contains_pattern(text))
                .push(" ESCAPE '\\'");
        }
        q.push(" ORDER BY d.id LIMIT ").push_bind(size as i64 + 1);
        let rows: Vec<DemonstrationRow> = q.build_query_as().fetch_all(&mut *conn).await?;
        let ids: Vec<String> = rows.iter().map(|r| r.id.clone()).collect();
        let mut streams = summaries_for(&mut conn, &ids).await?;
        let items = rows
            .into_iter()
            .map(|r| {
                let s = streams.remove(&r.id).unwrap_or_default();
                r.into_demonstration(s)
            })
            .collect();
        Ok(Page::from_rows(items, size, |d: &Demonstration| {
            d.id.clone()
        }))
    }

    /// The stored file of a demonstration's media slot: (blob, media type).
    /// Records what ffprobe read from a blob (derived data: no event).
    pub async fn set_blob_probe(&self, sha256: &str, probe: &MediaProbe) -> Result<()> {
        let json = serde_json::to_string(probe)
            .map_err(|e| StorageError::invalid("probe", e.to_string()))?;
        sqlx::query("UPDATE blob SET probe = ? WHERE sha256 = ?")
            .bind(json)
            .bind(sha256)
            .execute(&self.write)
            .await?;
        Ok(())
    }

    /// Blobs of demonstrations' media that have not been probed yet.
    pub async fn unprobed_media(&self) -> Result<Vec<String>> {
        let rows: Vec<(String,)> = sqlx::query_as(
            "SELECT sha256 FROM blob WHERE probe IS NULL AND sha256 IN
               (SELECT video_sha256 FROM demonstration UNION SELECT audio_sha256 FROM demonstration)",
        )
        .fetch_all(&self.read)
        .await?;
        Ok(rows.into_iter().map(|(s,)| s).collect())
    }

    pub async fn media(&self, demonstration_id: &str, kind: MediaKind) -> Result<Media> {
        let d = self.demonstration(demonstration_id).await?;
        match kind {
            MediaKind::Video => d.video,
            MediaKind::Audio => d.audio,
        }
        .ok_or_else(|| {
            StorageError::not_found("media", &format!("{demonstration_id}/{}", kind.as_str()))
        })
    }
}

impl WriteTx {
    pub async fn create_demonstration(
        &mut self,
        project_id: &str,
        new: NewDemonstration,
    ) -> Result<Demonstration> {
        fetch_project(&mut self.tx, project_id).await?;
        let name = require_name("name", &new.name)?;
        limit_len("teacher", &new.teacher, 500)?;
        limit_len("notes", &new.notes, 10_000)?;
        let id = new_id();
        let t = now();
        sqlx::query(
            "INSERT INTO demonstration (id, project_id, name, teacher, notes, created_at, updated_at)
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?6)",
        )
        .bind(&id)
        .bind(project_id)
        .bind(&name)
        .bind(new.teacher.trim())
        .bind(&new.notes)
        .bind(t)
        .execute(&mut *self.tx)
        .await?;
        let d = fetch_demonstration(&mut self.tx, &id).await?;
        self.record(
            scope(&d),
            "demonstration",
            &id,
            EventAction::Create,
            None,
            Some(&d),
        )
        .await?;
        Ok(d)
    }

    pub async fn demonstration(&mut self, id: &str) -> Result<Demonstration> {
        fetch_demonstration(&mut self.tx, id).await
    }

    pub async fn update_demonstration(
        &mut self,
        id: &str,
        expected_revision: i64,
        patch: DemonstrationPatch,
    ) -> Result<Demonstration> {
        let before: Demonstration = self.current(id, expected_revision).await?;
        let name = match &patch.name {
            Some(n) => require_name("name", n)?,
            None => before.name.clone(),
        };
        let teacher = patch
            .teacher
            .map(|t| t.trim().to_string())
            .unwrap_or_else(|| before.teacher.clone());
        let notes = patch.notes.unwrap_or_else(|| before.notes.clone());
        limit_len("teacher", &teacher, 500)?;
        limit_len("notes", &notes, 10_000)?;
        sqlx::query(
            "UPDATE demonstration SET name = ?, teacher = ?, notes = ?, revision = revision + 1, updated_at = ? WHERE id = ?",
        )
        .bind(&name)
        .bind(&teacher)
        .bind(&notes)
        .bind(now())
        .bind(id)
        .execute(&mut *self.tx)
        .await?;
        self.updated(id, &before).await
    }

    /// Soft delete, like projects.
    pub async fn delete_demonstration(&mut self, id: &str, expected_revision: i64) -> Result<()> {
        let before: Demonstration = self.current(id, expected_revision).await?;
        sqlx::query(
            "UPDATE demonstration SET deleted_at = ?, revision = revision + 1 WHERE id = ?",
        )
        .bind(now())
        .bind(id)
        .execute(&mut *self.tx)
        .await?;
        self.deleted(id, &before).await
    }

    /// Points a media slot at a stored blob (recording the blob row if new) and
    /// bumps the demonstration's revision. `expected_revision` is checked when given.
    pub async fn attach_media(
        &mut self,
        id: &str,
        kind: MediaKind,
        blob: &BlobRef,
        media_type: &str,
        expected_revision: Option<i64>,
    ) -> Result<Demonstration> {
        let before = fetch_demonstration(&mut self.tx, id).await?;
        if let Some(expected) = expected_revision {
            check_revision("demonstration", id, expected, before.revision)?;
        }
        sqlx::query("INSERT OR IGNORE INTO blob (sha256, size_bytes, created_at) VALUES (?, ?, ?)")
            .bind(&blob.sha256)
            .bind(blob.size_bytes as i64)
            .bind(now())
            .execute(&mut *self.tx)
            .await?;
        let sql = match kind {
            MediaKind::Video => {
                "UPDATE demonstration SET video_sha256 = ?, video_type = ?, revision = revision + 1, updated_at = ? WHERE id = ?"
            }
            MediaKind::Audio => {
                "UPDATE demonstration SET audio_sha256 = ?, audio_type = ?, revision = revision + 1, updated_at = ? WHERE id = ?"
            }
        };
        sqlx::query(sql)
            .bind(&blob.sha256)
            .bind(media_type)
            .bind(now())
            .bind(id)
            .execute(&mut *self.tx)
            .await?;
        self.updated(id, &before).await
    }

    /// Bumps a demonstration's revision after a change to one of its parts
    /// (streams), checking `expected_revision` when given.
    pub(crate) async fn touch_demonstration(
        &mut self,
        id: &str,
        expected_revision: Option<i64>,
    ) -> Result<Demonstration> {
        let d = fetch_demonstration(&mut self.tx, id).await?;
        if let Some(expected) = expected_revision {
            check_revision("demonstration", id, expected, d.revision)?;
        }
        sqlx::query(
            "UPDATE demonstration SET revision = revision + 1, updated_at = ? WHERE id = ?",
        )
        .bind(now())
        .bind(id)
        .execute(&mut *self.tx)
        .await?;
        Ok(d)
    }
}
