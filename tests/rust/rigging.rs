//! The auto-rig core: closest points, NICP registration, deformation transfer, binding onto a
//! head's vertices, example-based personalisation.

use blendface_core::rigging::closest::{closest_on_triangle, ClosestPoints};
use blendface_core::rigging::mesh::TriMesh;
use blendface_core::rigging::nicp::{Landmark, Nicp, NicpOptions};
use blendface_core::rigging::onto_mesh::{bind, keep_outside};
use blendface_core::rigging::personalise::{personalise, personalise_gradients, PersonaliseOptions};
use blendface_core::rigging::sparse::{factor, factor_cg, Triplets};
use blendface_core::rigging::transfer::Transfer;
use glam::{DMat3, DVec3};

/// A patch of the sphere of radius `r` around +z, `n`×`n` vertices over ±`half` radians.
fn cap(n: usize, half: f64, r: f64) -> TriMesh {
    let mut pos = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let a = -half + 2.0 * half * i as f64 / (n - 1) as f64;
            let b = -half + 2.0 * half * j as f64 / (n - 1) as f64;
            pos.push(DVec3::new(r * a.sin() * b.cos(), r * b.sin(), r * a.cos() * b.cos()));
        }
    }
    let mut tri = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let v = (j * n + i) as u32;
            let n = n as u32;
            tri.push([v, v + 1, v + n + 1]);
            tri.push([v, v + n + 1, v + n]);
        }
    }
    TriMesh { pos, tri }
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }
}

#[test]
fn closest_points_match_brute_force() {
    let m = cap(30, 1.0, 5.0);
    let grid = ClosestPoints::new(&m);
    let mut rng = Lcg(7);
    for _ in 0..300 {
        let p = DVec3::new(rng.next() * 8.0 - 4.0, rng.next() * 8.0 - 4.0, rng.next() * 8.0);
        let brute = m
            .tri
            .iter()
            .map(|t| {
                let (q, _) = closest_on_triangle(p, m.pos[t[0] as usize], m.pos[t[1] as usize], m.pos[t[2] as usize]);
                (q - p).length()
            })
            .fold(f64::INFINITY, f64::min);
        let hit = grid.nearest(p, 100.0).expect("a hit within 100");
        assert!((hit.dist - brute).abs() < 1e-9, "grid {} vs brute {}", hit.dist, brute);
        let t = grid.triangle(hit.tri);
        let back = m.pos[t[0] as usize] * hit.bary[0] + m.pos[t[1] as usize] * hit.bary[1] + m.pos[t[2] as usize] * hit.bary[2];
        assert!((back - hit.point).length() < 1e-9);
    }
    // nothing within a small reach of a far point
    assert!(grid.nearest(DVec3::new(0.0, 0.0, 50.0), 1.0).is_none());
}

#[test]
fn nicp_lands_a_coarse_template_on_a_finer_warped_surface() {
    // template: a coarse cap of radius 5; target: a finer cap of radius 6, bulged and shifted
    let template = cap(12, 0.9, 5.0);
    let mut target = cap(60, 1.1, 6.0);
    for p in &mut target.pos {
        p.z += 0.6 * (-(p.x * p.x + p.y * p.y) / 4.0).exp();
        *p += DVec3::new(0.2, -0.1, 0.0);
    }
    let normals = target.normals_at(&target.pos);
    let grid = ClosestPoints::new(&target);
    let size = template.size();
    // landmarks: the corners and the middle, at the matching points of the target
    let to_target = |p: DVec3| {
        let h = grid.nearest(p * 1.2 + DVec3::new(0.2, -0.1, 0.0), 10.0).unwrap();
        h.point
    };
    let lms: Vec<Landmark> = [0u32, 11, 132, 143, 66].iter().map(|&v| Landmark { vertex: v, point: to_target(template.pos[v as usize]), weight: 1.0 }).collect();
    let before: f64 = template.pos.iter().map(|&p| grid.nearest(p, 100.0).unwrap().dist.powi(2)).sum::<f64>() / template.pos.len() as f64;
    let mut nicp = Nicp::new(template.clone(), lms, NicpOptions { reject: 0.5, ..Default::default() });
    while !nicp.done() {
        nicp.step(&grid, &normals).unwrap();
    }
    let x = nicp.positions();
    let after: f64 = x.iter().map(|&p| grid.nearest(p, 100.0).unwrap().dist.powi(2)).sum::<f64>() / x.len() as f64;
    assert!(before.sqrt() / size > 0.05, "the start is far: {}", before.sqrt() / size);
    assert!(after.sqrt() / size < 2e-3, "registered RMS {} of the size", after.sqrt() / size);
    // the mesh did not fold: every triangle keeps its orientation
    let n0 = template.normals_at(&template.pos);
    let n1 = template.normals_at(x);
    assert!(n0.iter().zip(&n1).all(|(a, b)| a.dot(*b) > 0.5));
}

