//! Example-based personalisation (Li et al. 2010, survey §3.2): given the neutral, example poses
//! s_j of the same mesh and approximate weights w_j, find targets B near the prior (transferred)
//! targets B* that reproduce the examples, s_j − b₀ ≈ B w_j, alternating
//!
//! 1. B = argmin Σ_j ‖B w_j − (s_j − b₀)‖² + β Σ_k ‖B_k − B*_k‖²   (weights fixed), and
//! 2. w_j = argmin ‖B w − (s_j − b₀)‖² + γ ‖w − w_j⁰‖², 0 ≤ w ≤ 1  (targets fixed, the shared solver).
//!
//! An example given without weights (all zero) takes as w_j⁰ its first estimate from the prior
//! targets (a small ridge only), so the alternation does not shrink its weights towards zero
//! while the targets grow to make up for them.
//!
//! Li et al. state step 1 in deformation-gradient space, with the prior's pull on each triangle
//! weighted by how little the prior target deforms it, ω = ((1 + m) / (κ + m))^θ (m: the prior's
//! deformation there over its largest), so an example's residual is given to the targets that
//! move that part of the face and not spread over every target active in the example.
//! `personalise_gradients` does that: one small K×K solve per triangle for the nine entries of
//! every target's gradient there, then each target integrated back into vertex displacements by
//! one factored Poisson system (vertices no target and no example moves held at rest).
//! `personalise` does the same per vertex on the displacements themselves (m: the prior's
//! displacement over its largest), for meshes without triangles.

use super::gradients::Gradients;
use crate::solve::Solver;
use glam::{DMat3, DVec3};
use nalgebra::DMatrix;

/// How the personalisation runs.
#[derive(Clone, Debug)]
pub struct PersonaliseOptions {
    /// β: pull towards the prior targets, relative to one example at weight 1 (default 0.05).
    pub prior: f64,
    /// γ: pull of each example's weights towards the ones given (default 0.05).
    pub keep_weights: f64,
    /// Alternations of the two steps (default 3; 1 keeps the weights as given).
    pub rounds: usize,
    /// κ and θ of the locality weight ω = ((1 + m) / (κ + m))^θ (default 0.1 and 2, Li et al.'s;
    /// θ = 0 pulls every vertex towards the prior alike).
    pub kappa: f64,
    pub theta: f64,
    /// Fit each target's amplitude too: the prior pulls towards s_a B*_a, s_a found from the
    /// examples (default true), so a prior whose shape is right at another scale keeps its shape.
    pub amplitude: bool,
    /// With `amplitude`: a linear map per target instead of a scale (default true): the prior
    /// pulls towards A_a B*_a, A_a a 3 × 3 map of the displacements, so the prior's motion may
    /// also turn and stretch along an axis.
    pub linear: bool,
}

impl Default for PersonaliseOptions {
    fn default() -> Self {
        PersonaliseOptions { prior: 0.05, keep_weights: 0.05, rounds: 3, kappa: 0.1, theta: 2.0, amplitude: true, linear: true }
    }
}

