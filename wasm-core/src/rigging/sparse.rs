//! Sparse symmetric positive definite systems: assembled from triplets, factored once by
//! nalgebra-sparse's sparse Cholesky, then solved for x, y and z together. When the factorisation
//! fails (a matrix that rounding leaves barely definite: degenerate triangles, a free part), the
//! system is solved by Jacobi-preconditioned conjugate gradients instead.

use nalgebra::DMatrix;
use nalgebra_sparse::factorization::CscCholesky;
use nalgebra_sparse::{CooMatrix, CscMatrix};

/// Triplets (row, column, value) of a symmetric matrix; repeated entries add up.
#[derive(Clone, Debug, Default)]
pub struct Triplets {
    pub n: usize,
    pub rows: Vec<usize>,
    pub cols: Vec<usize>,
    pub vals: Vec<f64>,
}

impl Triplets {
    pub fn new(n: usize) -> Triplets {
        Triplets { n, ..Default::default() }
    }

    pub fn add(&mut self, r: usize, c: usize, v: f64) {
        self.rows.push(r);
        self.cols.push(c);
        self.vals.push(v);
    }

    /// Adds `v` on the diagonal of every row.
    pub fn add_identity(&mut self, v: f64) {
        for i in 0..self.n {
            self.add(i, i, v);
        }
    }

    /// Appends another matrix's entries scaled by `s`.
    pub fn add_scaled(&mut self, other: &Triplets, s: f64) {
        self.rows.extend_from_slice(&other.rows);
        self.cols.extend_from_slice(&other.cols);
        self.vals.extend(other.vals.iter().map(|v| v * s));
    }
}

/// A factored SPD matrix, or the matrix kept for conjugate gradients when it would not factor.
pub enum Spd {
    Cholesky { chol: CscCholesky<f64>, n: usize },
    Cg { a: CscMatrix<f64>, inv_diag: Vec<f64> },
}

/// Conjugate gradients stop at this relative residual ‖r‖/‖b‖ …
pub const CG_TOLERANCE: f64 = 1e-10;
/// … or after this many iterations per unknown's square root (at least 200).
pub const CG_ITERATIONS_PER_SQRT_N: usize = 40;

/// Factors the matrix the triplets describe.
///
/// ```
/// use blendface_core::rigging::sparse::*;
/// let mut t = Triplets::new(2);
/// t.add(0, 0, 4.0); t.add(1, 1, 2.0); t.add(0, 1, 1.0); t.add(1, 0, 1.0);
/// let x = factor(&t).unwrap().solve3(&[[5.0, 0.0, 0.0], [3.0, 0.0, 0.0]]);
/// assert!((x[0][0] - 1.0).abs() < 1e-12 && (x[1][0] - 1.0).abs() < 1e-12);
/// ```
pub fn factor(t: &Triplets) -> Result<Spd, String> {
    let csc = assemble(t)?;
    match CscCholesky::factor(&csc) {
        Ok(chol) => Ok(Spd::Cholesky { chol, n: t.n }),
        Err(_) => conjugate_gradients(csc),
    }
}

/// Keeps the matrix for Jacobi-preconditioned conjugate gradients, without trying Cholesky.
///
/// ```
/// use blendface_core::rigging::sparse::*;
/// let mut t = Triplets::new(2);
/// t.add(0, 0, 4.0); t.add(1, 1, 2.0); t.add(0, 1, 1.0); t.add(1, 0, 1.0);
/// let x = factor_cg(&t).unwrap().solve3(&[[5.0, 0.0, 0.0], [3.0, 0.0, 0.0]]);
/// assert!((x[0][0] - 1.0).abs() < 1e-8 && (x[1][0] - 1.0).abs() < 1e-8);
/// ```
pub fn factor_cg(t: &Triplets) -> Result<Spd, String> {
    conjugate_gradients(assemble(t)?)
}

fn assemble(t: &Triplets) -> Result<CscMatrix<f64>, String> {
    let coo = CooMatrix::try_from_triplets(t.n, t.n, t.rows.clone(), t.cols.clone(), t.vals.clone()).map_err(|e| format!("{e}"))?;
    Ok(CscMatrix::from(&coo))
}

fn conjugate_gradients(a: CscMatrix<f64>) -> Result<Spd, String> {
    let n = a.nrows();
    let mut diag = vec![0.0; n];
    for (r, c, v) in a.triplet_iter() {
        if r == c {
            diag[r] += *v;
        }
    }
    if diag.iter().any(|d| !(*d > 0.0)) {
        return Err("the system is not positive definite (a zero or negative diagonal)".into());
    }
    Ok(Spd::Cg { a, inv_diag: diag.iter().map(|d| 1.0 / d).collect() })
}

/// y = A x for a symmetric CSC matrix (column j's entries scattered into y).
fn mul(a: &CscMatrix<f64>, x: &[f64], y: &mut [f64]) {
    y.iter_mut().for_each(|v| *v = 0.0);
    for (j, col) in a.col_iter().enumerate() {
        let xj = x[j];
        for (&i, &v) in col.row_indices().iter().zip(col.values()) {
            y[i] += v * xj;
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Preconditioned conjugate gradients for one right-hand side, from x = 0.
fn cg(a: &CscMatrix<f64>, inv_diag: &[f64], b: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut x = vec![0.0; n];
    let bn = dot(b, b).sqrt();
    if bn == 0.0 {
        return x;
    }
    let mut r = b.to_vec();
    let mut z: Vec<f64> = r.iter().zip(inv_diag).map(|(r, d)| r * d).collect();
    let mut p = z.clone();
    let mut ap = vec![0.0; n];
    let mut rz = dot(&r, &z);
    let max_iter = (CG_ITERATIONS_PER_SQRT_N * (n as f64).sqrt() as usize).max(200);
    for _ in 0..max_iter {
        mul(a, &p, &mut ap);
        let pap = dot(&p, &ap);
        if !(pap > 0.0) {
            break;
        }
        let alpha = rz / pap;
        for i in 0..n {
            x[i] += alpha * p[i];
            r[i] -= alpha * ap[i];
        }
        if dot(&r, &r).sqrt() <= CG_TOLERANCE * bn {
            break;
        }
        for i in 0..n {
            z[i] = r[i] * inv_diag[i];
        }
        let rz_next = dot(&r, &z);
        let beta = rz_next / rz;
        rz = rz_next;
        for i in 0..n {
            p[i] = z[i] + beta * p[i];
        }
    }
    x
}

impl Spd {
    /// Solves for three right-hand sides at once (one per coordinate).
    pub fn solve3(&self, b: &[[f64; 3]]) -> Vec<[f64; 3]> {
        match self {
            Spd::Cholesky { chol, n } => {
                let m = DMatrix::from_fn(*n, 3, |r, c| b[r][c]);
                let x = chol.solve(&m);
                (0..*n).map(|r| [x[(r, 0)], x[(r, 1)], x[(r, 2)]]).collect()
            }
            Spd::Cg { a, inv_diag } => {
                let cols: Vec<Vec<f64>> = (0..3).map(|c| cg(a, inv_diag, &b.iter().map(|v| v[c]).collect::<Vec<_>>())).collect();
                (0..b.len()).map(|r| [cols[0][r], cols[1][r], cols[2][r]]).collect()
            }
        }
    }

    /// Whether the system was factored (false: it is solved by conjugate gradients).
    pub fn is_factored(&self) -> bool {
        matches!(self, Spd::Cholesky { .. })
    }
}
