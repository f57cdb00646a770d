"""The project's TFLite→ONNX conversion against the TFLite interpreter (ai-edge-litert) on a real photo."""
import os
from pathlib import Path
import numpy as np
from onnx import numpy_helper
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(os.environ.get("BLENDFACE_DATA", ROOT.parent / "shared" / "data"))
MODELS = ROOT / "public" / "generated" / "models"


def run_tflite(path, x):
    from ai_edge_litert.interpreter import Interpreter
    it = Interpreter(model_path=str(path))
    it.allocate_tensors()
    it.set_tensor(it.get_input_details()[0]["index"], x)
    it.invoke()
    return {d["name"]: it.get_tensor(d["index"]) for d in it.get_output_details()}


def run_onnx(path, x):
    import onnxruntime as ort
    s = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    names = [o.name for o in s.get_outputs()]
    return dict(zip(names, s.run(None, {"input": x})))


def photo(size, lo, hi, box=None):
    img = Image.open(DATA / "images" / "astronaut.png").convert("RGB")
    if box:
        img = img.crop(box)
    a = np.asarray(img.resize((size, size), Image.BILINEAR), np.float32) / 255.0
    return (a * (hi - lo) + lo)[None]


@pytest.mark.parametrize("name,size,lo,hi,box", [
    ("face_landmark", 192, 0.0, 1.0, (150, 30, 330, 210)),   # a crop around the face
    ("face_detection_short_range", 128, -1.0, 1.0, None),
    ("face_landmarks_detector", 256, 0.0, 1.0, (150, 30, 330, 210)),  # the Face Landmarker's v2
])
def test_onnx_matches_tflite_on_a_real_photo(name, size, lo, hi, box):
    x = photo(size, lo, hi, box)
    ref = run_tflite(ROOT / ".cache" / "models" / f"{name}.tflite", x)
    got = run_onnx(MODELS / f"{name}.onnx", x)
    assert set(ref) == set(got)
    for k in ref:
        assert ref[k].shape == got[k].shape, k
        diff = np.abs(ref[k].astype(np.float64) - got[k]).max()
        print(f"{name}:{k} max |diff| = {diff:.2e} (range {np.abs(ref[k]).max():.1f})")
        # landmarks are in crop pixels; scores and box regressors in their own units
        assert diff <= 1e-3, f"{k}: {diff}"
    if name == "face_landmark":
        lm = got["conv2d_21"].reshape(468, 3)
        presence = 1 / (1 + np.exp(-got["conv2d_31"].item()))
        assert presence > 0.9, "the photo shows a face"
        assert lm[:, 0].min() > 0 and lm[:, 0].max() < size and lm[:, 1].min() > 0 and lm[:, 1].max() < size


# --- face_landmark_with_attention: MediaPipe's custom ops, written out in ONNX ops

ATTENTION = ROOT / ".cache" / "models" / "face_landmark_with_attention.tflite"
INNER = ["multiply_by_constant", "landmarks_to_transform_matrix_v2", "p_re_lu_3", "transform_tensor_bilinear_v2",
         "reshape_1", "multiply_by_constant_1", "transform_landmarks_v2"]


def custom_options():
    import tflite
    from flatbuffers import flexbuffers
    m = tflite.Model.GetRootAsModel(ATTENTION.read_bytes(), 0)
    g = m.Subgraphs(0)
    out = {}
    for i in range(g.OperatorsLength()):
        op = g.Operators(i)
        code = m.OperatorCodes(op.OpcodeIndex())
        if code.CustomCode():
            name = g.Tensors(op.Outputs(0)).Name().decode()
            out[name] = flexbuffers.Loads(bytes(op.CustomOptionsAsNumpy())) if op.CustomOptionsLength() else {}
    return out


