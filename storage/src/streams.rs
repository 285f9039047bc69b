//! Streams: named numeric sequences of a demonstration, stored compactly as two
//! packed little-endian arrays per stream (i64 times, f32 values), not as a row
//! per number.

use crate::db::{WriteTx, now};
use crate::demonstrations::live_demonstration;
use crate::events::Scope;
use crate::types::{EventAction, StreamSummary};
use crate::{Result, StorageError, Store};
use sqlx::{QueryBuilder, Sqlite, SqliteConnection};
use std::collections::HashMap;
use taskstudio_learn::Samples;

#[derive(sqlx::FromRow)]
struct SummaryRow {
    demonstration_id: String,
    name: String,
    kind: String,
    dim: i64,
    n_samples: i64,
    schema: Option<String>,
    start_ms: Option<i64>,
    end_ms: Option<i64>,
}

#[derive(sqlx::FromRow)]
struct StreamRow {
    #[sqlx(flatten)]
    summary: SummaryRow,
    t_ms: Vec<u8>,
    samples: Vec<u8>,
}

impl From<SummaryRow> for StreamSummary {
    fn from(r: SummaryRow) -> Self {
        StreamSummary {
            name: r.name,
            kind: r.kind,
            dim: r.dim,
            n_samples: r.n_samples,
            schema: r.schema.and_then(|s| serde_json::from_str(&s).ok()),
            start_ms: r.start_ms,
            end_ms: r.end_ms,
        }
    }
}

/// The stream summaries of several demonstrations, by demonstration id.
pub(crate) async fn summaries_for(
    conn: &mut SqliteConnection,
    demonstration_ids: &[String],
) -> Result<HashMap<String, Vec<StreamSummary>>> {
    let mut out: HashMap<String, Vec<StreamSummary>> = HashMap::new();
    if demonstration_ids.is_empty() {
        return Ok(out);
    }
    let mut q: QueryBuilder<Sqlite> = QueryBuilder::new(
        "SELECT demonstration_id, name, kind, dim, n_samples, schema, start_ms, end_ms FROM stream WHERE demonstration_id IN (",
    );
    let mut sep = q.separated(", ");
    for id in demonstration_ids {
        sep.push_bind(id);
    }
    q.push(") ORDER BY demonstration_id, name");
    let rows: Vec<SummaryRow> = q.build_query_as().fetch_all(conn).await?;
    for r in rows {
        out.entry(r.demonstration_id.clone())
            .or_default()
            .push(r.into());
    }
    Ok(out)
}

fn pack(samples: &Samples) -> (Vec<u8>, Vec<u8>) {
    let t: Vec<u8> = samples.t_ms.iter().flat_map(|t| t.to_le_bytes()).collect();
    let v: Vec<u8> = samples
        .values
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    (t, v)
}

fn unpack(dim: usize, t: &[u8], v: &[u8]) -> Samples {
    Samples {
        dim,
        t_ms: t
            .chunks_exact(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect(),
        values: v
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap_or([0; 4])))
            .collect(),
    }
}

/// Checks what the storage layer relies on: consistent widths, finite values,
/// strictly increasing times.
fn validate(name: &str, schema: Option<&[String]>, samples: &Samples) -> Result<()> {
    if name.is_empty()
        || name.len() > 100
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
    {
        return Err(StorageError::invalid(
            "name",
            "a stream name is 1-100 of A-Z a-z 0-9 _ - .",
        ));
    }
    if samples.dim == 0 {
        return Err(StorageError::invalid(
            "dim",
            "a stream needs at least one dimension",
        ));
    }
    if samples.values.len() != samples.t_ms.len() * samples.dim {
        return Err(StorageError::invalid(
            "values",
            "every sample needs dim values",
        ));
    }
    if let Some(s) = schema
        && s.len() != samples.dim
    {
        return Err(StorageError::invalid(
            "schema",
            format!(
                "names {} dimensions, the samples have {}",
                s.len(),
                samples.dim
            ),
        ));
    }
    if let Some(i) = samples.values.iter().position(|v| !v.is_finite()) {
        return Err(StorageError::invalid(
            format!("values[{}]", i / samples.dim),
            "values must be finite numbers",
        ));
    }
    if let Some(i) = samples.t_ms.windows(2).position(|w| w[1] <= w[0]) {
        return Err(StorageError::invalid(
            format!("t_ms[{}]", i + 1),
            "sample times must strictly increase",
        ));
    }
    Ok(())
}

impl Store {
    /// A stream's summary and samples.
    pub async fn stream(
        &self,
        demonstration_id: &str,
        name: &str,
    ) -> Result<(StreamSummary, Samples)> {
        let mut conn = self.read.acquire().await?;
        let row: StreamRow = live_stream_row(
            &mut conn,
            demonstration_id,
            name,
            "demonstration_id, name, kind, dim, n_samples, schema, start_ms, end_ms, t_ms, samples",
        )
        .await?;
        let samples = unpack(row.summary.dim as usize, &row.t_ms, &row.samples);
        Ok((row.summary.into(), samples))
    }
}

impl Store {
    /// The meshcat scene stored with a stream, if it has one (see
    /// [`WriteTx::put_stream_scene`]).
    pub async fn stream_scene(
        &self,
        demonstration_id: &str,
        name: &str,
    ) -> Result<Option<Vec<u8>>> {
        let mut conn = self.read.acquire().await?;
        let row: (Option<Vec<u8>>,) =
            live_stream_row(&mut conn, demonstration_id, name, "scene").await?;
        Ok(row.0)
    }
}

