/**
 * Reads MediaPipe's canonical face (468 vertices, the face-landmark network's output order) out of
 * the `@mediapipe/face_mesh` package's packed asset file.
 *
 * The asset `geometry_pipeline_metadata_landmarks.binarypb` is a protobuf:
 *   1 canonical_mesh { 1 vertex_type, 2 primitive_type, 3 vertex_buffer: repeated float (x y z u v),
 *                      4 index_buffer: repeated uint32 }
 *   2 procrustes_landmark_basis { 1 landmark_id: uint32, 2 weight: float }   (repeated)
 * Repeated fields are not packed (one tag per value), but packed encoding is accepted too.
 *
 * @example
 * const face = parseCanonicalFace(bytes);
 * face.positions.length === 468 * 3; face.indices.length === 898 * 3;
 */
export interface CanonicalFace {
  /** x y z per vertex, centimetres, y up, +z towards the viewer. */
  positions: Float32Array;
  /** u v per vertex. */
  uvs: Float32Array;
  /** Triangle list. */
  indices: Uint32Array;
  /** The 33-point rigid basis MediaPipe uses for head pose: landmark ids and weights. */
  procrustes: { id: number; weight: number }[];
}

class Reader {
  pos = 0;
  constructor(readonly buf: Uint8Array, readonly view = new DataView(buf.buffer, buf.byteOffset, buf.byteLength)) {}
  get done() { return this.pos >= this.buf.length; }
  varint(): number {
    let result = 0, shift = 0, b: number;
    do {
      if (this.pos >= this.buf.length) throw new Error('protobuf: truncated varint');
      b = this.buf[this.pos++];
      result += (b & 0x7f) * 2 ** shift;
      shift += 7;
    } while (b & 0x80);
    return result;
  }
  float(): number { const v = this.view.getFloat32(this.pos, true); this.pos += 4; return v; }
  bytes(): Uint8Array { const n = this.varint(); const s = this.buf.subarray(this.pos, this.pos + n); this.pos += n; return s; }
  skip(wire: number) {
    if (wire === 0) this.varint();
    else if (wire === 1) this.pos += 8;
    else if (wire === 2) this.bytes();
    else if (wire === 5) this.pos += 4;
    else throw new Error(`protobuf: unsupported wire type ${wire}`);
  }
}

function parseMesh(buf: Uint8Array) {
  const r = new Reader(buf);
  const verts: number[] = [];
  const idx: number[] = [];
  while (!r.done) {
    const tag = r.varint(), field = Math.floor(tag / 8), wire = tag & 7;
    if (field === 3 && wire === 5) verts.push(r.float());
    else if (field === 3 && wire === 2) { const s = new Reader(r.bytes()); while (!s.done) verts.push(s.float()); }
    else if (field === 4 && wire === 0) idx.push(r.varint());
    else if (field === 4 && wire === 2) { const s = new Reader(r.bytes()); while (!s.done) idx.push(s.varint()); }
    else r.skip(wire);
  }
  return { verts, idx };
}

/** Parses the binarypb bytes themselves. */
export function parseCanonicalFace(buf: Uint8Array): CanonicalFace {
  const r = new Reader(buf);
  let mesh: ReturnType<typeof parseMesh> | null = null;
  const procrustes: { id: number; weight: number }[] = [];
  while (!r.done) {
    const tag = r.varint(), field = Math.floor(tag / 8), wire = tag & 7;
    if (field === 1 && wire === 2) mesh = parseMesh(r.bytes());
    else if (field === 2 && wire === 2) {
      const s = new Reader(r.bytes());
      let id = 0, weight = 0;
      while (!s.done) {
        const t = s.varint(), f = Math.floor(t / 8), w = t & 7;
        if (f === 1 && w === 0) id = s.varint();
        else if (f === 2 && w === 5) weight = s.float();
        else s.skip(w);
      }
      procrustes.push({ id, weight });
    } else r.skip(wire);
  }
  if (!mesh) throw new Error('canonical face: no canonical_mesh in metadata');
  const n = mesh.verts.length / 5;
  if (!Number.isInteger(n)) throw new Error('canonical face: vertex buffer is not x y z u v');
  const positions = new Float32Array(n * 3), uvs = new Float32Array(n * 2);
  for (let i = 0; i < n; i++) {
    positions.set(mesh.verts.slice(i * 5, i * 5 + 3), i * 3);
    uvs.set(mesh.verts.slice(i * 5 + 3, i * 5 + 5), i * 2);
  }
  return { positions, uvs, indices: Uint32Array.from(mesh.idx), procrustes };
}

/**
 * Finds the metadata inside the package's packed asset file, using the byte range the package's
 * loader script declares for it.
 *
 * @example
 * const face = canonicalFaceFromPackage(loaderJsText, packedDataBytes);
 */
export function canonicalFaceFromPackage(loaderJs: string, packed: Uint8Array): CanonicalFace {
  const m = /"filename":\s*"[^"]*geometry_pipeline_metadata_landmarks\.binarypb",\s*"start":\s*(\d+),\s*"end":\s*(\d+)/.exec(loaderJs);
  if (!m) throw new Error('canonical face: geometry_pipeline_metadata_landmarks.binarypb not listed in the loader');
  return parseCanonicalFace(packed.subarray(Number(m[1]), Number(m[2])));
}
