"""Cuts the .tflite models out of @mediapipe/face_mesh's packed asset file, at the byte ranges its loader declares."""
import json, re, sys
from pathlib import Path

def extract(pkg: Path, name: str) -> bytes:
    loader = (pkg / "face_mesh_solution_packed_assets_loader.js").read_text()
    m = re.search(r'"filename":\s*"[^"]*/' + re.escape(name) + r'",\s*"start":\s*(\d+),\s*"end":\s*(\d+)', loader)
    if not m:
        raise SystemExit(f"{name} is not listed in the package's loader")
    data = (pkg / "face_mesh_solution_packed_assets.data").read_bytes()
    return data[int(m.group(1)):int(m.group(2))]

if __name__ == "__main__":
    pkg, name, out = Path(sys.argv[1]), sys.argv[2], Path(sys.argv[3])
    out.write_bytes(extract(pkg, name))
