/**
 * Auto-rig a head without targets: landmarks found on a render of it (find-landmarks.ts), a robust
 * similarity of the template onto them (outliers dropped), the registration and transfer in a
 * worker (register-transfer.ts, with progress and cancel), then the shapes in the scene's space:
 * the head's displacements, the file's own eyes turned and lower teeth carried by the template's
 * eye and jaw motion, lids kept out of the eyeballs.
 *
 * @example
 * const head = headMesh(gltf.scene, headChoices(gltf.scene)[0].meshes);
 * const found = await findLandmarks(head, { draw, detect });
 * const rig = await autoRig(template, head, innerMeshes(gltf.scene, head), found.points, { onProgress });
 * applyShapes(rig);   // morph targets on the file's meshes
 */
import * as THREE from 'three';
import { similarityFit, type SimilarityMap, type Surface, type SurfaceLandmarks } from '../core';
import type { HeadMesh } from './head-mesh';
import { correctiveBases, PART, type Template } from './template';
import type { RigInput, RigOutput } from './register-transfer';
import { keepOutsideSphere } from '../core';

export interface AutoRigOptions {
  /** Head vertices this close to the registered template (fraction of its size) move fully (default 0.02). */
  near?: number;
  /** …and none beyond this (default 0.09). */
  far?: number;
  /** Also carry the shapes the naive way, for measuring (default false). */
  naive?: boolean;
  onProgress?: (fraction: number, what: string) => void;
  /** Aborting ends the worker; the promise rejects with an AbortError. */
  signal?: AbortSignal;
}

/** A rigidly driven mesh (an eye, the teeth) and its displacement per shape. */
export interface RigidPart { mesh: THREE.Mesh; deltas: Float32Array[] }

export interface AutoRig {
  head: HeadMesh;
  template: Template;
  /** Template frame → scene. */
  sim: SimilarityMap;
  /** Per landmark, 1 if it steered the fit (0: dropped as an outlier or not on the head). */
  kept: Uint8Array;
  /** The registered template in the scene's space. */
  registered: Float32Array;
  report: RigOutput['report'] & { size: number };
  /** Per template shape, the head's displacement (scene space, x y z per head vertex). */
  deltas: Float32Array[];
  naive: Float32Array[];
  parts: RigidPart[];
  /** The targets personalised from the head's own shapes, when it had some (see personalise-rig.ts). */
  personalised?: { deltas: Float32Array[]; examples: string[]; weights: Record<string, number>[]; mirrored: boolean };
  /** The file's eyeballs as spheres (scene space): no target puts a head vertex inside one. */
  eyes: { center: [number, number, number]; radius: number }[];
  timings: RigOutput['timings'];
}

const apply = (m: SimilarityMap, p: ArrayLike<number>, o = 0): [number, number, number] => {
  const r = m.r, x = p[o], y = p[o + 1], z = p[o + 2];
  return [m.s * (r[0] * x + r[1] * y + r[2] * z) + m.t[0], m.s * (r[3] * x + r[4] * y + r[5] * z) + m.t[1], m.s * (r[6] * x + r[7] * y + r[8] * z) + m.t[2]];
};
/** A scene-space point (at offset `o`) in the template's frame: the inverse of `sim`. */
export const toTemplateFrame = (m: SimilarityMap, p: ArrayLike<number>, o = 0): [number, number, number] => {
  const r = m.r, x = p[o] - m.t[0], y = p[o + 1] - m.t[1], z = p[o + 2] - m.t[2], k = 1 / m.s;
  return [k * (r[0] * x + r[3] * y + r[6] * z), k * (r[1] * x + r[4] * y + r[7] * z), k * (r[2] * x + r[5] * y + r[8] * z)];
};
/** A template-frame displacement in the scene's frame (s R d). */
const rotateScale = (m: SimilarityMap, d: Float32Array): Float32Array => {
  const out = new Float32Array(d.length), r = m.r, s = m.s;
  for (let i = 0; i < d.length; i += 3) {
    const x = d[i], y = d[i + 1], z = d[i + 2];
    out[i] = s * (r[0] * x + r[1] * y + r[2] * z);
    out[i + 1] = s * (r[3] * x + r[4] * y + r[5] * z);
    out[i + 2] = s * (r[6] * x + r[7] * y + r[8] * z);
  }
  return out;
};

/**
 * The similarity placing the template's vertices on the found landmarks, refitted without the
 * landmarks farther than 3× the median residual (three passes).
 */
