//! Stream codecs: CSV (header `t_ms,<dim names…>`, one row per sample) and JSON
//! (`{"t_ms": [...], "values": [[...], ...], "schema"?, "kind"?}`).

use serde::Deserialize;
use std::fmt;
use taskstudio_learn::Samples;

/// The most values a stream's sample may have (its dimension), in CSV and
/// JSON alike; LeRobot's import takes the same bound.
pub const MAX_STREAM_DIM: usize = 100_000;

/// A malformed stream or bundle file, located as precisely as the format allows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FormatError {
    pub line: Option<u64>,
    pub column: Option<u64>,
    pub field: Option<String>,
    pub message: String,
}

impl FormatError {
    pub fn at_line(line: u64, message: impl Into<String>) -> Self {
        FormatError {
            line: Some(line),
            column: None,
            field: None,
            message: message.into(),
        }
    }

    pub fn in_field(field: impl Into<String>, message: impl Into<String>) -> Self {
        FormatError {
            line: None,
            column: None,
            field: Some(field.into()),
            message: message.into(),
        }
    }

    /// A serde_json error, with its line, column and the path of the field.
    pub fn from_json(e: serde_path_to_error::Error<serde_json::Error>) -> Self {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let (line, column) = (inner.line() as u64, inner.column() as u64);
        // serde_json ends its message with the position, which we report apart.
        let text = inner.to_string();
        let suffix = format!(" at line {line} column {column}");
        let message = text.strip_suffix(&suffix).unwrap_or(&text).to_string();
        FormatError {
            line: Some(line),
            column: Some(column),
            field: (path != "." && !path.is_empty()).then_some(path),
            message,
        }
    }
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(l) = self.line {
            write!(f, "line {l}")?;
            if let Some(c) = self.column {
                write!(f, ", column {c}")?;
            }
            f.write_str(": ")?;
        }
        if let Some(field) = &self.field {
            write!(f, "{field}: ")?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for FormatError {}

/// A parsed stream: its samples and, when given, a name per dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedStream {
    pub schema: Option<Vec<String>>,
    pub kind: Option<String>,
    pub samples: Samples,
}

fn parse_value(text: &str, line: u64, column: &str) -> Result<f32, FormatError> {
    let v: f32 = text.trim().parse().map_err(|_| {
        FormatError::at_line(line, format!("column {column}: {text:?} is not a number"))
    })?;
    if !v.is_finite() {
        return Err(FormatError::at_line(
            line,
            format!("column {column}: {text:?} is not a finite number"),
        ));
    }
    Ok(v)
}

fn parse_time(text: &str, line: u64) -> Result<i64, FormatError> {
    text.trim().parse().map_err(|_| {
        FormatError::at_line(
            line,
            format!("t_ms: {text:?} is not a whole number of milliseconds"),
        )
    })
}

/// Parses a CSV stream. The first column must be `t_ms`; the header names the
/// other columns (the stream's schema). Every row must have as many fields as
/// the header, every value must be a finite number, and times must increase.
pub fn parse_csv(data: &[u8]) -> Result<ParsedStream, FormatError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(data);
    let mut records = reader.records();
    let header = match records.next() {
        Some(r) => r.map_err(|e| csv_error(&e))?,
        None => {
            return Err(FormatError::at_line(
                1,
                "empty file: expected a header row starting with t_ms",
            ));
        }
    };
    if header.get(0).map(|h| h.eq_ignore_ascii_case("t_ms")) != Some(true) {
        return Err(FormatError::at_line(
            1,
            "the first column of the header must be t_ms",
        ));
    }
    let schema: Vec<String> = header.iter().skip(1).map(str::to_string).collect();
    if schema.is_empty() {
        return Err(FormatError::at_line(
            1,
            "the header names no value columns after t_ms",
        ));
    }
    if schema.len() > MAX_STREAM_DIM {
        return Err(FormatError::at_line(
            1,
            format!(
                "the header names {} value columns; at most {MAX_STREAM_DIM} are read",
                schema.len()
            ),
        ));
    }
    let mut samples = Samples::new(schema.len());
    let mut row = Vec::with_capacity(schema.len());
    let mut last_t: Option<i64> = None;
    for record in records {
        let record = record.map_err(|e| csv_error(&e))?;
        let line = record.position().map(|p| p.line()).unwrap_or(0);
        if record.len() == 1 && record.get(0) == Some("") {
            continue; // a blank line
        }
        if record.len() != schema.len() + 1 {
            return Err(FormatError::at_line(
                line,
                format!(
                    "{} fields, but the header has {}",
                    record.len(),
                    schema.len() + 1
                ),
            ));
        }
        let t = parse_time(&record[0], line)?;
        if let Some(prev) = last_t
            && t <= prev
        {
            return Err(FormatError::at_line(
                line,
                format!("t_ms {t} does not come after {prev}"),
            ));
        }
        last_t = Some(t);
        row.clear();
        for (text, name) in record.iter().skip(1).zip(&schema) {
            row.push(parse_value(text, line, name)?);
        }
        samples.push(t, &row);
    }
    if samples.is_empty() {
        return Err(FormatError::at_line(2, "no samples after the header"));
    }
    Ok(ParsedStream {
        schema: Some(schema),
        kind: None,
        samples,
    })
}

