"""The project's TFLite→ONNX conversion against the TFLite interpreter (ai-edge-litert) on a real photo."""
import os
from pathlib import Path
import numpy as np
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
