"""Cuts a .tflite model out of where MediaPipe ships it: @mediapipe/face_mesh's packed asset file (at
the byte ranges its loader declares), or a Face Landmarker bundle (.task, a zip of .tflite files).

Usage: python extract.py <face_mesh package folder | bundle.task> <model.tflite> <out path>
"""
import re, sys, zipfile
from pathlib import Path


def extract(source: Path, name: str) -> bytes:
    if source.is_file():
        with zipfile.ZipFile(source) as z:
            if name not in z.namelist():
                raise SystemExit(f"{name} is not in {source.name} (it holds {', '.join(z.namelist())})")
            return z.read(name)
    loader = (source / "face_mesh_solution_packed_assets_loader.js").read_text()
    m = re.search(r'"filename":\s*"[^"]*/' + re.escape(name) + r'",\s*"start":\s*(\d+),\s*"end":\s*(\d+)', loader)
    if not m:
        raise SystemExit(f"{name} is not listed in the package's loader")
    data = (source / "face_mesh_solution_packed_assets.data").read_bytes()
    return data[int(m.group(1)):int(m.group(2))]


if __name__ == "__main__":
    src, name, out = Path(sys.argv[1]), sys.argv[2], Path(sys.argv[3])
    out.write_bytes(extract(src, name))
