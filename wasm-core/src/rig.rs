//! A blendshape rig in delta form (survey Eq 2.3): neutral b0 plus named targets.
//!
//! Each target owns one or more *shapes* (the full-weight delta and optional in-betweens), each shape
//! sitting at a knot weight. The delta of a target at weight w interpolates its shapes
//! piecewise-linearly with an implicit zero shape at w = 0, and extrapolates the end segments
//! linearly (Maya's in-betweens, survey §2.3). So every target's delta is Σ_j c_j(w) s_j for
//! hat-function coefficients c_j — the same coefficients three.js gets as `morphTargetInfluences`
//! when each shape is one morph target.

/// Delta storage of one shape: sparse (ascending vertex indices + xyz) or dense (xyz for every vertex).
#[derive(Clone, Debug)]
pub enum Delta {
    Sparse { idx: Vec<u32>, xyz: Vec<f32> },
    Dense(Vec<f32>),
}

/// One shape of a target: the delta reached at `knot` weight.
#[derive(Clone, Debug)]
pub struct Shape {
    pub knot: f32,
    pub delta: Delta,
}

/// A named target with its shapes (ascending knots, none at 0) and its weight range.
///
/// A *combination* (corrective) target has `drivers`: its weight is not its own but the product
/// of its drivers' weights (Maya's combination targets), e.g. jawOpen × mouthSmileLeft.
#[derive(Clone, Debug)]
pub struct Target {
    pub name: String,
    pub lo: f32,
    pub hi: f32,
    pub shapes: Vec<Shape>,
    /// Indices of the targets whose weights multiply into this one's (empty: a primary target).
    pub drivers: Vec<usize>,
}

/// What went wrong building a rig.
#[derive(Clone, Debug, PartialEq)]
pub enum RigError {
    BadNeutral(usize),
    BadDelta { target: String, reason: String },
    BadKnots(String),
    BadRange(String),
    BadDrivers(String),
}

impl std::fmt::Display for RigError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RigError::BadNeutral(n) => write!(f, "neutral has {n} floats, not a multiple of 3 (or not finite)"),
            RigError::BadDelta { target, reason } => write!(f, "target '{target}': {reason}"),
            RigError::BadKnots(t) => write!(f, "target '{t}': in-between knots must be finite, non-zero and strictly increasing"),
            RigError::BadRange(t) => write!(f, "target '{t}': weight range must be finite with lo <= hi"),
            RigError::BadDrivers(t) => write!(f, "combination target '{t}': its drivers must be two or more other primary targets"),
        }
    }
}

/// Density above which a sparse delta is stored dense (faster to stream than to gather).
pub const DENSE_FRACTION: f32 = 0.5;

/// The rig: b0 plus targets. Shapes are flattened in target order (`shape_of`), which is the
/// order of the morph targets a renderer sees.
#[derive(Clone, Debug, Default)]
pub struct Rig {
    pub neutral: Vec<f32>,
    pub targets: Vec<Target>,
}

impl Rig {
    /// A rig with neutral positions (x y z per vertex) and no targets.
    ///
    /// ```
    /// let rig = blendface_core::rig::Rig::new(vec![0.0; 9]).unwrap();
    /// assert_eq!(rig.vertex_count(), 3);
    /// ```
    pub fn new(neutral: Vec<f32>) -> Result<Rig, RigError> {
        if neutral.len() % 3 != 0 || neutral.iter().any(|v| !v.is_finite()) {
            return Err(RigError::BadNeutral(neutral.len()));
        }
        Ok(Rig { neutral, targets: Vec::new() })
    }

    pub fn vertex_count(&self) -> usize {
        self.neutral.len() / 3
    }

    pub fn shape_count(&self) -> usize {
        self.targets.iter().map(|t| t.shapes.len()).sum()
    }

