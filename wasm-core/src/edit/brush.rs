//! Sculpting a target's delta with brushes: grab (move a region along the view plane), smooth
//! (Laplacian relax of the delta, not of the neutral), inflate/deflate (along the vertex normal),
//! relax to neutral (erase the delta locally) and mask paint (protect vertices), optionally
//! mirrored across x = 0 through a mirror map.
//!
//! The brush picks vertices by their distance to the brush centre on the surface *as drawn*
//! (skinned, posed), with a smooth falloff; what it writes is the delta in the mesh's own
//! bind-pose space, through each vertex's inverse drawing map. A stroke step allocates nothing
//! once the stroke's first step has sized the scratch.

use glam::{Mat3, Vec3};

/// What a brush does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Brush {
    Grab,
    Smooth,
    Inflate,
    Relax,
    Mask,
}

impl Brush {
    /// The brush for a code (0 grab, 1 smooth, 2 inflate, 3 relax, 4 mask).
    pub fn from_code(c: u32) -> Option<Brush> {
        [Brush::Grab, Brush::Smooth, Brush::Inflate, Brush::Relax, Brush::Mask].get(c as usize).copied()
    }
}

/// The brush falloff at distance `d` of radius `r`: (1 − (d/r)²)², 1 at the centre, 0 with zero
/// slope at the rim.
///
/// ```
/// use blendface_core::edit::brush::falloff;
/// assert_eq!(falloff(0.0, 2.0), 1.0);
/// assert_eq!(falloff(2.0, 2.0), 0.0);
/// assert!((falloff(1.0, 2.0) - 0.5625).abs() < 1e-6);
/// ```
#[inline]
pub fn falloff(d: f32, r: f32) -> f32 {
    if !(d < r) {
        return 0.0;
    }
    let q = 1.0 - (d * d) / (r * r);
    q * q
}

/// x y z triples viewed as points (a [f32; 3] has the alignment of an f32, so the cast is exact).
#[inline]
fn as_points(v: &[f32]) -> &[[f32; 3]] {
    // SAFETY: [f32; 3] is three contiguous f32 with f32's alignment; the length is rounded down
    unsafe { std::slice::from_raw_parts(v.as_ptr() as *const [f32; 3], v.len() / 3) }
}

/// One vertex a stroke touches: its index, its brush weight (falloff × (1 − mask)) and, when it
/// takes the mirrored effect, the twin under the brush it mirrors (`src`, else itself).
#[derive(Clone, Copy, Debug)]
struct Touch {
    v: u32,
    src: u32,
    f: f32,
    mirrored: bool,
}

/// A mesh set up for sculpting: its 1-ring neighbours and incident triangles, its mirror twins,
/// the protection mask, and the scratch of the current stroke.
pub struct Sculpt {
    nv: usize,
    tris: Vec<u32>,
    /// CSR 1-ring: neighbours of v are `ring[ring_at[v]..ring_at[v + 1]]`.
    ring_at: Vec<u32>,
    ring: Vec<u32>,
    /// CSR vertex → incident triangles.
    tri_at: Vec<u32>,
    vtris: Vec<u32>,
    twin: Vec<i32>,
    /// Per vertex protection in [0, 1] (1: the brushes leave it alone).
    pub mask: Vec<f32>,
    touched: Vec<Touch>,
    /// The drawn morph without the edited shape (morphed − c · delta at the stroke's start) and the
    /// shape's coefficient c: a touched vertex's morphed position is `other + c · delta`.
    other: Vec<f32>,
    coefficient: f32,
    /// Grab: per touch, its delta when the stroke began and its inverse drawing map.
    start: Vec<Vec3>,
    inv: Vec<Mat3>,
    scratch: Vec<Vec3>,
    /// Per vertex stamp of the last step that visited it (dedups the normal update).
    stamp: Vec<u32>,
    step: u32,
    dirty: Vec<u32>,
    /// Per triangle: the step that last computed its (area-weighted) normal, and that normal.
    tri_stamp: Vec<u32>,
    face: Vec<Vec3>,
    dirty_tris: Vec<u32>,
}

/// Where a brush acts: the centre and radius in drawn space, the editable vertex range (one
/// mesh of the rig), the strength, symmetry and the factor that turns a drawn change into a
/// delta change (1 / the edited shape's coefficient in the current mix).
#[derive(Clone, Copy, Debug)]
pub struct Dab {
    pub center: Vec3,
    pub radius: f32,
    pub first: usize,
    pub end: usize,
    pub strength: f32,
    pub symmetric: bool,
    pub scale: f32,
}