fn csv_error(e: &csv::Error) -> FormatError {
    let line = e.position().map(|p| p.line()).unwrap_or(0);
    FormatError::at_line(line, e.to_string())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StreamJson {
    #[serde(default)]
    #[allow(dead_code)] // accepted so a GET body can be PUT back
    name: Option<String>,
    #[serde(default)]
    kind: Option<String>,
    #[serde(default)]
    dim: Option<usize>,
    #[serde(default)]
    schema: Option<Vec<String>>,
    t_ms: Vec<i64>,
    values: Vec<Vec<f64>>,
}

/// Parses a JSON stream (the body `GET` returns, or the same without `name`/`dim`).
pub fn parse_json(data: &[u8]) -> Result<ParsedStream, FormatError> {
    let de = &mut serde_json::Deserializer::from_slice(data);
    let s: StreamJson = serde_path_to_error::deserialize(de).map_err(FormatError::from_json)?;
    if s.t_ms.len() != s.values.len() {
        return Err(FormatError::in_field(
            "values",
            format!(
                "{} rows, but t_ms has {} times",
                s.values.len(),
                s.t_ms.len()
            ),
        ));
    }
    let dim = s
        .dim
        .or(s.schema.as_ref().map(Vec::len))
        .or(s.values.first().map(Vec::len))
        .ok_or_else(|| FormatError::in_field("values", "no samples"))?;
    if dim == 0 {
        return Err(FormatError::in_field(
            "values",
            "samples need at least one value",
        ));
    }
    if dim > MAX_STREAM_DIM {
        return Err(FormatError::in_field(
            if s.dim.is_some() { "dim" } else { "values" },
            format!("{dim} values per sample; at most {MAX_STREAM_DIM} are read"),
        ));
    }
    if let Some(schema) = &s.schema
        && schema.len() != dim
    {
        return Err(FormatError::in_field(
            "schema",
            format!("names {} dimensions, not {dim}", schema.len()),
        ));
    }
    let mut samples = Samples::new(dim);
    // `dim` may be only the body's claim: the row grows with the values
    // actually read (and a row of another length is refused below).
    let mut row = Vec::new();
    for (i, (t, values)) in s.t_ms.iter().zip(&s.values).enumerate() {
        if values.len() != dim {
            return Err(FormatError::in_field(
                format!("values[{i}]"),
                format!("{} values, expected {dim}", values.len()),
            ));
        }
        if i > 0 && *t <= s.t_ms[i - 1] {
            return Err(FormatError::in_field(
                format!("t_ms[{i}]"),
                "times must strictly increase",
            ));
        }
        row.clear();
        for (j, v) in values.iter().enumerate() {
            let f = *v as f32;
            if !f.is_finite() {
                return Err(FormatError::in_field(
                    format!("values[{i}][{j}]"),
                    "out of the range of f32",
                ));
            }
            row.push(f);
        }
        samples.push(*t, &row);
    }
    Ok(ParsedStream {
        schema: s.schema,
        kind: s.kind,
        samples,
    })
}

/// Writes a stream as CSV; values use the shortest text that reads back to the
/// same f32, so parse_csv(write_csv(s)) == s.
pub fn write_csv(schema: Option<&[String]>, samples: &Samples) -> String {
    let mut out = String::from("t_ms");
    for d in 0..samples.dim {
        out.push(',');
        match schema.and_then(|s| s.get(d)) {
            Some(name) => out.push_str(&csv_field(name)),
            None => out.push_str(&format!("v{d}")),
        }
    }
    out.push('\n');
    for (t, row) in samples.iter() {
        out.push_str(&t.to_string());
        for v in row {
            out.push(',');
            out.push_str(&v.to_string());
        }
        out.push('\n');
    }
    out
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips() {
        let p = parse_csv(b"t_ms,width,\"a,b\"\n0,1.5,2\n40,0.1,-3e-7\n").unwrap();
        assert_eq!(
            p.schema.as_deref(),
            Some(&["width".to_string(), "a,b".to_string()][..])
        );
        assert_eq!(p.samples.row(1), &[0.1, -3e-7]);
        let again = parse_csv(write_csv(p.schema.as_deref(), &p.samples).as_bytes()).unwrap();
        assert_eq!(again, p);
    }

    #[test]
    fn csv_errors_name_the_line() {
        let cases: [(&[u8], u64, &str); 6] = [
            (b"t_ms,a,b\n0,1,2\n40,1\n", 3, "2 fields"),
            (b"t_ms,a\n0,1\n10,abc\n", 3, "not a number"),
            (b"t_ms,a\n0,1\n10,NaN\n", 3, "not a finite number"),
            (b"t_ms,a\n0,1\n10,inf\n", 3, "not a finite number"),
            (b"t_ms,a\n10,1\n10,2\n", 3, "does not come after"),
            (b"time,a\n0,1\n", 1, "t_ms"),
        ];
        for (data, line, needle) in cases {
            let e = parse_csv(data).unwrap_err();
            assert_eq!(e.line, Some(line), "{e}");
            assert!(e.message.contains(needle), "{e}");
        }
        assert!(parse_csv(b"").is_err());
        assert!(parse_csv(b"t_ms,a\n").is_err());
    }

    #[test]
    fn json_errors_name_the_field() {
        let e = parse_json(br#"{"t_ms": [0, 10], "values": [[1, 2], [3]]}"#).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("values[1]"));
        let e = parse_json(br#"{"t_ms": [0, 10], "values": [[1], ["x"]]}"#).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("values[1][0]"));
        assert_eq!(e.line, Some(1));
        let e = parse_json(b"{\n  \"t_ms\": [0,\n").unwrap_err();
        assert_eq!(e.line, Some(3));
        let e = parse_json(br#"{"t_ms": [0], "values": [[1e300]]}"#).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("values[0][0]"));
        let ok = parse_json(
            br#"{"kind": "states", "schema": ["a"], "t_ms": [0, 5], "values": [[1], [2]]}"#,
        )
        .unwrap();
        assert_eq!(ok.samples.len(), 2);
        assert_eq!(ok.kind.as_deref(), Some("states"));
    }

    #[test]
    fn a_claimed_dimension_reserves_nothing() {
        // `dim` is the body's claim: reserving a row of 10^15 values
        // aborted the process (allocation failure) before any row was read.
        for rows in [
            r#""t_ms": [0], "values": [[1]]"#,
            r#""t_ms": [], "values": []"#,
        ] {
            let body = format!(r#"{{"dim": 1000000000000000, {rows}}}"#);
            let e = parse_json(body.as_bytes()).unwrap_err();
            assert_eq!(e.field.as_deref(), Some("dim"), "{e}");
        }
        let claim = format!(r#"{{"dim": {MAX_STREAM_DIM}, "t_ms": [0], "values": [[1]]}}"#);
        let e = parse_json(claim.as_bytes()).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("values[0]"), "{e}");
        let wide = format!(
            "t_ms{}\n0{}\n",
            ",a".repeat(MAX_STREAM_DIM + 1),
            ",1".repeat(MAX_STREAM_DIM + 1)
        );
        let e = parse_csv(wide.as_bytes()).unwrap_err();
        assert_eq!(e.line, Some(1), "{e}");
    }
}