#[test]
fn transfer_scales_with_the_target() {
    let src = cap(15, 0.8, 5.0);
    // a local bump as the source target; the edge rows stay in place
    let delta: Vec<DVec3> = src.pos.iter().map(|p| DVec3::new(0.0, 0.3, 0.5) * (-(p.x * p.x + p.y * p.y) / 2.0).exp()).collect();
    let hold: Vec<bool> = delta.iter().map(|d| d.length() < 1e-3).collect();
    // gradients are transferred as they are: the two meshes face the same way
    let r = DMat3::IDENTITY;
    let target_rest: Vec<DVec3> = src.pos.iter().map(|&p| r * p * 2.0 + DVec3::new(1.0, 2.0, 3.0)).collect();
    let t = Transfer::new(&src, &target_rest).unwrap();
    let d = t.shape(&src.pos, &delta, &hold, &[]).unwrap();
    let peak = delta.iter().map(|v| v.length()).fold(0.0, f64::max) * 2.0;
    let err = d.iter().zip(&delta).map(|(a, b)| (*a - r * *b * 2.0).length()).fold(0.0, f64::max);
    assert!(err < 0.02 * peak, "max error {err} vs peak {peak}");
    // held vertices stay
    assert!(d.iter().zip(&hold).filter(|(_, h)| **h).all(|(v, _)| v.length() < 1e-3 * peak));
}

/// Two lids: a flat grid (`n` columns, 4 rows each) above and below an opening of `gap`.
fn lids(n: usize, gap: f64) -> TriMesh {
    let mut pos = Vec::new();
    for (y0, dir) in [(gap / 2.0, 1.0), (-gap / 2.0, -1.0)] {
        for j in 0..4 {
            for i in 0..n {
                pos.push(DVec3::new(i as f64, y0 + dir * j as f64, 0.0));
            }
        }
    }
    let mut tri = Vec::new();
    for band in 0..2 {
        for j in 0..3 {
            for i in 0..n - 1 {
                let v = (band * 4 * n + j * n + i) as u32;
                let n = n as u32;
                tri.push([v, v + 1, v + n + 1]);
                tri.push([v, v + n + 1, v + n]);
            }
        }
    }
    TriMesh { pos, tri }
}