export function alignTemplate(template: Template, points: Float32Array): { sim: SimilarityMap; kept: Uint8Array; residualMedian: number } {
  const n = points.length / 3, tp = template.surface.positions;
  const kept = new Uint8Array(n);
  for (let i = 0; i < n; i++) kept[i] = Number.isFinite(points[i * 3]) ? 1 : 0;
  const count = kept.reduce((a, b) => a + b, 0);
  if (count < 4) throw new Error('too few landmarks are on the head (at least 4 are needed)');
  const a = tp.subarray(0, n * 3), b = points.map((v) => (Number.isFinite(v) ? v : 0));
  let sim = similarityFit(a, b, kept), med = 0;
  // a handful of hand-placed points are all kept; a network's 468 lose their outliers
  for (let pass = 0; pass < (count >= 20 ? 3 : 0); pass++) {
    const res: number[] = [];
    for (let i = 0; i < n; i++) {
      if (!Number.isFinite(points[i * 3])) { res.push(Infinity); continue; }
      const q = apply(sim, tp, i * 3);
      res.push(Math.hypot(q[0] - points[i * 3], q[1] - points[i * 3 + 1], q[2] - points[i * 3 + 2]));
    }
    med = [...res].filter(Number.isFinite).sort((x, y) => x - y)[Math.floor(res.filter(Number.isFinite).length / 2)];
    for (let i = 0; i < n; i++) kept[i] = res[i] <= 3 * med ? 1 : 0;
    sim = similarityFit(a, b, kept);
  }
  return { sim, kept, residualMedian: med / sim.s };
}

function runWorker(input: RigInput, o: AutoRigOptions): Promise<RigOutput> {
  const worker = new Worker(new URL('./rig-worker.ts', import.meta.url), { type: 'module' });
  return new Promise<RigOutput>((resolve, reject) => {
    const abort = () => { worker.terminate(); reject(new DOMException('auto-rig cancelled', 'AbortError')); };
    if (o.signal?.aborted) return abort();
    o.signal?.addEventListener('abort', abort, { once: true });
    worker.onmessage = (e) => {
      const d = e.data;
      if (d.type === 'progress') o.onProgress?.(d.fraction, d.what);
      else {
        o.signal?.removeEventListener('abort', abort);
        worker.terminate();
        if (d.type === 'done') resolve(d.out); else reject(new Error(d.message));
      }
    };
    worker.onerror = (e) => { worker.terminate(); reject(new Error(e.message || 'the auto-rig worker failed')); };
    worker.postMessage({ input });
  });
}

/** The rigid motion of the template part `part` in one shape (template frame), as a similarity. */
function partMotion(template: Template, part: number, delta: Float32Array, positions = template.parts.positions): SimilarityMap | null {
  const idx: number[] = [];
  template.parts.part.forEach((p, i) => { if (p === part) idx.push(i); });
  if (!idx.some((i) => delta[i * 3] || delta[i * 3 + 1] || delta[i * 3 + 2])) return null;
  const a = new Float32Array(idx.length * 3), b = new Float32Array(idx.length * 3);
  idx.forEach((v, k) => { for (let c = 0; c < 3; c++) { a[k * 3 + c] = positions[v * 3 + c]; b[k * 3 + c] = a[k * 3 + c] + delta[v * 3 + c]; } });
  return similarityFit(a, b);
}

/** Scene-space vertices of a mesh as drawn (bind pose, its node's transform). */
function drawnVertices(m: THREE.Mesh): Float32Array {
  const p = m.geometry.attributes.position, out = new Float32Array(p.count * 3), v = new THREE.Vector3();
  for (let i = 0; i < p.count; i++) { m.getVertexPosition(i, v).applyMatrix4(m.matrixWorld); out.set([v.x, v.y, v.z], i * 3); }
  return out;
}

/**
 * The template's inner parts `which` carried along by the registration: each of their vertices
 * moves as its 6 nearest skin vertices did (inverse-distance weights); the other parts' vertices
 * stay where the template has them. Template frame.
 */
function carryParts(template: Template, registered: Float32Array, size: number, which: number[]): Float32Array {
  const tp = template.surface.positions, pp = template.parts.positions, nSkin = tp.length / 3;
  const out = pp.slice();
  for (let v = 0; v < pp.length / 3; v++) {
    if (!which.includes(template.parts.part[v])) continue;
    const near: [number, number][] = [];
    for (let i = 0; i < nSkin; i++) {
      const d = (tp[i * 3] - pp[v * 3]) ** 2 + (tp[i * 3 + 1] - pp[v * 3 + 1]) ** 2 + (tp[i * 3 + 2] - pp[v * 3 + 2]) ** 2;
      if (near.length < 6 || d < near[near.length - 1][1]) { near.push([i, d]); near.sort((a, b) => a[1] - b[1]); if (near.length > 6) near.pop(); }
    }
    let wsum = 0;
    const acc = [0, 0, 0];
    for (const [i, d] of near) { const w = 1 / (Math.sqrt(d) + 1e-3 * size); wsum += w; for (let c = 0; c < 3; c++) acc[c] += w * (registered[i * 3 + c] - tp[i * 3 + c]); }
    for (let c = 0; c < 3; c++) out[v * 3 + c] = pp[v * 3 + c] + acc[c] / wsum;
  }
  return out;
}

