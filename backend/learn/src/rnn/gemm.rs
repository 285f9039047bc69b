//! C = βC + A·B (B possibly transposed) and C += AᵀB for row-major `f32`
//! slices, through `ndarray`'s general matrix product (matrixmultiply's
//! SGEMM underneath).

use ndarray::linalg::general_mat_mul;
use ndarray::{ArrayView2, ArrayViewMut2};

fn view(rows: usize, cols: usize, data: &[f32]) -> ArrayView2<'_, f32> {
    ArrayView2::from_shape((rows, cols), data).expect("the slice holds rows × cols values")
}

fn view_mut(rows: usize, cols: usize, data: &mut [f32]) -> ArrayViewMut2<'_, f32> {
    ArrayViewMut2::from_shape((rows, cols), data).expect("the slice holds rows × cols values")
}

/// `c (m×n) = beta·c + a (m×k) · b`, where `b` is k×n row-major, or n×k
/// row-major read transposed when `b_transposed`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn gemm(
    m: usize,
    k: usize,
    n: usize,
    a: &[f32],
    b: &[f32],
    b_transposed: bool,
    beta: f32,
    c: &mut [f32],
) {
    let a = view(m, k, a);
    let mut c = view_mut(m, n, c);
    if b_transposed {
        general_mat_mul(1.0, &a, &view(n, k, b).t(), beta, &mut c);
    } else {
        general_mat_mul(1.0, &a, &view(k, n, b), beta, &mut c);
    }
}

/// `c (m×n) += aᵀ · b` where `a` is k×m and `b` k×n, both row-major.
pub(crate) fn gemm_at_b(m: usize, k: usize, n: usize, a: &[f32], b: &[f32], c: &mut [f32]) {
    general_mat_mul(
        1.0,
        &view(k, m, a).t(),
        &view(k, n, b),
        1.0,
        &mut view_mut(m, n, c),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_match_the_definition() {
        // a 2×3, b 3×2
        let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let b = [7.0, 8.0, 9.0, 10.0, 11.0, 12.0];
        let mut c = [0.0; 4];
        gemm(2, 3, 2, &a, &b, false, 0.0, &mut c);
        assert_eq!(c, [58.0, 64.0, 139.0, 154.0]);
        // b given as its transpose (2×3), added to c.
        let bt = [7.0, 9.0, 11.0, 8.0, 10.0, 12.0];
        let mut c2 = [1.0; 4];
        gemm(2, 3, 2, &a, &bt, true, 1.0, &mut c2);
        assert_eq!(c2, [59.0, 65.0, 140.0, 155.0]);
        // aᵀ b with a 3×2 (so aᵀ is 2×3), b 3×2.
        let a3 = [1.0, 4.0, 2.0, 5.0, 3.0, 6.0];
        let mut c3 = [0.0; 4];
        gemm_at_b(2, 3, 2, &a3, &b, &mut c3);
        assert_eq!(c3, [58.0, 64.0, 139.0, 154.0]);
    }
}