impl Sculpt {
    /// A mesh of `nv` vertices with triangles `tris` (3 indices each; out-of-range ones are
    /// ignored) and mirror twins `twin` (one per vertex, -1 when none; empty for no symmetry).
    pub fn new(nv: usize, tris: &[u32], twin: &[i32]) -> Sculpt {
        let tris: Vec<u32> = tris.chunks_exact(3).filter(|t| t.iter().all(|&i| (i as usize) < nv)).flatten().copied().collect();
        // 1-ring from the triangles' edges, deduplicated per vertex
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(tris.len() * 2);
        for t in tris.chunks_exact(3) {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if a != b {
                    pairs.push((a, b));
                    pairs.push((b, a));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut ring_at = vec![0u32; nv + 1];
        for &(a, _) in &pairs {
            ring_at[a as usize + 1] += 1;
        }
        for v in 0..nv {
            ring_at[v + 1] += ring_at[v];
        }
        let ring = pairs.iter().map(|p| p.1).collect();
        let mut tri_at = vec![0u32; nv + 1];
        for &i in &tris {
            tri_at[i as usize + 1] += 1;
        }
        for v in 0..nv {
            tri_at[v + 1] += tri_at[v];
        }
        let mut fill = tri_at.clone();
        let mut vtris = vec![0u32; tris.len()];
        for (k, &i) in tris.iter().enumerate() {
            vtris[fill[i as usize] as usize] = (k / 3) as u32;
            fill[i as usize] += 1;
        }
        let twin = if twin.len() == nv { twin.to_vec() } else { Vec::new() };
        let ntri = tris.len() / 3;
        Sculpt { nv, tris, ring_at, ring, tri_at, vtris, twin, mask: vec![0.0; nv], touched: Vec::new(), other: Vec::new(), coefficient: 1.0, start: Vec::new(), inv: Vec::new(), scratch: Vec::new(), stamp: vec![0; nv], step: 0, dirty: Vec::new(), tri_stamp: vec![0; ntri], face: vec![Vec3::ZERO; ntri], dirty_tris: Vec::new() }
    }

    pub fn vertex_count(&self) -> usize {
        self.nv
    }

    /// Whether a mirror map is set (strokes can be mirrored).
    pub fn has_mirror(&self) -> bool {
        !self.twin.is_empty()
    }

    /// The vertices the last step changed, with their 1-ring (whose normals changed with them).
    pub fn dirty(&self) -> &[u32] {
        &self.dirty
    }

    /// Picks the vertices within the dab's radius of its centre in `drawn` positions, in the
    /// editable range, weighted by falloff and mask; with symmetry, each one's twin too (mirrored).
    fn select(&mut self, drawn: &[f32], dab: &Dab, masked: bool) {
        self.touched.clear();
        let end = dab.end.min(self.nv);
        let r2 = dab.radius * dab.radius;
        for v in dab.first..end {
            let p = Vec3::new(drawn[v * 3], drawn[v * 3 + 1], drawn[v * 3 + 2]);
            let d2 = p.distance_squared(dab.center);
            if !(d2 < r2) {
                continue;
            }
            let f = falloff(d2.sqrt(), dab.radius);
            let keep = |u: usize| if masked { 1.0 - self.mask[u] } else { 1.0 };
            let fv = f * keep(v);
            if fv > 0.0 {
                self.touched.push(Touch { v: v as u32, src: v as u32, f: fv, mirrored: false });
            }
            if dab.symmetric && !self.twin.is_empty() {
                let t = self.twin[v];
                if t >= 0 && (t as usize) >= dab.first && (t as usize) < end && t as usize != v {
                    let ft = f * keep(t as usize);
                    if ft > 0.0 {
                        self.touched.push(Touch { v: t as u32, src: v as u32, f: ft, mirrored: true });
                    }
                }
            }
        }
    }

    /// Marks the touched vertices and their 1-rings as dirty (their normals change).
    fn mark_dirty(&mut self) {
        self.step = self.step.wrapping_add(1).max(1);
        self.dirty.clear();
        for k in 0..self.touched.len() {
            let v = self.touched[k].v as usize;
            let (a, b) = (self.ring_at[v] as usize, self.ring_at[v + 1] as usize);
            for u in std::iter::once(v as u32).chain(self.ring[a..b].iter().copied()) {
                if self.stamp[u as usize] != self.step {
                    self.stamp[u as usize] = self.step;
                    self.dirty.push(u);
                }
            }
        }
    }

    /// Starts a stroke on a shape with `delta` whose coefficient in the current mix is `c`, over
    /// the morphed positions `morphed` (bind-pose space, every shape at its coefficient).
    pub fn begin(&mut self, delta: &[f32], morphed: &[f32], c: f32) {
        self.other.clear();
        self.other.extend(morphed.iter().zip(delta).map(|(&m, &d)| m - c * d));
        self.coefficient = c;
        self.touched.clear();
    }

    /// After a step: the touched vertices' morphed positions from their new deltas, and the normals
    /// of every vertex whose ring moved.
    fn refresh(&mut self, delta: &[f32], morphed: &mut [f32], normals: &mut [f32]) {
        let c = self.coefficient;
        if self.other.len() == morphed.len() {
            for t in &self.touched {
                let v = t.v as usize * 3;
                for a in 0..3 {
                    morphed[v + a] = self.other[v + a] + c * delta[v + a];
                }
            }
        }
        self.mark_dirty();
        self.update_normals(morphed, normals);
    }

    /// The normals of the dirty vertices from their incident triangles, each triangle's normal
    /// computed once per step.
    fn update_normals(&mut self, positions: &[f32], out: &mut [f32]) {
        let p3 = as_points(positions);
        let step = self.step;
        self.dirty_tris.clear();
        for &v in &self.dirty {
            let v = v as usize;
            for &t in &self.vtris[self.tri_at[v] as usize..self.tri_at[v + 1] as usize] {
                if self.tri_stamp[t as usize] != step {
                    self.tri_stamp[t as usize] = step;
                    self.dirty_tris.push(t);
                }
            }
        }
        for &t in &self.dirty_tris {
            let t = t as usize;
            let (a, b, c) = (Vec3::from_array(p3[self.tris[t * 3] as usize]), Vec3::from_array(p3[self.tris[t * 3 + 1] as usize]), Vec3::from_array(p3[self.tris[t * 3 + 2] as usize]));
            self.face[t] = (b - a).cross(c - a);
        }
        for &v in &self.dirty {
            let v = v as usize;
            let mut n = Vec3::ZERO;
            for &t in &self.vtris[self.tri_at[v] as usize..self.tri_at[v + 1] as usize] {
                n += self.face[t as usize];
            }
            let n = n.normalize_or_zero();
            out[v * 3] = n.x;
            out[v * 3 + 1] = n.y;
            out[v * 3 + 2] = n.z;
        }
    }

    /// Starts a grab stroke at `dab` (after [`begin`](Self::begin)): remembers the touched vertices, their weights, their deltas
    /// and the inverse of each one's drawing map (`linear(v)`: the 3×3 part of how vertex v's
    /// bind-pose delta is drawn). Returns how many vertices the stroke holds.
    pub fn begin_grab(&mut self, delta: &[f32], drawn: &[f32], dab: &Dab, linear: impl Fn(usize) -> Mat3) -> usize {
        self.select(drawn, dab, true);
        self.start.clear();
        self.inv.clear();
        for k in 0..self.touched.len() {
            let v = self.touched[k].v as usize;
            self.start.push(Vec3::new(delta[v * 3], delta[v * 3 + 1], delta[v * 3 + 2]));
            // a mirrored vertex moves as the reflection of its twin's bind-pose move
            let m = linear(self.touched[k].src as usize);
            let inv = if m.determinant().abs() > 1e-20 { m.inverse() } else { Mat3::IDENTITY };
            self.inv.push(inv);
        }
        self.touched.len()
    }

    /// One grab step: every held vertex moves by its weight × `moved` (drawn space, from where the
    /// stroke began), written as delta in bind-pose space (mirrored vertices get the mirror image
    /// of their twin's bind-pose move). Absolute, not cumulative: the same `moved` gives the same
    /// delta however many steps led to it.
    pub fn grab(&mut self, delta: &mut [f32], morphed: &mut [f32], normals: &mut [f32], moved: Vec3, scale: f32) {
        for (k, t) in self.touched.iter().enumerate() {
            let v = t.v as usize;
            let s = self.start[k];
            delta[v * 3] = s.x;
            delta[v * 3 + 1] = s.y;
            delta[v * 3 + 2] = s.z;
        }
        for (k, t) in self.touched.iter().enumerate() {
            let v = t.v as usize;
            let m = self.inv[k] * (moved * (t.f * scale));
            let m = if t.mirrored { Vec3::new(-m.x, m.y, m.z) } else { m };
            delta[v * 3] += m.x;
            delta[v * 3 + 1] += m.y;
            delta[v * 3 + 2] += m.z;
        }
        self.refresh(delta, morphed, normals);
    }

    /// One dab of a painting brush (smooth, inflate, relax, mask) at `dab` (after
    /// [`begin`](Self::begin)). `normals` are the unit normals of the morphed mesh in bind-pose
    /// space (inflate moves along them by `strength` × weight × the radius × 0.1 per dab, times the
    /// dab's scale); `morphed` and `normals` are brought up to date. Returns how many vertices it
    /// touched.
    pub fn dab(&mut self, brush: Brush, delta: &mut [f32], morphed: &mut [f32], normals: &mut [f32], drawn: &[f32], dab: &Dab) -> usize {
        self.select(drawn, dab, brush != Brush::Mask);
        let s = dab.strength.clamp(-1.0, 1.0);
        match brush {
            Brush::Grab => {}
            Brush::Mask => {
                for t in &self.touched {
                    let v = t.v as usize;
                    self.mask[v] = (self.mask[v] + s * t.f).clamp(0.0, 1.0);
                }
            }
            Brush::Relax => {
                for t in &self.touched {
                    let v = t.v as usize;
                    let keep = (1.0 - s.abs() * t.f).clamp(0.0, 1.0);
                    for a in 0..3 {
                        delta[v * 3 + a] *= keep;
                    }
                }
            }
            Brush::Inflate => {
                let amount = s * dab.radius * 0.1 * dab.scale;
                for t in &self.touched {
                    let v = t.v as usize;
                    let n = Vec3::new(normals[v * 3], normals[v * 3 + 1], normals[v * 3 + 2]);
                    let m = n * (amount * t.f);
                    delta[v * 3] += m.x;
                    delta[v * 3 + 1] += m.y;
                    delta[v * 3 + 2] += m.z;
                }
            }
            Brush::Smooth => {
                // Jacobi: every new delta from the old ones, then written back
                self.scratch.clear();
                for t in &self.touched {
                    let v = t.v as usize;
                    let (a, b) = (self.ring_at[v] as usize, self.ring_at[v + 1] as usize);
                    let d = Vec3::new(delta[v * 3], delta[v * 3 + 1], delta[v * 3 + 2]);
                    if a == b {
                        self.scratch.push(d);
                        continue;
                    }
                    let mut mean = Vec3::ZERO;
                    for &u in &self.ring[a..b] {
                        let u = u as usize;
                        mean += Vec3::new(delta[u * 3], delta[u * 3 + 1], delta[u * 3 + 2]);
                    }
                    mean /= (b - a) as f32;
                    self.scratch.push(d + (mean - d) * (s.abs() * t.f));
                }
                for (t, d) in self.touched.iter().zip(&self.scratch) {
                    let v = t.v as usize;
                    delta[v * 3] = d.x;
                    delta[v * 3 + 1] = d.y;
                    delta[v * 3 + 2] = d.z;
                }
            }
        }
        self.refresh(delta, morphed, normals);
        self.touched.len()
    }

    /// Area-weighted unit vertex normals of `positions` into `out` (x y z per vertex), for every
    /// vertex (`only` empty) or only the listed ones.
    pub fn normals(&self, positions: &[f32], only: &[u32], out: &mut [f32]) {
        let p3 = as_points(positions);
        let p = |i: u32| Vec3::from_array(p3[i as usize]);
        let one = |v: usize, out: &mut [f32]| {
            let mut n = Vec3::ZERO;
            for &t in &self.vtris[self.tri_at[v] as usize..self.tri_at[v + 1] as usize] {
                let t = t as usize * 3;
                let (a, b, c) = (p(self.tris[t]), p(self.tris[t + 1]), p(self.tris[t + 2]));
                n += (b - a).cross(c - a);
            }
            let n = n.normalize_or_zero();
            out[v * 3] = n.x;
            out[v * 3 + 1] = n.y;
            out[v * 3 + 2] = n.z;
        };
        if only.is_empty() {
            for v in 0..self.nv {
                one(v, out);
            }
        } else {
            for &v in only {
                one(v as usize, out);
            }
        }
    }

    /// The Laplacian energy of a delta over the vertices in `first..end`: Σ_v ‖d_v − mean of its
    /// neighbours' d‖² (what smoothing lowers).
    pub fn laplacian_energy(&self, delta: &[f32], first: usize, end: usize) -> f64 {
        let mut e = 0.0;
        for v in first..end.min(self.nv) {
            let (a, b) = (self.ring_at[v] as usize, self.ring_at[v + 1] as usize);
            if a == b {
                continue;
            }
            let d = Vec3::new(delta[v * 3], delta[v * 3 + 1], delta[v * 3 + 2]);
            let mut mean = Vec3::ZERO;
            for &u in &self.ring[a..b] {
                let u = u as usize;
                mean += Vec3::new(delta[u * 3], delta[u * 3 + 1], delta[u * 3 + 2]);
            }
            mean /= (b - a) as f32;
            e += (d - mean).length_squared() as f64;
        }
        e
    }
}
