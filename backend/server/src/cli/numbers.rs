//! CSV files of numbers for the commands that read points or inputs: one
//! row per line, no header, commas between values, blank lines skipped.
//! Every error names the file, the line and, for a bad value, the column.

use anyhow::Context;
use std::path::Path;

/// The rows of `path`. With `width`, each must have that many values;
/// without, as many as the first row. A value must be a finite number.
pub fn read_rows(path: &Path, width: Option<usize>) -> anyhow::Result<Vec<Vec<f64>>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut expected = width;
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = line.split(',').collect();
        match expected {
            Some(n) => anyhow::ensure!(
                cells.len() == n,
                "{}:{}: {} value{} where {} {} expected{}",
                path.display(),
                i + 1,
                cells.len(),
                if cells.len() == 1 { "" } else { "s" },
                n,
                if n == 1 { "is" } else { "are" },
                if width.is_some() {
                    ""
                } else {
                    " (as on the first row)"
                }
            ),
            None => expected = Some(cells.len()),
        }
        let row = cells
            .iter()
            .enumerate()
            .map(|(j, c)| {
                c.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .with_context(|| {
                        format!(
                            "{}:{}: column {}: {:?} is not a finite number",
                            path.display(),
                            i + 1,
                            j + 1,
                            c.trim()
                        )
                    })
            })
            .collect::<anyhow::Result<Vec<f64>>>()?;
        rows.push(row);
    }
    Ok(rows)
}

/// The rows as f32, refusing (with the row and column) a value f32 cannot hold.
/// Rows are numbered as `read_rows` returns them, blank lines skipped.
pub fn as_f32(path: &Path, rows: Vec<Vec<f64>>) -> anyhow::Result<Vec<Vec<f32>>> {
    rows.into_iter()
        .enumerate()
        .map(|(i, row)| {
            row.into_iter()
                .enumerate()
                .map(|(j, v)| {
                    let x = v as f32;
                    anyhow::ensure!(
                        x.is_finite(),
                        "{}: row {}: column {}: {v} is beyond single precision",
                        path.display(),
                        i + 1,
                        j + 1
                    );
                    Ok(x)
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str, width: Option<usize>) -> anyhow::Result<Vec<Vec<f64>>> {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("points.csv");
        std::fs::write(&path, text).unwrap();
        read_rows(&path, width).map_err(|e| {
            anyhow::anyhow!(
                e.to_string()
                    .replace(&path.display().to_string(), "points.csv")
            )
        })
    }

    #[test]
    fn rows_are_read_and_bad_ones_named() {
        assert_eq!(
            read("1,2\n\n3, 4.5\n", None).unwrap(),
            vec![vec![1.0, 2.0], vec![3.0, 4.5]]
        );
        assert_eq!(
            read("1,2\n3\n", None).unwrap_err().to_string(),
            "points.csv:2: 1 value where 2 are expected (as on the first row)"
        );
        assert_eq!(
            read("1,2\n", Some(3)).unwrap_err().to_string(),
            "points.csv:1: 2 values where 3 are expected"
        );
        assert_eq!(
            read("1,NaN\n", None).unwrap_err().to_string(),
            "points.csv:1: column 2: \"NaN\" is not a finite number"
        );
        assert_eq!(
            read("1,x\n", None).unwrap_err().to_string(),
            "points.csv:1: column 2: \"x\" is not a finite number"
        );
        let path = std::path::Path::new("x.csv");
        assert_eq!(as_f32(path, vec![vec![1.5]]).unwrap(), vec![vec![1.5f32]]);
        assert_eq!(
            as_f32(path, vec![vec![0.0], vec![1.0, 1e39]])
                .unwrap_err()
                .to_string(),
            "x.csv: row 2: column 2: 1000000000000000000000000000000000000000 is beyond single precision"
        );
    }
}
