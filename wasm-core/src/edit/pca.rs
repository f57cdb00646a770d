//! Principal components of a rig's targets (survey §2.2.2): the orthonormal directions that explain
//! most of the targets' deltas, from the eigen decomposition of their Gram matrix (targets ×
//! targets, so the cost is linear in the vertex count). The neutral is the origin: a weight of 0 on
//! every component is the neutral face, as it is for the targets.

use nalgebra::{DMatrix, SymmetricEigen};

/// The result of [`pca`].
#[derive(Clone, Debug)]
pub struct Pca {
    /// Every eigenvalue of the Gram matrix, descending (the variance each component explains).
    pub variance: Vec<f64>,
    /// The first K components as unit-norm dense deltas (x y z per vertex), mutually orthogonal.
    pub components: Vec<Vec<f32>>,
    /// Per target, its K coordinates on the components (target-major): d_i ≈ Σ_j c_ij u_j.
    pub coords: Vec<f32>,
    /// Per target, the largest vertex distance between the target and its K-component rebuild.
    pub error: Vec<f32>,
}

/// PCA of `deltas` (n dense deltas of equal length), keeping `k` components (at most n, and only
/// those with a non-zero eigenvalue).
///
/// ```
/// use blendface_core::edit::pca::pca;
/// // two targets along the same direction: one component explains them
/// let p = pca(&[&[1.0, 0.0, 0.0], &[2.0, 0.0, 0.0]], 1);
/// assert!((p.variance[0] - 5.0).abs() < 1e-9 && p.variance[1].abs() < 1e-9);
/// assert!(p.error.iter().all(|&e| e < 1e-6));
/// ```
pub fn pca(deltas: &[&[f32]], k: usize) -> Pca {
    let n = deltas.len();
    let len = deltas.first().map_or(0, |d| d.len());
    // Gram matrix, upper triangle then mirrored
    let mut g = DMatrix::<f64>::zeros(n, n);
    for i in 0..n {
        for j in i..n {
            let (a, b) = (deltas[i], deltas[j]);
            let mut s = 0.0f64;
            for c in 0..len.min(a.len()).min(b.len()) {
                s += a[c] as f64 * b[c] as f64;
            }
            g[(i, j)] = s;
            g[(j, i)] = s;
        }
    }
    let eig = SymmetricEigen::new(g);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[b].partial_cmp(&eig.eigenvalues[a]).unwrap_or(std::cmp::Ordering::Equal));
    let variance: Vec<f64> = order.iter().map(|&j| eig.eigenvalues[j].max(0.0)).collect();
    let top = variance.first().copied().unwrap_or(0.0);
    let kept: Vec<usize> = order.iter().copied().take(k.min(n)).filter(|&j| eig.eigenvalues[j] > top * 1e-12 && eig.eigenvalues[j] > 0.0).collect();
    let kk = kept.len();
    // u_j = D v_j / sqrt(λ_j); target i's coordinate on u_j is sqrt(λ_j) v_j[i]
    let mut components = Vec::with_capacity(kk);
    let mut coords = vec![0.0f32; n * kk];
    for (jj, &j) in kept.iter().enumerate() {
        let lam = eig.eigenvalues[j];
        let inv = 1.0 / lam.sqrt();
        let mut u = vec![0.0f64; len];
        for i in 0..n {
            let vij = eig.eigenvectors[(i, j)];
            coords[i * kk + jj] = (lam.sqrt() * vij) as f32;
            let f = vij * inv;
            if f != 0.0 {
                for (uc, &d) in u.iter_mut().zip(deltas[i]) {
                    *uc += f * d as f64;
                }
            }
        }
        components.push(u.into_iter().map(|x| x as f32).collect::<Vec<f32>>());
    }
    // each target rebuilt from its coordinates, compared vertex by vertex
    let mut error = vec![0.0f32; n];
    let mut rebuilt = vec![0.0f64; len];
    for i in 0..n {
        rebuilt.iter_mut().for_each(|x| *x = 0.0);
        for (jj, u) in components.iter().enumerate() {
            let c = coords[i * kk + jj] as f64;
            for (r, &x) in rebuilt.iter_mut().zip(u) {
                *r += c * x as f64;
            }
        }
        let mut worst = 0.0f64;
        for v in 0..len / 3 {
            let e: f64 = (0..3).map(|a| (rebuilt[v * 3 + a] - deltas[i][v * 3 + a] as f64).powi(2)).sum();
            worst = worst.max(e);
        }
        error[i] = worst.sqrt() as f32;
    }
    Pca { variance, components, coords, error }
}
