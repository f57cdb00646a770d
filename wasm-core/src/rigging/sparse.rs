//! Sparse symmetric positive definite systems: assembled from triplets, factored once by
//! nalgebra-sparse's sparse Cholesky, then solved for x, y and z together.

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

/// A factored SPD matrix.
pub struct Spd {
    chol: CscCholesky<f64>,
    n: usize,
}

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
    let coo = CooMatrix::try_from_triplets(t.n, t.n, t.rows.clone(), t.cols.clone(), t.vals.clone()).map_err(|e| format!("{e}"))?;
    let csc = CscMatrix::from(&coo);
    let chol = CscCholesky::factor(&csc).map_err(|_| "the system is not positive definite".to_string())?;
    Ok(Spd { chol, n: t.n })
}

impl Spd {
    /// Solves for three right-hand sides at once (one per coordinate).
    pub fn solve3(&self, b: &[[f64; 3]]) -> Vec<[f64; 3]> {
        let m = DMatrix::from_fn(self.n, 3, |r, c| b[r][c]);
        let x = self.chol.solve(&m);
        (0..self.n).map(|r| [x[(r, 0)], x[(r, 1)], x[(r, 2)]]).collect()
    }
}
