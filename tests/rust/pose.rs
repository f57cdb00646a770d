//! Rigid fits and landmark fitting.

#[path = "common.rs"]
mod common;
use blendface_core::pose::weighted_similarity;
use blendface_core::solve::landmarks::{FitOptions, LandmarkFitter};
use common::Rng;

fn rot(r: &mut Rng) -> [f64; 9] {
    // random rotation from a unit quaternion
    let q = [r.normal(), r.normal(), r.normal(), r.normal()];
    let n = (q.iter().map(|x| x * x).sum::<f64>()).sqrt();
    let [x, y, z, w] = q.map(|v| v / n);
    [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w), 2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w), 2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)]
}

/// A random face: neutral (3 per landmark) and a sparse basis (per target, 3 per landmark) with `density` of entries set.
fn synthetic_face(r: &mut Rng, n_lm: usize, n_t: usize, density: f64) -> (Vec<f32>, Vec<f32>) {
    let neutral = (0..n_lm * 3).map(|_| r.normal() as f32 * 5.0).collect();
    let basis = (0..n_t * n_lm * 3).map(|_| if r.chance(density) { r.normal() as f32 } else { 0.0 }).collect();
    (neutral, basis)
}

/// The face at weights `w`, seen through the similarity (s, R, t), each depth plus `depth_noise()`.
fn observe(neutral: &[f32], basis: &[f32], w: &[f64], rr: &[f64; 9], s: f64, t: [f64; 3], mut depth_noise: impl FnMut() -> f64) -> Vec<f32> {
    let rows = neutral.len();
    (0..rows / 3).flat_map(|i| {
        let p: Vec<f64> = (0..3).map(|a| neutral[i * 3 + a] as f64 + w.iter().enumerate().map(|(k, wk)| basis[k * rows + i * 3 + a] as f64 * wk).sum::<f64>()).collect();
        let q = [rr[0] * p[0] + rr[1] * p[1] + rr[2] * p[2], rr[3] * p[0] + rr[4] * p[1] + rr[5] * p[2], rr[6] * p[0] + rr[7] * p[1] + rr[8] * p[2]];
        [(s * q[0] + t[0]) as f32, (s * q[1] + t[1]) as f32, (s * q[2] + t[2] + depth_noise()) as f32]
    }).collect()
}

/// A fitter on a synthetic face: every landmark weighted 1, the first `n_pose` landmarks the rigid
/// basis (weight 1 each), every target bounded to 0–1.
fn plain_fitter(neutral: &[f32], basis: &[f32], n_lm: usize, n_t: usize, n_pose: u32, opt: FitOptions) -> LandmarkFitter {
    let ids: Vec<u32> = (0..n_pose).collect();
    LandmarkFitter::new(neutral, basis, n_t, &vec![1.0; n_lm], &ids, &vec![1.0; n_pose as usize], &vec![0.0; n_t], &vec![1.0; n_t], opt)
}

#[test]
fn similarity_procrustes_recovers_random_transforms() {
    let mut r = Rng::new(21);
    for _ in 0..500 {
        let n = 4 + r.below(40);
        let a: Vec<[f64; 3]> = (0..n).map(|_| [r.normal(), r.normal(), r.normal()]).collect();
        let (rr, s, t) = (rot(&mut r), r.range(0.1, 10.0), [r.normal(), r.normal(), r.normal()]);
        let b: Vec<[f64; 3]> = a.iter().map(|p| {
            let q = [rr[0] * p[0] + rr[1] * p[1] + rr[2] * p[2], rr[3] * p[0] + rr[4] * p[1] + rr[5] * p[2], rr[6] * p[0] + rr[7] * p[1] + rr[8] * p[2]];
            [s * q[0] + t[0], s * q[1] + t[1], s * q[2] + t[2]]
        }).collect();
        let w: Vec<f64> = (0..n).map(|_| r.range(0.1, 1.0)).collect();
        let f = weighted_similarity(&a, &b, &w);
        assert!((f.s - s).abs() < 1e-8 * s);
        for k in 0..9 {
            assert!((f.r[k] - rr[k]).abs() < 1e-8);
        }
        for i in 0..n {
            let p = f.apply(a[i]);
            for k in 0..3 {
                assert!((p[k] - b[i][k]).abs() < 1e-7);
            }
        }
    }
}