/// The `columns` of one stream of a live demonstration: not found when the
/// demonstration (or its project) is deleted or has no stream of that name.
async fn live_stream_row<T>(
    conn: &mut SqliteConnection,
    demonstration_id: &str,
    name: &str,
    columns: &'static str,
) -> Result<T>
where
    T: for<'r> sqlx::FromRow<'r, sqlx::sqlite::SqliteRow> + Send + Unpin,
{
    live_demonstration(conn, demonstration_id).await?;
    let sql = format!("SELECT {columns} FROM stream WHERE demonstration_id = ? AND name = ?");
    let row: Option<T> = sqlx::query_as(&sql)
        .bind(demonstration_id)
        .bind(name)
        .fetch_optional(&mut *conn)
        .await?;
    row.ok_or_else(|| StorageError::not_found("stream", &format!("{demonstration_id}/{name}")))
}

impl WriteTx {
    /// Stores the meshcat scene a stream poses (the commands that drew its
    /// objects, length-prefixed msgpack), after [`WriteTx::put_stream`] in
    /// the same transaction: the stream's event covers both.
    pub async fn put_stream_scene(
        &mut self,
        demonstration_id: &str,
        name: &str,
        scene: &[u8],
    ) -> Result<()> {
        let done =
            sqlx::query("UPDATE stream SET scene = ? WHERE demonstration_id = ? AND name = ?")
                .bind(scene)
                .bind(demonstration_id)
                .bind(name)
                .execute(&mut *self.tx)
                .await?;
        if done.rows_affected() == 0 {
            return Err(StorageError::not_found(
                "stream",
                &format!("{demonstration_id}/{name}"),
            ));
        }
        Ok(())
    }

    /// Creates or replaces a stream; bumps the demonstration's revision.
    pub async fn put_stream(
        &mut self,
        demonstration_id: &str,
        name: &str,
        kind: &str,
        schema: Option<Vec<String>>,
        samples: &Samples,
        expected_revision: Option<i64>,
    ) -> Result<StreamSummary> {
        validate(name, schema.as_deref(), samples)?;
        let kind = if kind.trim().is_empty() {
            name
        } else {
            kind.trim()
        };
        let d = self
            .touch_demonstration(demonstration_id, expected_revision)
            .await?;
        let before = d.streams.iter().find(|s| s.name == name).cloned();
        let (t, v) = pack(samples);
        let schema_json = schema
            .as_ref()
            .map(|s| serde_json::to_string(s).unwrap_or_default());
        sqlx::query(
            "INSERT INTO stream (demonstration_id, name, kind, dim, n_samples, schema, t_ms, samples, start_ms, end_ms, updated_at)
             VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)
             ON CONFLICT (demonstration_id, name) DO UPDATE SET kind = excluded.kind, dim = excluded.dim,
               n_samples = excluded.n_samples, schema = excluded.schema, t_ms = excluded.t_ms,
               samples = excluded.samples, start_ms = excluded.start_ms, end_ms = excluded.end_ms,
               scene = NULL, updated_at = excluded.updated_at",
        )
        .bind(demonstration_id)
        .bind(name)
        .bind(kind)
        .bind(samples.dim as i64)
        .bind(samples.len() as i64)
        .bind(schema_json)
        .bind(t)
        .bind(v)
        .bind(samples.t_ms.first())
        .bind(samples.t_ms.last())
        .bind(now())
        .execute(&mut *self.tx)
        .await?;
        let after = StreamSummary {
            name: name.to_string(),
            kind: kind.to_string(),
            dim: samples.dim as i64,
            n_samples: samples.len() as i64,
            schema,
            start_ms: samples.t_ms.first().copied(),
            end_ms: samples.t_ms.last().copied(),
        };
        let scope = Scope {
            project_id: Some(&d.project_id),
            demonstration_id: Some(demonstration_id),
        };
        let action = if before.is_some() {
            EventAction::Update
        } else {
            EventAction::Create
        };
        let entity_id = format!("{demonstration_id}/{name}");
        self.record(
            scope,
            "stream",
            &entity_id,
            action,
            before.as_ref(),
            Some(&after),
        )
        .await?;
        Ok(after)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packing_round_trips() {
        let mut s = Samples::new(3);
        s.push(-5, &[1.5, -0.0, f32::MAX]);
        s.push(1 << 40, &[f32::MIN_POSITIVE, 2.0, 3.0]);
        let (t, v) = pack(&s);
        assert_eq!((t.len(), v.len()), (16, 24));
        assert_eq!(unpack(3, &t, &v), s);
    }

    #[test]
    fn validation_names_the_sample() {
        let mut s = Samples::new(1);
        s.push(0, &[1.0]);
        s.push(10, &[f32::NAN]);
        let e = validate("states", None, &s).unwrap_err();
        assert!(
            matches!(e, StorageError::Invalid { ref field, .. } if field == "values[1]"),
            "{e}"
        );
        let mut s = Samples::new(1);
        s.push(10, &[1.0]);
        s.push(10, &[2.0]);
        assert!(
            matches!(validate("states", None, &s), Err(StorageError::Invalid { ref field, .. }) if field == "t_ms[1]")
        );
        assert!(validate("bad name", None, &Samples::new(1)).is_err());
        assert!(validate("states", Some(&["a".into(), "b".into()]), &Samples::new(1)).is_err());
    }
}
