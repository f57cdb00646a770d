//! Target editing: the mirror map on shuffled, nearly symmetric and asymmetric meshes; left/right
//! splits adding back to the target; flips to the other side.

#[path = "common.rs"]
mod common;
use blendface_core::edit::mirror::mirror_map;
use blendface_core::edit::split::{left_share, mirrored, split_left_right};
use common::Rng;

/// A symmetric cloud: `half` points with x > 0.01, their mirror images, and `mid` points on x = 0,
/// shuffled; returns positions and each vertex's true twin.
fn symmetric_cloud(r: &mut Rng, half: usize, mid: usize) -> (Vec<f32>, Vec<i32>) {
    let mut pts: Vec<([f32; 3], usize)> = Vec::new();
    for k in 0..half {
        let p = [r.range(0.01, 1.0) as f32, r.range(-1.0, 1.0) as f32, r.range(-1.0, 1.0) as f32];
        pts.push((p, k));
        pts.push(([-p[0], p[1], p[2]], k));
    }
    for k in 0..mid {
        pts.push(([0.0, r.range(-1.0, 1.0) as f32, r.range(-1.0, 1.0) as f32], half + k));
    }
    // shuffle
    for i in (1..pts.len()).rev() {
        let j = r.below(i + 1);
        pts.swap(i, j);
    }
    let pos: Vec<f32> = pts.iter().flat_map(|(p, _)| *p).collect();
    let twin: Vec<i32> = (0..pts.len())
        .map(|i| {
            let (p, g) = pts[i];
            if p[0] == 0.0 {
                return i as i32;
            }
            (0..pts.len()).find(|&j| j != i && pts[j].1 == g).unwrap() as i32
        })
        .collect();
    (pos, twin)
}

#[test]
fn the_mirror_map_pairs_every_vertex_of_a_symmetric_mesh_in_any_order() {
    let mut r = Rng::new(5);
    let (pos, truth) = symmetric_cloud(&mut r, 400, 30);
    let m = mirror_map(&pos, 1e-4);
    assert_eq!(m.unmatched, 0);
    assert_eq!(m.twin, truth);
    assert_eq!(m.worst, 0.0);
    // an involution: the twin's twin is the vertex
    for (i, &t) in m.twin.iter().enumerate() {
        assert_eq!(m.twin[t as usize], i as i32);
    }
}

#[test]
fn a_nearly_symmetric_mesh_still_pairs_within_the_tolerance_and_strays_are_reported() {
    let mut r = Rng::new(9);
    let (mut pos, truth) = symmetric_cloud(&mut r, 300, 10);
    // every vertex moved by up to 1e-4 (a scan, a sculpt), tolerance 1e-3: same pairs
    for v in pos.iter_mut() {
        *v += r.range(-1e-4, 1e-4) as f32;
    }
    let m = mirror_map(&pos, 1e-3);
    assert_eq!(m.unmatched, 0);
    assert_eq!(m.twin, truth);
    assert!(m.worst > 0.0 && m.worst < 4e-4, "worst {}", m.worst);
    // three stray vertices on one side only have no twin, and say so; the rest keep theirs
    let n = pos.len() / 3;
    pos.extend_from_slice(&[0.5, 3.0, 0.0, 0.6, 3.1, 0.0, 0.7, 3.2, 0.1]);
    let m = mirror_map(&pos, 1e-3);
    assert_eq!(m.unmatched, 3);
    assert_eq!(&m.twin[..n], &truth[..]);
    assert!(m.twin[n..].iter().all(|&t| t == -1));
    // non-finite vertices are left out, not matched
    let m = mirror_map(&[f32::NAN, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0], 1e-3);
    assert_eq!(m.twin, vec![-1, 2, 1]);
}