#[test]
fn landmark_fit_recovers_weights_and_pose_of_a_synthetic_face() {
    let mut r = Rng::new(22);
    let (n_lm, n_t) = (120, 10);
    let (neutral, basis) = synthetic_face(&mut r, n_lm, n_t, 0.3);
    let opt = FitOptions { l2: 1e-6, l1: 0.0, temporal: 0.0, alternations: 6, depth_weight: 1.0, pose_depth: 1.0 };
    let mut fit = plain_fitter(&neutral, &basis, n_lm, n_t, 30, opt);
    let w_true: Vec<f64> = (0..n_t).map(|k| if k % 3 == 0 { 0.0 } else { r.range(0.1, 0.9) }).collect();
    let (rr, s, t) = (rot(&mut r), 30.0, [100.0, 50.0, 10.0]);
    let obs = observe(&neutral, &basis, &w_true, &rr, s, t, || 0.0);
    for _ in 0..5 {
        fit.fit(&obs);
    }
    for k in 0..n_t {
        assert!((fit.w[k] - w_true[k]).abs() < 0.02, "w[{k}] = {} vs {}", fit.w[k], w_true[k]);
    }
    assert!((fit.pose.s - s).abs() < 0.5);
    // NaNs from a network: flagged, weights untouched
    let before = fit.w.clone();
    let mut bad = obs.clone();
    bad[7] = f32::NAN;
    assert_ne!(fit.fit(&bad).status, 0);
    assert_eq!(fit.w, before);
}

#[test]
fn per_row_weights_let_a_landmark_count_in_x_y_only() {
    // the depth of one landmark is garbage (as an iris's is): weighted 0 on that row, the fit is
    // exact; weighted 1 (per-landmark weights), it is pulled off
    let mut r = Rng::new(5);
    let (n_lm, n_t) = (60, 4);
    let neutral: Vec<f32> = (0..n_lm * 3).map(|_| r.normal() as f32 * 5.0).collect();
    let basis: Vec<f32> = (0..n_t * n_lm * 3).map(|_| r.normal() as f32).collect();
    let ids: Vec<u32> = (0..20).collect();
    let opt = FitOptions { l2: 1e-8, l1: 0.0, temporal: 0.0, alternations: 6, depth_weight: 1.0, pose_depth: 1.0 };
    let w_true = [0.2, 0.5, 0.0, 0.7];
    let mut obs: Vec<f32> = (0..n_lm * 3).map(|r| neutral[r] + (0..n_t).map(|k| basis[k * n_lm * 3 + r] * w_true[k] as f32).sum::<f32>()).collect();
    obs[(n_lm - 1) * 3 + 2] += 40.0;
    let mut rows = vec![1.0f32; n_lm * 3];
    rows[(n_lm - 1) * 3 + 2] = 0.0;
    let mut per_row = LandmarkFitter::new(&neutral, &basis, n_t, &rows, &ids, &vec![1.0; 20], &vec![0.0; n_t], &vec![1.0; n_t], opt);
    let mut per_landmark = plain_fitter(&neutral, &basis, n_lm, n_t, 20, opt);
    for _ in 0..4 {
        per_row.fit(&obs);
        per_landmark.fit(&obs);
    }
    let err = |f: &LandmarkFitter| (0..n_t).map(|k| (f.w[k] - w_true[k]).abs()).fold(0.0, f64::max);
    assert!(err(&per_row) < 1e-3, "per-row weights: {:?}", per_row.w);
    assert!(err(&per_landmark) > 10.0 * err(&per_row).max(1e-4), "the bad depth matters when weighted: {:?}", per_landmark.w);
}

