//! Deformation transfer (Sumner & Popović 2004) between two meshes of the same topology: each
//! source triangle's deformation gradient S = [ẽ₁ ẽ₂ ñ] [e₁ e₂ n]⁻¹ (n scaled by 1/√|e₁×e₂|) is
//! applied to the target triangle, and the target's vertices are the least-squares fit of those
//! gradients, Σ_t area_t ‖∇_t(X) − S_t‖², a sparse Poisson system (∇_t the target's per-triangle
//! gradient operator [x₁−x₀, x₂−x₀] E⁺). Vertices the source leaves in place are held in place,
//! and contacts the source makes are kept: two vertices apart at rest that the source shape brings
//! together (closed lids, pressed lips) meet on the target too, at the same fraction of the way
//! between them, however far apart they are on the target. Across the source's openings (the lip
//! slit, the lid gaps: boundary vertices near each other but several edges apart) each vertex is
//! tied to the one facing it, so that a shape opens or closes the target's opening as much as the
//! source's (in the shared frame): a jaw closed again by a corrective brings the lips back together.
//! Gradients are applied as they are, so the two meshes must face the same way (register first).

use super::mesh::TriMesh;
use super::gradients::Gradients;
use super::sparse::factor;
use glam::{DMat3, DVec3};

/// The target's gradient operators and the source's rest frames, reused for every shape.
pub struct Transfer {
    /// Per triangle, the inverse of the source rest frame [e₁ e₂ n].
    src_inv: Vec<Option<DMat3>>,
    /// The target's gradient operators and Poisson system.
    ops: Gradients,
    target_rest: Vec<DVec3>,
    /// The source's size (its bounding box's diagonal): the scale of the contacts' thresholds.
    source_size: f64,
    /// Vertex pairs facing each other across an opening of the source.
    pairs: Vec<(usize, usize)>,
}

/// Openings narrower than this fraction of the source's size have their sides tied …
pub const PAIR_GAP: f64 = 0.03;
/// … when the two sides are more than this many edges apart on the mesh.
pub const PAIR_MIN_EDGES: usize = 3;
/// The ties' weight against the gradients (relative to the mean diagonal of the Poisson system).
pub const PAIR_WEIGHT: f64 = 100.0;