/// Personalised targets (K deltas of `3n` each) from `prior` targets, `examples` (M deltas from
/// the neutral, `3n` each) and their approximate `weights` (M rows of K, refined in place).
pub fn personalise(prior: &[Vec<f32>], examples: &[Vec<f32>], weights: &mut [Vec<f64>], o: &PersonaliseOptions) -> Result<Vec<Vec<f32>>, String> {
    let k = prior.len();
    let m = examples.len();
    if k == 0 || m == 0 || weights.len() != m || weights.iter().any(|w| w.len() != k) {
        return Err("need targets, examples and one weight per target for each example".into());
    }
    let len = prior[0].len();
    if prior.iter().chain(examples.iter()).any(|d| d.len() != len) {
        return Err("every target and example must have the same vertices".into());
    }
    if len % 3 != 0 {
        return Err("targets must be x y z per vertex".into());
    }
    let mut w0: Vec<Vec<f64>> = weights.to_vec();
    let unknown: Vec<bool> = w0.iter().map(|w| w.iter().all(|x| *x == 0.0)).collect();
    // each prior target's largest displacement, the scale of its locality weight
    let peak: Vec<f64> = prior.iter().map(|d| d.chunks_exact(3).map(|p| norm(p[0], p[1], p[2])).fold(0.0, f64::max)).collect();
    let mut b: Vec<Vec<f32>> = prior.to_vec();
    let mut amp = vec![DMat3::IDENTITY; k];
    // per vertex, once: whether an example moves it, and whether anything (example or prior) does
    let by_example: Vec<bool> = (0..len / 3).map(|v| examples.iter().any(|d| moves(d, v))).collect();
    let active: Vec<bool> = (0..len / 3).map(|v| by_example[v] || prior.iter().any(|d| moves(d, v))).collect();
    for round in 0..o.rounds.max(1) {
        if round > 0 {
            refine_weights(&b, examples, weights, &mut w0, &unknown, round == 1, o.keep_weights);
        }
        // step 1, per vertex: (WᵀW + β diag ω_v) B_v = Wᵀ E_v + β diag ω_v s B*_v, alternated with
        // each target's amplitude s (the prior's shape, at the scale the examples show)
        let g = gram(weights, k);
        for pass in 0..if o.amplitude { AMPLITUDE_PASSES } else { 1 } {
            if pass > 0 {
                fit_amplitudes(&b, prior, &peak, &by_example, o, &mut amp);
            }
            for v in 0..len / 3 {
                if !active[v] {
                    // nothing moves here, and nothing will
                    continue;
                }
                let mut sys = g.clone();
                let mut rhs = DMatrix::<f64>::zeros(k, 3);
                for a in 0..k {
                    let wa = o.prior * locality(prior[a][v * 3], prior[a][v * 3 + 1], prior[a][v * 3 + 2], peak[a], o);
                    sys[(a, a)] += wa;
                    let p = amp[a] * DVec3::new(prior[a][v * 3] as f64, prior[a][v * 3 + 1] as f64, prior[a][v * 3 + 2] as f64);
                    for c in 0..3 {
                        rhs[(a, c)] = wa * p[c];
                    }
                }
                for (j, w) in weights.iter().enumerate() {
                    for a in 0..k {
                        if w[a] != 0.0 {
                            for c in 0..3 {
                                rhs[(a, c)] += w[a] * examples[j][v * 3 + c] as f64;
                            }
                        }
                    }
                }
                let Some(chol) = sys.cholesky() else { return Err("the example weights give a singular system".into()) };
                let x = chol.solve(&rhs);
                for a in 0..k {
                    for c in 0..3 {
                        b[a][v * 3 + c] = x[(a, c)] as f32;
                    }
                }
            }
        }
    }
    Ok(b)
}