#[test]
fn transfer_keeps_the_contacts_of_the_source() {
    // the source's upper margin comes down onto its lower margin; the target's opening is 2.5× wider
    let n = 8;
    let src = lids(n, 1.0);
    let target = lids(n, 2.5);
    let delta: Vec<DVec3> = (0..src.pos.len()).map(|i| {
        let (band, row) = (i / (4 * n), (i / n) % 4);
        if band == 0 { DVec3::new(0.0, -1.0 * (3 - row) as f64 / 3.0, 0.0) } else { DVec3::ZERO }
    }).collect();
    let hold: Vec<bool> = delta.iter().map(|d| d.length() < 1e-9).collect();
    let t = Transfer::new(&src, &target.pos).unwrap();
    let contacts = t.contacts(&src.pos, &delta);
    assert_eq!(contacts.len(), n, "one contact per upper margin vertex");
    let d = t.shape(&src.pos, &delta, &hold, &contacts).unwrap();
    for i in 0..n {
        let (up, low) = (target.pos[i] + d[i], target.pos[4 * n + i] + d[4 * n + i]);
        assert!((up - low).length() < 0.02 * 2.5, "column {i}: gap {} of 2.5", (up - low).length());
    }
    // without the contacts the wider opening stays open (the gradients alone move it by about 1)
    let free = t.shape(&src.pos, &delta, &hold, &[]).unwrap();
    assert!((target.pos[0] + free[0] - target.pos[4 * n]).length() > 1.0);
}

#[test]
fn binding_carries_template_deltas_and_fades_off_it() {
    let t = cap(10, 0.8, 5.0);
    let delta: Vec<DVec3> = t.pos.iter().map(|p| DVec3::new(p.x, 0.0, 0.0) * 0.1).collect();
    let head = vec![t.pos[45], (t.pos[45] + t.pos[46]) * 0.5, t.pos[45] * 1.5];
    let b = bind(&t, &head, 0.05, 1.0);
    let mut out = vec![0.0f32; 9];
    b.carry(&delta, &mut out);
    assert!((out[0] as f64 - delta[45].x).abs() < 1e-6);
    // a point between two vertices gets the average (the delta is linear in x)
    assert!((out[3] as f64 - (delta[45].x + delta[46].x) * 0.5).abs() < 1e-3);
    assert_eq!(&out[6..9], &[0.0, 0.0, 0.0]);
    let mut naive = vec![0.0f32; 9];
    b.copy_nearest(&delta, &mut naive);
    assert!((naive[3] as f64 - delta[45].x).abs() < 1e-6 || (naive[3] as f64 - delta[46].x).abs() < 1e-6);
}

#[test]
fn lids_are_kept_out_of_the_eyeball() {
    let rest = vec![DVec3::new(0.0, 0.0, 1.2), DVec3::new(0.0, 0.0, 0.5)];
    let mut delta = vec![0.0, 0.0, -0.5, 0.0, 0.0, 0.1];
    let moved = keep_outside(&rest, &mut delta, DVec3::ZERO, 1.0, 0.05);
    assert_eq!(moved, 1);
    assert!((1.2 + delta[2] as f64 - 1.05).abs() < 1e-6);
    // the vertex inside the sphere from the start is left alone
    assert_eq!(delta[5], 0.1);
}

/// Example poses: each row of `weights` mixing `targets`.
fn mix(weights: &[Vec<f64>], targets: &[Vec<f32>]) -> Vec<Vec<f32>> {
    weights.iter().map(|w| (0..targets[0].len()).map(|e| w.iter().zip(targets).map(|(x, t)| x * t[e] as f64).sum::<f64>() as f32).collect()).collect()
}

/// ‖x − truth‖ over every target.
fn error(x: &[Vec<f32>], truth: &[Vec<f32>]) -> f64 {
    x.iter().zip(truth).map(|(a, t)| a.iter().zip(t).map(|(p, q)| ((p - q) as f64).powi(2)).sum::<f64>()).sum::<f64>().sqrt()
}

/// k examples of k targets, example j mixing targets j and j + 1 at weights in [0.5, 1): each target in two.
fn paired_weights(k: usize, rng: &mut Lcg) -> Vec<Vec<f64>> {
    (0..k).map(|j| (0..k).map(|a| if a == j || a == (j + 1) % k { 0.5 + 0.5 * rng.next() } else { 0.0 }).collect()).collect()
}

