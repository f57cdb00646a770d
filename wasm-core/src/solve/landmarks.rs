//! Landmark fitting (webcam puppeteering): head pose and target weights from tracked landmarks.
//!
//! Per frame: (1) head pose by weighted similarity Procrustes of the rig's landmark vertices (at
//! the current expression) onto the observed landmarks, trusting the observed depth only by
//! `pose_depth` (the rest of each pose point's depth comes from the fitted face at the last pose,
//! iterated: at 0 the pose is the best fit of x, y alone); (2) the observed landmarks brought back
//! into the rig's frame; (3) the weights by the shared bounded solver on Eq 2.4 with the §4.3.1
//! terms (L2, L1, temporal), where each landmark's depth counts `depth_weight` of its x, y along
//! the camera's view axis (which turns with the head, so the Gram matrix is assembled per frame
//! from six pieces computed once); (1)–(3) alternate. "Calibrate neutral" stores the user's own
//! rest offsets (a personalised b0).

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
    /// How much the head pose trusts the observed depth (default 1): below 1 the pose points'
    /// depth is partly replaced by the fitted face's own (0: the pose from x, y alone).
    pub pose_depth: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions { l2: 2e-3, l1: 1e-3, temporal: 0.05, alternations: 2, depth_weight: 0.25, pose_depth: 1.0 }
    }
}

pub struct LandmarkFitter {
    n_lm: usize,
    n_t: usize,
    neutral: Vec<f64>,
    /// rows (3 per landmark) × targets, unweighted (personal shapes in place of the rig's, if any)
    /// The tracking shapes, row-major (landmark row × target), kept as the f32 they come in.
    basis: Vec<f32>,
    rig_basis: Vec<f32>,
    /// Per landmark: the x, y weight and the depth row's share of it.
    lm_w: Vec<f64>,
    lm_depth: Vec<f64>,
    /// Σᵢ wᵢ BᵢᵀBᵢ, and for the depth discount the six symmetric Σᵢ wᵢ(1 − dᵢ)(Bᵢₐᵀ Bᵢᵦ + Bᵢᵦᵀ Bᵢₐ)/(1 + [a = b]) (xx, yy, zz, xy, xz, yz)
    /// Σᵢ wᵢ BᵢᵀBᵢ and the six view-axis discount pieces, as packed lower triangles.
    gram0: Vec<f64>,
    depth_gram: [Vec<f64>; 6],
    gram: Vec<f64>,
    atb: Vec<f64>,
    pose_ids: Vec<usize>,
    pose_w: Vec<f64>,
    offset: Vec<f64>,
    /// The neutral calibration's frames so far: each the landmarks in the rig's frame less the rig's neutral.
    calib: Vec<Vec<f64>>,
    solver: Solver,
    opt: FitOptions,
    model_pts: Vec<[f64; 3]>,
    obs_pts: Vec<[f64; 3]>,
    /// The fitted weights (warm start of the next frame).
    pub w: Vec<f64>,
    /// The fitted head pose: rig space → observation space.
    pub pose: Similarity,
    posed: bool,
    /// The last frame's landmarks in the rig's frame, less the (personal) neutral: what the weights explain.
    pub delta: Vec<f32>,
    /// Evidence about the weights from elsewhere (a blendshape network's scores): per target the
    /// value and its strength relative to the landmarks' own on that target (0: none).
    evidence: Vec<f64>,
    evidence_w: Vec<f64>,
}

