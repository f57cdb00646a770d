//! A triangle mesh in double precision: positions and triangles, with area-weighted vertex
//! normals, vertex neighbours and the boundary.

use glam::DVec3;

/// Positions and triangles (indices into `pos`).
#[derive(Clone, Debug, Default)]
pub struct TriMesh {
    pub pos: Vec<DVec3>,
    pub tri: Vec<[u32; 3]>,
}

impl TriMesh {
    /// A mesh from flat arrays (x y z per vertex, three indices per triangle). Triangles that name
    /// a vertex out of range or repeat one are dropped; non-finite positions are refused.
    ///
    /// ```
    /// use blendface_core::rigging::mesh::TriMesh;
    /// let m = TriMesh::from_flat(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], &[0, 1, 2, 0, 0, 1]).unwrap();
    /// assert_eq!(m.tri.len(), 1);
    /// ```
    pub fn from_flat(pos: &[f32], tri: &[u32]) -> Result<TriMesh, String> {
        if pos.len() % 3 != 0 || tri.len() % 3 != 0 {
            return Err("positions and triangles must come in threes".into());
        }
        if !pos.iter().all(|v| v.is_finite()) {
            return Err("the mesh has non-finite vertex positions".into());
        }
        let n = (pos.len() / 3) as u32;
        let p = pos.chunks_exact(3).map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64)).collect();
        let t = tri
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .filter(|t| t.iter().all(|&i| i < n) && t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            .collect();
        Ok(TriMesh { pos: p, tri: t })
    }

    pub fn vertex_count(&self) -> usize {
        self.pos.len()
    }

    /// Area-weighted unit vertex normals of the mesh drawn at `pos` (zero for unused vertices).
    pub fn normals_at(&self, pos: &[DVec3]) -> Vec<DVec3> {
        let mut n = vec![DVec3::ZERO; pos.len()];
        for t in &self.tri {
            let [a, b, c] = t.map(|i| pos[i as usize]);
            let f = (b - a).cross(c - a);
            for &i in t {
                n[i as usize] += f;
            }
        }
        for v in &mut n {
            *v = v.normalize_or_zero();
        }
        n
    }

    /// The vertices sharing an edge with each vertex (sorted, without repeats).
    pub fn neighbours(&self) -> Vec<Vec<u32>> {
        let mut nb = vec![Vec::new(); self.pos.len()];
        for t in &self.tri {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                nb[a as usize].push(b);
                nb[b as usize].push(a);
            }
        }
        for v in &mut nb {
            v.sort_unstable();
            v.dedup();
        }
        nb
    }

    /// Per vertex, whether it lies on an open boundary (an edge used by one triangle only).
    pub fn boundary(&self) -> Vec<bool> {
        let mut edges: Vec<(u32, u32)> = Vec::with_capacity(self.tri.len() * 3);
        for t in &self.tri {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                edges.push((a.min(b), a.max(b)));
            }
        }
        edges.sort_unstable();
        let mut on = vec![false; self.pos.len()];
        let mut i = 0;
        while i < edges.len() {
            let mut j = i + 1;
            while j < edges.len() && edges[j] == edges[i] {
                j += 1;
            }
            if j - i == 1 {
                on[edges[i].0 as usize] = true;
                on[edges[i].1 as usize] = true;
            }
            i = j;
        }
        on
    }

    /// The diagonal of the bounding box of the vertices the triangles use.
    pub fn size(&self) -> f64 {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for t in &self.tri {
            for &i in t {
                lo = lo.min(self.pos[i as usize]);
                hi = hi.max(self.pos[i as usize]);
            }
        }
        if lo.x.is_finite() { (hi - lo).length() } else { 0.0 }
    }

    /// The mean edge length.
    pub fn mean_edge(&self) -> f64 {
        if self.tri.is_empty() {
            return 0.0;
        }
        let mut s = 0.0;
        for t in &self.tri {
            let [a, b, c] = t.map(|i| self.pos[i as usize]);
            s += (b - a).length() + (c - b).length() + (a - c).length();
        }
        s / (3 * self.tri.len()) as f64
    }
}