#[test]
fn personalisation_recovers_targets_from_examples() {
    let (k, len) = (6usize, 60usize);
    let mut rng = Lcg(3);
    let truth: Vec<Vec<f32>> = (0..k).map(|_| (0..len).map(|_| (rng.next() - 0.5) as f32).collect()).collect();
    let prior: Vec<Vec<f32>> = truth.iter().map(|t| t.iter().map(|v| v + 0.3 * (rng.next() - 0.5) as f32).collect()).collect();
    let true_w: Vec<Vec<f64>> = (0..10).map(|_| (0..k).map(|_| if rng.next() < 0.5 { rng.next() } else { 0.0 }).collect()).collect();
    let examples = mix(&true_w, &truth);
    // approximate weights: off by up to ±20%
    let mut w: Vec<Vec<f64>> = true_w.iter().map(|w| w.iter().map(|v| (v * (0.8 + 0.4 * rng.next())).min(1.0)).collect()).collect();
    let b = personalise(&prior, &examples, &mut w, &PersonaliseOptions::default()).unwrap();
    let err = |x: &[Vec<f32>]| error(x, &truth);
    assert!(err(&b) < 0.5 * err(&prior), "personalised {} vs prior {}", err(&b), err(&prior));
}

#[test]
fn personalisation_finds_weights_not_given_without_shrinking_them() {
    // weights not given are found from the prior and kept near that estimate: over the rounds they
    // must not drift towards zero while the targets grow to make up for them
    let (k, len) = (6usize, 90usize);
    let mut rng = Lcg(11);
    let truth: Vec<Vec<f32>> = (0..k).map(|_| (0..len).map(|_| (rng.next() - 0.5) as f32).collect()).collect();
    let prior: Vec<Vec<f32>> = truth.iter().map(|t| t.iter().map(|v| v + 0.1 * (rng.next() - 0.5) as f32).collect()).collect();
    let true_w: Vec<Vec<f64>> = (0..4).map(|_| (0..k).map(|_| if rng.next() < 0.5 { 0.3 + 0.6 * rng.next() } else { 0.0 }).collect()).collect();
    let examples = mix(&true_w, &truth);
    let mut w = vec![vec![0.0; k]; true_w.len()];
    let o = PersonaliseOptions { rounds: 4, amplitude: false, ..Default::default() };
    personalise(&prior, &examples, &mut w, &o).unwrap();
    let (mut found, mut given, mut off) = (0.0, 0.0, 0.0f64);
    for (a, b) in w.iter().flatten().zip(true_w.iter().flatten()) {
        found += a;
        given += b;
        off = off.max((a - b).abs());
    }
    assert!(found > 0.95 * given && found < 1.05 * given, "found weights sum to {found}, the truth's to {given}");
    assert!(off < 0.08, "a found weight is {off} off");
}

#[test]
fn personalisation_finds_a_prior_at_the_wrong_amplitude() {
    // the prior has the truth's shapes at half (or twice) their scale; few examples, each target in
    // two of them with another: fitting the amplitude recovers far more than pulling to the prior as is
    let (k, len) = (6usize, 90usize);
    let mut rng = Lcg(5);
    let truth: Vec<Vec<f32>> = (0..k).map(|_| (0..len).map(|_| (rng.next() - 0.5) as f32).collect()).collect();
    let prior: Vec<Vec<f32>> = truth.iter().enumerate().map(|(a, t)| t.iter().map(|v| v * if a % 2 == 0 { 0.5 } else { 2.0 }).collect()).collect();
    let true_w = paired_weights(k, &mut rng);
    let examples = mix(&true_w, &truth);
    let err = |x: &[Vec<f32>]| error(x, &truth);
    let run = |amplitude: bool| {
        let mut w = true_w.clone();
        let o = PersonaliseOptions { rounds: 1, prior: 0.5, amplitude, ..PersonaliseOptions::default() };
        err(&personalise(&prior, &examples, &mut w, &o).unwrap())
    };
    let (fitted, fixed) = (run(true), run(false));
    assert!(fitted < 0.5 * fixed, "amplitude fitted {fitted} vs fixed {fixed} (prior {})", err(&prior));
}

