//! Per-triangle gradient operators of a mesh at rest and the Poisson system that integrates
//! per-triangle gradients back into vertex displacements: ∇_t(d) = Σᵢ dᵢ gᵢᵀ over the triangle's
//! three vertices (gᵢ the rows of [x₁−x₀, x₂−x₀] E⁺), and d = argmin Σ_t area_t ‖∇_t(d) − D_t‖².

use super::sparse::{factor, Spd, Triplets};
use glam::{DMat3, DVec3};

/// The gradient operators of a mesh's triangles at rest.
pub struct Gradients {
    pub tri: Vec<[u32; 3]>,
    /// Per triangle, the gradient rows of its three vertices and its area (zero: degenerate).
    pub grad: Vec<([DVec3; 3], f64)>,
    /// Σ area gᵢ·gⱼ, the system without holds.
    pub poisson: Triplets,
    pub mean_diag: f64,
}

impl Gradients {
    /// The operators of `tri` over the vertices `rest`.
    ///
    /// ```
    /// use blendface_core::rigging::gradients::Gradients;
    /// use glam::DVec3;
    /// let rest = [DVec3::ZERO, DVec3::X, DVec3::Y];
    /// let g = Gradients::new(&[[0, 1, 2]], &rest);
    /// // stretching x by 2 has gradient diag(1, 0, 0) in the triangle's plane
    /// let d = g.of(&[DVec3::ZERO, DVec3::X, DVec3::ZERO]);
    /// assert!((d[0].x_axis.x - 1.0).abs() < 1e-12 && d[0].y_axis.length() < 1e-12);
    /// ```
    pub fn new(tri: &[[u32; 3]], rest: &[DVec3]) -> Gradients {
        let n = rest.len();
        let mut poisson = Triplets::new(n);
        let mut diag = vec![0.0; n];
        let mut grad = Vec::with_capacity(tri.len());
        for t in tri {
            let [p, q, r] = t.map(|i| rest[i as usize]);
            let (e1, e2) = (q - p, r - p);
            let area = 0.5 * e1.cross(e2).length();
            // E⁺ = (EᵀE)⁻¹ Eᵀ for E = [e1 e2]
            let (g11, g12, g22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
            let det = g11 * g22 - g12 * g12;
            if !(area > 1e-20) || !(det.abs() > 1e-30) {
                grad.push(([DVec3::ZERO; 3], 0.0));
                continue;
            }
            let r1 = (e1 * g22 - e2 * g12) / det;
            let r2 = (e2 * g11 - e1 * g12) / det;
            let g = [-(r1 + r2), r1, r2];
            for i in 0..3 {
                for j in 0..3 {
                    let v = area * g[i].dot(g[j]);
                    poisson.add(t[i] as usize, t[j] as usize, v);
                    if i == j {
                        diag[t[i] as usize] += v;
                    }
                }
            }
            grad.push((g, area));
        }
        let mean_diag = diag.iter().sum::<f64>() / n.max(1) as f64;
        Gradients { tri: tri.to_vec(), grad, poisson, mean_diag }
    }

    /// The per-triangle gradient of a displacement (zero on degenerate triangles).
    pub fn of(&self, d: &[DVec3]) -> Vec<DMat3> {
        self.tri
            .iter()
            .zip(&self.grad)
            .map(|(t, (g, area))| {
                if *area == 0.0 {
                    return DMat3::ZERO;
                }
                let mut m = DMat3::ZERO;
                for k in 0..3 {
                    // d gᵀ: column c is d · g[c]
                    let v = d[t[k] as usize];
                    m += DMat3::from_cols(v * g[k].x, v * g[k].y, v * g[k].z);
                }
                m
            })
            .collect()
    }

    /// The right-hand side Σ_t area D_t gᵢ of the Poisson system for per-triangle gradients `d`.
    pub fn rhs(&self, d: &[DMat3]) -> Vec<[f64; 3]> {
        let mut rhs = vec![[0.0; 3]; self.poisson.n];
        for (t, tri) in self.tri.iter().enumerate() {
            let (g, area) = self.grad[t];
            if area == 0.0 {
                continue;
            }
            for k in 0..3 {
                let v = d[t] * g[k] * area;
                let i = tri[k] as usize;
                rhs[i][0] += v.x;
                rhs[i][1] += v.y;
                rhs[i][2] += v.z;
            }
        }
        rhs
    }

    /// The weight that holds a vertex at its given place.
    pub fn hold_weight(&self) -> f64 {
        1e4 * self.mean_diag.max(1e-12)
    }

    /// The Poisson system with the `held` vertices pulled to their place by `hold_weight` (their
    /// right-hand side is the caller's) and, with nothing held, a faint pull to rest that fixes
    /// the free translation.
    pub fn held_system(&self, held: &[bool]) -> Triplets {
        let mut sys = self.poisson.clone();
        let mu = self.hold_weight();
        let mut any = false;
        for (i, &h) in held.iter().enumerate().take(self.poisson.n) {
            if h {
                sys.add(i, i, mu);
                any = true;
            }
        }
        sys.add_identity(if any { 1e-9 * self.mean_diag } else { 1e-6 * self.mean_diag });
        sys
    }

    /// The Poisson system factored with the `hold` vertices kept at rest, for integrating any
    /// number of gradient fields (`Integrator::integrate`).
    pub fn integrator(&self, hold: &[bool]) -> Result<Integrator<'_>, String> {
        Ok(Integrator { ops: self, spd: factor(&self.held_system(hold))? })
    }
}

/// A factored Poisson system with its holds.
pub struct Integrator<'a> {
    ops: &'a Gradients,
    spd: Spd,
}

impl Integrator<'_> {
    /// The displacement whose gradients best match `d` (held vertices stay at rest).
    pub fn integrate(&self, d: &[DMat3]) -> Vec<DVec3> {
        self.spd.solve3(&self.ops.rhs(d)).into_iter().map(DVec3::from).collect()
    }
}
