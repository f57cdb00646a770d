//! Linear blend skinning after the morph, as three.js renders skinned meshes: each vertex is moved
//! by the weighted sum of up to four bone matrices (3×4, row-major, already including the bind
//! matrices, so they map the morphed bind-pose position straight into the rig's root space).
//!
//! A mesh without a skin is one "bone" (its node's matrix) with weight 1, so every vertex of a rig
//! goes through the same path and a head node that moves a plain mesh moves it in the core too.

/// Influences per vertex (glTF's JOINTS_0 / WEIGHTS_0).
pub const INFLUENCES: usize = 4;

/// What went wrong setting up a skin.
#[derive(Clone, Debug, PartialEq)]
pub enum SkinError {
    Lengths { vertices: usize, joints: usize, weights: usize },
    JointOutOfRange { vertex: usize, joint: u32, bones: usize },
    BadWeight(usize),
    BadMatrix(usize),
}

impl std::fmt::Display for SkinError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SkinError::Lengths { vertices, joints, weights } => write!(f, "skin: {vertices} vertices need {} joint indices and weights, got {joints} and {weights}", vertices * INFLUENCES),
            SkinError::JointOutOfRange { vertex, joint, bones } => write!(f, "skin: vertex {vertex} uses joint {joint} of {bones}"),
            SkinError::BadWeight(v) => write!(f, "skin: vertex {v} has a non-finite weight"),
            SkinError::BadMatrix(b) => write!(f, "skin: bone {b}'s matrix is not finite"),
        }
    }
}

/// Per-vertex joints and weights plus the current bone matrices.
#[derive(Clone, Debug)]
pub struct Skin {
    /// `INFLUENCES` joint indices per vertex.
    pub joints: Vec<u32>,
    /// `INFLUENCES` weights per vertex (unused slots 0).
    pub weights: Vec<f32>,
    /// 12 floats per bone: rows of a 3×4 affine map.
    pub bones: Vec<f32>,
}

impl Skin {
    /// A skin for `vertices` vertices over `bone_count` bones, every bone the identity.
    ///
    /// ```
    /// use blendface_core::skin::Skin;
    /// let skin = Skin::new(1, vec![0, 0, 0, 0], vec![1.0, 0.0, 0.0, 0.0], 1).unwrap();
    /// assert_eq!(skin.apply(0, [1.0, 2.0, 3.0]), [1.0, 2.0, 3.0]);
    /// ```
    pub fn new(vertices: usize, joints: Vec<u32>, weights: Vec<f32>, bone_count: usize) -> Result<Skin, SkinError> {
        if joints.len() != vertices * INFLUENCES || weights.len() != vertices * INFLUENCES {
            return Err(SkinError::Lengths { vertices, joints: joints.len(), weights: weights.len() });
        }
        for (i, (&j, &w)) in joints.iter().zip(&weights).enumerate() {
            if !w.is_finite() {
                return Err(SkinError::BadWeight(i / INFLUENCES));
            }
            if w != 0.0 && j as usize >= bone_count {
                return Err(SkinError::JointOutOfRange { vertex: i / INFLUENCES, joint: j, bones: bone_count });
            }
        }
        let mut bones = vec![0.0; bone_count * 12];
        for b in bones.chunks_exact_mut(12) {
            b[0] = 1.0;
            b[5] = 1.0;
            b[10] = 1.0;
        }
        Ok(Skin { joints, weights, bones })
    }

    pub fn bone_count(&self) -> usize {
        self.bones.len() / 12
    }

    /// Checks the bone matrices (after a caller wrote them).
    pub fn check_bones(&self) -> Result<(), SkinError> {
        match self.bones.iter().position(|v| !v.is_finite()) {
            Some(i) => Err(SkinError::BadMatrix(i / 12)),
            None => Ok(()),
        }
    }

    /// The blended 3×4 matrix of vertex `v`.
    #[inline]
    pub fn matrix(&self, v: usize) -> [f32; 12] {
        let mut m = [0.0f32; 12];
        let o = v * INFLUENCES;
        for k in 0..INFLUENCES {
            let w = self.weights[o + k];
            if w == 0.0 {
                continue;
            }
            let b = &self.bones[self.joints[o + k] as usize * 12..][..12];
            for (mi, bi) in m.iter_mut().zip(b) {
                *mi += w * bi;
            }
        }
        m
    }

    /// Vertex `v`'s morphed bind-pose position `p` in root space.
    #[inline]
    pub fn apply(&self, v: usize, p: [f32; 3]) -> [f32; 3] {
        let m = self.matrix(v);
        transform(&m, p)
    }

    /// Skins every vertex of `out` (x y z per vertex) in place.
    pub fn apply_all(&self, out: &mut [f32]) {
        for (v, p) in out.chunks_exact_mut(3).enumerate() {
            let q = self.apply(v, [p[0], p[1], p[2]]);
            p.copy_from_slice(&q);
        }
    }
}

/// `m · (p, 1)` for a row-major 3×4 `m`.
#[inline]
pub fn transform(m: &[f32; 12], p: [f32; 3]) -> [f32; 3] {
    [
        m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3],
        m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7],
        m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + m[11],
    ]
}

/// `m · d` (the linear part only: how a delta moves).
#[inline]
pub fn transform_vector(m: &[f32; 12], d: [f32; 3]) -> [f32; 3] {
    [
        m[0] * d[0] + m[1] * d[1] + m[2] * d[2],
        m[4] * d[0] + m[5] * d[1] + m[6] * d[2],
        m[8] * d[0] + m[9] * d[1] + m[10] * d[2],
    ]
}