#[test]
fn personalisation_finds_a_prior_that_moves_the_other_way() {
    // the prior's motion is the truth's turned 30° about z and stretched 2× along y: no scale fits
    // it, a 3 × 3 map per target does
    let (k, n) = (6usize, 40usize);
    let mut rng = Lcg(7);
    let truth: Vec<Vec<f32>> = (0..k).map(|_| (0..n * 3).map(|_| (rng.next() - 0.5) as f32).collect()).collect();
    let map = glam::DMat3::from_rotation_z(0.5) * glam::DMat3::from_diagonal(glam::DVec3::new(1.0, 2.0, 1.0));
    let prior: Vec<Vec<f32>> = truth
        .iter()
        .map(|t| t.chunks_exact(3).flat_map(|p| (map * glam::DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).to_array().map(|v| v as f32)).collect())
        .collect();
    let true_w = paired_weights(k, &mut rng);
    let examples = mix(&true_w, &truth);
    let err = |x: &[Vec<f32>]| error(x, &truth);
    let run = |linear: bool| {
        let mut w = true_w.clone();
        let o = PersonaliseOptions { rounds: 1, prior: 0.5, linear, ..PersonaliseOptions::default() };
        err(&personalise(&prior, &examples, &mut w, &o).unwrap())
    };
    let (linear, scaled) = (run(true), run(false));
    assert!(linear < 0.6 * scaled, "linear map {linear} vs scale {scaled} (prior {})", err(&prior));
}

/// The graph Laplacian of a mesh (unit edge weights) plus `shift` on the diagonal.
fn laplacian(m: &TriMesh, shift: f64) -> Triplets {
    let mut t = Triplets::new(m.pos.len());
    for tri in &m.tri {
        for k in 0..3 {
            let (a, b) = (tri[k] as usize, tri[(k + 1) % 3] as usize);
            t.add(a, b, -1.0);
            t.add(b, a, -1.0);
            t.add(a, a, 1.0);
            t.add(b, b, 1.0);
        }
    }
    t.add_identity(shift);
    t
}

fn residual(t: &Triplets, x: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    let mut r: Vec<[f64; 3]> = b.to_vec();
    for k in 0..t.vals.len() {
        for c in 0..3 {
            r[t.rows[k]][c] -= t.vals[k] * x[t.cols[k]][c];
        }
    }
    let norm = |v: &[[f64; 3]]| v.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
    norm(&r) / norm(b)
}

#[test]
fn conjugate_gradients_agree_with_cholesky() {
    let m = cap(20, 0.8, 5.0);
    let t = laplacian(&m, 1e-3);
    let b: Vec<[f64; 3]> = m.pos.iter().map(|p| [p.x, p.y * p.x, (p.z - 4.0).sin()]).collect();
    let chol = factor(&t).unwrap();
    assert!(chol.is_factored());
    let cg = factor_cg(&t).unwrap();
    assert!(!cg.is_factored());
    let (x1, x2) = (chol.solve3(&b), cg.solve3(&b));
    let scale = x1.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    let diff = x1.iter().flatten().zip(x2.iter().flatten()).fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
    assert!(diff < 1e-6 * scale, "CG differs from Cholesky by {diff} (scale {scale})");
    assert!(residual(&t, &x2, &b) < 1e-8);
}

