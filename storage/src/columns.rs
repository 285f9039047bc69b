//! One column list per table, for the queries that read or write whole rows:
//! a column added to a table is added here once, and every `SELECT` and
//! `INSERT` of the row follows.

/// A table and the columns a whole row is read with, in the order the row
/// types (`sqlx::FromRow`, or tuples) read them.
pub(crate) struct Table {
    pub name: &'static str,
    pub columns: &'static [&'static str],
}

impl Table {
    /// `a, b, c`.
    pub(crate) fn columns(&self) -> String {
        self.columns.join(", ")
    }

    /// `x.a, x.b, x.c`: the columns of the table under an alias.
    pub(crate) fn columns_of(&self, alias: &str) -> String {
        self.columns
            .iter()
            .map(|c| format!("{alias}.{c}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The columns with some read as an expression instead (`'' AS body`):
    /// for a listing that leaves a large column out.
    pub(crate) fn columns_with(&self, instead: &[(&str, &str)]) -> String {
        self.columns
            .iter()
            .map(|c| match instead.iter().find(|(name, _)| name == c) {
                Some((name, expr)) => format!("{expr} AS {name}"),
                None => (*c).to_string(),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The columns but `except` (those the table's defaults fill).
    fn written(&self, except: &[&str]) -> Vec<&'static str> {
        self.columns
            .iter()
            .copied()
            .filter(|c| !except.contains(c))
            .collect()
    }

    /// `INSERT INTO t (a, b, …) ` for every column but `except`, for a
    /// `QueryBuilder` to push the rows' values after.
    pub(crate) fn insert_many(&self, except: &[&str]) -> String {
        format!(
            "INSERT INTO {} ({}) ",
            self.name,
            self.written(except).join(", ")
        )
    }

    /// The `INSERT` of a new row: the revision is the table's default, and
    /// `updated_at` takes the slot of `created_at`, so the time binds once.
    /// Bind every column but those two in order.
    pub(crate) fn insert_new(&self) -> String {
        let named = self.written(&["revision"]);
        let mut slots = Vec::with_capacity(named.len());
        let mut next = 0;
        let mut created = None;
        for c in &named {
            if *c == "updated_at"
                && let Some(slot) = created
            {
                slots.push(format!("?{slot}"));
                continue;
            }
            next += 1;
            if *c == "created_at" {
                created = Some(next);
            }
            slots.push(format!("?{next}"));
        }
        format!(
            "INSERT INTO {} ({}) VALUES ({})",
            self.name,
            named.join(", "),
            slots.join(", ")
        )
    }

    /// `INSERT INTO t (a, b, …) VALUES (?1, ?2, …)` for every column but
    /// `except`, bound in that order.
    pub(crate) fn insert(&self, except: &[&str]) -> String {
        let named = self.written(except);
        let slots: Vec<String> = (1..=named.len()).map(|i| format!("?{i}")).collect();
        format!(
            "INSERT INTO {} ({}) VALUES ({})",
            self.name,
            named.join(", "),
            slots.join(", ")
        )
    }
}

pub(crate) const UTTERANCE: Table = Table {
    name: "utterance",
    columns: &[
        "id",
        "demonstration_id",
        "start_ms",
        "end_ms",
        "text",
        "speaker",
        "source",
        "verb_frame",
        "proposed",
        "revision",
        "created_at",
        "updated_at",
    ],
};

pub(crate) const ALIGNMENT: Table = Table {
    name: "alignment",
    columns: &[
        "id",
        "demonstration_id",
        "utterance_id",
        "stream",
        "start_index",
        "end_index",
        "source",
        "revision",
        "created_at",
        "updated_at",
    ],
};

pub(crate) const LABEL: Table = Table {
    name: "label",
    columns: &[
        "id",
        "demonstration_id",
        "tier",
        "unit",
        "start",
        "end",
        "value",
        "source",
        "revision",
        "created_at",
        "updated_at",
    ],
};

pub(crate) const PARSE: Table = Table {
    name: "parse",
    columns: &[
        "id",
        "demonstration_id",
        "model_id",
        "job_id",
        "result",
        "created_at",
    ],
};

pub(crate) const MODEL: Table = Table {
    name: "model",
    columns: &[
        "id",
        "project_id",
        "kind",
        "version",
        "parent_id",
        "config",
        "body",
        "metrics",
        "training_data",
        "occurrences",
        "created_at",
    ],
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_row_binds_its_time_once() {
        assert_eq!(
            ALIGNMENT.insert_new(),
            "INSERT INTO alignment (id, demonstration_id, utterance_id, stream, start_index, end_index, source, created_at, updated_at) \
             VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?8)"
        );
    }

    #[test]
    fn an_insert_numbers_each_value_once_and_leaves_out_the_defaults() {
        assert_eq!(
            PARSE.insert(&["created_at"]),
            "INSERT INTO parse (id, demonstration_id, model_id, job_id, result) VALUES (?1, ?2, ?3, ?4, ?5)"
        );
        assert_eq!(
            PARSE.columns_of("p"),
            "p.id, p.demonstration_id, p.model_id, p.job_id, p.result, p.created_at"
        );
        assert_eq!(
            PARSE.columns_with(&[("result", "''")]),
            "id, demonstration_id, model_id, job_id, '' AS result, created_at"
        );
    }
}
