/**
 * Marker → rig correspondence: the take's reference frame is aligned to the rig by a robust
 * similarity fit (scale, rotation, translation) of the markers whose labels name a landmark
 * (`marker-roles.ts`) onto those landmarks, then every marker goes to the closest point of the rig's
 * surface (its triangle and barycentric weights, as the drag pins are).
 *
 * @example
 * const c = correspondMarkers(labels, frame0, valid0, surface);
 * c.points[m];   // { vertices, bary } on the rig
 * c.toRig;       // marker space → rig space
 */
import * as THREE from 'three';
import { similarityFit, type SimilarityMap } from '../core';
import { markerRole, type MarkerRole } from './marker-roles';

/** The rig surface markers land on: rest positions (root space), triangles, and where its landmarks are. */
export interface MarkerSurface {
  positions: Float32Array;
  triangles: Uint32Array;
  landmark: Partial<Record<MarkerRole, number>>;
}

export type Similarity = SimilarityMap;

export interface Correspondence {
  points: { vertices: [number, number, number]; bary: [number, number, number] }[];
  /** Marker space → rig space. */
  toRig: Similarity;
  /** The anchors the fit kept and its RMS residual there (rig units). */
  anchors: string[];
  residual: number;
}

export class CorrespondenceError extends Error {}

export const applySim = (m: Similarity, p: ArrayLike<number>, o = 0): [number, number, number] => {
  const r = m.r, x = p[o], y = p[o + 1], z = p[o + 2];
  return [m.s * (r[0] * x + r[1] * y + r[2] * z) + m.t[0], m.s * (r[3] * x + r[4] * y + r[5] * z) + m.t[1], m.s * (r[6] * x + r[7] * y + r[8] * z) + m.t[2]];
};

/**
 * The similarity a → b (the core's Umeyama fit), refusing point sets that are each other's mirror
 * image (the cross-covariance's determinant is negative: left and right labels swapped), which a
 * rotation cannot map.
 */
export function similarity(a: number[][], b: number[][]): Similarity {
  const n = a.length;
  const ca = [0, 0, 0], cb = [0, 0, 0];
  for (let i = 0; i < n; i++) for (let k = 0; k < 3; k++) { ca[k] += a[i][k] / n; cb[k] += b[i][k] / n; }
  const C = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  for (let i = 0; i < n; i++) for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) C[r][c] += (b[i][r] - cb[r]) * (a[i][c] - ca[c]);
  const det = C[0][0] * (C[1][1] * C[2][2] - C[1][2] * C[2][1]) - C[0][1] * (C[1][0] * C[2][2] - C[1][2] * C[2][0]) + C[0][2] * (C[1][0] * C[2][1] - C[1][1] * C[2][0]);
  if (det < 0) throw new CorrespondenceError('the markers are a mirror image of the rig (left and right labels swapped?)');
  return similarityFit(a.flat(), b.flat());
}

/** The closest point of triangle abc to p, as barycentric weights. */
export function closestBary(p: number[], a: number[], b: number[], c: number[]): [number, number, number] {
  tri.set(va.fromArray(a), vb.fromArray(b), vc.fromArray(c));
  tri.closestPointToPoint(vp.fromArray(p), q);
  if (!tri.getBarycoord(q, w)) return [1, 0, 0]; // a degenerate triangle: its first corner
  return [w.x, w.y, w.z];
}
const tri = new THREE.Triangle(), va = new THREE.Vector3(), vb = new THREE.Vector3(), vc = new THREE.Vector3(), vp = new THREE.Vector3(), q = new THREE.Vector3(), w = new THREE.Vector3();