#[test]
fn a_matrix_that_will_not_factor_is_solved_by_conjugate_gradients() {
    // a symmetric matrix with a negative eigenvalue but a positive diagonal: Cholesky refuses it,
    // and CG still reduces the residual on a right-hand side in its positive eigenspace
    let mut t = Triplets::new(2);
    t.add(0, 0, 1.0);
    t.add(1, 1, 1.0);
    t.add(0, 1, 2.0);
    t.add(1, 0, 2.0);
    let s = factor(&t).unwrap();
    assert!(!s.is_factored(), "an indefinite matrix should not factor");
    // [1 1] is an eigenvector with eigenvalue 3
    let x = s.solve3(&[[3.0, 0.0, 0.0], [3.0, 0.0, 0.0]]);
    assert!((x[0][0] - 1.0).abs() < 1e-9 && (x[1][0] - 1.0).abs() < 1e-9, "{x:?}");
    // a zero diagonal cannot be preconditioned: a clear error
    let mut z = Triplets::new(2);
    z.add(0, 1, 1.0);
    z.add(1, 0, 1.0);
    assert!(factor(&z).is_err());
}

#[test]
fn the_sides_of_a_narrow_opening_move_apart_as_the_sources_do() {
    // a slit (two bands 0.2 apart, no triangle across): the lower band drops by 1 while the upper
    // stays; on a target twice the size the lower band is not joined to anything the gradients
    // place, so only the ties across the slit carry the drop over
    let n = 8;
    let src = lids(n, 0.2);
    let target: Vec<DVec3> = src.pos.iter().map(|p| *p * 2.0).collect();
    let t = Transfer::new(&src, &target).unwrap();
    assert_eq!(t.pairs().len(), n, "one tie per margin column: {:?}", t.pairs());
    let delta: Vec<DVec3> = (0..src.pos.len()).map(|i| if i >= 4 * n { DVec3::new(0.0, -1.0, 0.0) } else { DVec3::ZERO }).collect();
    let hold: Vec<bool> = delta.iter().map(|d| d.length() < 1e-9).collect();
    let d = t.shape(&src.pos, &delta, &hold, &t.contacts(&src.pos, &delta)).unwrap();
    for i in 4 * n..8 * n {
        assert!((d[i] - DVec3::new(0.0, -1.0, 0.0)).length() < 0.02, "vertex {i} moved {:?}", d[i]);
    }
}

#[test]
fn gradient_space_personalisation_recovers_targets_from_examples() {
    let m = cap(14, 0.7, 5.0);
    let mut rng = Lcg(5);
    // compact bumps (zero near the rim, so the rim is held), each target one or two of them
    let bump = |c: DVec3, r: f64, dir: DVec3| -> Vec<f32> {
        m.pos.iter().flat_map(|p| { let s = (1.0 - (*p - c).length_squared() / (r * r)).max(0.0).powi(2); let v = dir * s; [v.x as f32, v.y as f32, v.z as f32] }).collect()
    };
    let spot = |rng: &mut Lcg| DVec3::new(3.0 * (rng.next() - 0.5), 3.0 * (rng.next() - 0.5), 5.0);
    let k = 5;
    let truth: Vec<Vec<f32>> = (0..k).map(|_| bump(spot(&mut rng), 1.2, DVec3::new(rng.next() - 0.5, rng.next() - 0.5, 1.0))).collect();
    let prior: Vec<Vec<f32>> = truth.iter().map(|t| { let e = bump(spot(&mut rng), 1.0, DVec3::new(0.0, 0.3, 0.3)); t.iter().zip(&e).map(|(a, b)| a + b).collect() }).collect();
    let true_w: Vec<Vec<f64>> = (0..10).map(|_| (0..k).map(|_| if rng.next() < 0.6 { rng.next() } else { 0.0 }).collect()).collect();
    let examples = mix(&true_w, &truth);
    let mut w: Vec<Vec<f64>> = true_w.iter().map(|w| w.iter().map(|v| (v * (0.8 + 0.4 * rng.next())).min(1.0)).collect()).collect();
    let b = personalise_gradients(&m.tri, &m.pos, &prior, &examples, &mut w, &PersonaliseOptions::default()).unwrap();
    let err = |x: &[Vec<f32>]| error(x, &truth);
    assert!(err(&b) < 0.5 * err(&prior), "personalised {} vs prior {}", err(&b), err(&prior));
}
