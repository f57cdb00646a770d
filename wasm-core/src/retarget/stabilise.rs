//! Stabilising a marker take: the head's rigid motion per frame, fitted on the markers that move
//! least relative to the others (forehead, nose bridge), chosen from the take's own variance.
//!
//! Positions are frame-major `frames × markers × 3`, with a per-sample validity byte; a frame fits
//! on the stable markers it has.

use crate::pose::{weighted_rigid, Similarity};

fn point(xyz: &[f32], i: usize) -> [f64; 3] {
    [xyz[i * 3] as f64, xyz[i * 3 + 1] as f64, xyz[i * 3 + 2] as f64]
}

/// Each marker's spread (RMS distance from its mean, after aligning every frame to `reference`
/// rigidly on all the markers both have): small for markers that ride on the skull.
pub fn marker_spread(xyz: &[f32], valid: &[u8], markers: usize, frames: usize, reference: usize) -> Vec<f64> {
    let w = vec![1.0; markers];
    let poses = rigid_poses(xyz, valid, markers, frames, reference, &w);
    let mut sum = vec![[0.0f64; 3]; markers];
    let mut sq = vec![0.0f64; markers];
    let mut n = vec![0usize; markers];
    for f in 0..frames {
        for m in 0..markers {
            let i = f * markers + m;
            if valid[i] == 0 {
                continue;
            }
            let p = poses[f].invert_point(point(xyz, i));
            for k in 0..3 {
                sum[m][k] += p[k];
            }
            sq[m] += p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
            n[m] += 1;
        }
    }
    (0..markers)
        .map(|m| {
            if n[m] < 2 {
                return f64::INFINITY;
            }
            let c = n[m] as f64;
            let mean2 = (sum[m][0] / c).powi(2) + (sum[m][1] / c).powi(2) + (sum[m][2] / c).powi(2);
            (sq[m] / c - mean2).max(0.0).sqrt()
        })
        .collect()
}

/// Weights for the head fit: 1 for the `keep` markers that spread least, 0 for the others.
pub fn stable_weights(spread: &[f64], keep: usize) -> Vec<f64> {
    let mut order: Vec<usize> = (0..spread.len()).filter(|&m| spread[m].is_finite()).collect();
    order.sort_by(|&a, &b| spread[a].partial_cmp(&spread[b]).unwrap_or(std::cmp::Ordering::Equal));
    let mut w = vec![0.0; spread.len()];
    for &m in order.iter().take(keep.max(3)) {
        w[m] = 1.0;
    }
    w
}

/// Per frame, the rigid map from the reference frame's markers to this frame's (weighted by `w`
/// over the markers both frames have); frames with fewer than 3 weighted markers keep the previous
/// frame's map.
pub fn rigid_poses(xyz: &[f32], valid: &[u8], markers: usize, frames: usize, reference: usize, w: &[f64]) -> Vec<Similarity> {
    let mut out = Vec::with_capacity(frames);
    let mut a = Vec::with_capacity(markers);
    let mut b = Vec::with_capacity(markers);
    let mut ww = Vec::with_capacity(markers);
    let mut last = Similarity::IDENTITY;
    for f in 0..frames {
        a.clear();
        b.clear();
        ww.clear();
        for m in 0..markers {
            let (ri, fi) = (reference * markers + m, f * markers + m);
            if valid[ri] != 0 && valid[fi] != 0 && w[m] > 0.0 {
                a.push(point(xyz, ri));
                b.push(point(xyz, fi));
                ww.push(w[m]);
            }
        }
        if a.len() >= 3 {
            last = weighted_rigid(&a, &b, &ww);
        }
        out.push(last);
    }
    out
}

/// The markers with the head's motion taken out: each frame mapped back into the reference
/// frame's head pose (invalid samples stay where they are, still invalid).
pub fn stabilised(xyz: &[f32], valid: &[u8], markers: usize, poses: &[Similarity]) -> Vec<f32> {
    let mut out = xyz.to_vec();
    for (f, pose) in poses.iter().enumerate() {
        for m in 0..markers {
            let i = f * markers + m;
            if valid[i] == 0 {
                continue;
            }
            let p = pose.invert_point(point(xyz, i));
            for k in 0..3 {
                out[i * 3 + k] = p[k] as f32;
            }
        }
    }
    out
}
