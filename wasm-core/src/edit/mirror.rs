//! The X-symmetry map of a mesh: for each vertex, the vertex nearest its mirror image across the
//! x = 0 plane, when one lies within a tolerance. Computed from the positions themselves, so it
//! works on meshes that are only nearly symmetric or whose vertices are in any order; vertices with
//! no twin within the tolerance are reported as unmatched.

/// A mesh's mirror map.
#[derive(Clone, Debug, PartialEq)]
pub struct MirrorMap {
    /// Per vertex, its twin's index (itself on the mid-plane), or -1 when none is within tolerance.
    pub twin: Vec<i32>,
    /// How many vertices have no twin.
    pub unmatched: usize,
    /// The largest distance between a mirrored vertex and its twin.
    pub worst: f32,
}

/// The mirror map of `positions` (x y z per vertex): a vertex's twin is the vertex nearest its
/// mirror image (−x, y, z), kept when closer than `tolerance` (in the positions' units). A spatial
/// hash with cells of the tolerance's size keeps it linear in the vertex count.
///
/// ```
/// use blendface_core::edit::mirror::mirror_map;
/// // a left point, its right twin, and one on the mid-plane
/// let m = mirror_map(&[1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 2.0, 0.0], 1e-4);
/// assert_eq!(m.twin, vec![1, 0, 2]);
/// assert_eq!(m.unmatched, 0);
/// ```
pub fn mirror_map(positions: &[f32], tolerance: f32) -> MirrorMap {
    let n = positions.len() / 3;
    let tol = if tolerance.is_finite() && tolerance > 0.0 { tolerance } else { 1e-6 };
    let cell = |v: f32| (v / tol).floor() as i64;
    let key = |x: i64, y: i64, z: i64| (x.wrapping_mul(73_856_093) ^ y.wrapping_mul(19_349_663) ^ z.wrapping_mul(83_492_791)) as u64;
    // vertices by cell, as one sorted list (no per-cell allocation)
    let mut entries: Vec<(u64, u32)> = (0..n)
        .filter(|&i| positions[i * 3..i * 3 + 3].iter().all(|v| v.is_finite()))
        .map(|i| (key(cell(positions[i * 3]), cell(positions[i * 3 + 1]), cell(positions[i * 3 + 2])), i as u32))
        .collect();
    entries.sort_unstable();
    let find = |k: u64| -> &[(u64, u32)] {
        let lo = entries.partition_point(|e| e.0 < k);
        let hi = entries.partition_point(|e| e.0 <= k);
        &entries[lo..hi]
    };
    let mut twin = vec![-1i32; n];
    let mut worst = 0.0f32;
    for i in 0..n {
        let p = [-positions[i * 3], positions[i * 3 + 1], positions[i * 3 + 2]];
        if !p.iter().all(|v| v.is_finite()) {
            continue;
        }
        let (cx, cy, cz) = (cell(p[0]), cell(p[1]), cell(p[2]));
        let mut best = (f32::INFINITY, -1i32);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    for &(_, j) in find(key(cx + dx, cy + dy, cz + dz)) {
                        let j = j as usize;
                        let d = ((positions[j * 3] - p[0]).powi(2) + (positions[j * 3 + 1] - p[1]).powi(2) + (positions[j * 3 + 2] - p[2]).powi(2)).sqrt();
                        if d < best.0 || (d == best.0 && (j as i32) < best.1) {
                            best = (d, j as i32);
                        }
                    }
                }
            }
        }
        if best.0 <= tol {
            twin[i] = best.1;
            worst = worst.max(best.0);
        }
    }
    let unmatched = twin.iter().filter(|&&t| t < 0).count();
    MirrorMap { twin, unmatched, worst }
}
