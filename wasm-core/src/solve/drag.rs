//! Direct manipulation (Lewis & Anjyo 2010, survey Eq 4.1): the smallest weight change that moves
//! pinned surface points where the user put them.
//!
//! E(w) = Σ_pins ‖P_i (x_i(w) − m_i)‖² + α‖w − w0‖² + γ‖w‖²,  lo ≤ w ≤ hi,
//! where x_i(w) is the pinned surface point (barycentric in a triangle) in the rig's model space,
//! m_i where the user wants it, and P_i projects onto the view plane for the dragged pin (depth is
//! left free) or is the identity for the pins that hold their places. In-betweens make x(w)
//! piecewise linear, so a few Gauss–Newton steps on the shared solver finish the job (one step is
//! exact when no target has in-betweens).

use super::{SolveInfo, Solver};
use crate::eval::shape_vertex_delta;
use crate::rig::{shape_coefficient_slopes, Rig};
use crate::skin::{transform, transform_vector, Skin};

/// A point on the surface and where it should go.
#[derive(Clone, Copy, Debug)]
pub struct Pin {
    pub vertices: [u32; 3],
    pub bary: [f32; 3],
    pub target: [f32; 3],
    /// `Some((u, v))`: only the miss along these two (view-plane) axes counts; `None`: all of it.
    pub plane: Option<([f32; 3], [f32; 3])>,
}

/// Terms of the drag problem with their defaults. Distances are measured in units of the rig's
/// size (its largest half-extent), so the defaults behave the same on a rig in metres or centimetres.
#[derive(Clone, Copy, Debug)]
pub struct DragOptions {
    /// α: pull towards the weights before the drag (default 1e-5: a tie-breaker, the pins win).
    pub anchor: f64,
    /// γ: pull towards zero (default 1e-7).
    pub l2: f64,
    /// λ₁: sparsity (default 0).
    pub l1: f64,
    /// Gauss–Newton steps (default 3; stops early once the weights stop changing).
    pub steps: u32,
}

impl Default for DragOptions {
    fn default() -> Self {
        DragOptions { anchor: 1e-5, l2: 1e-7, l1: 0.0, steps: 3 }
    }
}

