//! Splitting a symmetric target into its left and right halves, and flipping a target to the other
//! side. Left is the subject's own left, +x (as the ARKit names and the built-in face use it).

/// The share of a vertex at `x` that goes to the left half: 0 right of −width/2, 1 left of
/// +width/2, a smoothstep across the mid-plane between (a hard cut at width 0).
///
/// ```
/// use blendface_core::edit::split::left_share;
/// assert_eq!(left_share(-1.0, 0.5), 0.0);
/// assert_eq!(left_share(0.0, 0.5), 0.5);
/// assert_eq!(left_share(1.0, 0.5), 1.0);
/// ```
pub fn left_share(x: f32, width: f32) -> f32 {
    if !(width > 0.0) {
        return if x > 0.0 { 1.0 } else if x < 0.0 { 0.0 } else { 0.5 };
    }
    let s = ((x + 0.5 * width) / width).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// Splits `delta` (x y z per vertex) of a mesh with `neutral` positions into its left and right
/// halves, falling off across the x = 0 plane over `width` (see [`left_share`]). The right half is
/// `delta − left`, so the halves add back to `delta` exactly up to one rounding.
///
/// ```
/// use blendface_core::edit::split::split_left_right;
/// let (l, r) = split_left_right(&[1.0, 0.0, 0.0, -1.0, 0.0, 0.0], &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0], 0.1);
/// assert_eq!(l, vec![0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
/// assert_eq!(r, vec![0.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
/// ```
pub fn split_left_right(neutral: &[f32], delta: &[f32], width: f32) -> (Vec<f32>, Vec<f32>) {
    let n = delta.len() / 3;
    let mut left = vec![0.0f32; delta.len()];
    let mut right = vec![0.0f32; delta.len()];
    for v in 0..n {
        let a = left_share(neutral[v * 3], width);
        for c in 0..3 {
            let d = delta[v * 3 + c];
            let l = a * d;
            left[v * 3 + c] = l;
            right[v * 3 + c] = d - l;
        }
    }
    (left, right)
}

/// `delta` flipped to the other side with a mirror map's twins: each vertex takes its twin's delta
/// with x negated (an eyeBlinkLeft becomes an eyeBlinkRight). Vertices without a twin (−1) get 0.
///
/// ```
/// use blendface_core::edit::split::mirrored;
/// // vertex 0 (left) moves up and outwards; flipped, vertex 1 (its right twin) does, mirrored
/// assert_eq!(mirrored(&[0.5, 1.0, 0.0, 0.0, 0.0, 0.0], &[1, 0]), vec![0.0, 0.0, 0.0, -0.5, 1.0, 0.0]);
/// ```
pub fn mirrored(delta: &[f32], twin: &[i32]) -> Vec<f32> {
    let n = delta.len() / 3;
    let mut out = vec![0.0f32; delta.len()];
    for v in 0..n.min(twin.len()) {
        let t = twin[v];
        if t < 0 || t as usize >= n {
            continue;
        }
        let t = t as usize;
        out[v * 3] = -delta[t * 3];
        out[v * 3 + 1] = delta[t * 3 + 1];
        out[v * 3 + 2] = delta[t * 3 + 2];
    }
    out
}
