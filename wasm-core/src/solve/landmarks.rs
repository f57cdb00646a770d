//! Landmark fitting (webcam puppeteering): head pose and target weights from tracked landmarks.
//!
//! Per frame: (1) head pose by weighted similarity Procrustes of the rig's landmark vertices (at
//! the current expression) onto the observed landmarks; (2) the observed landmarks brought back
//! into the rig's frame; (3) the weights by the shared bounded solver on Eq 2.4 with the §4.3.1
//! terms (L2, L1, temporal); (1)–(3) alternate. The landmark basis A is fixed, so its Gram matrix is
//! computed once. "Calibrate neutral" stores the user's own rest offsets (a personalised b0).

use super::{SolveInfo, Solver};
use crate::pose::{weighted_similarity, Similarity};

/// Terms of the landmark fit, with their defaults.
#[derive(Clone, Copy, Debug)]
pub struct FitOptions {
    /// L2 weight per target (default 2e-3), L1 weight (default 1e-3), temporal weight (default 0.05).
    pub l2: f64,
    pub l1: f64,
    pub temporal: f64,
    /// Pose/expression alternations per frame (default 2).
    pub alternations: u32,
    /// Weight of the depth (z) rows relative to x, y (default 0.25: the network's z is noisy).
    pub depth_weight: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions { l2: 2e-3, l1: 1e-3, temporal: 0.05, alternations: 2, depth_weight: 0.25 }
    }
}

pub struct LandmarkFitter {
    n_lm: usize,
    n_t: usize,
    neutral: Vec<f64>,
    /// rows (3 per landmark) × targets, unweighted
    basis: Vec<f64>,
    row_w: Vec<f64>,
    pose_ids: Vec<usize>,
    pose_w: Vec<f64>,
    offset: Vec<f64>,
    calib_sum: Vec<f64>,
    calib_frames: usize,
    solver: Solver,
    opt: FitOptions,
    b: Vec<f64>,
    model_pts: Vec<[f64; 3]>,
    obs_pts: Vec<[f64; 3]>,
    /// The fitted weights (warm start of the next frame).
    pub w: Vec<f64>,
    /// The fitted head pose: rig space → observation space.
    pub pose: Similarity,
}

impl LandmarkFitter {
    /// `neutral`: 3 per landmark; `basis`: for each target, 3 per landmark (its linear delta);
    /// `landmark_w`: a weight per landmark (depth rows get `depth_weight` of it) or per row (3 per
    /// landmark, used as given); `pose_ids`/`pose_w`: the rigid basis for head pose.
    pub fn new(neutral: &[f32], basis: &[f32], n_targets: usize, landmark_w: &[f32], pose_ids: &[u32], pose_w: &[f32], lo: &[f32], hi: &[f32], opt: FitOptions) -> LandmarkFitter {
        let n_lm = neutral.len() / 3;
        let rows = n_lm * 3;
        let mut a = vec![0.0; rows * n_targets];
        let mut bas = vec![0.0; rows * n_targets];
        let mut row_w = vec![0.0; rows];
        for r in 0..rows {
            let lw = if landmark_w.len() == rows { landmark_w[r] as f64 } else { landmark_w[r / 3] as f64 * if r % 3 == 2 { opt.depth_weight } else { 1.0 } };
            row_w[r] = lw;
            for k in 0..n_targets {
                let v = basis[k * rows + r] as f64;
                bas[r * n_targets + k] = v;
                a[r * n_targets + k] = v * lw.sqrt();
            }
        }
        let mut solver = Solver::new(n_targets);
        solver.set_matrix(rows, &a);
        for k in 0..n_targets {
            solver.lo[k] = lo[k] as f64;
            solver.hi[k] = hi[k] as f64;
            solver.l2[k] = opt.l2;
            solver.l1[k] = opt.l1;
        }
        solver.temporal = opt.temporal;
        LandmarkFitter {
            n_lm,
            n_t: n_targets,
            neutral: neutral.iter().map(|&x| x as f64).collect(),
            basis: bas,
            row_w,
            pose_ids: pose_ids.iter().map(|&i| i as usize).collect(),
            pose_w: pose_w.iter().map(|&x| x as f64).collect(),
            offset: vec![0.0; rows],
            calib_sum: vec![0.0; rows],
            calib_frames: 0,
            solver,
            opt,
            b: vec![0.0; rows],
            model_pts: vec![[0.0; 3]; pose_ids.len()],
            obs_pts: vec![[0.0; 3]; pose_ids.len()],
            w: vec![0.0; n_targets],
            pose: Similarity::IDENTITY,
        }
    }

