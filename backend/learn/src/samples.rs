//! Timed numeric samples: the plain form of a stream (visual states, joint
//! angles, glove pose and force, detector outputs) that every learner reads.

use serde::{Deserialize, Serialize};

/// `n` samples of `dim` values each, with a time in milliseconds per sample.
/// Values are row-major: sample `i` is `values[i*dim .. (i+1)*dim]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Samples {
    pub dim: usize,
    pub t_ms: Vec<i64>,
    pub values: Vec<f32>,
}

impl Samples {
    /// An empty sequence of `dim`-dimensional samples.
    pub fn new(dim: usize) -> Self {
        Samples {
            dim,
            t_ms: Vec::new(),
            values: Vec::new(),
        }
    }

    /// Appends one sample; `row` must have `dim` values.
    pub fn push(&mut self, t_ms: i64, row: &[f32]) {
        assert_eq!(row.len(), self.dim, "sample width must equal dim");
        self.t_ms.push(t_ms);
        self.values.extend_from_slice(row);
    }

    pub fn len(&self) -> usize {
        self.t_ms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_ms.is_empty()
    }

    /// The values of sample `i`.
    pub fn row(&self, i: usize) -> &[f32] {
        &self.values[i * self.dim..(i + 1) * self.dim]
    }

    /// Iterates over `(t_ms, values)` pairs.
    pub fn iter(&self) -> impl Iterator<Item = (i64, &[f32])> {
        self.t_ms
            .iter()
            .copied()
            .zip(self.values.chunks_exact(self.dim.max(1)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_row_major() {
        let mut s = Samples::new(2);
        s.push(0, &[1.0, 2.0]);
        s.push(40, &[3.0, 4.0]);
        assert_eq!(s.len(), 2);
        assert_eq!(s.row(1), &[3.0, 4.0]);
        let collected: Vec<_> = s.iter().map(|(t, r)| (t, r.to_vec())).collect();
        assert_eq!(collected, vec![(0, vec![1.0, 2.0]), (40, vec![3.0, 4.0])]);
    }
}