/// Boundary vertex pairs facing each other across an opening: for each boundary vertex, the
/// nearest boundary vertex within `PAIR_GAP` of the size that is more than `PAIR_MIN_EDGES` edges
/// away, each pair once.
pub fn facing_pairs(m: &TriMesh) -> Vec<(usize, usize)> {
    let on = m.boundary();
    let nb = m.neighbours();
    let gap = PAIR_GAP * m.size();
    let ends: Vec<usize> = (0..m.pos.len()).filter(|&i| on[i]).collect();
    let mut out = Vec::new();
    let mut ring = vec![usize::MAX; m.pos.len()];
    for &a in &ends {
        // mark the vertices within PAIR_MIN_EDGES edges of a
        ring[a] = a;
        let mut front = vec![a];
        for _ in 0..PAIR_MIN_EDGES {
            let mut next = Vec::new();
            for &v in &front {
                for &w in &nb[v] {
                    if ring[w as usize] != a {
                        ring[w as usize] = a;
                        next.push(w as usize);
                    }
                }
            }
            front = next;
        }
        let mut best: Option<(usize, f64)> = None;
        for &b in &ends {
            if ring[b] == a {
                continue;
            }
            let d = (m.pos[b] - m.pos[a]).length();
            if d < gap && best.is_none_or(|(_, e)| d < e) {
                best = Some((b, d));
            }
        }
        if let Some((b, _)) = best {
            out.push((a.min(b), a.max(b)));
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

fn frame(a: DVec3, b: DVec3, c: DVec3) -> Option<DMat3> {
    let e1 = b - a;
    let e2 = c - a;
    let n = e1.cross(e2);
    let l = n.length();
    if !(l > 1e-20) {
        return None;
    }
    Some(DMat3::from_cols(e1, e2, n / l.sqrt()))
}

impl Transfer {
    /// Prepares a transfer from `source` (rest positions) to `target_rest` (same triangles).
    pub fn new(source: &TriMesh, target_rest: &[DVec3]) -> Result<Transfer, String> {
        if source.pos.len() != target_rest.len() {
            return Err("source and target must have the same vertices".into());
        }
        let src_inv = source
            .tri
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| source.pos[i as usize]);
                frame(a, b, c).and_then(|m| if m.determinant().abs() > 1e-30 { Some(m.inverse()) } else { None })
            })
            .collect();
        let ops = Gradients::new(&source.tri, target_rest);
        Ok(Transfer { src_inv, ops, target_rest: target_rest.to_vec(), source_size: source.size(), pairs: facing_pairs(source) })
    }

    /// The vertex pairs tied across the source's openings.
    pub fn pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }

    /// The source's contacts in a shape and where they put each vertex on the target: for every
    /// moved vertex a, the vertex b nearest it in the shape, if the shape brings them within 2% of
    /// their rest distance (and that distance is more than 0.5% of the source's size); a and b then
    /// meet at X_a + t (X_b − X_a) on the target, t the fraction of the way a moved towards b.
    pub fn contacts(&self, source_rest: &[DVec3], source_delta: &[DVec3]) -> Vec<(usize, DVec3)> {
        let n = source_rest.len().min(self.target_rest.len());
        let min_rest = 0.005 * self.source_size;
        let moved: Vec<usize> = (0..n).filter(|&i| source_delta[i].length() > 0.1 * min_rest).collect();
        let mut out = Vec::new();
        for &a in &moved {
            let pa = source_rest[a] + source_delta[a];
            let mut best: Option<(usize, f64)> = None;
            for b in 0..n {
                let rest = (source_rest[b] - source_rest[a]).length();
                if b == a || rest < min_rest {
                    continue;
                }
                let d = (source_rest[b] + source_delta[b] - pa).length();
                if d < 0.02 * rest && best.is_none_or(|(_, e)| d < e) {
                    best = Some((b, d));
                }
            }
            let Some((b, _)) = best else { continue };
            let line = source_rest[b] - source_rest[a];
            let t = (source_delta[a].dot(line) / line.length_squared()).clamp(0.0, 1.0);
            let (xa, xb) = (self.target_rest[a], self.target_rest[b]);
            out.push((a, xa + (xb - xa) * t - xa));
        }
        out
    }

    /// The target's displacement for the source deformed to `source_rest + source_delta`.
    /// Vertices with `hold[i]` keep their rest position; `fixed` vertices get the displacement given.
    pub fn shape(&self, source_rest: &[DVec3], source_delta: &[DVec3], hold: &[bool], fixed: &[(usize, DVec3)]) -> Result<Vec<DVec3>, String> {
        let n = self.target_rest.len();
        let mut pinned = vec![None; n];
        for &(i, d) in fixed {
            if i < n && !hold[i] {
                pinned[i] = Some(d);
            }
        }
        let held: Vec<bool> = (0..n).map(|i| hold[i] || pinned[i].is_some()).collect();
        let mut sys = self.ops.held_system(&held);
        let mu = self.ops.hold_weight();
        // the sides of each opening move apart or together as the source's do (a pinned side is
        // left to its contact; a held side stays and its tie pulls the other)
        let wp = PAIR_WEIGHT * self.ops.mean_diag.max(1e-12);
        let mut ties = Vec::new();
        for &(a, b) in &self.pairs {
            if a >= n || b >= n || (hold[a] && hold[b]) || pinned[a].is_some() || pinned[b].is_some() {
                continue;
            }
            sys.add(a, a, wp);
            sys.add(b, b, wp);
            sys.add(a, b, -wp);
            sys.add(b, a, -wp);
            ties.push((a, b, source_delta[a] - source_delta[b]));
        }
        // S − I per triangle: the gradient of the displacement the source triangle asks for
        let wanted: Vec<DMat3> = self
            .ops
            .tri
            .iter()
            .zip(&self.src_inv)
            .map(|(tri, inv)| {
                let [a, b, c] = tri.map(|i| source_rest[i as usize] + source_delta[i as usize]);
                match (inv, frame(a, b, c)) {
                    (Some(inv), Some(def)) => def * *inv - DMat3::IDENTITY,
                    _ => DMat3::ZERO,
                }
            })
            .collect();
        let mut rhs = self.ops.rhs(&wanted);
        for &(a, b, c) in &ties {
            for k in 0..3 {
                rhs[a][k] += wp * c[k];
                rhs[b][k] -= wp * c[k];
            }
        }
        for (i, p) in pinned.iter().enumerate() {
            if let Some(d) = p {
                rhs[i][0] += mu * d.x;
                rhs[i][1] += mu * d.y;
                rhs[i][2] += mu * d.z;
            }
        }
        let spd = factor(&sys)?;
        Ok(spd.solve3(&rhs).into_iter().map(DVec3::from).collect())
    }
}
