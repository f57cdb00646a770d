//! Rig core against a naive dense f64 evaluator: random rigs (sparse and dense shapes, in-betweens,
//! negative knots), random weights inside and outside the knots, random head poses.

#[path = "common.rs"]
mod common;
use blendface_core::eval::{evaluate, evaluate_vertex, Rigid};
use blendface_core::rig::{delta_to_whole, shape_coefficient_slopes, shape_coefficients, whole_to_delta, Delta, Rig, RigError, Shape};
use blendface_core::solve::drag::{DragOptions, DragSolver, Pin};
use common::Rng;

struct Naive {
    neutral: Vec<f64>,
    /// per target: (knots, dense deltas)
    targets: Vec<(Vec<f64>, Vec<Vec<f64>>)>,
}

impl Naive {
    /// Piecewise-linear interpolation through (0, 0) and (knot_j, delta_j), extrapolated linearly.
    fn delta(&self, k: usize, w: f64, v: usize, a: usize) -> f64 {
        let (knots, ds) = &self.targets[k];
        let mut pts: Vec<(f64, f64)> = knots.iter().zip(ds).map(|(&kn, d)| (kn, d[v * 3 + a])).collect();
        pts.push((0.0, 0.0));
        pts.sort_by(|x, y| x.0.partial_cmp(&y.0).unwrap());
        let mut i = 0;
        while i + 2 < pts.len() && w > pts[i + 1].0 {
            i += 1;
        }
        let (x0, y0) = pts[i];
        let (x1, y1) = pts[i + 1];
        y0 + (y1 - y0) * (w - x0) / (x1 - x0)
    }
    fn eval(&self, w: &[f64], pose: &Rigid) -> Vec<f64> {
        let n = self.neutral.len() / 3;
        let mut out = vec![0.0; n * 3];
        for v in 0..n {
            let mut p = [0.0; 3];
            for a in 0..3 {
                p[a] = self.neutral[v * 3 + a];
                for k in 0..self.targets.len() {
                    p[a] += self.delta(k, w[k], v, a);
                }
            }
            for a in 0..3 {
                out[v * 3 + a] = (0..3).map(|b| pose.r[a * 3 + b] as f64 * p[b]).sum::<f64>() + pose.t[a] as f64;
            }
        }
        out
    }
}

fn random_rotation(r: &mut Rng) -> [f32; 9] {
    let (a, b, c) = (r.range(-1.0, 1.0), r.range(-1.0, 1.0), r.range(-1.0, 1.0));
    let (ca, sa, cb, sb, cc, sc) = (a.cos(), a.sin(), b.cos(), b.sin(), c.cos(), c.sin());
    let m = [cb * cc, -cb * sc, sb, sa * sb * cc + ca * sc, -sa * sb * sc + ca * cc, -sa * cb, -ca * sb * cc + sa * sc, ca * sb * sc + sa * cc, ca * cb];
    m.map(|x| x as f32)
}

fn random_rig(r: &mut Rng) -> (Rig, Naive) {
    let n = 1 + r.below(60);
    let neutral: Vec<f32> = (0..n * 3).map(|_| r.range(-1.0, 1.0) as f32).collect();
    let mut rig = Rig::new(neutral.clone()).unwrap();
    let mut naive = Naive { neutral: neutral.iter().map(|&x| x as f64).collect(), targets: vec![] };
    for t in 0..r.below(8) {
        let nshapes = 1 + r.below(4);
        let mut knots: Vec<f64> = (0..nshapes).map(|_| r.range(-1.0, 1.5)).filter(|k| k.abs() > 0.05).collect();
        knots.sort_by(|a, b| a.partial_cmp(b).unwrap());
        knots.dedup_by(|a, b| (*a - *b).abs() < 0.05);
        if knots.is_empty() {
            knots.push(1.0);
        }
        let density = r.f();
        let mut shapes = vec![];
        let mut dense = vec![];
        for &k in &knots {
            let mut d = vec![0.0f32; n * 3];
            let mut idx = vec![];
            let mut xyz = vec![];
            for v in 0..n {
                if r.f() < density {
                    idx.push(v as u32);
                    for a in 0..3 {
                        let x = r.range(-0.5, 0.5) as f32;
                        d[v * 3 + a] = x;
                        xyz.push(x);
                    }
                }
            }
            shapes.push((k as f32, idx, xyz));
            dense.push(d.iter().map(|&x| x as f64).collect());
        }
        let knots32: Vec<f64> = knots.iter().map(|&k| k as f32 as f64).collect();
        rig.add_target(&format!("t{t}"), -1.0, 2.0, shapes).unwrap();
        naive.targets.push((knots32, dense));
    }
    (rig, naive)
}