#[test]
fn depth_is_discounted_along_the_cameras_view_axis_whatever_the_heads_turn() {
    // the head turned 50°, every observed depth wrong (as a network's can be): with the depth
    // rows weighted 0 and the pose from x, y alone, weights and turn are still exact
    let mut r = Rng::new(9);
    let (n_lm, n_t) = (120, 8);
    let (neutral, basis) = synthetic_face(&mut r, n_lm, n_t, 0.4);
    let w_true: Vec<f64> = (0..n_t).map(|k| if k % 3 == 0 { 0.0 } else { r.range(0.1, 0.9) }).collect();
    let (c, s_) = (50f64.to_radians().cos(), 50f64.to_radians().sin());
    let rr = [c, 0.0, s_, 0.0, 1.0, 0.0, -s_, 0.0, c];
    let (s, t) = (30.0, [100.0, 50.0, 10.0]);
    let obs = observe(&neutral, &basis, &w_true, &rr, s, t, || 40.0 * r.normal());
    let run = |depth_weight: f64, pose_depth: f64| {
        let opt = FitOptions { l2: 1e-8, l1: 0.0, temporal: 0.0, alternations: 6, depth_weight, pose_depth };
        let mut fit = plain_fitter(&neutral, &basis, n_lm, n_t, 40, opt);
        for _ in 0..40 {
            fit.fit(&obs);
        }
        let err = (0..n_t).map(|k| (fit.w[k] - w_true[k]).abs()).fold(0.0, f64::max);
        let turn = (fit.pose.r[2].atan2(fit.pose.r[0]).to_degrees() - 50.0).abs();
        (err, turn)
    };
    let (err, turn) = run(0.0, 0.0);
    assert!(err < 1e-3 && turn < 0.05, "discounted: weights off by {err}, turn by {turn}°");
    let (err_full, turn_full) = run(1.0, 1.0);
    assert!(err_full > 20.0 * err.max(1e-4) && turn_full > 1.0, "the bad depth counts when trusted: {err_full}, {turn_full}°");
}

#[test]
fn a_personal_target_shape_replaces_the_rigs_and_can_be_undone() {
    // the face's own blink moves half as far as the rig's: with that shape, a full blink reads 1
    let mut r = Rng::new(13);
    let (n_lm, n_t) = (80, 5);
    let (neutral, basis) = synthetic_face(&mut r, n_lm, n_t, 0.5);
    let opt = FitOptions { l2: 1e-8, l1: 0.0, temporal: 0.0, alternations: 6, depth_weight: 0.25, pose_depth: 1.0 };
    let mut fit = plain_fitter(&neutral, &basis, n_lm, n_t, 30, opt);
    let k = 2;
    let own: Vec<f32> = (0..n_lm * 3).map(|i| 0.5 * basis[k * n_lm * 3 + i]).collect();
    let obs: Vec<f32> = (0..n_lm * 3).map(|i| neutral[i] + own[i]).collect();
    let settle = |fit: &mut LandmarkFitter| { for _ in 0..4 { fit.fit(&obs); } fit.w.clone() };
    let rig = settle(&mut fit);
    assert!((rig[k] - 0.5).abs() < 1e-3, "with the rig's shape the face reads half: {rig:?}");
    fit.set_target_shape(k, Some(&own));
    let personal = settle(&mut fit);
    assert!((personal[k] - 1.0).abs() < 1e-3, "with its own shape, all of it: {personal:?}");
    for j in (0..n_t).filter(|&j| j != k) {
        assert!(personal[j].abs() < 1e-3);
    }
    fit.set_target_shape(k, None);
    assert!((settle(&mut fit)[k] - 0.5).abs() < 1e-3, "and back");
    // a shape of the wrong size or with NaNs is ignored
    fit.set_target_shape(k, Some(&own[..10]));
    let mut bad = own.clone();
    bad[3] = f32::NAN;
    fit.set_target_shape(k, Some(&bad));
    assert!((settle(&mut fit)[k] - 0.5).abs() < 1e-3);
}

