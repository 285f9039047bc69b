//! The Dynamic Time Alignment Kernel (Shimodaira et al. 2002), the
//! similarity of two sequences of frames that ACA and the event
//! segmentation of the tactile-glove paper build on (§III-A, eq. 4):
//!
//! κ_ij = exp(−‖x_i − y_j‖² / (2σ²)),
//! u_11 = 2 κ_11,
//! u_ij = max(u_{i−1,j} + κ_ij, u_{i−1,j−1} + 2 κ_ij, u_{i,j−1} + κ_ij),
//! τ(X, Y) = u_nm / (n + m).
//!
//! τ is symmetric, lies in [0, 1] and is 1 when the sequences are equal.

/// The Gaussian frame kernel with bandwidth σ.
pub fn frame_kernel(x: &[f64], y: &[f64], sigma: f64) -> f64 {
    let d2: f64 = x.iter().zip(y).map(|(a, b)| (a - b) * (a - b)).sum();
    (-d2 / (2.0 * sigma * sigma)).exp()
}

/// τ(X, Y) for frame sequences `x` and `y` (each frame a vector of the
/// same length); 0 when either is empty.
pub fn dtak(x: &[Vec<f64>], y: &[Vec<f64>], sigma: f64) -> f64 {
    dtak_with(x.len(), y.len(), |i, j| frame_kernel(&x[i], &y[j], sigma))
}

/// τ over a precomputed frame kernel `k(i, j)` between frames `0..n` of
/// one sequence and `0..m` of the other.
pub fn dtak_with(n: usize, m: usize, k: impl Fn(usize, usize) -> f64) -> f64 {
    if n == 0 || m == 0 {
        return 0.0;
    }
    // One row of u at a time: u[j] is u_{i, j+1}.
    let mut previous = vec![f64::NEG_INFINITY; m];
    let mut current = vec![f64::NEG_INFINITY; m];
    for i in 0..n {
        for j in 0..m {
            let kij = k(i, j);
            current[j] = if i == 0 && j == 0 {
                2.0 * kij
            } else {
                let up = if i > 0 {
                    previous[j] + kij
                } else {
                    f64::NEG_INFINITY
                };
                let diagonal = if i > 0 && j > 0 {
                    previous[j - 1] + 2.0 * kij
                } else {
                    f64::NEG_INFINITY
                };
                let left = if j > 0 {
                    current[j - 1] + kij
                } else {
                    f64::NEG_INFINITY
                };
                up.max(diagonal).max(left)
            };
        }
        std::mem::swap(&mut previous, &mut current);
    }
    previous[m - 1] / (n + m) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seq(values: &[f64]) -> Vec<Vec<f64>> {
        values.iter().map(|&v| vec![v]).collect()
    }

    #[test]
    fn a_hand_computed_case() {
        // X = (0, 1), Y = (0, 0, 1), σ = 1: κ = exp(−d²/2).
        let e = (-0.5f64).exp();
        // κ rows: x=0 → (1, 1, e); x=1 → (e, e, 1).
        // u_11 = 2; u_12 = 2 + 1 = 3; u_13 = 3 + e;
        // u_21 = 2 + e; u_22 = max(3 + e, 2 + 2e, 2 + e + e) = 3 + e;
        // u_23 = max(u_13 + 1, u_12 + 2, u_22 + 1) = max(4 + e, 5, 4 + e) = 5.
        let tau = dtak(&seq(&[0.0, 1.0]), &seq(&[0.0, 0.0, 1.0]), 1.0);
        assert!((tau - 5.0 / 5.0).abs() < 1e-12, "{tau}");
        let x = seq(&[0.0, 2.0]);
        let y = seq(&[1.0]);
        // κ = (e, e) with d = 1: u_11 = 2e, u_21 = 3e; τ = 3e / 3.
        assert!((dtak(&x, &y, 1.0) - e).abs() < 1e-12);
    }

    #[test]
    fn symmetric_bounded_and_one_on_itself() {
        let a = seq(&[0.1, 0.5, 0.9, 0.4, 0.2]);
        let b = seq(&[0.0, 0.6, 0.6, 1.0, 0.3, 0.2, 0.1]);
        for sigma in [0.1, 0.5, 2.0] {
            let ab = dtak(&a, &b, sigma);
            let ba = dtak(&b, &a, sigma);
            assert!((ab - ba).abs() < 1e-12);
            assert!((0.0..=1.0).contains(&ab));
            assert!((dtak(&a, &a, sigma) - 1.0).abs() < 1e-12);
        }
        assert_eq!(dtak(&a, &[], 1.0), 0.0);
    }
}
