//! The first two principal components of a set of states (the
//! logic-words paper's PCA of memory cells, Figs. 6–9 and 14). Only the two
//! leading components of an H × H covariance (H ≤ 700) are needed, so they
//! are found by power iteration with deflation rather than a full
//! eigendecomposition.

use ndarray::{Array1, Array2};

/// The mean of `rows` and their first two principal axes (unit vectors),
/// with the variance each explains.
#[derive(Debug, Clone)]
pub struct Components {
    pub mean: Vec<f64>,
    pub axes: [Vec<f64>; 2],
    pub variance: [f64; 2],
}

/// The leading eigenvector and eigenvalue of a symmetric matrix.
fn leading(c: &Array2<f64>) -> (Array1<f64>, f64) {
    let d = c.nrows();
    // A start with a part along every axis (a fixed, uneven one).
    let mut v = Array1::from_iter((0..d).map(|i| 1.0 + (i as f64 * 0.618).fract()));
    let mut lambda = 0.0;
    for _ in 0..1000 {
        let w = c.dot(&v);
        let norm = w.dot(&w).sqrt();
        if norm == 0.0 {
            return (v, 0.0);
        }
        let next = w / norm;
        let moved = (&next - &v).mapv(f64::abs).sum();
        v = next;
        lambda = norm;
        if moved < 1e-10 {
            break;
        }
    }
    (v, lambda)
}

pub fn components(rows: &[Vec<f32>]) -> Components {
    let (n, d) = (rows.len(), rows.first().map_or(0, Vec::len));
    let x = Array2::from_shape_fn((n, d), |(i, j)| f64::from(rows[i][j]));
    let mean = x
        .mean_axis(ndarray::Axis(0))
        .unwrap_or_else(|| Array1::zeros(d));
    let centred = &x - &mean;
    let mut c = centred.t().dot(&centred) / (n.max(2) - 1) as f64;
    let (a, la) = leading(&c);
    // Deflate: take the first component's share out, then find the next.
    let outer = a
        .view()
        .insert_axis(ndarray::Axis(1))
        .dot(&a.view().insert_axis(ndarray::Axis(0)));
    c -= &(outer * la);
    let (b, lb) = leading(&c);
    Components {
        mean: mean.to_vec(),
        axes: [a.to_vec(), b.to_vec()],
        variance: [la, lb],
    }
}

impl Components {
    pub fn project(&self, row: &[f32]) -> [f64; 2] {
        let along = |axis: &[f64]| {
            row.iter()
                .zip(&self.mean)
                .zip(axis)
                .map(|((v, m), a)| (f64::from(*v) - m) * a)
                .sum()
        };
        [along(&self.axes[0]), along(&self.axes[1])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_components_are_the_directions_of_most_spread() {
        // Points spread along (1, 1, 0) most, then along (1, -1, 0), not at all in z.
        let mut rows = Vec::new();
        for i in -5i32..=5 {
            for j in -1i32..=1 {
                let (a, b) = (i as f32, 0.3 * j as f32);
                rows.push(vec![a + b, a - b, 0.0]);
            }
        }
        let c = components(&rows);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((c.axes[0][0].abs() - s).abs() < 1e-6 && (c.axes[0][1].abs() - s).abs() < 1e-6);
        assert!(c.axes[0][2].abs() < 1e-6);
        let dot = c.axes[0][0] * c.axes[1][0] + c.axes[0][1] * c.axes[1][1];
        assert!((c.axes[1][0].abs() - s).abs() < 1e-6 && dot.abs() < 1e-6);
        assert!(c.variance[0] > c.variance[1] && c.variance[1] > 0.0);
        let p = c.project(&[1.0, 1.0, 0.0]);
        assert!((p[0].abs() - 2.0f64.sqrt()).abs() < 1e-6 && p[1].abs() < 1e-6);
    }
}
