//! In-place dense Cholesky (LLᵀ) of a small symmetric positive definite matrix, row-major.

/// Factors the leading `n`×`n` block of `a` (row stride `n`) in place into its lower triangle.
/// Returns `false` when a pivot falls below `min_pivot` (the matrix is singular or indefinite
/// to working precision); `a` is then partly overwritten.
///
/// ```
/// let mut a = [4.0, 2.0, 2.0, 3.0];
/// assert!(blendface_core::solve::cholesky::factor(&mut a, 2, 1e-12));
/// assert_eq!(a[0], 2.0);
/// ```
pub fn factor(a: &mut [f64], n: usize, min_pivot: f64) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if !(d > min_pivot) {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        let inv = 1.0 / d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            let (ri, rj) = (i * n, j * n);
            for k in 0..j {
                s -= a[ri + k] * a[rj + k];
            }
            a[i * n + j] = s * inv;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place (`b` becomes x) with the factor from [`factor`].
pub fn solve(l: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}
