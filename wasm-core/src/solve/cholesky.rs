//! In-place dense Cholesky (LLᵀ) of a small symmetric positive definite matrix, row-major, with
//! the factor kept up to date when one row and column is appended or removed (the active-set
//! solver's free set changes by one target per step).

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
    factor_strided(a, n, n, min_pivot)
}

/// [`factor`] for the leading `n`×`n` block of a matrix stored with row stride `stride` ≥ `n`.
pub fn factor_strided(a: &mut [f64], n: usize, stride: usize, min_pivot: f64) -> bool {
    for j in 0..n {
        let rj = j * stride;
        let mut d = a[rj + j];
        for k in 0..j {
            d -= a[rj + k] * a[rj + k];
        }
        if !(d > min_pivot) {
            return false;
        }
        let d = d.sqrt();
        a[rj + j] = d;
        let inv = 1.0 / d;
        for i in j + 1..n {
            let ri = i * stride;
            let mut s = a[ri + j];
            for k in 0..j {
                s -= a[ri + k] * a[rj + k];
            }
            a[ri + j] = s * inv;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place (`b` becomes x) with the factor from [`factor`].
pub fn solve(l: &[f64], n: usize, b: &mut [f64]) {
    solve_strided(l, n, n, b)
}

/// [`solve`] with a factor stored with row stride `stride`.
pub fn solve_strided(l: &[f64], n: usize, stride: usize, b: &mut [f64]) {
    for i in 0..n {
        let ri = i * stride;
        let mut s = b[i];
        for k in 0..i {
            s -= l[ri + k] * b[k];
        }
        b[i] = s / l[ri + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * stride + i] * b[k];
        }
        b[i] = s / l[i * stride + i];
    }
}

/// Grows the `m`×`m` factor `l` (row stride `stride` > `m`) to `m + 1` for the matrix with one row
/// and column appended: `col` holds its first `m` entries (the new column above the diagonal is
/// `col`, which this overwrites) and `diag` its diagonal entry. Returns `false` (the factor is left
/// at `m`) when the new pivot falls below `min_pivot`.
///
/// ```
/// use blendface_core::solve::cholesky::{append, factor_strided};
/// // [[4, 2], [2, 3]] factored as 1×1, then grown to 2×2
/// let mut l = [4.0, 0.0, 0.0, 0.0];
/// assert!(factor_strided(&mut l, 1, 2, 1e-12));
/// assert!(append(&mut l, 1, 2, &mut [2.0], 3.0, 1e-12));
/// assert_eq!(l, [2.0, 0.0, 1.0, 2f64.sqrt()]);
/// ```
pub fn append(l: &mut [f64], m: usize, stride: usize, col: &mut [f64], diag: f64, min_pivot: f64) -> bool {
    // y = L⁻¹ col is the new row; its pivot is √(diag − |y|²)
    let mut d = diag;
    for i in 0..m {
        let ri = i * stride;
        let mut s = col[i];
        for k in 0..i {
            s -= l[ri + k] * col[k];
        }
        let y = s / l[ri + i];
        col[i] = y;
        d -= y * y;
    }
    if !(d > min_pivot) {
        return false;
    }
    let rm = m * stride;
    l[rm..rm + m].copy_from_slice(&col[..m]);
    l[rm + m] = d.sqrt();
    true
}

/// Shrinks the `m`×`m` factor `l` (row stride `stride`) to `m − 1` for the matrix with row and
/// column `p` removed: the rows below `p` move up, and the trailing block takes back the removed
/// column's share by a rank-one update (Givens-style, so it stays positive definite). `x` is
/// scratch of at least `m` entries.
///
/// ```
/// use blendface_core::solve::cholesky::{factor_strided, remove};
/// // diag(4, 9, 16) with its middle row and column removed is diag(4, 16)
/// let mut l = [4.0, 0.0, 0.0, 0.0, 9.0, 0.0, 0.0, 0.0, 16.0];
/// assert!(factor_strided(&mut l, 3, 3, 1e-12));
/// remove(&mut l, 3, 3, 1, &mut [0.0; 3]);
/// assert_eq!((l[0], l[3], l[4]), (2.0, 0.0, 4.0));
/// ```
pub fn remove(l: &mut [f64], m: usize, stride: usize, p: usize, x: &mut [f64]) {
    // the removed column below the diagonal, then rows p+1.. moved up and column p dropped
    for i in p + 1..m {
        x[i - p - 1] = l[i * stride + p];
    }
    for i in p + 1..m {
        let (src, dst) = (i * stride, (i - 1) * stride);
        for k in 0..p {
            l[dst + k] = l[src + k];
        }
        for k in p + 1..=i {
            l[dst + k - 1] = l[src + k];
        }
    }
    // the trailing block L₂₂ (rows and columns p.. of the new factor): L₂₂' L₂₂'ᵀ = L₂₂ L₂₂ᵀ + x xᵀ
    let r = m - 1 - p;
    for k in 0..r {
        let kk = (p + k) * stride + p + k;
        let lkk = l[kk];
        let rr = lkk.hypot(x[k]);
        let (c, s) = (rr / lkk, x[k] / lkk);
        l[kk] = rr;
        for i in k + 1..r {
            let ik = (p + i) * stride + p + k;
            l[ik] = (l[ik] + s * x[i]) / c;
            x[i] = c * x[i] - s * l[ik];
        }
    }
}
