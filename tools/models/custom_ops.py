"""
MediaPipe's custom TFLite ops of face_landmark_with_attention, written out in plain ONNX ops
(version 2 semantics, as MediaPipe's mediapipe/util/tflite/operations/*.cc define them):

- Landmarks2TransformMatrix: from 468 landmarks, the 4×4 matrix that maps an output grid
  (output_width × output_height) onto a crop around a subset of the landmarks, rotated so the
  line from landmark `left_rotation_idx` to `right_rotation_idx` is level, scaled by scale_x/y:
  M = Shift(centre) · Rot(θ) · Scale(s·size/out) · Shift(−out/2), θ = atan2(dy, dx).
- TransformTensorBilinear: samples a feature map (bilinear, pixel centres: input = M·(out + ½) − ½)
  on that grid; grid points outside the map read 0.
- TransformLandmarks: maps points (x, y) back through M's upper 2×2 block and translation.

Each function adds nodes to a `tflite_to_onnx.Converter` (`c.node`, `c.init`, `c.fresh`).
`reference_*` are the same operations in numpy, for the tests.
"""
import numpy as np


def _const(c, base, value, dtype=np.float32):
    return c.init(base, np.asarray(value, dtype))


def _op(c, op, inputs, **attrs):
    out = c.fresh(op.lower())
    c.node(op, inputs, [out], **attrs)
    return out


def landmarks_to_transform_matrix(c, lm, out, o):
    """lm: [1, 468, 3] (x, y, z); out: [1, 4, 4]. Few nodes (each costs dispatch time in onnxruntime-web)."""
    subset = np.array(o["subset_idxs"], np.int64)
    ow, oh = float(o["output_width"]), float(o["output_height"])
    if abs(float(o.get("target_rotation_radians", 0.0))) > 0:
        raise NotImplementedError("target_rotation_radians ≠ 0")
    n = 468
    # d = right − left and the subset's points, both as one product with a constant selector
    sel = np.zeros((n, subset.size + 1), np.float32)
    sel[subset, np.arange(subset.size)] = 1.0
    sel[o["right_rotation_idx"], subset.size] += 1.0
    sel[o["left_rotation_idx"], subset.size] -= 1.0
    xy_t = _op(c, "Transpose", [_op(c, "Slice", [lm, _const(c, "b", [0], np.int64), _const(c, "e", [2], np.int64), _const(c, "ax", [2], np.int64)])], perm=[0, 2, 1])  # [1,2,468]
    picked = _op(c, "Transpose", [_op(c, "MatMul", [xy_t, _const(c, "select", sel)])], perm=[0, 2, 1])   # [1,S+1,2]
    pts = _op(c, "Slice", [picked, _const(c, "b", [0], np.int64), _const(c, "e", [subset.size], np.int64), _const(c, "ax", [1], np.int64)])  # [1,S,2]
    d = _op(c, "Slice", [picked, _const(c, "b", [subset.size], np.int64), _const(c, "e", [subset.size + 1], np.int64), _const(c, "ax", [1], np.int64)])  # [1,1,2]
    u = _op(c, "Div", [d, _op(c, "ReduceL2", [d], axes=[2], keepdims=1)])                       # (cos θ, sin θ)
    # R(θ) = [[c, −s], [s, c]] from u by a constant product; points rotated by −θ are p·R(θ)
    rot = _op(c, "Reshape", [_op(c, "MatMul", [u, _const(c, "k", [[1, 0, 0, 1], [0, -1, 1, 0]])]), _const(c, "shape", [1, 2, 2], np.int64)])
    r = _op(c, "MatMul", [pts, rot])                                                             # [1,S,2]
    lo = _op(c, "ReduceMin", [r], axes=[1], keepdims=1)                                          # [1,1,2]
    hi = _op(c, "ReduceMax", [r], axes=[1], keepdims=1)
    mid = _op(c, "Mul", [_op(c, "Add", [hi, lo]), _const(c, "half", [0.5])])
    centre = _op(c, "MatMul", [mid, _op(c, "Transpose", [rot], perm=[0, 2, 1])])                # back by +θ: [1,1,2]
    # A = R(θ)·diag(scale·size/out), t = centre − A·(out/2)
    scale = _op(c, "Mul", [_op(c, "Sub", [hi, lo]), _const(c, "scale", [float(o["scale_x"]) / ow, float(o["scale_y"]) / oh])])  # [1,1,2]
    a = _op(c, "Mul", [rot, scale])                                                              # column j × scale_j
    t = _op(c, "Sub", [_op(c, "Transpose", [centre], perm=[0, 2, 1]), _op(c, "MatMul", [a, _const(c, "halfout", [[ow / 2], [oh / 2]])])])  # [1,2,1]
    top = _op(c, "Concat", [a, _const(c, "zeros", np.zeros((1, 2, 1))), t], axis=2)             # [1,2,4]
    c.node("Concat", [top, _const(c, "rows", [[[0, 0, 1, 0], [0, 0, 0, 1]]])], [out], axis=1)