#[test]
fn left_and_right_halves_add_back_to_the_target_and_fall_off_across_the_mid_plane() {
    let mut r = Rng::new(13);
    let (pos, _) = symmetric_cloud(&mut r, 500, 40);
    let delta: Vec<f32> = (0..pos.len()).map(|_| r.range(-1.0, 1.0) as f32).collect();
    for width in [0.0f32, 0.05, 0.3, 2.0] {
        let (l, rt) = split_left_right(&pos, &delta, width);
        for i in 0..delta.len() {
            assert!((l[i] + rt[i] - delta[i]).abs() <= 1e-6, "width {width}: {} + {} vs {}", l[i], rt[i], delta[i]);
        }
        for v in 0..pos.len() / 3 {
            let x = pos[v * 3];
            let a = left_share(x, width);
            if x > width / 2.0 + 1e-6 {
                assert_eq!(a, 1.0);
                assert_eq!(&rt[v * 3..v * 3 + 3], &[0.0, 0.0, 0.0]);
            } else if x < -width / 2.0 - 1e-6 {
                assert_eq!(a, 0.0);
                assert_eq!(&l[v * 3..v * 3 + 3], &[0.0, 0.0, 0.0]);
            }
        }
    }
    // the share rises monotonically and is symmetric about the mid-plane: a(x) + a(−x) = 1
    let mut last = 0.0;
    for k in 0..=100 {
        let x = -0.2 + 0.004 * k as f32;
        let a = left_share(x, 0.3);
        assert!(a >= last);
        assert!((a + left_share(-x, 0.3) - 1.0).abs() < 1e-6);
        last = a;
    }
}

#[test]
fn a_target_flipped_twice_is_itself_and_a_left_half_flips_onto_the_right() {
    let mut r = Rng::new(21);
    let (pos, _) = symmetric_cloud(&mut r, 300, 20);
    let m = mirror_map(&pos, 1e-4);
    let delta: Vec<f32> = (0..pos.len()).map(|_| r.range(-1.0, 1.0) as f32).collect();
    assert_eq!(mirrored(&mirrored(&delta, &m.twin), &m.twin), delta);
    // a symmetric target's left half, flipped, is its right half
    let sym: Vec<f32> = {
        let d = delta.clone();
        let f = mirrored(&d, &m.twin);
        d.iter().zip(&f).map(|(a, b)| 0.5 * (a + b)).collect()
    };
    let (left, right) = split_left_right(&pos, &sym, 0.2);
    let flipped = mirrored(&left, &m.twin);
    for i in 0..sym.len() {
        assert!((flipped[i] - right[i]).abs() < 1e-6, "{i}: {} vs {}", flipped[i], right[i]);
    }
    // vertices without a twin get nothing
    let out = mirrored(&[1.0, 1.0, 1.0, 2.0, 2.0, 2.0], &[-1, 0]);
    assert_eq!(out, vec![0.0, 0.0, 0.0, -1.0, 1.0, 1.0]);
}

// --- brushes, combination targets, PCA

use blendface_core::edit::brush::{falloff, Brush, Dab, Sculpt};
use blendface_core::edit::pca::pca;
use blendface_core::rig::Rig;
use glam::{Mat3, Vec3};

/// A symmetric grid in the z = 0 plane, x and y in [-1, 1], `n` × `n` vertices, two triangles per cell.
fn grid(n: usize) -> (Vec<f32>, Vec<u32>) {
    let mut pos = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let x = -1.0 + 2.0 * i as f32 / (n - 1) as f32;
            let y = -1.0 + 2.0 * j as f32 / (n - 1) as f32;
            pos.extend_from_slice(&[x, y, 0.0]);
        }
    }
    let mut tris = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let a = (j * n + i) as u32;
            tris.extend_from_slice(&[a, a + 1, a + n as u32, a + 1, a + n as u32 + 1, a + n as u32]);
        }
    }
    (pos, tris)
}

fn dab(center: [f32; 3], radius: f32, nv: usize, symmetric: bool) -> Dab {
    Dab { center: Vec3::from(center), radius, first: 0, end: nv, strength: 1.0, symmetric, scale: 1.0 }
}

