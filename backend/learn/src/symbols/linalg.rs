//! The little dense linear algebra the HDP-HMM's emissions need: matrices
//! of a few rows (2 to 4), row-major, with the Cholesky factor of a
//! symmetric positive-definite one, solves and inverses through it.

/// A row-major `rows` × `cols` matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Mat {
    pub rows: usize,
    pub cols: usize,
    pub data: Vec<f64>,
}

impl Mat {
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            data: vec![0.0; rows * cols],
        }
    }

    pub fn identity(n: usize) -> Self {
        let mut m = Self::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = 1.0;
        }
        m
    }

    pub fn scaled(mut self, s: f64) -> Self {
        self.data.iter_mut().for_each(|v| *v *= s);
        self
    }

    pub fn add(&self, other: &Self) -> Self {
        Self {
            rows: self.rows,
            cols: self.cols,
            data: self
                .data
                .iter()
                .zip(&other.data)
                .map(|(a, b)| a + b)
                .collect(),
        }
    }

    pub fn sub(&self, other: &Self) -> Self {
        Self {
            rows: self.rows,
            cols: self.cols,
            data: self
                .data
                .iter()
                .zip(&other.data)
                .map(|(a, b)| a - b)
                .collect(),
        }
    }

    pub fn transpose(&self) -> Self {
        let mut t = Self::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                t[(j, i)] = self[(i, j)];
            }
        }
        t
    }

    pub fn mul(&self, other: &Self) -> Self {
        assert_eq!(self.cols, other.rows);
        let mut out = Self::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self[(i, k)];
                for j in 0..other.cols {
                    out[(i, j)] += a * other[(k, j)];
                }
            }
        }
        out
    }

    /// `self · x` for a vector.
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        (0..self.rows)
            .map(|i| (0..self.cols).map(|j| self[(i, j)] * x[j]).sum())
            .collect()
    }

    /// Adds `a bᵀ · w` (an outer product).
    pub fn add_outer(&mut self, a: &[f64], b: &[f64], w: f64) {
        for i in 0..self.rows {
            for j in 0..self.cols {
                self[(i, j)] += w * a[i] * b[j];
            }
        }
    }

    /// The lower-triangular L with L Lᵀ = self, or None when not positive definite.
    pub fn cholesky(&self) -> Option<Self> {
        let n = self.rows;
        let mut l = Self::zeros(n, n);
        for j in 0..n {
            let mut d = self[(j, j)];
            for k in 0..j {
                d -= l[(j, k)] * l[(j, k)];
            }
            if !(d > 0.0 && d.is_finite()) {
                return None;
            }
            let d = d.sqrt();
            l[(j, j)] = d;
            for i in j + 1..n {
                let mut s = self[(i, j)];
                for k in 0..j {
                    s -= l[(i, k)] * l[(j, k)];
                }
                l[(i, j)] = s / d;
            }
        }
        Some(l)
    }

    /// The symmetric part, ½ (M + Mᵀ): rounding keeps no matrix exactly symmetric.
    pub fn symmetrised(&self) -> Self {
        self.add(&self.transpose()).scaled(0.5)
    }
}

impl std::ops::Index<(usize, usize)> for Mat {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        &self.data[i * self.cols + j]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Mat {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        &mut self.data[i * self.cols + j]
    }
}

/// Solves L y = b for lower-triangular L.
pub fn forward_solve(l: &Mat, b: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; b.len()];
    for i in 0..l.rows {
        let s: f64 = (0..i).map(|k| l[(i, k)] * y[k]).sum();
        y[i] = (b[i] - s) / l[(i, i)];
    }
    y
}

/// Solves Lᵀ x = y for lower-triangular L.
pub fn backward_solve(l: &Mat, y: &[f64]) -> Vec<f64> {
    let n = l.rows;
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| l[(k, i)] * x[k]).sum();
        x[i] = (y[i] - s) / l[(i, i)];
    }
    x
}

/// The inverse of an SPD matrix from its Cholesky factor.
pub fn inverse_from_cholesky(l: &Mat) -> Mat {
    let n = l.rows;
    let mut inv = Mat::zeros(n, n);
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        let x = backward_solve(l, &forward_solve(l, &e));
        for i in 0..n {
            inv[(i, j)] = x[i];
        }
    }
    inv.symmetrised()
}

/// log |M| from M's Cholesky factor.
pub fn log_det_from_cholesky(l: &Mat) -> f64 {
    2.0 * (0..l.rows).map(|i| l[(i, i)].ln()).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_inverse_and_determinant() {
        let m = Mat {
            rows: 3,
            cols: 3,
            data: vec![4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0],
        };
        let l = m.cholesky().unwrap();
        let back = l.mul(&l.transpose());
        assert!(
            back.data
                .iter()
                .zip(&m.data)
                .all(|(a, b)| (a - b).abs() < 1e-12)
        );
        let inv = inverse_from_cholesky(&l);
        let eye = m.mul(&inv);
        assert!(
            eye.data
                .iter()
                .zip(&Mat::identity(3).data)
                .all(|(a, b)| (a - b).abs() < 1e-12)
        );
        // det = 4(15 − 1) − 2(6 − 0.6) + 0.6(2 − 3) = 56 − 10.8 − 0.6.
        assert!((log_det_from_cholesky(&l) - 44.6f64.ln()).abs() < 1e-12);
        assert!(
            Mat {
                rows: 2,
                cols: 2,
                data: vec![1.0, 2.0, 2.0, 1.0]
            }
            .cholesky()
            .is_none()
        );
    }
}
