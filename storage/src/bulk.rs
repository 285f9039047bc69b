//! Many utterances or labels of one demonstration written in a few
//! statements: what imports write. The rows, their checks and their events
//! are the same as `create_utterance` / `create_label` one at a time would
//! make, but a statement carries up to [`ROWS_PER_STATEMENT`] rows, so an
//! import of tens of thousands of rows holds the write connection for
//! moments, not minutes.

use crate::annotations::{LIVE_DEMONSTRATION, UtteranceRow, check_span, frame_json};
use crate::columns::{LABEL, UTTERANCE};
use crate::db::{WriteTx, limit_len, new_id, now, require_name};
use crate::demonstrations::live_demonstration;
use crate::types::*;
use crate::{MAX_TEXT, StorageError};
use serde::Serialize;
use sqlx::{QueryBuilder, Sqlite};
use std::collections::HashMap;

/// Rows per INSERT: 11 columns each stays well under SQLite's 32,766 bound
/// parameters.
pub const ROWS_PER_STATEMENT: usize = 500;

/// A bulk write refused: which item (when one item is to blame) and why.
#[derive(Debug)]
pub struct BulkError {
    pub index: Option<usize>,
    pub error: StorageError,
}

impl From<StorageError> for BulkError {
    fn from(error: StorageError) -> Self {
        BulkError { index: None, error }
    }
}

impl From<sqlx::Error> for BulkError {
    fn from(e: sqlx::Error) -> Self {
        StorageError::from(e).into()
    }
}

type BulkResult<T> = std::result::Result<T, BulkError>;

fn at<T>(index: usize, r: crate::Result<T>) -> BulkResult<T> {
    r.map_err(|error| BulkError {
        index: Some(index),
        error,
    })
}

impl WriteTx {
    /// Creates `new` utterances of a demonstration, in order; all or none
    /// (the caller's transaction).
    pub async fn create_utterances(
        &mut self,
        demonstration_id: &str,
        new: Vec<NewUtterance>,
    ) -> BulkResult<Vec<Utterance>> {
        let (demonstration_id, project_id) = self.scope_of(demonstration_id).await?;
        for (i, u) in new.iter().enumerate() {
            at(i, check_span("start_ms", u.start_ms, "end_ms", u.end_ms))?;
            at(i, limit_len("text", &u.text, MAX_TEXT))?;
            at(i, limit_len("speaker", &u.speaker, 500))?;
        }
        let t = now();
        let mut made = Vec::with_capacity(new.len());
        for chunk in new.chunks(ROWS_PER_STATEMENT) {
            let ids: Vec<String> = chunk.iter().map(|_| new_id()).collect();
            let mut insert = QueryBuilder::<Sqlite>::new(UTTERANCE.insert_many(&["revision"]));
            insert.push_values(chunk.iter().zip(&ids), |mut row, (u, id)| {
                row.push_bind(id)
                    .push_bind(&demonstration_id)
                    .push_bind(u.start_ms)
                    .push_bind(u.end_ms)
                    .push_bind(&u.text)
                    .push_bind(u.speaker.trim())
                    .push_bind(u.source)
                    .push_bind(frame_json(&u.verb_frame))
                    .push_bind(u.proposed)
                    .push_bind(t)
                    .push_bind(t);
            });
            insert.build().execute(&mut *self.tx).await?;
            let mut select = QueryBuilder::<Sqlite>::new(format!(
                "SELECT {} FROM utterance x {LIVE_DEMONSTRATION} WHERE x.id IN ",
                UTTERANCE.columns_of("x")
            ));
            select.push_tuples(&ids, |mut b, id| {
                b.push_bind(id);
            });
            let rows: Vec<UtteranceRow> = select.build_query_as().fetch_all(&mut *self.tx).await?;
            let stored = in_order(&ids, rows.into_iter().map(Utterance::from), |u| &u.id)?;
            self.record_created(&project_id, &demonstration_id, "utterance", &stored)
                .await?;
            made.extend(stored);
        }
        Ok(made)
    }

