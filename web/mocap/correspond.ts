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
import { markerRole, type MarkerRole } from './marker-roles';

/** The rig surface markers land on: rest positions (root space), triangles, and where its landmarks are. */
export interface MarkerSurface {
  positions: Float32Array;
  triangles: Uint32Array;
  landmark: Partial<Record<MarkerRole, number>>;
}

export interface Similarity { s: number; r: number[]; t: number[] }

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

/** Umeyama's similarity a → b (3×3 SVD by Jacobi on the cross-covariance's symmetric square). */
export function similarity(a: number[][], b: number[][]): Similarity {
  const n = a.length;
  const ca = [0, 0, 0], cb = [0, 0, 0];
  for (let i = 0; i < n; i++) for (let k = 0; k < 3; k++) { ca[k] += a[i][k] / n; cb[k] += b[i][k] / n; }
  const C = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  let va = 0;
  for (let i = 0; i < n; i++) {
    const da = a[i].map((v, k) => v - ca[k]), db = b[i].map((v, k) => v - cb[k]);
    for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) C[r][c] += (db[r] * da[c]) / n;
    va += (da[0] ** 2 + da[1] ** 2 + da[2] ** 2) / n;
  }
  // polar decomposition by Newton iteration: R = C (CᵀC)^(-1/2), with the determinant made +1
  let R = C.map((row) => [...row]);
  for (let it = 0; it < 50; it++) {
    const inv = inverse3(R);
    if (!inv) break;
    const next = R.map((row, i) => row.map((v, j) => 0.5 * (v + inv[j][i])));
    const d = Math.max(...next.flat().map((v, k) => Math.abs(v - R.flat()[k])));
    R = next;
    if (d < 1e-12) break;
  }
  if (det3(R) < 0) throw new CorrespondenceError('the markers are a mirror image of the rig (left and right labels swapped?)');
  let num = 0;
  for (let i = 0; i < n; i++) {
    const da = a[i].map((v, k) => v - ca[k]), db = b[i].map((v, k) => v - cb[k]);
    const rda = [0, 1, 2].map((r) => R[r][0] * da[0] + R[r][1] * da[1] + R[r][2] * da[2]);
    num += (rda[0] * db[0] + rda[1] * db[1] + rda[2] * db[2]) / n;
  }
  const s = va > 0 ? num / va : 1;
  const r = R.flat();
  const t = [0, 1, 2].map((k) => cb[k] - s * (r[k * 3] * ca[0] + r[k * 3 + 1] * ca[1] + r[k * 3 + 2] * ca[2]));
  return { s, r, t };
}

function det3(m: number[][]) {
  return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}
function inverse3(m: number[][]): number[][] | null {
  const d = det3(m);
  if (!Number.isFinite(d) || Math.abs(d) < 1e-300) return null;
  const [[a, b, c], [e, f, g], [h, i, j]] = m;
  return [[(f * j - g * i) / d, (c * i - b * j) / d, (b * g - c * f) / d], [(g * h - e * j) / d, (a * j - c * h) / d, (c * e - a * g) / d], [(e * i - f * h) / d, (b * h - a * i) / d, (a * f - b * e) / d]];
}

/** The closest point of triangle abc to p, as barycentric weights (Ericson, Real-Time Collision Detection 5.1.5). */
export function closestBary(p: number[], a: number[], b: number[], c: number[]): [number, number, number] {
  const sub = (x: number[], y: number[]) => [x[0] - y[0], x[1] - y[1], x[2] - y[2]];
  const dot = (x: number[], y: number[]) => x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  const ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return [1, 0, 0];
  const bp = sub(p, b), d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return [0, 1, 0];
  const vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) { const v = d1 / (d1 - d3); return [1 - v, v, 0]; }
  const cp = sub(p, c), d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return [0, 0, 1];
  const vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) { const w = d2 / (d2 - d6); return [1 - w, 0, w]; }
  const va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) { const w = (d4 - d3) / (d4 - d3 + (d5 - d6)); return [0, 1 - w, w]; }
  const den = 1 / (va + vb + vc), v = vb * den, w = vc * den;
  return [1 - v - w, v, w];
}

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