/** A mesh's connected components (by its triangles), as a component id per vertex. */
function components(g: THREE.BufferGeometry): Int32Array {
  const n = g.attributes.position.count, parent = Int32Array.from({ length: n }, (_, i) => i);
  const find = (x: number): number => { while (parent[x] !== x) x = parent[x] = parent[parent[x]]; return x; };
  const idx = g.index?.array;
  if (idx) for (let t = 0; t + 2 < idx.length; t += 3) { parent[find(idx[t])] = find(idx[t + 1]); parent[find(idx[t + 1])] = find(idx[t + 2]); }
  else for (let t = 0; t + 2 < n; t += 3) { parent[find(t)] = find(t + 1); parent[find(t + 1)] = find(t + 2); }
  return parent.map((_, i) => find(i));
}

/**
 * The registration's input in the template's frame: the head moved there by the landmarks'
 * similarity (`alignTemplate`), and the kept landmarks (those `use` accepts) as its targets.
 */
export function registrationInput(template: Template, head: HeadMesh, points: Float32Array, use: (landmark: number) => boolean = () => true): { sim: SimilarityMap; kept: Uint8Array; head: Surface; landmarks: SurfaceLandmarks } {
  const { sim, kept } = alignTemplate(template, points);
  const headT = new Float32Array(head.positions.length);
  for (let i = 0; i < headT.length; i += 3) headT.set(toTemplateFrame(sim, head.positions, i), i);
  const vertex: number[] = [], point: number[] = [];
  kept.forEach((k, i) => { if (k && use(i)) { vertex.push(i); point.push(...toTemplateFrame(sim, points, i * 3)); } });
  return { sim, kept, head: { positions: headT, triangles: head.triangles }, landmarks: { vertex: Uint32Array.from(vertex), point: Float32Array.from(point), weight: new Float32Array(vertex.length).fill(1) } };
}