#[test]
fn a_grab_moves_the_vertices_under_the_brush_by_their_falloff_and_nothing_outside() {
    let (pos, tris) = grid(41);
    let nv = pos.len() / 3;
    let twin = mirror_map(&pos, 1e-4).twin;
    let mut s = Sculpt::new(nv, &tris, &twin);
    let mut delta = vec![0.0f32; nv * 3];
    let mut morphed = pos.clone();
    let mut normals = vec![0.0f32; nv * 3];
    s.begin(&delta, &morphed, 1.0);
    let d = dab([0.5, 0.2, 0.0], 0.3, nv, true);
    let held = s.begin_grab(&delta, &pos, &d, |_| Mat3::IDENTITY);
    assert!(held > 10);
    // two steps: the second is absolute, not added to the first
    s.grab(&mut delta, &mut morphed, &mut normals, Vec3::new(0.0, 0.0, 0.05), 1.0);
    s.grab(&mut delta, &mut morphed, &mut normals, Vec3::new(0.0, 0.0, 0.1), 1.0);
    for v in 0..nv {
        let p = Vec3::new(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]);
        let f = falloff(p.distance(Vec3::new(0.5, 0.2, 0.0)), 0.3);
        let fm = falloff(p.distance(Vec3::new(-0.5, 0.2, 0.0)), 0.3);
        assert!((delta[v * 3 + 2] - 0.1 * (f + fm)).abs() < 1e-6, "vertex {v}");
        assert_eq!(delta[v * 3], 0.0);
        // the morphed positions and normals follow
        assert!((morphed[v * 3 + 2] - delta[v * 3 + 2]).abs() < 1e-7);
    }
    // X-symmetry: each vertex's twin moved by the mirrored amount
    for v in 0..nv {
        let t = twin[v] as usize;
        assert!((delta[v * 3 + 2] - delta[t * 3 + 2]).abs() < 1e-7);
    }
    // a bump tilts the normals of its flank, the flat far side keeps +z
    let far = 40 * 41; // (-1, 1)
    assert!(normals[far * 3 + 2] == 0.0 || (normals[far * 3 + 2] - 1.0).abs() < 1e-6);
    let flank = s.dirty().iter().map(|&v| v as usize).find(|&v| normals[v * 3].abs() > 0.05);
    assert!(flank.is_some(), "some normal on the bump's flank tilts");
}

#[test]
fn a_grab_through_a_drawing_map_writes_the_bind_pose_delta_and_the_mask_protects() {
    let (pos, tris) = grid(21);
    let nv = pos.len() / 3;
    let mut s = Sculpt::new(nv, &tris, &[]);
    // vertices at x < 0 masked
    for v in 0..nv {
        if pos[v * 3] < 0.0 {
            s.mask[v] = 1.0;
        }
    }
    let mut delta = vec![0.0f32; nv * 3];
    let mut morphed = pos.clone();
    let mut normals = vec![0.0f32; nv * 3];
    s.begin(&delta, &morphed, 0.5);
    // drawn = 2 × bind pose: a drawn move of m is a bind-pose move of m / 2; at coefficient 0.5
    // the stored delta is divided by 0.5 again (edit in context)
    let drawn: Vec<f32> = pos.iter().map(|v| v * 2.0).collect();
    let d = Dab { center: Vec3::new(0.0, 0.0, 0.0), radius: 1.0, first: 0, end: nv, strength: 1.0, symmetric: false, scale: 2.0 };
    s.begin_grab(&delta, &drawn, &d, |_| Mat3::from_diagonal(Vec3::splat(2.0)));
    s.grab(&mut delta, &mut morphed, &mut normals, Vec3::new(0.0, 0.4, 0.0), d.scale);
    let centre = 10 * 21 + 10;
    assert!((delta[centre * 3 + 1] - 0.4).abs() < 1e-6, "0.4 drawn / 2 (map) / 0.5 (coefficient)");
    assert!((morphed[centre * 3 + 1] - (pos[centre * 3 + 1] + 0.2)).abs() < 1e-6);
    for v in 0..nv {
        if pos[v * 3] < 0.0 {
            assert_eq!(delta[v * 3 + 1], 0.0, "masked vertex {v} moved");
        }
    }
}