    /// Creates `new` labels of a demonstration, in order; all or none.
    pub async fn create_labels(
        &mut self,
        demonstration_id: &str,
        new: Vec<NewLabel>,
    ) -> BulkResult<Vec<Label>> {
        let (demonstration_id, project_id) = self.scope_of(demonstration_id).await?;
        let mut checked = Vec::with_capacity(new.len());
        for (i, l) in new.iter().enumerate() {
            let tier = at(i, require_name("tier", &l.tier))?;
            at(i, check_span("start", l.start, "end", l.end))?;
            at(i, limit_len("value", &l.value, MAX_TEXT))?;
            let source = at(i, require_name("source", &l.source))?;
            checked.push((tier, source));
        }
        let t = now();
        let mut made = Vec::with_capacity(new.len());
        for (chunk, names) in new
            .chunks(ROWS_PER_STATEMENT)
            .zip(checked.chunks(ROWS_PER_STATEMENT))
        {
            let ids: Vec<String> = chunk.iter().map(|_| new_id()).collect();
            let mut insert = QueryBuilder::<Sqlite>::new(LABEL.insert_many(&["revision"]));
            insert.push_values(
                chunk.iter().zip(names).zip(&ids),
                |mut row, ((l, (tier, source)), id)| {
                    row.push_bind(id)
                        .push_bind(&demonstration_id)
                        .push_bind(tier)
                        .push_bind(l.unit)
                        .push_bind(l.start)
                        .push_bind(l.end)
                        .push_bind(&l.value)
                        .push_bind(source)
                        .push_bind(t)
                        .push_bind(t);
                },
            );
            insert.build().execute(&mut *self.tx).await?;
            let mut select = QueryBuilder::<Sqlite>::new(format!(
                "SELECT {} FROM label x {LIVE_DEMONSTRATION} WHERE x.id IN ",
                LABEL.columns_of("x")
            ));
            select.push_tuples(&ids, |mut b, id| {
                b.push_bind(id);
            });
            let rows: Vec<Label> = select.build_query_as().fetch_all(&mut *self.tx).await?;
            let stored = in_order(&ids, rows, |l| &l.id)?;
            self.record_created(&project_id, &demonstration_id, "label", &stored)
                .await?;
            made.extend(stored);
        }
        Ok(made)
    }

    /// The demonstration's id and its project's, or NotFound.
    async fn scope_of(&mut self, demonstration_id: &str) -> BulkResult<(String, String)> {
        let id = live_demonstration(&mut self.tx, demonstration_id).await?;
        let (project_id,): (String,) =
            sqlx::query_as("SELECT project_id FROM demonstration WHERE id = ?")
                .bind(&id)
                .fetch_one(&mut *self.tx)
                .await?;
        Ok((id, project_id))
    }

    /// One create event per row, as `record_child` writes them.
    async fn record_created<T: Serialize + HasId>(
        &mut self,
        project_id: &str,
        demonstration_id: &str,
        entity: &str,
        rows: &[T],
    ) -> BulkResult<()> {
        if rows.is_empty() {
            return Ok(());
        }
        let mut after = Vec::with_capacity(rows.len());
        for r in rows {
            after.push(
                serde_json::to_string(r)
                    .map_err(|e| StorageError::invalid(entity, e.to_string()))?,
            );
        }
        let t = now();
        let mut insert = QueryBuilder::<Sqlite>::new(
            "INSERT INTO event (at, actor, project_id, demonstration_id, entity, entity_id, action, before, after, undoes) ",
        );
        insert.push_values(rows.iter().zip(&after), |mut row, (r, json)| {
            row.push_bind(t)
                .push_bind(&self.actor)
                .push_bind(project_id)
                .push_bind(demonstration_id)
                .push_bind(entity)
                .push_bind(r.id())
                .push_bind(EventAction::Create)
                .push_bind(None::<String>)
                .push_bind(json)
                .push_bind(self.undoes);
        });
        insert.build().execute(&mut *self.tx).await?;
        Ok(())
    }
}

/// Rows whose id a bulk write records in its events.
trait HasId {
    fn id(&self) -> &str;
}