export async function autoRig(template: Template, head: HeadMesh, inner: { eyes: THREE.Mesh[]; teeth: THREE.Mesh[]; tongue: THREE.Mesh[] }, points: Float32Array, o: AutoRigOptions = {}): Promise<AutoRig> {
  const { sim, kept, head: headT, landmarks } = registrationInput(template, head, points);
  const size = (() => {
    const b = new THREE.Box3().setFromBufferAttribute(new THREE.BufferAttribute(template.surface.positions, 3));
    return b.getSize(new THREE.Vector3()).length();
  })();
  const out = await runWorker({
    template: template.surface,
    shapes: template.shapes.map((s) => s.face),
    bases: correctiveBases(template),
    head: headT,
    landmarks,
    near: (o.near ?? 0.02) * size,
    far: (o.far ?? 0.09) * size,
    naive: o.naive,
  }, o);
  // the mouth's parts where the registration puts them (the teeth pieces and tongues follow them)
  const carried = carryParts(template, out.registered, size, [PART.UpperTeeth, PART.LowerTeeth, PART.Tongue]);
  const registered = new Float32Array(out.registered.length);
  for (let i = 0; i < registered.length; i += 3) registered.set(apply(sim, out.registered, i), i);
  const deltas = out.deltas.map((d) => rotateScale(sim, d));
  const naive = out.naive.map((d) => rotateScale(sim, d));

  // the file's own eyes and teeth, driven rigidly by the template's eye and jaw motion
  const parts: RigidPart[] = [];
  const eyeSpheres: { center: [number, number, number]; radius: number }[] = [];
  for (const eye of inner.eyes) {
    const v = drawnVertices(eye);
    const c = new THREE.Box3().setFromBufferAttribute(new THREE.BufferAttribute(v, 3)).getCenter(new THREE.Vector3());
    const ct = toTemplateFrame(sim, c.toArray());
    const part = ct[0] > 0 ? PART.EyeLeft : PART.EyeRight;
    const radii: number[] = [];
    for (let i = 0; i < v.length; i += 3) radii.push(Math.hypot(v[i] - c.x, v[i + 1] - c.y, v[i + 2] - c.z));
    radii.sort((x, y) => x - y);
    eyeSpheres.push({ center: [c.x, c.y, c.z], radius: radii[Math.floor(radii.length / 2)] });
    parts.push({ mesh: eye, deltas: template.shapes.map((s) => {
      const m = partMotion(template, part, s.parts);
      const d = new Float32Array(v.length);
      if (!m) return d;
      // the template eye's rotation, about this eye's own centre, in the scene's frame
      const q = new THREE.Quaternion().setFromRotationMatrix(new THREE.Matrix4().set(m.r[0], m.r[1], m.r[2], 0, m.r[3], m.r[4], m.r[5], 0, m.r[6], m.r[7], m.r[8], 0, 0, 0, 0, 1));
      const S = new THREE.Matrix4().set(sim.r[0], sim.r[1], sim.r[2], 0, sim.r[3], sim.r[4], sim.r[5], 0, sim.r[6], sim.r[7], sim.r[8], 0, 0, 0, 0, 1);
      const qs = new THREE.Quaternion().setFromRotationMatrix(S).multiply(q).multiply(new THREE.Quaternion().setFromRotationMatrix(S).invert());
      const p = new THREE.Vector3();
      for (let i = 0; i < v.length; i += 3) {
        p.set(v[i] - c.x, v[i + 1] - c.y, v[i + 2] - c.z).applyQuaternion(qs);
        d[i] = p.x + c.x - v[i]; d[i + 1] = p.y + c.y - v[i + 1]; d[i + 2] = p.z + c.z - v[i + 2];
      }
      return d;
    }) });
  }
  // teeth meshes: each connected piece follows rigidly the template's upper or lower teeth, whichever
  // it lies nearer, about that part's carried place (a tongue inside a teeth mesh goes with the
  // jaw); a tongue mesh follows the template's tongue; names saying upper or lower decide for the
  // whole mesh
  const mouthParts = [PART.UpperTeeth, PART.LowerTeeth] as number[];
  // (by the mean distance of the piece's vertices to each part: an arch's centroid lies in the tongue)
  const partVerts = mouthParts.map((p) => { const v: number[] = []; template.parts.part.forEach((q, i) => { if (q === p) v.push(i); }); return v; });
  const partOfPiece = (pts: number[][]) => {
    let best = Infinity, at: number = PART.LowerTeeth;
    partVerts.forEach((vs, k) => {
      if (!vs.length) return;
      let sum = 0;
      for (const c of pts) {
        let m = Infinity;
        for (const v of vs) m = Math.min(m, (carried[v * 3] - c[0]) ** 2 + (carried[v * 3 + 1] - c[1]) ** 2 + (carried[v * 3 + 2] - c[2]) ** 2);
        sum += Math.sqrt(m);
      }
      if (sum / pts.length < best) { best = sum / pts.length; at = mouthParts[k]; }
    });
    return at;
  };
  for (const mesh of [...inner.teeth, ...inner.tongue]) {
    const v = drawnVertices(mesh), n = v.length / 3;
    const named = inner.tongue.includes(mesh) ? PART.Tongue : /upper/i.test(mesh.name) ? PART.UpperTeeth : /lower/i.test(mesh.name) ? PART.LowerTeeth : -1;
    const comp = components(mesh.geometry), partOf = new Int32Array(n);
    const pts = new Map<number, number[][]>();
    for (let i = 0; i < n; i++) (pts.get(comp[i]) ?? pts.set(comp[i], []).get(comp[i])!).push(toTemplateFrame(sim, v, i * 3));
    const pieces = new Map([...pts].map(([k, p]) => [k, named >= 0 ? named : partOfPiece(p)]));
    for (let i = 0; i < n; i++) partOf[i] = pieces.get(comp[i])!;
    parts.push({ mesh, deltas: template.shapes.map((s) => {
      const d = new Float32Array(v.length);
      for (const part of new Set(partOf)) {
        const m = partMotion(template, part, s.parts, carried);
        if (!m) continue;
        for (let i = 0; i < n; i++) {
          if (partOf[i] !== part) continue;
          const q = apply(sim, apply(m, toTemplateFrame(sim, v, i * 3)));
          d[i * 3] = q[0] - v[i * 3]; d[i * 3 + 1] = q[1] - v[i * 3 + 1]; d[i * 3 + 2] = q[2] - v[i * 3 + 2];
        }
      }
      return d;
    }) });
  }
  // lids ride over the eyeballs: nothing a target moves ends inside one
  for (const e of eyeSpheres) for (const d of deltas) keepOutsideSphere(head.positions, d, e.center, e.radius, 0.03 * e.radius);

  return { head, template, sim, kept, registered, report: { ...out.report, fitRms: out.report.fitRms * sim.s, landmarkRms: out.report.landmarkRms * sim.s, size: size * sim.s }, deltas, naive, parts, eyes: eyeSpheres, timings: out.timings };
}