@pytest.fixture(scope="module")
def attention():
    import sys
    import onnxruntime as ort
    sys.path.insert(0, str(ROOT / "tools" / "models"))
    from tflite_to_onnx import convert
    model = convert(ATTENTION.read_bytes(), expose=INNER)
    s = ort.InferenceSession(model.SerializeToString(), providers=["CPUExecutionProvider"])
    x = photo(192, 0.0, 1.0, (150, 30, 330, 210))
    return dict(zip([o.name for o in s.get_outputs()], s.run(None, {"input": x}))), custom_options()


def test_custom_ops_match_their_reference_loops(attention):
    import custom_ops as ops
    out, opts = attention
    m = ops.reference_landmarks_to_transform_matrix(out["multiply_by_constant"], opts["landmarks_to_transform_matrix_v2"])
    np.testing.assert_allclose(out["landmarks_to_transform_matrix_v2"], m, rtol=1e-4, atol=1e-4)
    f = ops.reference_transform_tensor_bilinear(out["p_re_lu_3"], out["landmarks_to_transform_matrix_v2"], 16, 16)
    print("bilinear max |diff|", np.abs(f - out["transform_tensor_bilinear_v2"]).max(), "range", np.abs(f).max())
    np.testing.assert_allclose(out["transform_tensor_bilinear_v2"], f, rtol=1e-4, atol=1e-4)
    assert np.abs(f).max() > 0.1, "the crop samples real features"
    p = ops.reference_transform_landmarks(out["reshape_1"], out["multiply_by_constant_1"])
    np.testing.assert_allclose(out["transform_landmarks_v2"], p, rtol=1e-4, atol=1e-3)


def test_refined_landmarks_sit_on_the_face_mesh(attention):
    out, opts = attention
    mesh = out["output_mesh_identity"].reshape(468, 3)[:, :2]
    subsets = [opts[k]["subset_idxs"] for k in ("landmarks_to_transform_matrix_v2", "landmarks_to_transform_matrix_v2_1", "landmarks_to_transform_matrix_v2_2")]
    for name, sub in zip(("output_lips", "output_left_eye", "output_right_eye"), subsets):
        r = out[name].reshape(-1, 2)
        d = np.linalg.norm(r - mesh[sub], axis=1)
        print(f"{name}: {len(sub)} points, mean {d.mean():.2f} px / max {d.max():.2f} px from the mesh's own")
        assert d.mean() < 2.0 and d.max() < 5.0
    for name, sub in (("output_left_iris", subsets[1]), ("output_right_iris", subsets[2])):
        iris = out[name].reshape(5, 2)
        eye = mesh[sub[:16]]  # the eye's contour
        assert np.all(iris[0] > eye.min(0)) and np.all(iris[0] < eye.max(0)), "iris centre inside the eye"
        radius = np.linalg.norm(iris[1:] - iris[0], axis=1)
        assert 1.5 < radius.mean() < 10 and radius.std() < 0.3 * radius.mean(), "four points around the centre"


def test_twin_eye_heads_run_as_one_with_the_same_results():
    import sys
    import onnxruntime as ort
    sys.path.insert(0, str(ROOT / "tools" / "models"))
    from tflite_to_onnx import convert
    buf = ATTENTION.read_bytes()
    apart, merged = convert(buf, merge=False), convert(buf)
    grouped = [n for n in merged.graph.node if n.op_type == "Conv" and any(a.name == "group" and a.i == 2 for a in n.attribute)]
    print(f"nodes: {len(apart.graph.node)} apart, {len(merged.graph.node)} merged; {len(grouped)} convolutions of both eyes at once")
    assert len(merged.graph.node) < len(apart.graph.node) - 60 and len(grouped) >= 10
    x = photo(192, 0.0, 1.0, (150, 30, 330, 210))
    run = lambda m: dict(zip([o.name for o in m.graph.output], ort.InferenceSession(m.SerializeToString(), providers=["CPUExecutionProvider"]).run(None, {"input": x})))
    a, b = run(apart), run(merged)
    assert set(a) == set(b)
    for k in a:
        diff = np.abs(a[k] - b[k]).max()
        print(f"{k}: max |diff| {diff:.1e}")
        assert diff <= 1e-3, k  # crop pixels: ≤ 1e-3 px, as against TFLite
    # each eye still gets its own head: the two eyes' outputs differ
    assert np.abs(b["output_left_eye"] - b["output_right_eye"]).max() > 1.0


