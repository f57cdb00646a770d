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