/// The personalisation in deformation-gradient space (see the module's comment): `tri` are the
/// mesh's triangles, `rest` its neutral; the rest as for `personalise`.
pub fn personalise_gradients(tri: &[[u32; 3]], rest: &[DVec3], prior: &[Vec<f32>], examples: &[Vec<f32>], weights: &mut [Vec<f64>], o: &PersonaliseOptions) -> Result<Vec<Vec<f32>>, String> {
    let k = prior.len();
    if k == 0 || examples.is_empty() || weights.len() != examples.len() || weights.iter().any(|w| w.len() != k) {
        return Err("need targets, examples and one weight per target for each example".into());
    }
    let len = rest.len() * 3;
    if prior.iter().chain(examples.iter()).any(|d| d.len() != len) {
        return Err("every target and example must have the mesh's vertices".into());
    }
    let vecs = |d: &Vec<f32>| -> Vec<DVec3> { d.chunks_exact(3).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)).collect() };
    let ops = Gradients::new(tri, rest);
    let dp: Vec<Vec<DMat3>> = prior.iter().map(|d| ops.of(&vecs(d))).collect();
    let de: Vec<Vec<DMat3>> = examples.iter().map(|d| ops.of(&vecs(d))).collect();
    let fro = |m: &DMat3| (m.x_axis.length_squared() + m.y_axis.length_squared() + m.z_axis.length_squared()).sqrt();
    let peak: Vec<f64> = dp.iter().map(|d| d.iter().map(fro).fold(0.0, f64::max)).collect();
    // vertices nothing moves stay at rest; everything else is integrated
    let hold: Vec<bool> = (0..rest.len()).map(|v| !prior.iter().chain(examples.iter()).any(|d| moves(d, v))).collect();
    let integrator = ops.integrator(&hold)?;
    let touched: Vec<bool> = (0..tri.len()).map(|t| de.iter().any(|d| d[t] != DMat3::ZERO)).collect();
    let mut w0: Vec<Vec<f64>> = weights.to_vec();
    let unknown: Vec<bool> = w0.iter().map(|w| w.iter().all(|x| *x == 0.0)).collect();
    let mut b: Vec<Vec<f32>> = prior.to_vec();
    for round in 0..o.rounds.max(1) {
        if round > 0 {
            refine_weights(&b, examples, weights, &mut w0, &unknown, round == 1, o.keep_weights);
        }
        let g = gram(weights, k);
        let mut dk: Vec<Vec<DMat3>> = dp.clone();
        for t in 0..tri.len() {
            if !touched[t] {
                continue;
            }
            // (WᵀW + β diag ω_t) D_t = Wᵀ E_t + β diag ω_t D*_t, nine columns
            let mut sys = g.clone();
            let mut rhs = DMatrix::<f64>::zeros(k, 9);
            for a in 0..k {
                let m = if peak[a] > 0.0 { fro(&dp[a][t]) / peak[a] } else { 0.0 };
                let wa = o.prior * omega(m, o);
                sys[(a, a)] += wa;
                let p = dp[a][t].to_cols_array();
                for c in 0..9 {
                    rhs[(a, c)] = wa * p[c];
                }
            }
            for (j, w) in weights.iter().enumerate() {
                let e = de[j][t].to_cols_array();
                for a in 0..k {
                    if w[a] != 0.0 {
                        for c in 0..9 {
                            rhs[(a, c)] += w[a] * e[c];
                        }
                    }
                }
            }
            let Some(chol) = sys.cholesky() else { return Err("the example weights give a singular system".into()) };
            let x = chol.solve(&rhs);
            for (a, d) in dk.iter_mut().enumerate() {
                let mut cols = [0.0; 9];
                for (c, v) in cols.iter_mut().enumerate() {
                    *v = x[(a, c)];
                }
                d[t] = DMat3::from_cols_array(&cols);
            }
        }
        for (a, d) in dk.iter().enumerate() {
            b[a] = integrator.integrate(d).iter().flat_map(|v| [v.x as f32, v.y as f32, v.z as f32]).collect();
        }
    }
    Ok(b)
}

/// Whether displacement `d` moves vertex `v`.
fn moves(d: &[f32], v: usize) -> bool {
    d[v * 3] != 0.0 || d[v * 3 + 1] != 0.0 || d[v * 3 + 2] != 0.0
}

fn norm(x: f32, y: f32, z: f32) -> f64 {
    ((x as f64).powi(2) + (y as f64).powi(2) + (z as f64).powi(2)).sqrt()
}

/// Li et al.'s ω for a prior displacement `(x, y, z)` of a target whose largest is `peak`.
fn locality(x: f32, y: f32, z: f32, peak: f64, o: &PersonaliseOptions) -> f64 {
    omega(if peak > 0.0 { norm(x, y, z) / peak } else { 0.0 }, o)
}

/// Li et al.'s ω = ((1 + m) / (κ + m))^θ for a prior's motion `m` (over its largest).
fn omega(m: f64, o: &PersonaliseOptions) -> f64 {
    ((1.0 + m) / (o.kappa + m)).powf(o.theta)
}

/// WᵀW over the examples' weights (K × K).
fn gram(weights: &[Vec<f64>], k: usize) -> DMatrix<f64> {
    let mut g = DMatrix::<f64>::zeros(k, k);
    for w in weights {
        for a in 0..k {
            if w[a] != 0.0 {
                for c in 0..k {
                    g[(a, c)] += w[a] * w[c];
                }
            }
        }
    }
    g
}

/// Alternations of the targets and their amplitudes in step 1, when amplitudes are fitted.
const AMPLITUDE_PASSES: usize = 4;
/// The range a target's amplitude is fitted in, relative to its prior.
const AMPLITUDE_RANGE: (f64, f64) = (0.25, 4.0);