#[test]
fn evaluation_matches_naive_dense_reference_on_random_rigs() {
    let mut r = Rng::new(11);
    let mut dense_seen = false;
    let mut sparse_seen = false;
    for case in 0..500 {
        let (rig, naive) = random_rig(&mut r);
        for t in &rig.targets {
            for s in &t.shapes {
                match s.delta {
                    Delta::Dense(_) => dense_seen = true,
                    Delta::Sparse { .. } => sparse_seen = true,
                }
            }
        }
        let w: Vec<f32> = rig.targets.iter().map(|_| r.range(-1.2, 1.8) as f32).collect();
        let pose = if r.chance(0.5) { Rigid::IDENTITY } else { Rigid { r: random_rotation(&mut r), t: [r.range(-1.0, 1.0) as f32, 0.3, -0.2] } };
        let mut coeffs = vec![0.0; rig.shape_count()];
        let mut out = vec![0.0; rig.neutral.len()];
        evaluate(&rig, &w, &pose, &mut coeffs, &mut out);
        let w64: Vec<f64> = w.iter().map(|&x| x as f64).collect();
        let want = naive.eval(&w64, &pose);
        for i in 0..out.len() {
            assert!((out[i] as f64 - want[i]).abs() < 2e-5, "case {case}, coord {i}: {} vs {}", out[i], want[i]);
        }
        // a single vertex agrees with the full pass (pose-free)
        if rig.vertex_count() > 0 && pose.is_identity() {
            let v = r.below(rig.vertex_count());
            let mut p = [0.0; 3];
            evaluate_vertex(&rig, &coeffs, v, &mut p);
            for a in 0..3 {
                assert!((p[a] - out[v * 3 + a]).abs() < 1e-6);
            }
        }
    }
    assert!(dense_seen && sparse_seen);
}

#[test]
fn in_between_coefficients_interpolate_and_their_slopes_are_exact() {
    let s = |k: f32| Shape { knot: k, delta: Delta::Dense(vec![]) };
    let shapes = [s(0.25), s(0.5), s(1.0)];
    let mut c = [0.0; 3];
    shape_coefficients(&shapes, 0.125, &mut c);
    assert_eq!(c, [0.5, 0.0, 0.0]);
    shape_coefficients(&shapes, 0.5, &mut c);
    assert_eq!(c, [0.0, 1.0, 0.0]);
    shape_coefficients(&shapes, 0.75, &mut c);
    assert_eq!(c, [0.0, 0.5, 0.5]);
    shape_coefficients(&shapes, 1.5, &mut c); // extrapolates the last segment
    assert_eq!(c, [0.0, -1.0, 2.0]);
    let mut r = Rng::new(12);
    for _ in 0..2000 {
        let w = r.range(-0.5, 1.5) as f32;
        let h = 1e-3f32;
        let mut sl = [0.0; 3];
        shape_coefficient_slopes(&shapes, w, &mut sl);
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        shape_coefficients(&shapes, w, &mut a);
        shape_coefficients(&shapes, w + h, &mut b);
        // away from knots, the forward difference equals the slope
        if [0.0f32, 0.25, 0.5, 1.0].iter().all(|k| (w - k).abs() > 2.0 * h) {
            for j in 0..3 {
                assert!(((b[j] - a[j]) / h - sl[j]).abs() < 1e-2, "w={w}");
            }
        }
    }
}