#[test]
fn per_target_sparsity_shrinks_only_the_targets_it_is_set_for() {
    // two targets in play at 0.5: a heavy L1 on one pulls it towards 0, the other stays exact
    let mut r = Rng::new(31);
    let (n_lm, n_t) = (80, 4);
    let (neutral, basis) = synthetic_face(&mut r, n_lm, n_t, 0.5);
    let opt = FitOptions { l2: 1e-8, l1: 0.0, temporal: 0.0, alternations: 6, depth_weight: 1.0, pose_depth: 1.0 };
    let mut fit = plain_fitter(&neutral, &basis, n_lm, n_t, 30, opt);
    let w_true = [0.5, 0.0, 0.5, 0.0];
    let obs = observe(&neutral, &basis, &w_true, &rot(&mut r), 1.0, [0.0; 3], || 0.0);
    let settle = |fit: &mut LandmarkFitter| { for _ in 0..4 { fit.fit(&obs); } fit.w.clone() };
    let plain = settle(&mut fit);
    assert!((plain[0] - 0.5).abs() < 1e-3 && (plain[2] - 0.5).abs() < 1e-3, "{plain:?}");
    // the L1 on target 0 as large as its own data term at 0.5: it gives way; a bad entry is ignored
    let g00: f64 = (0..n_lm * 3).map(|i| (basis[i] as f64).powi(2)).sum();
    fit.set_l1(&[g00 as f32, -1.0, f32::NAN]);
    let sparse = settle(&mut fit);
    assert!(sparse[0] < 0.45, "target 0 shrinks: {sparse:?}");
    assert!((sparse[2] - 0.5).abs() < 0.05, "target 2 keeps its weight: {sparse:?}");
    assert!(sparse.iter().all(|w| w.is_finite() && (0.0..=1.0).contains(w)));
}

#[test]
fn an_unbounded_error_column_takes_the_networks_error_off_the_targets() {
    // the observation is a target at 0.4 plus an "error" motion that partly looks like another
    // target: fitted with the targets alone, that other target reads the error; with the error
    // as an extra unbounded column (a weak L2, set per target), it does not, and the first target
    // keeps 0.4; with a heavy L2 on the error column the targets read it again
    let mut r = Rng::new(47);
    let (n_lm, n_t) = (80, 4);
    let (neutral, basis) = synthetic_face(&mut r, n_lm, n_t, 0.5);
    let rows = n_lm * 3;
    // the error: half of target 1's shape plus a motion of its own
    let err: Vec<f32> = (0..rows).map(|i| 0.5 * basis[rows + i] + 0.5 * r.normal() as f32).collect();
    let mut with_err = basis.clone();
    with_err.extend_from_slice(&err);
    let opt = FitOptions { l2: 1e-6, l1: 0.0, temporal: 0.0, alternations: 6, depth_weight: 1.0, pose_depth: 1.0 };
    let ids: Vec<u32> = (0..30).collect();
    let (lo, hi) = ([0.0, 0.0, 0.0, 0.0, f32::NEG_INFINITY], [1.0, 1.0, 1.0, 1.0, f32::INFINITY]);
    let mut targets_only = plain_fitter(&neutral, &basis, n_lm, n_t, 30, opt);
    let mut fit = LandmarkFitter::new(&neutral, &with_err, n_t + 1, &vec![1.0; n_lm], &ids, &vec![1.0; 30], &lo, &hi, opt);
    let w_true = [0.4, 0.0, 0.0, 0.0, 0.7];
    let obs = observe(&neutral, &with_err, &w_true, &rot(&mut r), 2.0, [1.0, 2.0, 3.0], || 0.0);
    for _ in 0..4 { targets_only.fit(&obs); fit.fit(&obs); }
    assert!(targets_only.w[1] > 0.15, "the error reads as target 1 without its column: {:?}", targets_only.w);
    assert!((fit.w[0] - 0.4).abs() < 1e-3 && fit.w[1].abs() < 1e-3 && (fit.w[4] - 0.7).abs() < 1e-3, "with it: {:?}", fit.w);
    // a heavy L2 on the error column (a bad entry ignored): the targets take the error again
    fit.set_l2(&[1e-6, -1.0, f32::NAN, 1e-6, 1e6]);
    for _ in 0..4 { fit.fit(&obs); }
    assert!(fit.w[4].abs() < 0.01 && fit.w[1] > 0.15, "held at 0 by its L2: {:?}", fit.w);
}