/// Each target's amplitude s_a = argmin_s Σ_v ω_v ‖B_a(v) − s B*_a(v)‖² over the vertices some
/// example moves (a target the examples leave at its prior keeps s = 1), as the map s_a I, or
/// with `linear` the 3 × 3 map A_a fitted the same way, held near s_a I.
fn fit_amplitudes(b: &[Vec<f32>], prior: &[Vec<f32>], peak: &[f64], moved: &[bool], o: &PersonaliseOptions, amp: &mut [DMat3]) {
    let n = moved.len();
    for (a, s) in amp.iter_mut().enumerate() {
        // M = Σ ω B pᵀ and Q = Σ ω p pᵀ; the best scale is tr M / tr Q
        let (mut m, mut q) = (DMat3::ZERO, DMat3::ZERO);
        for v in (0..n).filter(|&v| moved[v]) {
            let p = &prior[a][v * 3..v * 3 + 3];
            let w = locality(p[0], p[1], p[2], peak[a], o);
            let pv = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            let bv = DVec3::new(b[a][v * 3] as f64, b[a][v * 3 + 1] as f64, b[a][v * 3 + 2] as f64);
            m += outer(bv, pv) * w;
            q += outer(pv, pv) * w;
        }
        let den = trace(q);
        if den <= 0.0 {
            continue;
        }
        let scale = (trace(m) / den).clamp(AMPLITUDE_RANGE.0, AMPLITUDE_RANGE.1);
        *s = DMat3::from_diagonal(DVec3::splat(scale));
        if o.linear {
            // A = argmin Σ ω ‖B − A p‖² + λ ‖A − s I‖², i.e. (M + λ s I)(Q + λ I)⁻¹; a map whose
            // mean scale leaves the amplitude's range, or that flips the motion, keeps the scale
            let lambda = LINEAR_RIDGE * den / 3.0;
            let map = (m + DMat3::from_diagonal(DVec3::splat(lambda * scale))) * (q + DMat3::from_diagonal(DVec3::splat(lambda))).inverse();
            if map.is_finite() && map.determinant() > 0.0 && (AMPLITUDE_RANGE.0..=AMPLITUDE_RANGE.1).contains(&(trace(map) / 3.0)) {
                *s = map;
            }
        }
    }
}

/// u vᵀ.
fn outer(u: DVec3, v: DVec3) -> DMat3 {
    DMat3::from_cols(u * v.x, u * v.y, u * v.z)
}

fn trace(m: DMat3) -> f64 {
    m.x_axis.x + m.y_axis.y + m.z_axis.z
}

/// λ of a linear map's fit towards the target's scale, relative to the prior's weighted squared
/// motion per axis.
const LINEAR_RIDGE: f64 = 0.01;

/// Ridge of the first estimate of weights not given, relative to the targets' mean squared
/// motion (only to condition it: a pull towards 0 would shrink them).
const UNKNOWN_RIDGE: f64 = 0.01;

/// Step 2: each example's weights given the targets, bounded to [0, 1], near the weights given
/// (`w0`). An example whose weights were not given (`unknown`) is first estimated with a small
/// ridge only (`first`), and that estimate becomes the weights it stays near in later rounds.
fn refine_weights(b: &[Vec<f32>], examples: &[Vec<f32>], weights: &mut [Vec<f64>], w0: &mut [Vec<f64>], unknown: &[bool], first: bool, gamma: f64) {
    let k = b.len();
    let len = b[0].len();
    let mut gram = vec![0.0; k * k];
    for a in 0..k {
        for c in a..k {
            let s: f64 = (0..len).map(|e| b[a][e] as f64 * b[c][e] as f64).sum();
            gram[a * k + c] = s;
            gram[c * k + a] = s;
        }
    }
    let scale = (0..k).map(|a| gram[a * k + a]).sum::<f64>() / k as f64;
    for (j, ex) in examples.iter().enumerate() {
        let atb: Vec<f64> = (0..k).map(|a| (0..len).map(|e| b[a][e] as f64 * ex[e] as f64).sum()).collect();
        let btb: f64 = ex.iter().map(|v| (*v as f64) * (*v as f64)).sum();
        let mut s = Solver::new(k);
        s.set_normal_equations(&gram, &atb, btb);
        s.lo = vec![0.0; k];
        s.hi = vec![1.0; k];
        let estimate = unknown[j] && first;
        s.anchor = if estimate { UNKNOWN_RIDGE } else { gamma } * scale;
        s.w0 = w0[j].clone();
        let mut w = weights[j].clone();
        s.solve(&mut w);
        if w.iter().all(|v| v.is_finite()) {
            weights[j] = w;
        }
        if estimate {
            w0[j] = weights[j].clone();
        }
    }
}