    /// Adds a target from shapes given as (knot, sparse idx, xyz). Knots must increase and skip 0.
    /// A shape touching more than [`DENSE_FRACTION`] of the vertices is stored dense.
    pub fn add_target(
        &mut self,
        name: &str,
        lo: f32,
        hi: f32,
        shapes: Vec<(f32, Vec<u32>, Vec<f32>)>,
    ) -> Result<usize, RigError> {
        if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
            return Err(RigError::BadRange(name.into()));
        }
        if shapes.is_empty() {
            return Err(RigError::BadDelta { target: name.into(), reason: "no shapes".into() });
        }
        let nv = self.vertex_count();
        let mut prev = f32::NEG_INFINITY;
        let mut out = Vec::with_capacity(shapes.len());
        for (knot, idx, xyz) in shapes {
            if !knot.is_finite() || knot == 0.0 || knot <= prev {
                return Err(RigError::BadKnots(name.into()));
            }
            prev = knot;
            if xyz.len() != idx.len() * 3 {
                return Err(RigError::BadDelta { target: name.into(), reason: format!("{} indices but {} floats", idx.len(), xyz.len()) });
            }
            if let Some(&bad) = idx.iter().find(|&&i| i as usize >= nv) {
                return Err(RigError::BadDelta { target: name.into(), reason: format!("vertex index {bad} out of range (rig has {nv})") });
            }
            if xyz.iter().any(|v| !v.is_finite()) {
                return Err(RigError::BadDelta { target: name.into(), reason: "non-finite delta".into() });
            }
            let delta = if idx.len() as f32 > DENSE_FRACTION * nv as f32 {
                let mut d = vec![0.0f32; nv * 3];
                for (j, &i) in idx.iter().enumerate() {
                    for a in 0..3 {
                        d[i as usize * 3 + a] += xyz[j * 3 + a];
                    }
                }
                Delta::Dense(d)
            } else {
                // sorted by vertex, duplicates summed: lookups can binary-search
                let mut order: Vec<usize> = (0..idx.len()).collect();
                order.sort_by_key(|&j| idx[j]);
                let mut sidx: Vec<u32> = Vec::with_capacity(idx.len());
                let mut sxyz: Vec<f32> = Vec::with_capacity(xyz.len());
                for j in order {
                    if sidx.last() == Some(&idx[j]) {
                        let b = sxyz.len() - 3;
                        for a in 0..3 {
                            sxyz[b + a] += xyz[j * 3 + a];
                        }
                    } else {
                        sidx.push(idx[j]);
                        sxyz.extend_from_slice(&xyz[j * 3..j * 3 + 3]);
                    }
                }
                Delta::Sparse { idx: sidx, xyz: sxyz }
            };
            out.push(Shape { knot, delta });
        }
        self.targets.push(Target { name: name.into(), lo, hi, shapes: out, drivers: Vec::new() });
        Ok(self.targets.len() - 1)
    }

    /// Adds a single-shape target from a dense delta (x y z for every vertex); zero rows are dropped.
    pub fn add_dense_target(&mut self, name: &str, delta: &[f32]) -> Result<usize, RigError> {
        if delta.len() != self.neutral.len() {
            return Err(RigError::BadDelta { target: name.into(), reason: "dense delta length differs from neutral".into() });
        }
        let (idx, xyz) = sparsify(delta);
        self.add_target(name, 0.0, 1.0, vec![(1.0, idx, xyz)])
    }

    /// Makes target `k` a combination target driven by `drivers` (two or more distinct primary
    /// targets other than `k`): its weight becomes their product ([`Rig::weight_of`]).
    ///
    /// ```
    /// use blendface_core::rig::Rig;
    /// let mut rig = Rig::new(vec![0.0; 3]).unwrap();
    /// for n in ["jawOpen", "smile", "fix"] { rig.add_dense_target(n, &[0.0, 1.0, 0.0]).unwrap(); }
    /// rig.set_drivers(2, &[0, 1]).unwrap();
    /// assert_eq!(rig.weight_of(&[0.5, 0.4, 0.0], 2), 0.2);
    /// ```
    pub fn set_drivers(&mut self, k: usize, drivers: &[usize]) -> Result<(), RigError> {
        let name = self.targets.get(k).map(|t| t.name.clone()).unwrap_or_default();
        let mut seen = drivers.to_vec();
        seen.sort_unstable();
        seen.dedup();
        let ok = k < self.targets.len()
            && (drivers.is_empty() || drivers.len() >= 2)
            && seen.len() == drivers.len()
            && drivers.iter().all(|&d| d != k && d < self.targets.len() && self.targets[d].drivers.is_empty())
            && !self.targets.iter().any(|t| t.drivers.contains(&k));
        if !ok {
            return Err(RigError::BadDrivers(name));
        }
        self.targets[k].drivers = drivers.to_vec();
        Ok(())
    }

    /// Whether any target is a combination target.
    pub fn has_combinations(&self) -> bool {
        self.targets.iter().any(|t| !t.drivers.is_empty())
    }

    /// The weight target `k` is evaluated at: `w[k]`, or the product of its drivers' weights for a
    /// combination target.
    #[inline]
    pub fn weight_of(&self, w: &[f32], k: usize) -> f32 {
        let t = &self.targets[k];
        if t.drivers.is_empty() {
            w[k]
        } else {
            t.drivers.iter().map(|&d| w[d]).product()
        }
    }

    /// Writes every shape's hat-function coefficient for weights `w` (one per target) into `coeffs`
    /// (one per shape, in flattened shape order). Combination targets take their drivers' product.
    pub fn coefficients(&self, w: &[f32], coeffs: &mut [f32]) {
        let mut s = 0;
        for (k, t) in self.targets.iter().enumerate() {
            let n = t.shapes.len();
            shape_coefficients(&t.shapes, self.weight_of(w, k), &mut coeffs[s..s + n]);
            s += n;
        }
    }

    /// Shape `s` (flattened order) as a dense delta, converting it in place when it is sparse, so an
    /// editor can write into it.
    pub fn dense_shape_mut(&mut self, s: usize) -> Option<&mut Vec<f32>> {
        let nv3 = self.neutral.len();
        let shape = self.targets.iter_mut().flat_map(|t| t.shapes.iter_mut()).nth(s)?;
        if let Delta::Sparse { idx, xyz } = &shape.delta {
            let mut d = vec![0.0f32; nv3];
            for (j, &i) in idx.iter().enumerate() {
                d[i as usize * 3..i as usize * 3 + 3].copy_from_slice(&xyz[j * 3..j * 3 + 3]);
            }
            shape.delta = Delta::Dense(d);
        }
        match &mut shape.delta {
            Delta::Dense(d) => Some(d),
            Delta::Sparse { .. } => None,
        }
    }
}