#[test]
fn neutral_calibration_ignores_a_blink_or_a_word_during_it() {
    // the personal neutral differs from the rig's; of 12 calibration frames (turning slightly,
    // a little noise), 3 have target 1 at 0.8 (a blink) and 2 target 3 at 0.6 (a word): the
    // resting face then reads 0, where averaging every frame would make it read target 1 below 0
    let mut r = Rng::new(31);
    let (n_lm, n_t) = (90, 6);
    let (neutral, basis) = synthetic_face(&mut r, n_lm, n_t, 0.4);
    let own: Vec<f32> = neutral.iter().map(|&v| v + 0.3 * r.normal() as f32).collect();
    let opt = FitOptions { l2: 1e-8, l1: 0.0, temporal: 0.0, alternations: 6, depth_weight: 1.0, pose_depth: 1.0 };
    let mut fit = plain_fitter(&neutral, &basis, n_lm, n_t, 30, opt);
    let mut lo = vec![0.0f32; n_t];
    lo[1] = -1.0; // let target 1 go negative, so a leaked blink shows
    let ids: Vec<u32> = (0..30).collect();
    let mut fit_neg = LandmarkFitter::new(&neutral, &basis, n_t, &vec![1.0; n_lm], &ids, &vec![1.0; 30], &lo, &vec![1.0; n_t], opt);
    for f in 0..12 {
        let mut w = vec![0.0; n_t];
        if f % 4 == 1 { w[1] = 0.8; }
        if f == 6 || f == 10 { w[3] = 0.6; }
        let (rr, s, t) = (rot(&mut r), 20.0 + f as f64, [10.0 * f as f64, 5.0, 0.0]);
        let mut obs = observe(&own, &basis, &w, &rr, s, t, || 0.0);
        obs.iter_mut().for_each(|v| *v += 0.01 * r.normal() as f32);
        fit.calibrate(&obs);
        fit_neg.calibrate(&obs);
    }
    assert_eq!(fit.finish_calibration(), 6, "the closer half of 12");
    assert_eq!(fit_neg.finish_calibration(), 6);
    let rest = observe(&own, &basis, &vec![0.0; n_t], &rot(&mut r), 25.0, [3.0, 4.0, 5.0], || 0.0);
    for _ in 0..5 { fit.fit(&rest); fit_neg.fit(&rest); }
    for k in 0..n_t {
        assert!(fit.w[k].abs() < 0.02, "resting face reads w[{k}] = {}", fit.w[k]);
        assert!(fit_neg.w[k].abs() < 0.02, "resting face (target 1 may go negative) reads w[{k}] = {}", fit_neg.w[k]);
    }
    // and an expression on the personal neutral reads as itself
    let w_true = [0.0, 0.7, 0.0, 0.3, 0.0, 0.5];
    let obs = observe(&own, &basis, &w_true, &rot(&mut r), 25.0, [3.0, 4.0, 5.0], || 0.0);
    for _ in 0..5 { fit.fit(&obs); }
    for k in 0..n_t {
        assert!((fit.w[k] - w_true[k]).abs() < 0.02, "w[{k}] = {} vs {}", fit.w[k], w_true[k]);
    }
}

