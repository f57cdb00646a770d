//! Carries displacements from the registered template onto a head's own vertices: each head vertex
//! is bound to its closest point on the registered template (triangle + barycentric coordinates)
//! with a weight that fades from 1 to 0 as the vertex lies farther from the template, so the back
//! of the head and anything the template does not cover stay still.

use super::closest::ClosestPoints;
use super::mesh::TriMesh;
use glam::DVec3;

/// Each head vertex's place on the registered template.
#[derive(Clone, Debug, Default)]
pub struct Binding {
    /// The template triangle's vertices (all u32::MAX when out of reach).
    pub corners: Vec<[u32; 3]>,
    pub bary: Vec<[f64; 3]>,
    /// The template vertex nearest the closest point (the naive baseline copies its delta).
    pub nearest: Vec<u32>,
    /// 1 within `near` of the template, fading to 0 at `far`.
    pub weight: Vec<f64>,
}

fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Binds `head` positions to the `template` (its registered positions). `near` and `far` are
/// distances in the head's units.
///
/// ```
/// use blendface_core::rigging::{mesh::TriMesh, onto_mesh::bind};
/// use glam::DVec3;
/// let t = TriMesh { pos: vec![DVec3::ZERO, DVec3::X, DVec3::Y], tri: vec![[0, 1, 2]] };
/// let b = bind(&t, &[DVec3::new(0.2, 0.2, 0.0), DVec3::new(0.2, 0.2, 5.0)], 0.1, 1.0);
/// assert_eq!(b.weight, vec![1.0, 0.0]);
/// ```
pub fn bind(template: &TriMesh, head: &[DVec3], near: f64, far: f64) -> Binding {
    let grid = ClosestPoints::new(template);
    let mut b = Binding::default();
    for &p in head {
        match grid.nearest(p, far) {
            Some(h) => {
                let t = grid.triangle(h.tri);
                let k = (0..3).max_by(|&i, &j| h.bary[i].total_cmp(&h.bary[j])).unwrap_or(0);
                b.corners.push(t);
                b.bary.push(h.bary);
                b.nearest.push(t[k]);
                b.weight.push(1.0 - smoothstep(near, far, h.dist));
            }
            None => {
                b.corners.push([u32::MAX; 3]);
                b.bary.push([0.0; 3]);
                b.nearest.push(u32::MAX);
                b.weight.push(0.0);
            }
        }
    }
    b
}

impl Binding {
    /// The head's displacement (x y z per vertex) for a template displacement: barycentric
    /// interpolation, times the weight.
    pub fn carry(&self, template_delta: &[DVec3], out: &mut [f32]) {
        for (v, c) in self.corners.iter().enumerate() {
            let d = if self.weight[v] > 0.0 && c[0] != u32::MAX {
                let b = self.bary[v];
                (template_delta[c[0] as usize] * b[0] + template_delta[c[1] as usize] * b[1] + template_delta[c[2] as usize] * b[2]) * self.weight[v]
            } else {
                DVec3::ZERO
            };
            out[v * 3] = d.x as f32;
            out[v * 3 + 1] = d.y as f32;
            out[v * 3 + 2] = d.z as f32;
        }
    }

    /// The naive baseline: each head vertex copies its nearest template vertex's displacement
    /// (times the same weight).
    pub fn copy_nearest(&self, template_delta: &[DVec3], out: &mut [f32]) {
        for (v, &k) in self.nearest.iter().enumerate() {
            let d = if self.weight[v] > 0.0 && k != u32::MAX { template_delta[k as usize] * self.weight[v] } else { DVec3::ZERO };
            out[v * 3] = d.x as f32;
            out[v * 3 + 1] = d.y as f32;
            out[v * 3 + 2] = d.z as f32;
        }
    }
}

/// Pushes displaced vertices that end inside a sphere (an eyeball) back onto its surface plus
/// `margin` (or where they started, if nearer), changing only vertices that started outside it. `delta` is x y z per vertex.
pub fn keep_outside(rest: &[DVec3], delta: &mut [f32], center: DVec3, radius: f64, margin: f64) -> usize {
    let mut moved = 0;
    for (v, &p) in rest.iter().enumerate() {
        let start = (p - center).length();
        if start < radius {
            continue;
        }
        let keep = (radius + margin).min(start);
        let q = p + DVec3::new(delta[v * 3] as f64, delta[v * 3 + 1] as f64, delta[v * 3 + 2] as f64);
        let r = q - center;
        let l = r.length();
        if l < keep && l > 1e-12 {
            let out = center + r * (keep / l) - p;
            delta[v * 3] = out.x as f32;
            delta[v * 3 + 1] = out.y as f32;
            delta[v * 3 + 2] = out.z as f32;
            moved += 1;
        }
    }
    moved
}
