"""What the blendshape network needs beside its weights, read out of what MediaPipe ships:
- its 52 output labels ('_neutral' and 51 ARKit names), a string vector inside the .tflite;
- which of the 478 face landmarks its input points are: the model reads N points (its input shape
  [1, N, 2]); the Face Landmarker's wasm holds that index list as N ascending int32s below 478.

Usage: python blendshape_meta.py <face_blendshapes.tflite> <vision_wasm_internal.wasm> <out.json>
"""
import json
import struct
import sys

import numpy as np
import tflite

LANDMARKS = 478


def labels(buf: bytes, count: int) -> list:
    """The first flatbuffer vector of `count` strings (uint32 count, then offsets to length-prefixed UTF-8)."""
    def string_at(p):
        if p + 4 > len(buf):
            return None
        n = struct.unpack_from("<I", buf, p)[0]
        if not 0 < n < 64 or p + 4 + n >= len(buf) or buf[p + 4 + n] != 0:
            return None
        s = buf[p + 4:p + 4 + n]
        return s.decode() if all(32 < c < 127 for c in s) else None

    for at in range(0, len(buf) - 4 * (count + 1), 4):
        if struct.unpack_from("<I", buf, at)[0] != count:
            continue
        out = []
        for k in range(count):
            slot = at + 4 + 4 * k
            s = string_at(slot + struct.unpack_from("<I", buf, slot)[0])
            if s is None:
                break
            out.append(s)
        if len(out) == count:
            return out
    raise SystemExit(f"no vector of {count} labels in the blendshape model")


def input_points(wasm: bytes, n: int) -> list:
    """The one run of `n` strictly ascending int32s in [0, 478) that starts at 0."""
    found = []
    for off in range(4):
        a = np.frombuffer(wasm[off:off + (len(wasm) - off) // 4 * 4], dtype="<i4")
        for i in np.flatnonzero(a[: len(a) - n] == 0):
            run = a[i:i + n].astype(np.int64)
            if run[-1] < LANDMARKS and np.all(np.diff(run) > 0):
                found.append([int(x) for x in run])
    unique = {tuple(r) for r in found}
    if len(unique) != 1:
        raise SystemExit(f"expected one list of {n} landmark indices in the wasm, found {len(unique)}")
    return list(unique.pop())


def main(model_path: str, wasm_path: str, out: str) -> None:
    buf = open(model_path, "rb").read()
    g = tflite.Model.GetRootAsModel(buf, 0).Subgraphs(0)
    inp = g.Tensors(g.Inputs(0)).ShapeAsNumpy()
    outp = g.Tensors(g.Outputs(0)).ShapeAsNumpy()
    names = labels(buf, int(outp[-1]))
    points = input_points(open(wasm_path, "rb").read(), int(inp[1]))
    with open(out, "w") as f:
        json.dump({"labels": names, "points": points}, f)
    print(f"[models] {out}: {len(names)} labels, {len(points)} input points")


if __name__ == "__main__":
    main(*sys.argv[1:4])
