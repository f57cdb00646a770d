/**
 * The head an auto-rig works on: the mesh the user picks from a loaded file (all its primitives
 * together), its vertices as drawn in bind pose in the scene's space, its triangles, and for each
 * vertex the inverse of the map from its own (bind) space to the scene's, so displacements found
 * in the scene's space are written back as the mesh's own morph deltas. The file's other meshes
 * named as eyes, teeth or tongue are found too: the rig drives them rigidly.
 *
 * @example
 * const choices = headChoices(gltf.scene);          // one per glTF mesh, the likeliest head first
 * const head = headMesh(gltf.scene, choices[0].meshes);
 * head.positions; head.triangles; head.toBind;
 */
import * as THREE from 'three';

export interface HeadChoice {
  name: string;
  meshes: THREE.Mesh[];
  vertices: number;
}

export interface HeadPrimitive {
  mesh: THREE.Mesh;
  /** First vertex of this primitive in the head's concatenated vertices. */
  offset: number;
  count: number;
}

export interface HeadMesh {
  primitives: HeadPrimitive[];
  /** Drawn positions (x y z per vertex, scene space, bind pose). */
  positions: Float32Array;
  triangles: Uint32Array;
  /** Per vertex, the 3×3 (column-major) map from scene-space displacements to the mesh's own. */
  toBind: Float32Array;
}

const INNER = /eye|teeth|tooth|tongue/i;

/** The file's meshes that could be the head, grouped by glTF mesh, the likeliest first (by name, then size). */
export function headChoices(root: THREE.Object3D, meshOf: (m: THREE.Mesh) => string = (m) => (m.parent && (m.parent as THREE.Group).isGroup && m.parent.children.every((c) => (c as THREE.Mesh).isMesh) ? m.parent.uuid : m.uuid)): HeadChoice[] {
  const groups = new Map<string, HeadChoice>();
  root.traverse((o) => {
    const m = o as THREE.Mesh;
    if (!m.isMesh || !m.geometry?.attributes.position) return;
    const key = meshOf(m);
    const name = (m.parent && key === m.parent.uuid ? m.parent.name : m.name) || 'unnamed mesh';
    if (!groups.has(key)) groups.set(key, { name, meshes: [], vertices: 0 });
    const g = groups.get(key)!;
    g.meshes.push(m);
    g.vertices += m.geometry.attributes.position.count;
  });
  const score = (c: HeadChoice) => (/head|face/i.test(c.name) && !INNER.test(c.name) ? 1e9 : 0) - (INNER.test(c.name) || /hair|lash|brow/i.test(c.name) ? 1e9 : 0) + c.vertices;
  return [...groups.values()].sort((a, b) => score(b) - score(a));
}

