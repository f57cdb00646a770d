//! Rig evaluation, survey Eq 2.4: f = R(b0 + Σ_k d_k(w_k)) + t, into caller-owned memory.
//!
//! The hot path allocates nothing: the caller passes the coefficient scratch and the output.

use crate::rig::{Delta, Rig};
use crate::skin::Skin;

/// A rigid head transform: row-major 3×3 rotation (or any linear map) and translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid {
    pub r: [f32; 9],
    pub t: [f32; 3],
}

impl Rigid {
    pub const IDENTITY: Rigid = Rigid { r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], t: [0.0; 3] };

    pub fn is_identity(&self) -> bool {
        *self == Rigid::IDENTITY
    }

    #[inline]
    pub fn apply(&self, p: [f32; 3]) -> [f32; 3] {
        let r = &self.r;
        [
            r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + self.t[0],
            r[3] * p[0] + r[4] * p[1] + r[5] * p[2] + self.t[1],
            r[6] * p[0] + r[7] * p[1] + r[8] * p[2] + self.t[2],
        ]
    }
}

/// Adds `c · delta` to `out` (x y z per vertex).
#[inline]
pub fn add_delta(out: &mut [f32], delta: &Delta, c: f32) {
    match delta {
        Delta::Dense(d) => {
            for (o, &v) in out.iter_mut().zip(d.iter()) {
                *o += c * v;
            }
        }
        Delta::Sparse { idx, xyz } => {
            for (j, &i) in idx.iter().enumerate() {
                let i = i as usize * 3;
                out[i] += c * xyz[j * 3];
                out[i + 1] += c * xyz[j * 3 + 1];
                out[i + 2] += c * xyz[j * 3 + 2];
            }
        }
    }
}

/// Evaluates the rig for shape coefficients `coeffs` (see [`Rig::coefficients`]) with head pose
/// `pose`, writing x y z per vertex into `out` (length = neutral length).
///
/// ```
/// use blendface_core::{rig::Rig, eval::*};
/// let mut rig = Rig::new(vec![0.0, 0.0, 0.0]).unwrap();
/// rig.add_dense_target("up", &[0.0, 1.0, 0.0]).unwrap();
/// let mut out = [0.0; 3];
/// evaluate_coefficients(&rig, &[0.5], &Rigid::IDENTITY, &mut out);
/// assert_eq!(out, [0.0, 0.5, 0.0]);
/// ```
pub fn evaluate_coefficients(rig: &Rig, coeffs: &[f32], pose: &Rigid, out: &mut [f32]) {
    out.copy_from_slice(&rig.neutral);
    let mut s = 0;
    for t in &rig.targets {
        for shape in &t.shapes {
            let c = coeffs[s];
            s += 1;
            if c != 0.0 {
                add_delta(out, &shape.delta, c);
            }
        }
    }
    if !pose.is_identity() {
        for p in out.chunks_exact_mut(3) {
            let q = pose.apply([p[0], p[1], p[2]]);
            p.copy_from_slice(&q);
        }
    }
}

/// Evaluates the rig for shape coefficients `coeffs`, then skins every vertex (morph in the bind
/// pose first, then the bones, as three.js does), then applies `pose`.
pub fn evaluate_skinned(rig: &Rig, coeffs: &[f32], skin: Option<&Skin>, pose: &Rigid, out: &mut [f32]) {
    evaluate_coefficients(rig, coeffs, &Rigid::IDENTITY, out);
    if let Some(s) = skin {
        s.apply_all(out);
    }
    if !pose.is_identity() {
        for p in out.chunks_exact_mut(3) {
            let q = pose.apply([p[0], p[1], p[2]]);
            p.copy_from_slice(&q);
        }
    }
}

/// Evaluates the rig at target weights `w`; `coeffs` is scratch of length `rig.shape_count()`.
pub fn evaluate(rig: &Rig, w: &[f32], pose: &Rigid, coeffs: &mut [f32], out: &mut [f32]) {
    rig.coefficients(w, coeffs);
    evaluate_coefficients(rig, coeffs, pose, out);
}

/// Evaluates a single vertex (no full-mesh pass): used by manipulators and the solver.
pub fn evaluate_vertex(rig: &Rig, coeffs: &[f32], vertex: usize, out: &mut [f32; 3]) {
    let b = vertex * 3;
    out.copy_from_slice(&rig.neutral[b..b + 3]);
    let mut s = 0;
    for t in &rig.targets {
        for shape in &t.shapes {
            let c = coeffs[s];
            s += 1;
            if c == 0.0 {
                continue;
            }
            let d = shape_vertex_delta(&shape.delta, vertex);
            for a in 0..3 {
                out[a] += c * d[a];
            }
        }
    }
}

/// Evaluates one surface point as drawn: the barycentric blend of three vertices, each morphed
/// (coefficients `coeffs`), skinned (if `skin`) and posed, without a full-mesh pass.
///
/// ```
/// use blendface_core::{eval::{evaluate_point, Rigid}, rig::Rig};
/// let mut rig = Rig::new(vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]).unwrap();
/// rig.add_dense_target("up", &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]).unwrap();
/// let p = evaluate_point(&rig, &[0.5], None, &Rigid::IDENTITY, [0, 1, 2], [0.5, 0.5, 0.0]);
/// assert_eq!(p, [0.5, 0.0, 0.5]);
/// ```
pub fn evaluate_point(rig: &Rig, coeffs: &[f32], skin: Option<&Skin>, pose: &Rigid, vertices: [u32; 3], bary: [f32; 3]) -> [f32; 3] {
    let mut out = [0.0f32; 3];
    let mut v = [0.0f32; 3];
    for c in 0..3 {
        let i = vertices[c] as usize;
        evaluate_vertex(rig, coeffs, i, &mut v);
        let q = skin.map_or(v, |s| s.apply(i, v));
        for a in 0..3 {
            out[a] += bary[c] * q[a];
        }
    }
    pose.apply(out)
}

/// The delta of one shape at one vertex (zero where a sparse shape does not touch it).
pub fn shape_vertex_delta(delta: &Delta, vertex: usize) -> [f32; 3] {
    match delta {
        Delta::Dense(d) => [d[vertex * 3], d[vertex * 3 + 1], d[vertex * 3 + 2]],
        Delta::Sparse { idx, xyz } => match idx.binary_search(&(vertex as u32)) {
            Ok(j) => [xyz[j * 3], xyz[j * 3 + 1], xyz[j * 3 + 2]],
            Err(_) => [0.0; 3],
        },
    }
}