/// 1 / the largest half-extent of the points' box (1 for an empty or flat-out degenerate set).
fn inv_half_extent(points: &[f32]) -> f64 {
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in points.chunks_exact(3) {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let size = (0..3).map(|a| 0.5 * (hi[a] - lo[a]) as f64).fold(0.0, f64::max);
    if size > 0.0 && size.is_finite() {
        1.0 / size
    } else {
        1.0
    }
}

/// Solves drag problems for one rig; holds all scratch so a pointer move allocates nothing
/// (after the first move with the largest pin count).
pub struct DragSolver {
    solver: Solver,
    a: Vec<f64>,
    b: Vec<f64>,
    coeffs: Vec<f32>,
    slopes: Vec<f32>,
    jac: Vec<f64>,
    w_old: Vec<f32>,
    w_new: Vec<f32>,
    /// 1 / the rig's size: residuals and Jacobians are scaled by it.
    inv_scale: f64,
    /// Per pin: its neutral point, then its delta for every shape (3 + 3·S values), cached while
    /// the pins stay the same surface points (only their targets move during a drag).
    basis: Vec<f64>,
    basis_key: Vec<([u32; 3], [u32; 3])>,
    /// The skin generation the cached basis was made with (0: none).
    basis_skin: u64,
    first_shape: Vec<usize>,
    /// Per target: may the drag move it (false: it keeps its weight).
    free: Vec<bool>,
    bounds: Vec<(f64, f64)>,
}

impl DragSolver {
    pub fn new(rig: &Rig) -> DragSolver {
        let n = rig.targets.len();
        let mut solver = Solver::new(n);
        for (k, t) in rig.targets.iter().enumerate() {
            solver.lo[k] = t.lo as f64;
            solver.hi[k] = t.hi as f64;
        }
        let inv_scale = inv_half_extent(&rig.neutral);
        let mut first_shape = Vec::with_capacity(n + 1);
        let mut acc = 0;
        for t in &rig.targets {
            first_shape.push(acc);
            acc += t.shapes.len();
        }
        first_shape.push(acc);
        let bounds = rig.targets.iter().map(|t| (t.lo as f64, t.hi as f64)).collect();
        DragSolver { inv_scale, solver, a: Vec::new(), b: Vec::new(), coeffs: vec![0.0; rig.shape_count()], slopes: vec![0.0; 16], jac: vec![0.0; 3 * n], w_old: Vec::with_capacity(n), w_new: Vec::with_capacity(n), basis: Vec::new(), basis_key: Vec::new(), basis_skin: 0, first_shape, free: vec![true; n], bounds }
    }

    /// Measures distances in units of these points' size (x y z each; e.g. the skinned, drawn
    /// mesh, whose scale can differ from the bind-pose vertices').
    pub fn set_scale_from(&mut self, points: &[f32]) {
        self.inv_scale = inv_half_extent(points);
    }

    /// Which targets the drag may move (one flag per target; the others keep their weights).
    pub fn set_free(&mut self, free: &[bool]) {
        for (f, &v) in self.free.iter_mut().zip(free) {
            *f = v;
        }
    }

    /// Caches each pin's neutral point and per-shape deltas (unless the pins are the cached ones),
    /// skinned by the bone matrices of `skin` when there is one (skinning is affine per vertex).
    fn prepare(&mut self, rig: &Rig, skin: Option<(&Skin, u64)>, pins: &[Pin]) {
        let gen = skin.map_or(0, |s| s.1);
        let same = self.basis_skin == gen
            && self.basis_key.len() == pins.len()
            && pins.iter().zip(&self.basis_key).all(|(p, k)| p.vertices == k.0 && p.bary.map(f32::to_bits) == k.1);
        if same {
            return;
        }
        self.basis_skin = gen;
        let ns = rig.shape_count();
        let stride = 3 + 3 * ns;
        self.basis.clear();
        self.basis.resize(pins.len() * stride, 0.0);
        self.basis_key.clear();
        for (pi, pin) in pins.iter().enumerate() {
            self.basis_key.push((pin.vertices, pin.bary.map(f32::to_bits)));
            let b = &mut self.basis[pi * stride..(pi + 1) * stride];
            for c in 0..3 {
                let v = pin.vertices[c] as usize;
                let f = pin.bary[c] as f64;
                let m = skin.map(|(sk, _)| sk.matrix(v));
                let n0 = [rig.neutral[v * 3], rig.neutral[v * 3 + 1], rig.neutral[v * 3 + 2]];
                let n0 = m.as_ref().map_or(n0, |m| transform(m, n0));
                for a in 0..3 {
                    b[a] += f * n0[a] as f64;
                }
                let mut s = 0;
                for t in &rig.targets {
                    for shape in &t.shapes {
                        let d = shape_vertex_delta(&shape.delta, v);
                        let d = m.as_ref().map_or(d, |m| transform_vector(m, d));
                        for a in 0..3 {
                            b[3 + s * 3 + a] += f * d[a] as f64;
                        }
                        s += 1;
                    }
                }
            }
        }
    }

    /// Position of pin `pi` at the current shape coefficients.
    #[inline]
    fn point(&self, pi: usize) -> [f64; 3] {
        let stride = 3 + 3 * self.coeffs.len();
        let b = &self.basis[pi * stride..(pi + 1) * stride];
        let mut p = [b[0], b[1], b[2]];
        for (s, &c) in self.coeffs.iter().enumerate() {
            if c != 0.0 {
                let c = c as f64;
                p[0] += c * b[3 + s * 3];
                p[1] += c * b[4 + s * 3];
                p[2] += c * b[5 + s * 3];
            }
        }
        p
    }

    /// The drag energy at `w` (what each Gauss–Newton step must lower).
    fn energy(&mut self, rig: &Rig, pins: &[Pin], w0: &[f32], w: &[f32], opt: &DragOptions) -> f64 {
        rig.coefficients(w, &mut self.coeffs);
        self.energy_at_coefficients(pins, w0, w, opt)
    }

    /// The drag energy at `w`, with `self.coeffs` already holding w's shape coefficients.
    fn energy_at_coefficients(&self, pins: &[Pin], w0: &[f32], w: &[f32], opt: &DragOptions) -> f64 {
        let mut e = 0.0;
        for (pi, pin) in pins.iter().enumerate() {
            let p = self.point(pi);
            let r = [p[0] - pin.target[0] as f64, p[1] - pin.target[1] as f64, p[2] - pin.target[2] as f64];
            e += match pin.plane {
                Some((u, v)) => {
                    let a = r[0] * u[0] as f64 + r[1] * u[1] as f64 + r[2] * u[2] as f64;
                    let b = r[0] * v[0] as f64 + r[1] * v[1] as f64 + r[2] * v[2] as f64;
                    a * a + b * b
                }
                None => r[0] * r[0] + r[1] * r[1] + r[2] * r[2],
            } * self.inv_scale * self.inv_scale;
        }
        for k in 0..w.len() {
            e += opt.anchor * ((w[k] - w0[k]) as f64).powi(2) + opt.l2 * (w[k] as f64).powi(2) + opt.l1 * (w[k] as f64).abs();
        }
        e
    }

    /// Moves `w` (warm start in, solution out) to bring every pin to its target with the smallest
    /// change from `w0`.
    ///
    /// ```
    /// use blendface_core::{rig::Rig, solve::drag::*};
    /// let mut rig = Rig::new(vec![0.0; 9]).unwrap();
    /// rig.add_dense_target("up", &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0]).unwrap();
    /// let mut d = DragSolver::new(&rig);
    /// let pin = Pin { vertices: [0, 1, 2], bary: [1.0, 0.0, 0.0], target: [0.0, 0.5, 0.0], plane: None };
    /// let mut w = [0.0f32];
    /// d.solve(&rig, &[pin], &[0.0], &mut w, &DragOptions::default());
    /// assert!((w[0] - 0.5).abs() < 1e-3);
    /// ```
    pub fn solve(&mut self, rig: &Rig, pins: &[Pin], w0: &[f32], w: &mut [f32], opt: &DragOptions) -> SolveInfo {
        self.solve_skinned(rig, None, pins, w0, w, opt)
    }

    /// [`solve`](Self::solve) with the pins on the skinned surface: `skin` with a generation
    /// number that changes whenever its bone matrices do (the per-pin basis is cached by it).
    pub fn solve_skinned(&mut self, rig: &Rig, skin: Option<(&Skin, u64)>, pins: &[Pin], w0: &[f32], w: &mut [f32], opt: &DragOptions) -> SolveInfo {
        let n = rig.targets.len();
        for k in 0..n {
            let (lo, hi) = self.bounds[k];
            // a combination target's weight follows its drivers: never a free variable
            if self.free[k] && rig.targets[k].drivers.is_empty() {
                self.solver.lo[k] = lo;
                self.solver.hi[k] = hi;
            } else {
                let v = (w[k] as f64).clamp(lo, hi);
                self.solver.lo[k] = v;
                self.solver.hi[k] = v;
            }
        }
        let rows: usize = pins.iter().map(|p| if p.plane.is_some() { 2 } else { 3 }).sum();
        self.solver.anchor = opt.anchor;
        for k in 0..n {
            self.solver.l2[k] = opt.l2;
            self.solver.l1[k] = opt.l1;
            self.solver.w0[k] = w0[k] as f64;
        }
        self.prepare(rig, skin, pins);
        let mut info = SolveInfo::default();
        for _step in 0..opt.steps.max(1) {
            rig.coefficients(w, &mut self.coeffs);
            self.a.clear();
            self.a.resize(rows * n, 0.0);
            self.b.clear();
            self.b.resize(rows, 0.0);
            let mut row = 0;
            let stride = 3 + 3 * self.coeffs.len();
            for (pi, pin) in pins.iter().enumerate() {
                // Jacobian of the pinned point: 3 × n, from the cached per-shape deltas
                // a combination target adds its slope times the other drivers' product to each driver
                for pass in 0..2 {
                    for (k, t) in rig.targets.iter().enumerate() {
                        let combo = !t.drivers.is_empty();
                        if combo != (pass == 1) {
                            continue;
                        }
                        let ns = t.shapes.len();
                        if self.slopes.len() < ns {
                            self.slopes.resize(ns, 0.0);
                        }
                        shape_coefficient_slopes(&t.shapes, rig.weight_of(w, k), &mut self.slopes[..ns]);
                        let (mut jx, mut jy, mut jz) = (0.0, 0.0, 0.0);
                        let b = &self.basis[pi * stride..(pi + 1) * stride];
                        for j in 0..ns {
                            let sl = self.slopes[j] as f64;
                            if sl != 0.0 {
                                let s = self.first_shape[k] + j;
                                jx += sl * b[3 + s * 3];
                                jy += sl * b[4 + s * 3];
                                jz += sl * b[5 + s * 3];
                            }
                        }
                        if !combo {
                            self.jac[k] = jx;
                            self.jac[n + k] = jy;
                            self.jac[2 * n + k] = jz;
                            continue;
                        }
                        self.jac[k] = 0.0;
                        self.jac[n + k] = 0.0;
                        self.jac[2 * n + k] = 0.0;
                        for &d in &t.drivers {
                            let others: f64 = t.drivers.iter().filter(|&&e| e != d).map(|&e| w[e] as f64).product();
                            self.jac[d] += jx * others;
                            self.jac[n + d] += jy * others;
                            self.jac[2 * n + d] += jz * others;
                        }
                    }
                }
                let p = self.point(pi);
                let r = [pin.target[0] as f64 - p[0], pin.target[1] as f64 - p[1], pin.target[2] as f64 - p[2]];
                let axes: [[f64; 3]; 3];
                let na = match pin.plane {
                    Some((u, v)) => {
                        axes = [[u[0] as f64, u[1] as f64, u[2] as f64], [v[0] as f64, v[1] as f64, v[2] as f64], [0.0; 3]];
                        2
                    }
                    None => {
                        axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
                        3
                    }
                };
                for ax in axes.iter().take(na) {
                    let arow = &mut self.a[row * n..(row + 1) * n];
                    let mut jw = 0.0;
                    for k in 0..n {
                        let j = ax[0] * self.jac[k] + ax[1] * self.jac[n + k] + ax[2] * self.jac[2 * n + k];
                        arow[k] = j;
                        jw += j * w[k] as f64;
                    }
                    self.b[row] = ax[0] * r[0] + ax[1] * r[1] + ax[2] * r[2] + jw;
                    row += 1;
                }
            }
            self.solver.set_matrix(rows, &self.a);
            self.solver.set_rhs(&self.b);
            self.w_old.clear();
            self.w_old.extend_from_slice(w);
            // self.coeffs still holds the coefficients of w from the top of this step
            let e_old = self.energy_at_coefficients(pins, w0, w, opt);
            info = self.solver.solve_f32(w);
            // in-betweens make the model piecewise linear: backtrack until the true energy drops
            self.w_new.clear();
            self.w_new.extend_from_slice(w);
            let mut t = 1.0f32;
            while self.energy(rig, pins, w0, w, opt) > e_old && t > 1e-3 {
                t *= 0.5;
                for k in 0..n {
                    w[k] = self.w_old[k] + t * (self.w_new[k] - self.w_old[k]);
                }
            }
            let moved = (0..n).map(|k| (w[k] - self.w_old[k]).abs()).fold(0.0f32, f32::max);
            if moved < 1e-6 || !(rig.has_combinations() || rig.targets.iter().any(|t| t.shapes.len() > 1)) {
                break;
            }
        }
        info
    }
}