#[test]
fn whole_face_and_delta_forms_round_trip() {
    let mut r = Rng::new(13);
    let n = 300;
    let b0: Vec<f32> = (0..n).map(|_| r.range(-5.0, 5.0) as f32).collect();
    let whole: Vec<f32> = (0..n).map(|_| r.range(-5.0, 5.0) as f32).collect();
    let mut d = vec![0.0; n];
    let mut back = vec![0.0; n];
    whole_to_delta(&b0, &whole, &mut d);
    delta_to_whole(&b0, &d, &mut back);
    for i in 0..n {
        assert!((back[i] - whole[i]).abs() < 1e-5);
    }
}

#[test]
fn bad_rigs_are_refused_with_reasons() {
    assert!(matches!(Rig::new(vec![0.0; 4]), Err(RigError::BadNeutral(4))));
    assert!(Rig::new(vec![f32::NAN, 0.0, 0.0]).is_err());
    let mut rig = Rig::new(vec![0.0; 6]).unwrap();
    assert!(matches!(rig.add_target("a", 0.0, 1.0, vec![(0.0, vec![0], vec![1.0, 0.0, 0.0])]), Err(RigError::BadKnots(_))));
    assert!(matches!(rig.add_target("a", 0.0, 1.0, vec![(1.0, vec![0], vec![1.0, 0.0, 0.0]), (0.5, vec![0], vec![1.0, 0.0, 0.0])]), Err(RigError::BadKnots(_))));
    assert!(matches!(rig.add_target("a", 0.0, 1.0, vec![(1.0, vec![2], vec![1.0, 0.0, 0.0])]), Err(RigError::BadDelta { .. })));
    assert!(matches!(rig.add_target("a", 1.0, 0.0, vec![(1.0, vec![0], vec![1.0, 0.0, 0.0])]), Err(RigError::BadRange(_))));
    assert!(matches!(rig.add_target("a", 0.0, 1.0, vec![(1.0, vec![0], vec![f32::INFINITY, 0.0, 0.0])]), Err(RigError::BadDelta { .. })));
    assert_eq!(rig.targets.len(), 0);
}

/// A rig like real ones: single shapes and gentle in-betweens (an arc-like curve through 0.25..1).
fn realistic_rig(r: &mut Rng) -> Rig {
    let n = 3 + r.below(40);
    let mut rig = Rig::new((0..n * 3).map(|_| r.range(-1.0, 1.0) as f32).collect()).unwrap();
    for t in 0..1 + r.below(8) {
        let full: Vec<f32> = (0..n * 3).map(|_| if r.chance(0.4) { r.range(-0.5, 0.5) as f32 } else { 0.0 }).collect();
        let bend: Vec<f32> = (0..n * 3).map(|_| r.range(-0.05, 0.05) as f32).collect();
        let (idx, _) = blendface_core::rig::sparsify(&full);
        let knots: &[f32] = if r.chance(0.5) { &[1.0] } else { &[0.25, 0.5, 0.75, 1.0] };
        let shapes = knots
            .iter()
            .map(|&k| {
                let xyz: Vec<f32> = idx.iter().flat_map(|&i| (0..3).map(move |a| i as usize * 3 + a)).map(|j| full[j] * k + bend[j] * (std::f32::consts::PI * k).sin()).collect();
                (k, idx.clone(), xyz)
            })
            .collect();
        if !idx.is_empty() {
            rig.add_target(&format!("t{t}"), 0.0, 1.0, shapes).unwrap();
        }
    }
    rig
}