const ZERO: usize = usize::MAX;

/// The segment of a target's piecewise-linear curve that holds `w`: the two shapes at its ends
/// (`ZERO` for the implicit zero shape) and their knots. End segments extend for extrapolation.
/// At a knot, `right` picks the segment to its right.
#[inline]
fn segment(shapes: &[Shape], w: f32, right: bool) -> (usize, usize, f32, f32) {
    let n = shapes.len();
    let first_pos = shapes.iter().position(|s| s.knot > 0.0).unwrap_or(n);
    // i-th knot in ascending order, the zero shape placed between negative and positive knots
    let at = |i: usize| if i < first_pos { i } else if i == first_pos { ZERO } else { i - 1 };
    let knot = |j: usize| if j == ZERO { 0.0 } else { shapes[j].knot };
    let mut seg = 0;
    while seg + 1 < n {
        let k = knot(at(seg + 1));
        if w > k || (right && w == k) {
            seg += 1;
        } else {
            break;
        }
    }
    let (ja, jb) = (at(seg), at(seg + 1));
    (ja, jb, knot(ja), knot(jb))
}

/// Hat-function coefficients of one target's shapes at weight `w` (implicit zero shape at 0,
/// linear extrapolation past the first and last knot).
///
/// ```
/// use blendface_core::rig::*;
/// let s = |k| Shape { knot: k, delta: Delta::Dense(vec![]) };
/// let mut c = [0.0; 2];
/// shape_coefficients(&[s(0.5), s(1.0)], 0.75, &mut c);
/// assert_eq!(c, [0.5, 0.5]);
/// ```
pub fn shape_coefficients(shapes: &[Shape], w: f32, out: &mut [f32]) {
    for c in out.iter_mut() {
        *c = 0.0;
    }
    if shapes.is_empty() {
        return;
    }
    let (ja, jb, a, b) = segment(shapes, w, false);
    let u = (w - a) / (b - a);
    if ja != ZERO {
        out[ja] += 1.0 - u;
    }
    if jb != ZERO {
        out[jb] += u;
    }
}

/// Derivative of each shape coefficient with respect to the target weight at `w` (the slope of
/// the segment holding `w`; at a knot, the segment to its right).
pub fn shape_coefficient_slopes(shapes: &[Shape], w: f32, out: &mut [f32]) {
    for c in out.iter_mut() {
        *c = 0.0;
    }
    if shapes.is_empty() {
        return;
    }
    let (ja, jb, a, b) = segment(shapes, w, true);
    let s = 1.0 / (b - a);
    if ja != ZERO {
        out[ja] -= s;
    }
    if jb != ZERO {
        out[jb] += s;
    }
}

/// Splits a dense delta into (indices, xyz) of its non-zero vertices.
pub fn sparsify(delta: &[f32]) -> (Vec<u32>, Vec<f32>) {
    let mut idx = Vec::new();
    let mut xyz = Vec::new();
    for (i, v) in delta.chunks_exact(3).enumerate() {
        if v[0] != 0.0 || v[1] != 0.0 || v[2] != 0.0 {
            idx.push(i as u32);
            xyz.extend_from_slice(v);
        }
    }
    (idx, xyz)
}

/// Whole-face to delta form (Eq 2.1/2.2 → 2.3): d_k = b_k − b0.
pub fn whole_to_delta(neutral: &[f32], whole: &[f32], out: &mut [f32]) {
    for i in 0..neutral.len() {
        out[i] = whole[i] - neutral[i];
    }
}

/// Delta to whole-face form: b_k = b0 + d_k.
pub fn delta_to_whole(neutral: &[f32], delta: &[f32], out: &mut [f32]) {
    for i in 0..neutral.len() {
        out[i] = neutral[i] + delta[i];
    }
}