@pytest.mark.parametrize("name", ["face_landmark", "face_landmark_with_attention"])
def test_dense_heads_run_as_gemm_with_the_same_results(name):
    import copy
    import sys
    import onnxruntime as ort
    sys.path.insert(0, str(ROOT / "tools" / "models"))
    from tflite_to_onnx import Converter
    from dense_heads import dense_heads_as_gemm
    conv = Converter((ROOT / ".cache" / "models" / f"{name}.tflite").read_bytes()).convert()
    gemm = dense_heads_as_gemm(copy.deepcopy(conv))
    widths = sorted(int(numpy_helper.to_array(t).shape[0]) for t in gemm.graph.initializer if t.name.endswith("_gemm_w"))
    print(f"{name}: Gemm heads of {widths} outputs")
    assert 1404 in widths  # the mesh head
    x = photo(192, 0.0, 1.0, (150, 30, 330, 210))
    run = lambda m: dict(zip([o.name for o in m.graph.output], ort.InferenceSession(m.SerializeToString(), providers=["CPUExecutionProvider"]).run(None, {"input": x})))
    a, b = run(conv), run(gemm)
    assert set(a) == set(b)
    for k in a:
        assert np.abs(a[k] - b[k]).max() <= 1e-4, k


# --- MediaPipe's Face Landmarker networks (face_landmarker.task): v2 landmarks and blendshapes

def v2_landmarks():
    """The v2 network's outputs (ONNX) on the photo's face crop."""
    return run_onnx(MODELS / "face_landmarks_detector.onnx", photo(256, 0.0, 1.0, (150, 30, 330, 210)))


def test_v2_landmarks_find_the_face_and_its_irises():
    got = v2_landmarks()
    lm = got["Identity"].reshape(478, 3)
    assert 1 / (1 + np.exp(-got["Identity_1"].item())) > 0.9, "the photo shows a face"
    assert lm[:, 0].min() > 0 and lm[:, 0].max() < 256 and lm[:, 1].min() > 0 and lm[:, 1].max() < 256
    # the irises (468–477) sit between their eye's corners (33/133 and 263/362)
    for centre, a, b in ((468, 33, 133), (473, 263, 362)):
        lo, hi = sorted((lm[a, 0], lm[b, 0]))
        assert lo < lm[centre, 0] < hi


def test_blendshapes_match_tflite_and_read_the_points_they_name():
    import json
    meta = json.loads((MODELS / "face_blendshapes.json").read_text())
    assert meta["labels"][0] == "_neutral" and len(meta["labels"]) == 52 and "jawOpen" in meta["labels"]
    assert len(meta["points"]) == 146 and meta["points"] == sorted(set(meta["points"])) and meta["points"][-1] == 477
    lm = v2_landmarks()["Identity"].reshape(478, 3)
    pts = lm[meta["points"], :2][None].astype(np.float32)
    ref = run_tflite(ROOT / ".cache" / "models" / "face_blendshapes.tflite", pts)
    (out,) = run_onnx(MODELS / "face_blendshapes.onnx", pts).values()
    (k, r), = ref.items()
    assert r.shape == out.shape == (52,)
    diff = np.abs(r - out).max()
    print(f"face_blendshapes max |diff| = {diff:.2e}")
    assert diff <= 1e-3
    scores = dict(zip(meta["labels"], out))
    # a closed-mouthed smiling astronaut: the scores are probabilities, the mouth is not wide open
    assert np.all((out >= 0) & (out <= 1)) and scores["jawOpen"] < 0.3 and scores["mouthSmileLeft"] > 0.2
    # the network is invariant to where the points are and how large (it normalises them itself)
    moved = run_tflite(ROOT / ".cache" / "models" / "face_blendshapes.tflite", (pts * 2.5 + 40).astype(np.float32))
    assert np.abs(list(moved.values())[0] - r).max() < 1e-3