#[test]
fn drag_reaches_reachable_pins_with_the_smallest_change() {
    let mut r = Rng::new(14);
    let mut tested = 0;
    let mut stalled = 0;
    for _ in 0..300 {
        let rig = realistic_rig(&mut r);
        if rig.targets.is_empty() {
            continue;
        }
        tested += 1;
        // a reachable goal: the rig's own surface at random in-range weights, near the start
        let w0: Vec<f32> = rig.targets.iter().map(|_| r.f() as f32).collect();
        let w_goal: Vec<f32> = w0.iter().map(|&x| (x + r.range(-0.3, 0.3) as f32).clamp(0.0, 1.0)).collect();
        let mut coeffs = vec![0.0; rig.shape_count()];
        rig.coefficients(&w_goal, &mut coeffs);
        let mut goal = [0.0f32; 3];
        let v = r.below(rig.vertex_count()) as u32;
        evaluate_vertex(&rig, &coeffs, v as usize, &mut goal);
        let pin = Pin { vertices: [v, v, v], bary: [1.0, 0.0, 0.0], target: goal, plane: None };
        let mut d = DragSolver::new(&rig);
        let mut w = w0.clone();
        d.solve(&rig, &[pin], &w0, &mut w, &DragOptions { anchor: 1e-6, l2: 0.0, steps: 20, ..Default::default() });
        rig.coefficients(&w, &mut coeffs);
        let mut got = [0.0f32; 3];
        evaluate_vertex(&rig, &coeffs, v as usize, &mut got);
        let miss = ((got[0] - goal[0]).powi(2) + (got[1] - goal[1]).powi(2) + (got[2] - goal[2]).powi(2)).sqrt();
        // Gauss–Newton on the piecewise-linear in-between curves can stall at a kink: rare, and small
        if miss >= 1e-3 {
            stalled += 1;
        }
        assert!(miss < 1e-2, "miss {miss}");
        assert!(w.iter().all(|&x| (0.0..=1.0).contains(&x)));
        // smallest change (exact for linear targets, where the problem is convex): never farther
        // from w0 than the goal weights, which reach the goal too
        let linear = rig.targets.iter().all(|t| t.shapes.len() == 1);
        let dist = |a: &[f32]| a.iter().zip(&w0).map(|(x, y)| (x - y) * (x - y)).sum::<f32>();
        if linear {
            assert!(dist(&w) <= dist(&w_goal) + 1e-4, "{} > {}", dist(&w), dist(&w_goal));
        }
    }
    assert!(tested > 200);
    assert!(stalled * 100 <= tested, "{stalled} of {tested} drags stalled short of a reachable goal");
}

/// A 3×4 rotation about z by `a` plus translation `t` (row-major), as a bone matrix.
fn bone(a: f32, t: [f32; 3]) -> [f32; 12] {
    let (s, c) = a.sin_cos();
    [c, -s, 0.0, t[0], s, c, 0.0, t[1], 0.0, 0.0, 1.0, t[2]]
}

