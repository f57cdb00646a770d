//! Rigid fits: weighted similarity Procrustes (Umeyama), the head pose of landmark tracking.

use nalgebra::{Matrix3, Vector3};

/// x ↦ s R x + t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Similarity {
    pub s: f64,
    /// Row-major rotation.
    pub r: [f64; 9],
    pub t: [f64; 3],
}

impl Similarity {
    pub const IDENTITY: Similarity = Similarity { s: 1.0, r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], t: [0.0; 3] };

    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let r = &self.r;
        [
            self.s * (r[0] * p[0] + r[1] * p[1] + r[2] * p[2]) + self.t[0],
            self.s * (r[3] * p[0] + r[4] * p[1] + r[5] * p[2]) + self.t[1],
            self.s * (r[6] * p[0] + r[7] * p[1] + r[8] * p[2]) + self.t[2],
        ]
    }

    /// The inverse map: x ↦ Rᵀ (x − t) / s.
    pub fn invert_point(&self, p: [f64; 3]) -> [f64; 3] {
        let r = &self.r;
        let d = [p[0] - self.t[0], p[1] - self.t[1], p[2] - self.t[2]];
        let inv = 1.0 / self.s;
        [
            inv * (r[0] * d[0] + r[3] * d[1] + r[6] * d[2]),
            inv * (r[1] * d[0] + r[4] * d[1] + r[7] * d[2]),
            inv * (r[2] * d[0] + r[5] * d[1] + r[8] * d[2]),
        ]
    }
}

/// The similarity minimising Σ wᵢ ‖s R aᵢ + t − bᵢ‖² (Umeyama 1991), R a proper rotation.
/// Degenerate input (all weights 0, coincident points) gives the identity-like best it can.
///
/// ```
/// use blendface_core::pose::*;
/// let a = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
/// let b: Vec<[f64; 3]> = a.iter().map(|p| [2.0 * p[0] + 1.0, 2.0 * p[1], 2.0 * p[2]]).collect();
/// let s = weighted_similarity(&a, &b, &[1.0; 4]);
/// assert!((s.s - 2.0).abs() < 1e-9 && (s.t[0] - 1.0).abs() < 1e-9);
/// ```
pub fn weighted_similarity(a: &[[f64; 3]], b: &[[f64; 3]], w: &[f64]) -> Similarity {
    let total: f64 = w.iter().filter(|x| x.is_finite() && **x > 0.0).sum();
    if !(total > 0.0) {
        return Similarity::IDENTITY;
    }
    let mut ca = Vector3::zeros();
    let mut cb = Vector3::zeros();
    for i in 0..a.len() {
        let wi = if w[i].is_finite() && w[i] > 0.0 { w[i] } else { 0.0 };
        ca += Vector3::from(a[i]) * wi;
        cb += Vector3::from(b[i]) * wi;
    }
    ca /= total;
    cb /= total;
    let mut cov = Matrix3::zeros();
    let mut var_a = 0.0;
    for i in 0..a.len() {
        let wi = if w[i].is_finite() && w[i] > 0.0 { w[i] } else { 0.0 };
        let da = Vector3::from(a[i]) - ca;
        let db = Vector3::from(b[i]) - cb;
        cov += db * da.transpose() * wi;
        var_a += wi * da.norm_squared();
    }
    cov /= total;
    var_a /= total;
    let svd = cov.svd(true, true);
    let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
    let mut d = Matrix3::identity();
    if (u * vt).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = u * d * vt;
    let sv = svd.singular_values;
    let s = if var_a > 0.0 { (sv[0] * d[(0, 0)] + sv[1] * d[(1, 1)] + sv[2] * d[(2, 2)]) / var_a } else { 1.0 };
    let t = cb - r * ca * s;
    let mut rr = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            rr[i * 3 + j] = r[(i, j)];
        }
    }
    Similarity { s, r: rr, t: [t[0], t[1], t[2]] }
}

/// The rigid map (scale 1) minimising Σ wᵢ ‖R aᵢ + t − bᵢ‖²: Umeyama's rotation with the
/// translation taken between the weighted centroids.
///
/// ```
/// use blendface_core::pose::*;
/// let a = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
/// let b: Vec<[f64; 3]> = a.iter().map(|p| [p[0] + 1.0, p[1], p[2]]).collect();
/// let m = weighted_rigid(&a, &b, &[1.0; 3]);
/// assert!((m.s - 1.0).abs() < 1e-12 && (m.t[0] - 1.0).abs() < 1e-9);
/// ```
pub fn weighted_rigid(a: &[[f64; 3]], b: &[[f64; 3]], w: &[f64]) -> Similarity {
    let mut m = weighted_similarity(a, b, w);
    m.s = 1.0;
    let (mut ca, mut cb, mut total) = ([0.0; 3], [0.0; 3], 0.0);
    for i in 0..a.len() {
        let wi = if w[i].is_finite() && w[i] > 0.0 { w[i] } else { 0.0 };
        total += wi;
        for k in 0..3 {
            ca[k] += wi * a[i][k];
            cb[k] += wi * b[i][k];
        }
    }
    if total > 0.0 {
        let r = m.r;
        for k in 0..3 {
            m.t[k] = cb[k] / total - (r[k * 3] * ca[0] + r[k * 3 + 1] * ca[1] + r[k * 3 + 2] * ca[2]) / total;
        }
    }
    m
}