def transform_tensor_bilinear(c, feat, m, out, h, w, o):
    """feat: NCHW [1, C, h, w]; m: [1, 4, 4]; out: NCHW [1, C, oh, ow]."""
    ow, oh = int(o["output_width"]), int(o["output_height"])
    gx, gy = np.meshgrid(np.arange(ow, dtype=np.float32) + 0.5, np.arange(oh, dtype=np.float32) + 0.5)
    grid = np.stack([gx, gy, np.zeros_like(gx), np.ones_like(gx)], axis=-1).reshape(1, oh * ow, 4)  # (out + ½, 0, 1)
    rows = _op(c, "Slice", [m, _const(c, "b", [0], np.int64), _const(c, "e", [2], np.int64), _const(c, "ax", [1], np.int64)])  # [1,2,4]
    tc = _op(c, "MatMul", [_const(c, "grid", grid), _op(c, "Transpose", [rows], perm=[0, 2, 1])])  # [1,P,2]: input pixel + ½
    # in bounds (0 ≤ x − ½ ≤ w−1, same for y), else the sample is 0: x equals itself clipped
    lim = _const(c, "lim", [w - 0.5, h - 0.5])
    clipped = _op(c, "Min", [_op(c, "Max", [tc, _const(c, "lo", [0.5])]), lim])
    ok = _op(c, "ReduceMin", [_op(c, "Where", [_op(c, "Equal", [tc, clipped]), _const(c, "one", 1.0), _const(c, "zero", 0.0)])], axes=[2], keepdims=0)  # [1,P]
    # GridSample with align_corners: −1 ↔ pixel 0, +1 ↔ pixel w−1
    k = np.array([2.0 / (w - 1), 2.0 / (h - 1)], np.float32)
    norm = _op(c, "Sub", [_op(c, "Mul", [tc, _const(c, "k", k)]), _const(c, "off", 0.5 * k + 1.0)])
    g4 = _op(c, "Reshape", [norm, _const(c, "gshape", [1, oh, ow, 2], np.int64)])
    sampled = _op(c, "GridSample", [feat, g4], align_corners=1, mode="bilinear", padding_mode="zeros")  # [1,C,oh,ow]
    mask = _op(c, "Reshape", [ok, _const(c, "mshape", [1, 1, oh, ow], np.int64)])
    c.node("Mul", [sampled, mask], [out])


def transform_landmarks(c, pts, m, out):
    """pts: [1, N, 2]; m: [1, 4, 4]; out: [1, N, 2] = A·p + t (A: m's upper-left 2×2, t: m[0:2, 3])."""
    hom = _op(c, "Pad", [pts, _const(c, "pads", [0, 0, 0, 0, 0, 2], np.int64), _const(c, "one", 1.0)])  # (x, y, 1, 1)
    # (x, y, 1, 1)·Mᵀ would add m[:, 2] too: that column is (0, 0, 1, 0), so rows 0–1 only get t
    prod = _op(c, "MatMul", [hom, _op(c, "Transpose", [m], perm=[0, 2, 1])])                 # [1,N,4]
    c.node("Slice", [prod, _const(c, "b", [0], np.int64), _const(c, "e", [2], np.int64), _const(c, "ax", [2], np.int64)], [out])


# --- numpy references (the C++ loops, written plainly), for the tests

def reference_landmarks_to_transform_matrix(lm, o):
    xy = lm[0, :, :2].astype(np.float64)
    d = xy[o["right_rotation_idx"]] - xy[o["left_rotation_idx"]]
    theta = np.arctan2(d[1], d[0])
    r = -theta
    rot = np.array([[np.cos(r), -np.sin(r)], [np.sin(r), np.cos(r)]])
    pts = xy[np.array(o["subset_idxs"])] @ rot.T
    lo, hi = pts.min(0), pts.max(0)
    centre = np.array([[np.cos(-r), -np.sin(-r)], [np.sin(-r), np.cos(-r)]]) @ ((lo + hi) / 2)
    size = hi - lo
    sx, sy = o["scale_x"] * size[0] / o["output_width"], o["scale_y"] * size[1] / o["output_height"]
    def m4(a):
        out = np.eye(4)
        out[:2, :2] = a[:, :2]
        out[:2, 3] = a[:, 2]
        return out
    t = m4(np.array([[1, 0, centre[0]], [0, 1, centre[1]]]))
    t = t @ m4(np.array([[np.cos(theta), -np.sin(theta), 0], [np.sin(theta), np.cos(theta), 0]]))
    t = t @ m4(np.array([[sx, 0, 0], [0, sy, 0]]))
    t = t @ m4(np.array([[1, 0, -o["output_width"] / 2], [0, 1, -o["output_height"] / 2]]))
    return t[None].astype(np.float32)


def reference_transform_tensor_bilinear(feat_nhwc, m, oh, ow):
    _, h, w, ch = feat_nhwc.shape
    x = m[0, 0].astype(np.float64).copy()
    y = m[0, 1].astype(np.float64).copy()
    x[3] += x[0] * 0.5 + x[1] * 0.5 - 0.5
    y[3] += y[0] * 0.5 + y[1] * 0.5 - 0.5
    out = np.zeros((1, oh, ow, ch), np.float32)
    def read(r, q):
        return feat_nhwc[0, r, q] if 0 <= r < h and 0 <= q < w else np.zeros(ch, np.float32)
    for oy in range(oh):
        for ox in range(ow):
            tx, ty = x[0] * ox + x[1] * oy + x[3], y[0] * ox + y[1] * oy + y[3]
            if tx < 0 or tx > w - 1 or ty < 0 or ty > h - 1:
                continue
            fx, fy = int(np.floor(tx)), int(np.floor(ty))
            rx, ly = tx - fx, ty - fy
            upper = (1 - rx) * read(fy, fx) + rx * read(fy, fx + 1)
            lower = (1 - rx) * read(fy + 1, fx) + rx * read(fy + 1, fx + 1)
            out[0, oy, ox] = ly * lower + (1 - ly) * upper
    return out


def reference_transform_landmarks(pts, m):
    return (pts[0] @ m[0, :2, :2].T + m[0, :2, 3])[None].astype(np.float32)