/** The matrix taking mesh `m`'s vertex `i` from its bind space to the scene's (skin included). */
function vertexMatrix(m: THREE.Mesh, i: number, out: THREE.Matrix4, tmp: THREE.Matrix4): THREE.Matrix4 {
  out.copy(m.matrixWorld);
  const s = m as THREE.SkinnedMesh;
  if (!s.isSkinnedMesh || !s.skeleton) return out;
  const idx = s.geometry.attributes.skinIndex, wt = s.geometry.attributes.skinWeight;
  const blend = new THREE.Matrix4().set(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
  const e = blend.elements;
  for (let k = 0; k < 4; k++) {
    const w = wt.getComponent(i, k);
    if (!w) continue;
    tmp.fromArray(s.skeleton.boneMatrices!, idx.getComponent(i, k) * 16);
    for (let j = 0; j < 16; j++) e[j] += w * tmp.elements[j];
  }
  return out.multiply(s.bindMatrixInverse).multiply(blend).multiply(s.bindMatrix);
}

/** The picked meshes as one head, in bind pose (skeletons are put back in their bind pose). */
export function headMesh(root: THREE.Object3D, meshes: THREE.Mesh[]): HeadMesh {
  for (const m of meshes) (m as THREE.SkinnedMesh).skeleton?.pose();
  root.updateMatrixWorld(true);
  for (const m of meshes) (m as THREE.SkinnedMesh).skeleton?.update();
  const total = meshes.reduce((n, m) => n + m.geometry.attributes.position.count, 0);
  const positions = new Float32Array(total * 3), toBind = new Float32Array(total * 9);
  const tris: number[] = [];
  const primitives: HeadPrimitive[] = [];
  const M = new THREE.Matrix4(), tmp = new THREE.Matrix4(), L = new THREE.Matrix3(), v = new THREE.Vector3();
  let offset = 0;
  for (const m of meshes) {
    const g = m.geometry, p = g.attributes.position, count = p.count;
    for (let i = 0; i < count; i++) {
      vertexMatrix(m, i, M, tmp);
      v.fromBufferAttribute(p, i).applyMatrix4(M);
      positions.set([v.x, v.y, v.z], (offset + i) * 3);
      L.setFromMatrix4(M);
      if (Math.abs(L.determinant()) > 1e-30) L.invert(); else L.identity();
      toBind.set(L.elements, (offset + i) * 9);
    }
    const idx = g.index ? (g.index.array as ArrayLike<number>) : Array.from({ length: count }, (_, i) => i);
    const draw = g.drawRange, start = Math.max(0, draw.start), end = Math.min(idx.length, draw.count === Infinity ? idx.length : start + draw.count);
    for (let t = start; t + 2 < end; t += 3) tris.push(idx[t] + offset, idx[t + 1] + offset, idx[t + 2] + offset);
    primitives.push({ mesh: m, offset, count });
    offset += count;
  }
  return { primitives, positions, triangles: Uint32Array.from(tris), toBind };
}

/** A scene-space displacement (x y z per head vertex) as each primitive's own morph delta. */
export function bindDeltas(head: HeadMesh, delta: Float32Array): Float32Array[] {
  return head.primitives.map((p) => {
    const out = new Float32Array(p.count * 3);
    for (let i = 0; i < p.count; i++) {
      const k = (p.offset + i) * 9, d = (p.offset + i) * 3, m = head.toBind;
      const x = delta[d], y = delta[d + 1], z = delta[d + 2];
      out[i * 3] = m[k] * x + m[k + 3] * y + m[k + 6] * z;
      out[i * 3 + 1] = m[k + 1] * x + m[k + 4] * y + m[k + 7] * z;
      out[i * 3 + 2] = m[k + 2] * x + m[k + 5] * y + m[k + 8] * z;
    }
    return out;
  });
}

/** The file's eye, teeth and tongue meshes (by name), apart from the head's own. */
export function innerMeshes(root: THREE.Object3D, head: HeadMesh): { eyes: THREE.Mesh[]; teeth: THREE.Mesh[]; tongue: THREE.Mesh[] } {
  const own = new Set(head.primitives.map((p) => p.mesh));
  const out = { eyes: [] as THREE.Mesh[], teeth: [] as THREE.Mesh[], tongue: [] as THREE.Mesh[] };
  root.traverse((o) => {
    const m = o as THREE.Mesh;
    if (!m.isMesh || own.has(m)) return;
    const name = `${m.name} ${m.parent?.name ?? ''}`;
    if (/eye/i.test(name) && !/lash|brow|lid|shadow/i.test(name)) out.eyes.push(m);
    else if (/teeth|tooth/i.test(name)) out.teeth.push(m);
    else if (/tongue/i.test(name)) out.tongue.push(m);
  });
  return out;
}

/** Each mesh's own targets, read the first time they are asked for (before the auto-rig replaces them). */
const own = new WeakMap<THREE.Mesh, Map<string, Float32Array>>();

/**
 * A mesh's own morph targets as the file has them: relative deltas in the mesh's bind space, by
 * name. Read once per mesh, so they are the file's even after `applyShapes` wrote new targets.
 *
 * @example
 * ownTargets(mesh).get('viseme_aa'); // x y z per vertex
 */
export function ownTargets(mesh: THREE.Mesh): Map<string, Float32Array> {
  let out = own.get(mesh);
  if (out) return out;
  out = new Map();
  const g = mesh.geometry, base = g.attributes.position;
  for (const [name, i] of Object.entries(mesh.morphTargetDictionary ?? {})) {
    const a = g.morphAttributes.position?.[i];
    if (!a) continue;
    const d = new Float32Array(a.count * 3);
    for (let k = 0; k < a.count; k++) for (let c = 0; c < 3; c++) d[k * 3 + c] = a.getComponent(k, c) - (g.morphTargetsRelative ? 0 : base.getComponent(k, c));
    out.set(name, d);
  }
  own.set(mesh, out);
  return out;
}

/**
 * The head's own morph targets (`ownTargets` of its meshes) as scene-space displacements per head
 * vertex, by name: a primitive without a target of that name contributes zeros.
 *
 * @example
 * const shapes = sceneDeltas(head); shapes.get('viseme_aa');
 */
export function sceneDeltas(head: HeadMesh): Map<string, Float32Array> {
  const out = new Map<string, Float32Array>();
  const L = new THREE.Matrix3(), v = new THREE.Vector3();
  for (const p of head.primitives) {
    for (const [name, a] of ownTargets(p.mesh)) {
      if (!out.has(name)) out.set(name, new Float32Array(head.positions.length));
      const d = out.get(name)!;
      for (let k = 0; k < p.count; k++) {
        L.fromArray(head.toBind, (p.offset + k) * 9).invert();
        v.fromArray(a, k * 3).applyMatrix3(L);
        d.set([v.x, v.y, v.z], (p.offset + k) * 3);
      }
    }
  }
  return out;
}