impl HasId for Utterance {
    fn id(&self) -> &str {
        &self.id
    }
}

impl HasId for Label {
    fn id(&self) -> &str {
        &self.id
    }
}

/// `rows` in the order of `ids` (a SELECT … IN returns them in any order).
fn in_order<T>(
    ids: &[String],
    rows: impl IntoIterator<Item = T>,
    id_of: impl Fn(&T) -> &String,
) -> BulkResult<Vec<T>> {
    let mut by_id: HashMap<String, T> = rows.into_iter().map(|r| (id_of(&r).clone(), r)).collect();
    ids.iter()
        .map(|id| {
            by_id.remove(id).ok_or_else(|| {
                StorageError::invalid("bulk", format!("row {id} was not stored")).into()
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{PageRequest, Store};

    async fn demo(store: &Store) -> String {
        let mut tx = store.write("test").await.unwrap();
        let p = tx
            .create_project(NewProject {
                name: "P".into(),
                description: String::new(),
            })
            .await
            .unwrap();
        let d = tx
            .create_demonstration(
                &p.id,
                NewDemonstration {
                    name: "d".into(),
                    teacher: String::new(),
                    notes: String::new(),
                },
            )
            .await
            .unwrap();
        tx.commit().await.unwrap();
        d.id
    }

    fn utterance(i: i64) -> NewUtterance {
        NewUtterance {
            start_ms: i * 10,
            end_ms: i * 10 + 5,
            text: format!("word {i}"),
            speaker: " teacher ".into(),
            source: UtteranceSource::default(),
            verb_frame: None,
            proposed: false,
        }
    }

    #[tokio::test]
    async fn bulk_rows_and_events_equal_one_at_a_time() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path(), None).await.unwrap();
        let d = demo(&store).await;
        let n = ROWS_PER_STATEMENT as i64 * 2 + 7;
        let mut tx = store.write("bulk").await.unwrap();
        let made = tx
            .create_utterances(&d, (0..n).map(utterance).collect())
            .await
            .unwrap();
        let one = tx.create_utterance(&d, utterance(n)).await.unwrap();
        tx.commit().await.unwrap();
        assert_eq!(made.len(), n as usize);
        assert_eq!(made[3].text, "word 3");
        assert_eq!(made[3].speaker, one.speaker, "trimmed alike");
        assert_eq!(
            (made[3].revision, made[3].proposed),
            (one.revision, one.proposed)
        );
        let listed = store
            .utterances(&d, &Default::default(), &PageRequest::default())
            .await
            .unwrap();
        assert_eq!(listed.items[3], made[3]);
        let events = store
            .demonstration_events(&d, false, &PageRequest::default())
            .await
            .unwrap();
        // The demonstration's own creation, then one event a row.
        assert_eq!(store.event_count().await.unwrap(), 2 + n + 1);
        let third = &events.items[1 + 3];
        assert_eq!(
            (third.entity.as_str(), third.entity_id.as_str()),
            ("utterance", made[3].id.as_str())
        );
        assert_eq!(third.after.as_ref().unwrap()["text"], "word 3");
    }

    #[tokio::test]
    async fn a_bad_row_names_its_index_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::open(dir.path(), None).await.unwrap();
        let d = demo(&store).await;
        let before = store.event_count().await.unwrap();
        let mut rows: Vec<NewLabel> = (0..10)
            .map(|i| NewLabel {
                tier: "action".into(),
                unit: LabelUnit::default(),
                start: i,
                end: i + 1,
                value: "grasp".into(),
                source: "import".into(),
            })
            .collect();
        rows[7].end = -1;
        let mut tx = store.write("bulk").await.unwrap();
        let err = tx.create_labels(&d, rows).await.unwrap_err();
        drop(tx);
        assert_eq!(err.index, Some(7));
        assert!(err.error.to_string().contains("end"), "{}", err.error);
        assert_eq!(store.event_count().await.unwrap(), before);
        let gone = store
            .write("bulk")
            .await
            .unwrap()
            .create_labels("no-such-demonstration", vec![])
            .await
            .unwrap_err();
        assert_eq!(gone.index, None);
    }
}