impl LandmarkFitter {
    /// `neutral`: 3 per landmark; `basis`: for each target, 3 per landmark (its linear delta);
    /// `landmark_w`: a weight per landmark (depth rows get `depth_weight` of it) or per row (3 per
    /// landmark, used as given); `pose_ids`/`pose_w`: the rigid basis for head pose.
    pub fn new(neutral: &[f32], basis: &[f32], n_targets: usize, landmark_w: &[f32], pose_ids: &[u32], pose_w: &[f32], lo: &[f32], hi: &[f32], opt: FitOptions) -> LandmarkFitter {
        let n_lm = neutral.len() / 3;
        let rows = n_lm * 3;
        let n = n_targets;
        let mut bas = vec![0.0f32; rows * n];
        for r in 0..rows {
            for k in 0..n {
                bas[r * n + k] = basis[k * rows + r];
            }
        }
        // per landmark: x, y weight w and depth share d (the depth row weighs w·d)
        let (mut lm_w, mut lm_depth) = (vec![0.0; n_lm], vec![0.0; n_lm]);
        for i in 0..n_lm {
            let (wxy, wz) = if landmark_w.len() == rows {
                (0.5 * (landmark_w[i * 3] + landmark_w[i * 3 + 1]) as f64, landmark_w[i * 3 + 2] as f64)
            } else {
                (landmark_w[i] as f64, landmark_w[i] as f64 * opt.depth_weight)
            };
            lm_w[i] = wxy;
            lm_depth[i] = if wxy > 0.0 { (wz / wxy).min(1.0) } else { 0.0 };
        }
        let (gram0, depth_gram) = grams(&bas, n, &lm_w, &lm_depth);
        let gram = unpack(&gram0, n);
        let mut solver = Solver::new(n_targets);
        solver.set_normal_equations(&gram, &vec![0.0; n], 0.0);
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
            rig_basis: bas.clone(),
            basis: bas,
            lm_w,
            lm_depth,
            gram,
            gram0,
            depth_gram,
            atb: vec![0.0; n_targets],
            pose_ids: pose_ids.iter().map(|&i| i as usize).collect(),
            pose_w: pose_w.iter().map(|&x| x as f64).collect(),
            offset: vec![0.0; rows],
            calib: Vec::new(),
            solver,
            opt,
            model_pts: vec![[0.0; 3]; pose_ids.len()],
            obs_pts: vec![[0.0; 3]; pose_ids.len()],
            w: vec![0.0; n_targets],
            pose: Similarity::IDENTITY,
            posed: false,
            delta: vec![0.0; rows],
            evidence: vec![0.0; n_targets],
            evidence_w: vec![0.0; n_targets],
        }
    }

    /// Evidence for the next fits: target k is pulled towards `values[k]` by `strengths[k]` times
    /// the landmarks' own weight on it (the Gram diagonal: 1 weighs the evidence as much as the
    /// landmarks do). Non-finite or negative strengths count as 0; shorter slices leave the rest without.
    pub fn set_evidence(&mut self, values: &[f32], strengths: &[f32]) {
        for k in 0..self.n_t {
            let (v, s) = (values.get(k).copied().unwrap_or(0.0), strengths.get(k).copied().unwrap_or(0.0));
            let ok = v.is_finite() && s.is_finite() && s > 0.0;
            self.evidence[k] = if ok { v as f64 } else { 0.0 };
            self.evidence_w[k] = if ok { s as f64 * self.gram0[k * (k + 1) / 2 + k] } else { 0.0 };
        }
    }

    fn model_point(&self, i: usize) -> [f64; 3] {
        let mut p = [0.0; 3];
        for a in 0..3 {
            let r = i * 3 + a;
            let mut v = self.neutral[r] + self.offset[r];
            for k in 0..self.n_t {
                v += self.basis[r * self.n_t + k] as f64 * self.w[k];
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
            }
            // the first frame starts from the observed depth; later ones from the last pose
            self.pose = self.pose_of_model_points(obs, self.posed.then_some(self.pose));
            self.posed = true;
            // the normal equations with the depth discounted along the view axis v (rig frame)
            let v = [self.pose.r[6], self.pose.r[7], self.pose.r[8]];
            let n = self.n_t;
            let coef = [v[0] * v[0], v[1] * v[1], v[2] * v[2], v[0] * v[1], v[0] * v[2], v[1] * v[2]];
            // G = G0 − Σ_m coef_m D_m over the packed lower triangle, mirrored
            let [d0, d1, d2, d3, d4, d5] = &self.depth_gram;
            let g0 = &self.gram0;
            let mut e = 0;
            for k in 0..n {
                for j in 0..=k {
                    let g = g0[e] - coef[0] * d0[e] - coef[1] * d1[e] - coef[2] * d2[e] - coef[3] * d3[e] - coef[4] * d4[e] - coef[5] * d5[e];
                    self.gram[k * n + j] = g;
                    self.gram[j * n + k] = g;
                    e += 1;
                }
            }
            self.atb.iter_mut().for_each(|x| *x = 0.0);
            let mut btb = 0.0;
            for i in 0..self.n_lm {
                let q = self.pose.invert_point([obs[i * 3] as f64, obs[i * 3 + 1] as f64, obs[i * 3 + 2] as f64]);
                let mut d = [0.0; 3];
                for a in 0..3 {
                    let r = i * 3 + a;
                    d[a] = q[a] - self.neutral[r] - self.offset[r];
                    self.delta[r] = d[a] as f32;
                }
                let w = self.lm_w[i];
                if w == 0.0 {
                    continue;
                }
                let vd = v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
                let c = w * (1.0 - self.lm_depth[i]) * vd;
                btb += w * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - c * vd;
                for a in 0..3 {
                    let e = w * d[a] - c * v[a];
                    let row = &self.basis[(i * 3 + a) * n..(i * 3 + a + 1) * n];
                    for (o, &b) in self.atb.iter_mut().zip(row) {
                        *o += b as f64 * e;
                    }
                }
            }
            for k in 0..n {
                let p = self.evidence_w[k];
                if p > 0.0 {
                    self.gram[k * n + k] += p;
                    self.atb[k] += p * self.evidence[k];
                    btb += p * self.evidence[k] * self.evidence[k];
                }
            }
            self.solver.set_normal_equations(&self.gram, &self.atb, btb);
            for k in 0..self.n_t {
                self.solver.w_prev[k] = self.w[k];
            }
            let mut w = std::mem::take(&mut self.w);
            info = self.solver.solve(&mut w);
            self.w = w;
        }
        info
    }

    /// The head pose of `model_pts` (the pose points of the face as modelled) in `obs`, trusting the
    /// observed depth by `pose_depth`: from `start`, or from the fit of the observed depth when
    /// there is none (or the depth is trusted fully), the depth not trusted taken from the
    /// modelled face at the pose so far, six times.
    fn pose_of_model_points(&mut self, obs: &[f32], start: Option<Similarity>) -> Similarity {
        for (j, &i) in self.pose_ids.iter().enumerate() {
            self.obs_pts[j] = [obs[i * 3] as f64, obs[i * 3 + 1] as f64, obs[i * 3 + 2] as f64];
        }
        let trust = self.opt.pose_depth.clamp(0.0, 1.0);
        let mut pose = match start {
            Some(p) if trust < 1.0 => p,
            _ => weighted_similarity(&self.model_pts, &self.obs_pts, &self.pose_w),
        };
        if trust < 1.0 {
            for _ in 0..6 {
                for (j, &i) in self.pose_ids.iter().enumerate() {
                    let z = pose.apply(self.model_pts[j])[2];
                    self.obs_pts[j][2] = trust * obs[i * 3 + 2] as f64 + (1.0 - trust) * z;
                }
                pose = weighted_similarity(&self.model_pts, &self.obs_pts, &self.pose_w);
            }
        }
        pose
    }

    /// Adds a frame of a relaxed face to the neutral calibration (call `finish_calibration` after).
    /// The frame's head pose is found as the fit finds it (the observed depth trusted by
    /// `pose_depth`), so what the personal neutral keeps is the face's shape, not part of its turn.
    pub fn calibrate(&mut self, obs: &[f32]) {
        if obs.len() < self.n_lm * 3 || obs.iter().any(|v| !v.is_finite()) {
            return;
        }
        for (j, &i) in self.pose_ids.iter().enumerate() {
            self.model_pts[j] = [self.neutral[i * 3], self.neutral[i * 3 + 1], self.neutral[i * 3 + 2]];
        }
        let pose = self.pose_of_model_points(obs, None);
        let mut d = vec![0.0; self.n_lm * 3];
        for i in 0..self.n_lm {
            let q = pose.invert_point([obs[i * 3] as f64, obs[i * 3 + 1] as f64, obs[i * 3 + 2] as f64]);
            for a in 0..3 {
                d[i * 3 + a] = q[a] - self.neutral[i * 3 + a];
            }
        }
        self.calib.push(d);
    }

    /// Makes the calibration frames the personal neutral; returns how many were used. Robust to a
    /// blink or a word during it: the frames are ranked by their distance from the per-coordinate
    /// median frame (each landmark weighted as in the fit), and the closer half (all of them up to
    /// three frames) are averaged.
    pub fn finish_calibration(&mut self) -> usize {
        let frames = std::mem::take(&mut self.calib);
        let n = frames.len();
        if n == 0 {
            return 0;
        }
        let rows = self.offset.len();
        let keep = if n <= 3 { n } else { n.div_ceil(2) };
        let mut order: Vec<usize> = (0..n).collect();
        if keep < n {
            let mut median = vec![0.0; rows];
            let mut col = vec![0.0; n];
            for r in 0..rows {
                for (f, d) in frames.iter().enumerate() {
                    col[f] = d[r];
                }
                col.sort_by(|a, b| a.total_cmp(b));
                median[r] = if n % 2 == 1 { col[n / 2] } else { 0.5 * (col[n / 2 - 1] + col[n / 2]) };
            }
            let dist: Vec<f64> = frames.iter().map(|d| {
                (0..rows).map(|r| {
                    let i = r / 3;
                    let w = if r % 3 == 2 { self.lm_w[i] * self.lm_depth[i] } else { self.lm_w[i] };
                    w * (d[r] - median[r]).powi(2)
                }).sum()
            }).collect();
            order.sort_by(|&a, &b| dist[a].total_cmp(&dist[b]));
        }
        self.offset.iter_mut().for_each(|v| *v = 0.0);
        for &f in &order[..keep] {
            for r in 0..rows {
                self.offset[r] += frames[f][r] / keep as f64;
            }
        }
        for v in self.w.iter_mut() {
            *v = 0.0;
        }
        keep
    }

    /// Replaces target `k`'s landmark shape (3 per landmark, rig frame, at weight 1) with a
    /// personal one, such as the user's own blink seen by the tracker (`None`: the rig's again).
    pub fn set_target_shape(&mut self, k: usize, shape: Option<&[f32]>) {
        let n = self.n_t;
        if k >= n || shape.is_some_and(|d| d.len() != self.n_lm * 3 || d.iter().any(|v| !v.is_finite())) {
            return;
        }
        for r in 0..self.n_lm * 3 {
            self.basis[r * n + k] = match shape {
                Some(d) => d[r],
                None => self.rig_basis[r * n + k],
            };
        }
        let (g0, dg) = grams(&self.basis, n, &self.lm_w, &self.lm_depth);
        self.gram0 = g0;
        self.depth_gram = dg;
    }

    /// Forgets the last head pose (call when the face was lost): the next frame starts afresh.
    pub fn reset_pose(&mut self) {
        self.posed = false;
    }

    /// Per-target sparsity penalties replacing the options' uniform `l1`: entries that are
    /// negative or not finite, and any past the target count, are ignored.
    pub fn set_l1(&mut self, l1: &[f32]) {
        for (k, &v) in l1.iter().enumerate().take(self.n_t) {
            if v.is_finite() && v >= 0.0 {
                self.solver.l1[k] = v as f64;
            }
        }
    }

    /// Per-target L2 weights replacing the options' uniform `l2` (as `set_l1`: negative or
    /// non-finite entries, and any past the target count, are ignored).
    pub fn set_l2(&mut self, l2: &[f32]) {
        for (k, &v) in l2.iter().enumerate().take(self.n_t) {
            if v.is_finite() && v >= 0.0 {
                self.solver.l2[k] = v as f64;
            }
        }
    }

    pub fn reset_calibration(&mut self) {
        self.calib.clear();
        self.offset.iter_mut().for_each(|v| *v = 0.0);
    }
}