#[test]
fn smooth_lowers_the_laplacian_energy_relax_erases_and_inflate_follows_the_normal() {
    let (pos, tris) = grid(31);
    let nv = pos.len() / 3;
    let mut r = Rng::new(3);
    let mut delta: Vec<f32> = (0..nv * 3).map(|i| if i % 3 == 2 { r.range(-0.05, 0.05) as f32 } else { 0.0 }).collect();
    let mut s = Sculpt::new(nv, &tris, &[]);
    let mut morphed: Vec<f32> = pos.iter().zip(&delta).map(|(p, d)| p + d).collect();
    let mut normals = vec![0.0f32; nv * 3];
    s.begin(&delta, &morphed, 1.0);
    s.normals(&morphed, &[], &mut normals);
    let e0 = s.laplacian_energy(&delta, 0, nv);
    let d = dab([0.0, 0.0, 0.0], 5.0, nv, false);
    for _ in 0..3 {
        s.dab(Brush::Smooth, &mut delta, &mut morphed, &mut normals, &pos, &d);
    }
    let e1 = s.laplacian_energy(&delta, 0, nv);
    assert!(e1 < 0.3 * e0, "smooth: {e0} → {e1}");
    // relax at full strength at the centre erases the delta there
    let d = dab([0.0, 0.0, 0.0], 0.2, nv, false);
    s.dab(Brush::Relax, &mut delta, &mut morphed, &mut normals, &pos, &d);
    let centre = 15 * 31 + 15;
    assert_eq!(delta[centre * 3 + 2], 0.0);
    // inflate on a flat patch moves along its normal (±z)
    let mut flat = vec![0.0f32; nv * 3];
    let mut m2 = pos.clone();
    let mut n2 = vec![0.0f32; nv * 3];
    s.begin(&flat, &m2, 1.0);
    s.normals(&m2, &[], &mut n2);
    s.dab(Brush::Inflate, &mut flat, &mut m2, &mut n2, &pos, &dab([0.0, 0.0, 0.0], 0.5, nv, false));
    assert!(flat[centre * 3 + 2].abs() > 0.04 && flat[centre * 3].abs() < 1e-7 && flat[centre * 3 + 1].abs() < 1e-7);
}

#[test]
fn a_combination_target_evaluates_as_the_product_of_its_drivers_and_drags_through_them() {
    use blendface_core::eval::{evaluate, Rigid};
    use blendface_core::solve::drag::{DragOptions, DragSolver, Pin};
    let mut rig = Rig::new(vec![0.0; 9]).unwrap();
    rig.add_dense_target("a", &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0]).unwrap();
    rig.add_dense_target("b", &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0]).unwrap();
    rig.add_dense_target("fix", &[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0]).unwrap();
    assert!(rig.set_drivers(2, &[0, 2]).is_err(), "a target cannot drive itself");
    assert!(rig.set_drivers(2, &[0]).is_err(), "one driver is not a combination");
    rig.set_drivers(2, &[0, 1]).unwrap();
    assert!(rig.set_drivers(0, &[1, 2]).is_err(), "a combination cannot drive");
    let mut coeffs = vec![0.0; 3];
    let mut out = vec![0.0; 9];
    // its own weight slot is ignored
    evaluate(&rig, &[0.5, 0.6, 0.9], &Rigid::IDENTITY, &mut coeffs, &mut out);
    assert!((out[2] - 0.3).abs() < 1e-6 && (out[0] - 0.5).abs() < 1e-6 && (out[1] - 0.6).abs() < 1e-6);
    // a drag pulling only z reaches it through the drivers (z = a·b)
    let mut d = DragSolver::new(&rig);
    let pin = Pin { vertices: [0, 1, 2], bary: [1.0, 0.0, 0.0], target: [0.5, 0.5, 0.25], plane: None };
    let mut w = [0.2f32, 0.2, 0.0];
    d.solve(&rig, &[pin], &[0.2, 0.2, 0.0], &mut w, &DragOptions { steps: 8, ..Default::default() });
    assert!((w[0] - 0.5).abs() < 1e-2 && (w[1] - 0.5).abs() < 1e-2, "{w:?}");
    evaluate(&rig, &w, &Rigid::IDENTITY, &mut coeffs, &mut out);
    assert!((out[2] - 0.25).abs() < 1e-2);
}

#[test]
fn pca_with_every_component_rebuilds_the_targets_and_its_components_are_orthonormal() {
    let mut r = Rng::new(11);
    let (n, len) = (12, 300 * 3);
    let deltas: Vec<Vec<f32>> = (0..n).map(|_| (0..len).map(|_| if r.chance(0.3) { r.range(-1.0, 1.0) as f32 } else { 0.0 }).collect()).collect();
    let refs: Vec<&[f32]> = deltas.iter().map(|d| d.as_slice()).collect();
    let p = pca(&refs, n);
    assert_eq!(p.components.len(), n);
    assert!(p.error.iter().all(|&e| e < 1e-5), "{:?}", p.error);
    for i in 0..n {
        for j in 0..n {
            let dot: f64 = p.components[i].iter().zip(&p.components[j]).map(|(&a, &b)| a as f64 * b as f64).sum();
            assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-5);
        }
    }
    assert!(p.variance.windows(2).all(|w| w[0] >= w[1]));
    // fewer components: the error grows, and is the rebuild's true vertex error
    let p3 = pca(&refs, 3);
    assert!(p3.error.iter().any(|&e| e > 0.1));
}