/** The closest surface point to `p` over every triangle. */
export function closestSurfacePoint(surface: MarkerSurface, p: number[]) {
  const P = surface.positions, T = surface.triangles;
  let best = { vertices: [0, 0, 0] as [number, number, number], bary: [1, 0, 0] as [number, number, number], d: Infinity };
  const at = (i: number) => [P[i * 3], P[i * 3 + 1], P[i * 3 + 2]];
  for (let t = 0; t < T.length; t += 3) {
    const a = at(T[t]), b = at(T[t + 1]), c = at(T[t + 2]);
    const w = closestBary(p, a, b, c);
    const q = [0, 1, 2].map((k) => w[0] * a[k] + w[1] * b[k] + w[2] * c[k]);
    const d = (q[0] - p[0]) ** 2 + (q[1] - p[1]) ** 2 + (q[2] - p[2]) ** 2;
    if (d < best.d) best = { vertices: [T[t], T[t + 1], T[t + 2]], bary: w, d };
  }
  return best;
}

/** Aligns the markers of one frame to the rig and puts each on its surface (see the module comment). */
export function correspondMarkers(labels: string[], frame: Float32Array, valid: Uint8Array, surface: MarkerSurface): Correspondence {
  let pairs = labels.map((l, m) => ({ label: l, m, role: markerRole(l) })).filter((p) => p.role && valid[p.m] && surface.landmark[p.role!] !== undefined);
  if (pairs.length < 4) throw new CorrespondenceError(`only ${pairs.length} of the markers name a landmark this rig has (nose tip, chin, mouth and eye corners, lips, nose bridge, forehead); at least 4 are needed to place the markers on the face`);
  const P = surface.positions;
  const rigPoint = (v: number) => [P[v * 3], P[v * 3 + 1], P[v * 3 + 2]];
  let fit = similarity(pairs.map((p) => Array.from(frame.subarray(p.m * 3, p.m * 3 + 3))), pairs.map((p) => rigPoint(surface.landmark[p.role!]!)));
  // robust: anchors far off the fit (a marker placed off its landmark) are dropped, then refit
  for (let round = 0; round < 2 && pairs.length > 5; round++) {
    const res = pairs.map((p) => { const q = applySim(fit, frame, p.m * 3), r = rigPoint(surface.landmark[p.role!]!); return Math.hypot(q[0] - r[0], q[1] - r[1], q[2] - r[2]); });
    const med = [...res].sort((a, b) => a - b)[Math.floor(res.length / 2)];
    const keep = pairs.filter((_, i) => res[i] <= 2.5 * med);
    if (keep.length === pairs.length || keep.length < 4) break;
    pairs = keep;
    fit = similarity(pairs.map((p) => Array.from(frame.subarray(p.m * 3, p.m * 3 + 3))), pairs.map((p) => rigPoint(surface.landmark[p.role!]!)));
  }
  // refine on the whole surface: each marker to its closest surface point, the similarity refitted
  // to all of them (the anchors only start it: markers sit near, not on, the landmarks)
  const seen = labels.map((_, m) => m).filter((m) => valid[m]);
  for (let it = 0; it < 8; it++) {
    const from = seen.map((m) => Array.from(frame.subarray(m * 3, m * 3 + 3)));
    const to = seen.map((m) => { const c = closestSurfacePoint(surface, applySim(fit, frame, m * 3)); const [a, b, c2] = c.vertices.map(rigPoint); return [0, 1, 2].map((k) => c.bary[0] * a[k] + c.bary[1] * b[k] + c.bary[2] * c2[k]); });
    const next = similarity(from, to);
    const moved = Math.abs(next.s - fit.s) + next.r.reduce((d, v, k) => d + Math.abs(v - fit.r[k]), 0);
    fit = next;
    if (moved < 1e-7) break;
  }
  let sq = 0;
  for (const p of pairs) { const q = applySim(fit, frame, p.m * 3), r = rigPoint(surface.landmark[p.role!]!); sq += (q[0] - r[0]) ** 2 + (q[1] - r[1]) ** 2 + (q[2] - r[2]) ** 2; }
  const points = labels.map((_, m) => {
    const q = applySim(fit, frame, m * 3);
    const c = closestSurfacePoint(surface, q);
    return { vertices: c.vertices, bary: c.bary };
  });
  return { points, toRig: fit, anchors: pairs.map((p) => p.label), residual: Math.sqrt(sq / pairs.length) };
}
