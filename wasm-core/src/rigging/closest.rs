//! Closest points on a triangle mesh: a uniform grid of triangle references searched in growing
//! shells of cells, so a query costs the triangles near the point, not the whole mesh.

use super::mesh::TriMesh;
use glam::DVec3;

/// The point of a mesh closest to a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub tri: u32,
    /// Barycentric coordinates of `point` in the triangle.
    pub bary: [f64; 3],
    pub point: DVec3,
    pub dist: f64,
}

/// A mesh's triangles filed in a uniform grid.
pub struct ClosestPoints {
    pos: Vec<DVec3>,
    tri: Vec<[u32; 3]>,
    origin: DVec3,
    cell: f64,
    dims: [usize; 3],
    /// Cell c's triangles are `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

/// The point of triangle abc closest to p, and its barycentric coordinates (Ericson, Real-Time
/// Collision Detection §5.1.5).
pub fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> (DVec3, [f64; 3]) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, [1.0, 0.0, 0.0]);
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, [1.0 - v, v, 0.0]);
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, [0.0, 1.0 - w, w]);
    }
    let denom = va + vb + vc;
    if !(denom.abs() > 0.0) {
        return (a, [1.0, 0.0, 0.0]);
    }
    let v = vb / denom;
    let w = vc / denom;
    (a + ab * v + ac * w, [1.0 - v - w, v, w])
}

impl ClosestPoints {
    /// Files `mesh`'s triangles; cells are about twice the mean edge, at most 128 per axis.
    pub fn new(mesh: &TriMesh) -> ClosestPoints {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for t in &mesh.tri {
            for &i in t {
                lo = lo.min(mesh.pos[i as usize]);
                hi = hi.max(mesh.pos[i as usize]);
            }
        }
        if !lo.x.is_finite() {
            lo = DVec3::ZERO;
            hi = DVec3::ONE;
        }
        let extent = (hi - lo).max(DVec3::splat(1e-9));
        let mut cell = (mesh.mean_edge() * 2.0).max(extent.max_element() / 128.0).max(1e-9);
        // keep the grid to a few million cells whatever the shape of the box
        while (extent.x / cell + 1.0) * (extent.y / cell + 1.0) * (extent.z / cell + 1.0) > 4.0e6 {
            cell *= 1.25;
        }
        let dims = [0, 1, 2].map(|k| ((extent[k] / cell) as usize + 1).max(1));
        let cells = dims[0] * dims[1] * dims[2];
        let index = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
        let to_cell = |p: DVec3| [0, 1, 2].map(|k| (((p[k] - lo[k]) / cell) as isize).clamp(0, dims[k] as isize - 1) as usize);
        // two passes: count, then fill
        let mut count = vec![0u32; cells + 1];
        let boxes: Vec<([usize; 3], [usize; 3])> = mesh
            .tri
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| mesh.pos[i as usize]);
                (to_cell(a.min(b).min(c)), to_cell(a.max(b).max(c)))
            })
            .collect();
        for (l, h) in &boxes {
            for z in l[2]..=h[2] {
                for y in l[1]..=h[1] {
                    for x in l[0]..=h[0] {
                        count[index([x, y, z]) + 1] += 1;
                    }
                }
            }
        }
        for c in 0..cells {
            count[c + 1] += count[c];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; count[cells] as usize];
        for (t, (l, h)) in boxes.iter().enumerate() {
            for z in l[2]..=h[2] {
                for y in l[1]..=h[1] {
                    for x in l[0]..=h[0] {
                        let c = index([x, y, z]);
                        items[fill[c] as usize] = t as u32;
                        fill[c] += 1;
                    }
                }
            }
        }
        ClosestPoints { pos: mesh.pos.clone(), tri: mesh.tri.clone(), origin: lo, cell, dims, start: count, items }
    }

    /// The closest point of the mesh to `p` within `max_dist` (None when there is none that near).
    pub fn nearest(&self, p: DVec3, max_dist: f64) -> Option<Hit> {
        let rel = (p - self.origin) / self.cell;
        let c = [0, 1, 2].map(|k| rel[k].floor() as isize);
        let mut best: Option<Hit> = None;
        let max_ring = ((max_dist / self.cell).ceil() as isize + 1).min(self.dims.iter().copied().max().unwrap_or(1) as isize + 1);
        for ring in 0..=max_ring {
            // every cell of this shell is at least (ring − 1) cells from p
            let reach = (ring - 1).max(0) as f64 * self.cell;
            if reach > max_dist || best.map_or(false, |b| reach > b.dist) {
                break;
            }
            for z in c[2] - ring..=c[2] + ring {
                for y in c[1] - ring..=c[1] + ring {
                    for x in c[0] - ring..=c[0] + ring {
                        let on_shell = (x - c[0]).abs() == ring || (y - c[1]).abs() == ring || (z - c[2]).abs() == ring;
                        if !on_shell || x < 0 || y < 0 || z < 0 {
                            continue;
                        }
                        let (ux, uy, uz) = (x as usize, y as usize, z as usize);
                        if ux >= self.dims[0] || uy >= self.dims[1] || uz >= self.dims[2] {
                            continue;
                        }
                        let cell = (uz * self.dims[1] + uy) * self.dims[0] + ux;
                        for &t in &self.items[self.start[cell] as usize..self.start[cell + 1] as usize] {
                            let [a, b, cc] = self.tri[t as usize].map(|i| self.pos[i as usize]);
                            let (q, bary) = closest_on_triangle(p, a, b, cc);
                            let d = (q - p).length();
                            if d <= max_dist && best.map_or(true, |h| d < h.dist) {
                                best = Some(Hit { tri: t, bary, point: q, dist: d });
                            }
                        }
                    }
                }
            }
        }
        best
    }

    /// The triangle `t`'s vertex indices.
    pub fn triangle(&self, t: u32) -> [u32; 3] {
        self.tri[t as usize]
    }
}
