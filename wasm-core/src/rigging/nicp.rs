//! Non-rigid ICP (survey Eq 3.1): the template's vertices X move onto a target surface P,
//!
//!   E(X) = Σᵢ wᵢ ‖xᵢ − cᵢ‖² + β Σₗ ‖x_l − p_l‖² + λ ‖L (X − X′)‖²,
//!
//! cᵢ the closest target point (point-to-point blended with point-to-plane: the target point slides
//! along the target's tangent plane by `plane`), wᵢ = 0 for correspondences farther than the
//! rejection distance or whose normals disagree, p_l the landmark points, L the template's uniform
//! Laplacian (the bending term penalises the Laplacian of the displacement). Correspondences and
//! solves alternate while λ softens from stiff to loose along a schedule. Each solve is one sparse
//! Cholesky for x, y and z together. Run it a step at a time so a caller can report progress.

use super::closest::ClosestPoints;
use super::mesh::TriMesh;
use super::sparse::{factor, Triplets};
use glam::DVec3;

/// A template vertex held to a point.
#[derive(Clone, Copy, Debug)]
pub struct Landmark {
    pub vertex: u32,
    pub point: DVec3,
    pub weight: f64,
}

/// How the registration runs.
#[derive(Clone, Debug)]
pub struct NicpOptions {
    /// The stiffness λ of each stage (default 1, 0.1, …, 1e-7, as the survey's schedule).
    pub stiffness: Vec<f64>,
    /// Correspondence/solve rounds per stage (default 3).
    pub rounds: usize,
    /// The landmark weight β (default 1).
    pub landmark_weight: f64,
    /// Correspondences farther than this fraction of the template's size are dropped (default 0.06).
    pub reject: f64,
    /// Correspondences whose normals' cosine is below this are dropped (default 0.3).
    pub normal_cos: f64,
    /// 0 point-to-point … 1 point-to-plane (default 0.5).
    pub plane: f64,
}

impl Default for NicpOptions {
    fn default() -> Self {
        NicpOptions {
            stiffness: (0..8).map(|k| 10f64.powi(-k)).collect(),
            rounds: 3,
            landmark_weight: 1.0,
            reject: 0.06,
            normal_cos: 0.3,
            plane: 0.5,
        }
    }
}

/// What the last round measured.
#[derive(Clone, Copy, Debug, Default)]
pub struct NicpReport {
    /// RMS distance of the accepted correspondences.
    pub fit_rms: f64,
    pub accepted: usize,
    /// RMS distance of the landmark vertices from their points.
    pub landmark_rms: f64,
}

/// A registration in progress.
pub struct Nicp {
    template: TriMesh,
    rest: Vec<DVec3>,
    x: Vec<DVec3>,
    bending: Triplets,
    landmarks: Vec<Landmark>,
    o: NicpOptions,
    size: f64,
    round: usize,
    report: NicpReport,
}

/// LᵀL of the uniform Laplacian (L = I − mean of neighbours).
fn bending(nb: &[Vec<u32>]) -> Triplets {
    let mut t = Triplets::new(nb.len());
    for (r, row) in nb.iter().enumerate() {
        if row.is_empty() {
            continue;
        }
        let w = -1.0 / row.len() as f64;
        let entries: Vec<(usize, f64)> = std::iter::once((r, 1.0)).chain(row.iter().map(|&j| (j as usize, w))).collect();
        for &(i, a) in &entries {
            for &(j, b) in &entries {
                t.add(i, j, a * b);
            }
        }
    }
    t
}

impl Nicp {
    /// Starts a registration of `template` (already placed near the target, e.g. by a similarity
    /// fit of its landmarks) with landmark constraints.
    pub fn new(template: TriMesh, landmarks: Vec<Landmark>, o: NicpOptions) -> Nicp {
        let bending = bending(&template.neighbours());
        let size = template.size().max(1e-12);
        let rest = template.pos.clone();
        Nicp { x: rest.clone(), rest, template, bending, landmarks, o, size, round: 0, report: NicpReport::default() }
    }

    pub fn total_rounds(&self) -> usize {
        self.o.stiffness.len() * self.o.rounds
    }

    pub fn done(&self) -> bool {
        self.round >= self.total_rounds()
    }

    /// The fraction of the rounds done.
    pub fn progress(&self) -> f64 {
        self.round as f64 / self.total_rounds().max(1) as f64
    }

    pub fn positions(&self) -> &[DVec3] {
        &self.x
    }

    pub fn report(&self) -> NicpReport {
        self.report
    }

    /// One round: closest points from the current positions, then the solve at this stage's λ.
    /// `target_normals` are the target mesh's vertex normals (interpolated at the hit).
    pub fn step(&mut self, target: &ClosestPoints, target_normals: &[DVec3]) -> Result<(), String> {
        if self.done() {
            return Ok(());
        }
        let lambda = self.o.stiffness[self.round / self.o.rounds.max(1)];
        let n = self.x.len();
        let normals = self.template.normals_at(&self.x);
        let reject = self.o.reject * self.size;
        let mut sys = Triplets::new(n);
        sys.add_scaled(&self.bending, lambda);
        sys.add_identity(1e-9);
        let mut rhs = vec![[0.0; 3]; n];
        let (mut fit2, mut accepted) = (0.0, 0usize);
        for i in 0..n {
            let Some(h) = target.nearest(self.x[i], reject) else { continue };
            let t = target.triangle(h.tri);
            let nt = (target_normals[t[0] as usize] * h.bary[0] + target_normals[t[1] as usize] * h.bary[1] + target_normals[t[2] as usize] * h.bary[2]).normalize_or_zero();
            if normals[i] != DVec3::ZERO && nt.dot(normals[i]) < self.o.normal_cos {
                continue;
            }
            let off = h.point - self.x[i];
            let c = self.x[i] + off * (1.0 - self.o.plane) + nt * (off.dot(nt) * self.o.plane);
            sys.add(i, i, 1.0);
            let d = c - self.rest[i];
            for k in 0..3 {
                rhs[i][k] += d[k];
            }
            fit2 += h.dist * h.dist;
            accepted += 1;
        }
        let beta = self.o.landmark_weight;
        let mut lm2 = 0.0;
        for l in &self.landmarks {
            let i = l.vertex as usize;
            if i >= n || !(l.weight > 0.0) {
                continue;
            }
            let w = beta * l.weight;
            sys.add(i, i, w);
            let d = l.point - self.rest[i];
            for k in 0..3 {
                rhs[i][k] += w * d[k];
            }
            lm2 += (self.x[i] - l.point).length_squared();
        }
        let spd = factor(&sys)?;
        let d = spd.solve3(&rhs);
        for i in 0..n {
            let v = self.rest[i] + DVec3::from(d[i]);
            if v.is_finite() {
                self.x[i] = v;
            }
        }
        self.report = NicpReport {
            fit_rms: if accepted > 0 { (fit2 / accepted as f64).sqrt() } else { f64::NAN },
            accepted,
            landmark_rms: if self.landmarks.is_empty() { 0.0 } else { (lm2 / self.landmarks.len() as f64).sqrt() },
        };
        self.round += 1;
        Ok(())
    }
}