#[test]
fn skinning_follows_the_morph_and_blends_bones_like_three_js() {
    use blendface_core::eval::{evaluate_point, evaluate_skinned};
    use blendface_core::skin::{transform, Skin};
    let mut r = Rng::new(11);
    let nv = 40;
    let neutral: Vec<f32> = (0..nv * 3).map(|_| r.range(-1.0, 1.0) as f32).collect();
    let mut rig = Rig::new(neutral.clone()).unwrap();
    let d: Vec<f32> = (0..nv * 3).map(|_| r.range(-0.2, 0.2) as f32).collect();
    rig.add_dense_target("t", &d).unwrap();
    // two bones, vertices blended between them with random weights
    let mut joints = vec![0u32; nv * 4];
    let mut weights = vec![0.0f32; nv * 4];
    for v in 0..nv {
        let w = r.f() as f32;
        joints[v * 4] = 0;
        joints[v * 4 + 1] = 1;
        weights[v * 4] = w;
        weights[v * 4 + 1] = 1.0 - w;
    }
    let mut skin = Skin::new(nv, joints, weights.clone(), 2).unwrap();
    let (b0, b1) = (bone(0.3, [0.1, 0.0, 0.0]), bone(-0.5, [0.0, 0.2, -0.1]));
    skin.bones[..12].copy_from_slice(&b0);
    skin.bones[12..].copy_from_slice(&b1);
    skin.check_bones().unwrap();
    let mut out = vec![0.0; nv * 3];
    evaluate_skinned(&rig, &[0.7], Some(&skin), &Rigid::IDENTITY, &mut out);
    for v in 0..nv {
        // morph first, then the weighted sum of the bones' transforms of the morphed point
        let p = [neutral[v * 3] + 0.7 * d[v * 3], neutral[v * 3 + 1] + 0.7 * d[v * 3 + 1], neutral[v * 3 + 2] + 0.7 * d[v * 3 + 2]];
        let (q0, q1) = (transform(&b0, p), transform(&b1, p));
        let w = weights[v * 4];
        for a in 0..3 {
            assert!((out[v * 3 + a] - (w * q0[a] + (1.0 - w) * q1[a])).abs() < 1e-5);
        }
    }
    // one surface point as drawn (the drag step's pins) is the barycentric blend of the full
    // evaluation, with the skin and a head pose on top
    let pose = Rigid { r: random_rotation(&mut r), t: [0.3, -0.2, 0.5] };
    evaluate_skinned(&rig, &[0.7], Some(&skin), &pose, &mut out);
    for k in 0..20 {
        let vs = [(k * 7) % nv as u32, (k * 3 + 1) % nv as u32, (k * 11 + 5) % nv as u32];
        let (a, b) = (r.f() as f32, r.f() as f32);
        let bary = [a * 0.5, b * 0.5, 1.0 - a * 0.5 - b * 0.5];
        let got = evaluate_point(&rig, &[0.7], Some(&skin), &pose, vs, bary);
        for c in 0..3 {
            let want: f32 = (0..3).map(|j| bary[j] * out[vs[j] as usize * 3 + c]).sum();
            assert!((got[c] - want).abs() < 1e-5, "point {k} axis {c}: {} vs {want}", got[c]);
        }
    }
    // bad input is refused, not drawn
    assert!(Skin::new(nv, vec![0; nv * 4], vec![0.0; nv * 3], 1).is_err());
    assert!(Skin::new(1, vec![5, 0, 0, 0], vec![1.0, 0.0, 0.0, 0.0], 2).is_err());
    skin.bones[3] = f32::NAN;
    assert!(skin.check_bones().is_err());
}

#[test]
fn a_drag_reaches_a_goal_on_the_skinned_surface_and_leaves_locked_targets_alone() {
    use blendface_core::eval::evaluate_skinned;
    use blendface_core::skin::Skin;
    let neutral = vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let mut rig = Rig::new(neutral).unwrap();
    rig.add_dense_target("up", &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0]).unwrap();
    rig.add_dense_target("right", &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]).unwrap();
    // the whole mesh turned 90° about z and moved: "up" in the bind pose is -x when drawn
    let mut skin = Skin::new(3, vec![0; 12], vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], 1).unwrap();
    skin.bones.copy_from_slice(&bone(std::f32::consts::FRAC_PI_2, [2.0, 0.0, 0.0]));
    let mut d = DragSolver::new(&rig);
    let pin = Pin { vertices: [0, 1, 2], bary: [1.0, 0.0, 0.0], target: [2.0 - 0.4, 0.3, 0.0], plane: None };
    let mut w = [0.0f32, 0.0];
    d.solve_skinned(&rig, Some((&skin, 1)), &[pin], &[0.0, 0.0], &mut w, &DragOptions::default());
    assert!((w[0] - 0.4).abs() < 1e-3 && (w[1] - 0.3).abs() < 1e-3, "{w:?}");
    let mut out = [0.0f32; 9];
    let mut c = [0.0f32; 2];
    rig.coefficients(&w, &mut c);
    evaluate_skinned(&rig, &c, Some(&skin), &Rigid::IDENTITY, &mut out);
    assert!((out[0] - 1.6).abs() < 1e-3 && (out[1] - 0.3).abs() < 1e-3);
    // "right" locked: only "up" may move, so the pin gets the nearest point it can reach
    d.set_free(&[true, false]);
    let mut w = [0.0f32, 0.0];
    d.solve_skinned(&rig, Some((&skin, 1)), &[pin], &[0.0, 0.0], &mut w, &DragOptions::default());
    assert_eq!(w[1], 0.0);
    assert!((w[0] - 0.4).abs() < 1e-3);
}