#[test]
fn evidence_pulls_a_target_towards_its_value_by_its_strength_and_leaves_the_others() {
    // the face at w = 0.6 on target 0; evidence says 0.2 for it: at strength 1 (as much as its
    // landmarks) the fit meets halfway, at strength 0 it ignores it; target 1 has none throughout
    let mut r = Rng::new(41);
    let (n_lm, n_t) = (80, 3);
    let (neutral, basis) = synthetic_face(&mut r, n_lm, n_t, 0.5);
    let opt = FitOptions { l2: 1e-8, l1: 0.0, temporal: 0.0, alternations: 6, depth_weight: 1.0, pose_depth: 1.0 };
    let mut fit = plain_fitter(&neutral, &basis, n_lm, n_t, 30, opt);
    let w_true = [0.6, 0.3, 0.0];
    let obs = observe(&neutral, &basis, &w_true, &rot(&mut r), 2.0, [1.0, 2.0, 3.0], || 0.0);
    let settle = |fit: &mut LandmarkFitter| { for _ in 0..4 { fit.fit(&obs); } fit.w.clone() };
    let plain = settle(&mut fit);
    assert!((plain[0] - 0.6).abs() < 1e-3, "{plain:?}");
    fit.set_evidence(&[0.2, 0.9, 0.0], &[1.0, 0.0, f32::NAN]);
    let pulled = settle(&mut fit);
    // targets 0 and 1 share landmarks, so the halfway point is only near 0.4
    assert!((pulled[0] - 0.4).abs() < 0.08, "target 0 meets the evidence halfway: {pulled:?}");
    assert!(pulled[0] < 0.5, "{pulled:?}");
    fit.set_evidence(&[0.2, 0.9, 0.0], &[100.0, 0.0, 0.0]);
    let strong = settle(&mut fit);
    assert!((strong[0] - 0.2).abs() < 0.02, "strong evidence wins: {strong:?}");
    fit.set_evidence(&[], &[]);
    let back = settle(&mut fit);
    assert!((back[0] - 0.6).abs() < 1e-3 && (back[1] - 0.3).abs() < 1e-3, "no evidence, the landmarks alone: {back:?}");
}

#[test]
fn a_neutral_calibrated_with_the_head_turned_keeps_the_faces_shape_not_its_turn() {
    // the observed depth reads 0.4 of the true one (as the landmark network's does), and the pose
    // trusts it ¼; calibrated on frames turned 25°, the fit then reads a frontal face and a turned
    // one within 1° and 2° (seen 0.55° and 1.55°; a calibration that fitted its poses trusting the
    // depth fully kept part of the turn in the personal neutral: 1.62° and 3.20°)
    let mut r = Rng::new(47);
    let (n_lm, n_t) = (90, 4);
    let (neutral, basis) = synthetic_face(&mut r, n_lm, n_t, 0.4);
    let opt = FitOptions { l2: 1e-6, l1: 0.0, temporal: 0.0, alternations: 4, depth_weight: 0.25, pose_depth: 0.25 };
    let mut fit = plain_fitter(&neutral, &basis, n_lm, n_t, 30, opt);
    let yaw = |deg: f64| { let (s, c) = (deg.to_radians().sin(), deg.to_radians().cos()); [c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c] };
    let seen = |rr: &[f64; 9]| -> Vec<f32> {
        let mut o = observe(&neutral, &basis, &vec![0.0; n_t], rr, 10.0, [5.0, 2.0, 300.0], || 0.0);
        for i in 0..n_lm { o[i * 3 + 2] = 300.0 + 0.4 * (o[i * 3 + 2] - 300.0); }
        o
    };
    for _ in 0..8 { fit.calibrate(&seen(&yaw(25.0))); }
    fit.finish_calibration();
    let angle = |a: &[f64; 9], b: &[f64; 9]| {
        let tr: f64 = (0..3).map(|i| (0..3).map(|k| a[k * 3 + i] * b[k * 3 + i]).sum::<f64>()).sum();
        ((tr - 1.0) / 2.0).clamp(-1.0, 1.0).acos().to_degrees()
    };
    for deg in [0.0, 25.0] {
        let rr = yaw(deg);
        for _ in 0..6 { fit.fit(&seen(&rr)); }
        let e = angle(&fit.pose.r, &rr);
        assert!(e < if deg == 0.0 { 1.0 } else { 2.0 }, "turned {deg}°: read {e}° off");
    }
}