/// The full symmetric n×n matrix of a packed lower triangle (row by row, k ≥ j).
fn unpack(packed: &[f64], n: usize) -> Vec<f64> {
    let mut full = vec![0.0; n * n];
    let mut e = 0;
    for k in 0..n {
        for j in 0..=k {
            full[k * n + j] = packed[e];
            full[j * n + k] = packed[e];
            e += 1;
        }
    }
    full
}

/// The pieces of the per-frame Gram matrix: Σᵢ wᵢ BᵢᵀBᵢ and the six view-axis discount pieces,
/// each a packed lower triangle (row by row, k ≥ j). The depth discount is along the camera's
/// view axis, which turns with the head, so the pieces are kept by rig axis pair and assembled
/// per frame.
fn grams(bas: &[f32], n: usize, lm_w: &[f64], lm_depth: &[f64]) -> (Vec<f64>, [Vec<f64>; 6]) {
    let n_lm = lm_w.len();
    let tri = n * (n + 1) / 2;
    let mut gram0 = vec![0.0; tri];
    let mut depth_gram: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; tri]);
    const AXES: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
    for i in 0..n_lm {
        let (w, c) = (lm_w[i], lm_w[i] * (1.0 - lm_depth[i]));
        if w == 0.0 {
            continue;
        }
        for a in 0..3 {
            let ra = &bas[(i * 3 + a) * n..(i * 3 + a + 1) * n];
            let mut e = 0;
            for k in 0..n {
                for j in 0..=k {
                    gram0[e] += w * ra[k] as f64 * ra[j] as f64;
                    e += 1;
                }
            }
        }
        if c == 0.0 {
            continue;
        }
        for (m, &(a, b)) in AXES.iter().enumerate() {
            let ra = &bas[(i * 3 + a) * n..(i * 3 + a + 1) * n];
            let rb = &bas[(i * 3 + b) * n..(i * 3 + b + 1) * n];
            let g = &mut depth_gram[m];
            let mut e = 0;
            for k in 0..n {
                for j in 0..=k {
                    let (ak, aj, bk, bj) = (ra[k] as f64, ra[j] as f64, rb[k] as f64, rb[j] as f64);
                    g[e] += if a == b { c * ak * bj } else { c * (ak * bj + bk * aj) };
                    e += 1;
                }
            }
        }
    }
    (gram0, depth_gram)
}