    fn model_point(&self, i: usize) -> [f64; 3] {
        let mut p = [0.0; 3];
        for a in 0..3 {
            let r = i * 3 + a;
            let mut v = self.neutral[r] + self.offset[r];
            for k in 0..self.n_t {
                v += self.basis[r * self.n_t + k] * self.w[k];
            }
            p[a] = v;
        }
        p
    }

    /// Fits one frame of observed landmarks (3 per landmark, any similarity frame of the rig's).
    pub fn fit(&mut self, obs: &[f32]) -> SolveInfo {
        let mut info = SolveInfo::default();
        if obs.len() < self.n_lm * 3 || obs.iter().any(|v| !v.is_finite()) {
            info.status = super::Status::NONFINITE_INPUT;
            return info;
        }
        for _ in 0..self.opt.alternations.max(1) {
            for (j, &i) in self.pose_ids.iter().enumerate() {
                self.model_pts[j] = self.model_point(i);
                self.obs_pts[j] = [obs[i * 3] as f64, obs[i * 3 + 1] as f64, obs[i * 3 + 2] as f64];
            }
            self.pose = weighted_similarity(&self.model_pts, &self.obs_pts, &self.pose_w);
            for i in 0..self.n_lm {
                let q = self.pose.invert_point([obs[i * 3] as f64, obs[i * 3 + 1] as f64, obs[i * 3 + 2] as f64]);
                for a in 0..3 {
                    let r = i * 3 + a;
                    self.b[r] = (q[a] - self.neutral[r] - self.offset[r]) * self.row_w[r].sqrt();
                }
            }
            self.solver.set_rhs(&self.b);
            for k in 0..self.n_t {
                self.solver.w_prev[k] = self.w[k];
            }
            let mut w = std::mem::take(&mut self.w);
            info = self.solver.solve(&mut w);
            self.w = w;
        }
        info
    }

    /// Adds a frame of a relaxed face to the neutral calibration (call `finish_calibration` after).
    pub fn calibrate(&mut self, obs: &[f32]) {
        if obs.iter().any(|v| !v.is_finite()) {
            return;
        }
        for (j, &i) in self.pose_ids.iter().enumerate() {
            self.model_pts[j] = [self.neutral[i * 3], self.neutral[i * 3 + 1], self.neutral[i * 3 + 2]];
            self.obs_pts[j] = [obs[i * 3] as f64, obs[i * 3 + 1] as f64, obs[i * 3 + 2] as f64];
        }
        let pose = weighted_similarity(&self.model_pts, &self.obs_pts, &self.pose_w);
        for i in 0..self.n_lm {
            let q = pose.invert_point([obs[i * 3] as f64, obs[i * 3 + 1] as f64, obs[i * 3 + 2] as f64]);
            for a in 0..3 {
                self.calib_sum[i * 3 + a] += q[a] - self.neutral[i * 3 + a];
            }
        }
        self.calib_frames += 1;
    }

    /// Makes the averaged calibration frames the personal neutral; returns how many were used.
    pub fn finish_calibration(&mut self) -> usize {
        let n = self.calib_frames;
        if n > 0 {
            for r in 0..self.offset.len() {
                self.offset[r] = self.calib_sum[r] / n as f64;
            }
        }
        self.calib_sum.iter_mut().for_each(|v| *v = 0.0);
        self.calib_frames = 0;
        for v in self.w.iter_mut() {
            *v = 0.0;
        }
        n
    }

    pub fn reset_calibration(&mut self) {
        self.offset.iter_mut().for_each(|v| *v = 0.0);
    }
}
