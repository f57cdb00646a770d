/**
 * Mirrored examples for personalisation: on a symmetric head, an example expression flipped across
 * the face's plane of symmetry is an example of the mirrored expression (a sculpted smile on the
 * left is also one on the right), so every example given counts twice. The plane is the template's
 * mid-plane (x = 0 in its frame, placed by the landmarks to within a few degrees) refined on the
 * head's own vertices as in ICP: each vertex is paired with the one nearest its mirror image, and
 * the plane refitted to the pairs. A head without that symmetry (a scan with a lopsided face, one
 * with hair over one eye) gets none.
 *
 * @example
 * const sym = headSymmetry(rig);
 * const images = sym ? mirroredExamples(sym, targetNames, examples, weights) : null;
 */
import { mirrorMap, similarityFit } from '../core';
import { otherSide } from '../edit/ops/side-names';
import type { AutoRig } from './auto-rig';

export interface HeadSymmetry {
  /** Per head vertex, the vertex nearest its mirror image (−1: none near). */
  twin: Int32Array;
  /** The plane of symmetry in the scene's space: unit normal n and offset d (n·p = d). */
  normal: [number, number, number];
  offset: number;
  /** Share of the head's vertices paired within `tolerance` of their mirror image. */
  paired: number;
}

export interface HeadSymmetryOptions {
  /** A vertex pairs with one this close to its mirror image, as a share of the face's size (default 0.005). */
  tolerance?: number;
  /** The head counts as symmetric when at least this share of its vertices pair (default 0.9). */
  minPaired?: number;
}

/** The head's plane of symmetry and vertex pairing, or null when the head is not symmetric (see `HeadSymmetryOptions`). */
export function headSymmetry(rig: Pick<AutoRig, 'head' | 'sim' | 'report'>, o: HeadSymmetryOptions = {}): HeadSymmetry | null {
  const tol = (o.tolerance ?? 0.005) * rig.report.size, minPaired = o.minPaired ?? 0.9;
  const p = rig.head.positions, nv = p.length / 3;
  const r = rig.sim.r, t = rig.sim.t;
  // the template's x = 0 in the scene: normal R e_x through the template's origin
  let n: [number, number, number] = [r[0], r[3], r[6]];
  let d = n[0] * t[0] + n[1] * t[1] + n[2] * t[2];
  // coarse to fine, as in ICP: pair each vertex with the one nearest its mirror image, fit the
  // rigid motion T taking the mirror images onto their pairs, and take T∘mirror's plane; the
  // coarse rounds on an even subsample of at most SAMPLE vertices (the loose pairing is costly)
  const step = Math.max(1, Math.ceil(nv / SAMPLE));
  const sample = new Float32Array(Math.ceil(nv / step) * 3);
  for (let v = 0, i = 0; v < nv; v += step, i += 3) sample.set(p.subarray(v * 3, v * 3 + 3), i);
  for (const k of [30, 16, 8, 4]) [n, d] = refinePlane(sample, n, d, k * tol) ?? [n, d];
  for (const k of [2, 1]) [n, d] = refinePlane(p, n, d, k * tol) ?? [n, d];
  const twin = pairAcross(p, n, d, tol);
  let paired = 0;
  for (let v = 0; v < nv; v++) if (twin[v] >= 0) paired++;
  if (paired < minPaired * nv) return null;
  // the vertices left without a twin at the tight tolerance take the nearest within a loose one
  const loose = pairAcross(p, n, d, 6 * tol);
  for (let v = 0; v < nv; v++) if (twin[v] < 0) twin[v] = loose[v];
  return { twin, normal: n, offset: d, paired: paired / nv };
}

/** At most this many vertices place the plane in the coarse rounds. */
const SAMPLE = 4000;

/** One round of the plane's ICP (see `headSymmetry`): the plane n·p = d refitted to the pairs found within `tol`, or null with too few. */
function refinePlane(p: Float32Array, n: [number, number, number], d: number, tol: number): [[number, number, number], number] | null {
  const twin = pairAcross(p, n, d, tol), nv = p.length / 3;
  // the paired vertices, their mirror images and their pairs
  const o: number[] = [], a: number[] = [], b: number[] = [];
  for (let v = 0; v < nv; v++) {
    const q = twin[v];
    if (q < 0) continue;
    const x = p[v * 3], y = p[v * 3 + 1], z = p[v * 3 + 2], h = 2 * (n[0] * x + n[1] * y + n[2] * z - d);
    o.push(x, y, z);
    a.push(x - h * n[0], y - h * n[1], z - h * n[2]);
    b.push(p[q * 3], p[q * 3 + 1], p[q * 3 + 2]);
  }
  if (a.length < 9) return null;
  const T = rigidFit(a, b);
  // T∘mirror = R (I − 2nnᵀ) x + t: its linear part L is a reflection I − 2n'n'ᵀ, so I − L = 2n'n'ᵀ
  const L = (i: number, j: number) => { let sum = 0; for (let c = 0; c < 3; c++) sum += T.r[i * 3 + c] * ((c === j ? 1 : 0) - 2 * n[c] * n[j]); return sum; };
  const cols = [0, 1, 2].map((j) => [0, 1, 2].map((i) => (i === j ? 1 : 0) - L(i, j)));
  const col = cols.reduce((best, c) => (Math.hypot(...c) > Math.hypot(...best) ? c : best));
  const len = Math.hypot(...col);
  if (!(len > 0)) return null;
  let next: [number, number, number] = [col[0] / len, col[1] / len, col[2] / len];
  if (next[0] * n[0] + next[1] * n[1] + next[2] * n[2] < 0) next = [-next[0], -next[1], -next[2]];
  // a point and its image under T∘mirror straddle the plane: their midpoint lies on it
  let sum = 0;
  for (let i = 0; i < a.length; i += 3) {
    const img = apply3(T, a[i], a[i + 1], a[i + 2]);
    sum += (next[0] * (o[i] + img[0]) + next[1] * (o[i + 1] + img[1]) + next[2] * (o[i + 2] + img[2])) / 2;
  }
  return [next, sum / (a.length / 3)];
}

/** The rotation and translation taking points `a` onto `b` (the core's Umeyama fit, its scale left out). */
function rigidFit(a: number[], b: number[]): { r: number[]; t: number[] } {
  const m = similarityFit(a, b);
  // with the scale fixed at 1, the best translation is the centroids' difference after rotating
  const ca = [0, 0, 0], cb = [0, 0, 0], n = a.length / 3;
  for (let i = 0; i < a.length; i += 3) for (let c = 0; c < 3; c++) { ca[c] += a[i + c] / n; cb[c] += b[i + c] / n; }
  const rc = [0, 1, 2].map((i) => m.r[i * 3] * ca[0] + m.r[i * 3 + 1] * ca[1] + m.r[i * 3 + 2] * ca[2]);
  return { r: m.r, t: [cb[0] - rc[0], cb[1] - rc[1], cb[2] - rc[2]] };
}

const apply3 = (T: { r: number[]; t: number[] }, x: number, y: number, z: number): [number, number, number] =>
  [T.r[0] * x + T.r[1] * y + T.r[2] * z + T.t[0], T.r[3] * x + T.r[4] * y + T.r[5] * z + T.t[1], T.r[6] * x + T.r[7] * y + T.r[8] * z + T.t[2]];

/** Per vertex, the vertex nearest its mirror image across n·p = d within `tol` (the core's x = 0 search, in a frame where the plane is x = 0). */
function pairAcross(p: Float32Array, n: [number, number, number], d: number, tol: number): Int32Array {
  // a Householder reflection takes n to e_x; with the plane moved to the origin, the plane is x = 0
  const u = [n[0] - 1, n[1], n[2]], uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const q = new Float32Array(p.length);
  for (let i = 0; i < p.length; i += 3) {
    const x = p[i] - d * n[0], y = p[i + 1] - d * n[1], z = p[i + 2] - d * n[2];
    const k = uu > 1e-12 ? (2 * (u[0] * x + u[1] * y + u[2] * z)) / uu : 0;
    q[i] = x - k * u[0]; q[i + 1] = y - k * u[1]; q[i + 2] = z - k * u[2];
  }
  return mirrorMap(q, tol).twin;
}

/** `delta` (x y z per head vertex) flipped across the plane: each vertex takes its twin's motion, reflected (no twin: no motion). */
export function mirrorDelta(sym: HeadSymmetry, delta: Float32Array): Float32Array {
  const out = new Float32Array(delta.length), [a, b, c] = sym.normal;
  sym.twin.forEach((q, v) => {
    if (q < 0) return;
    const x = delta[q * 3], y = delta[q * 3 + 1], z = delta[q * 3 + 2], k = 2 * (a * x + b * y + c * z);
    out[v * 3] = x - k * a; out[v * 3 + 1] = y - k * b; out[v * 3 + 2] = z - k * c;
  });
  return out;
}

/**
 * The mirror images of the examples and their weight rows (one weight per name in `names`): each
 * delta flipped, each weight moved to the other side's target (`mouthSmileLeft` ↔
 * `mouthSmileRight`; a target without a side keeps its own).
 *
 * @example
 * const images = mirroredExamples(sym, names, [smileLeft], [weights]); // images.examples[0]: a right smile
 */
export function mirroredExamples(sym: HeadSymmetry, names: string[], examples: Float32Array[], weights: Float64Array[]): { examples: Float32Array[]; weights: Float64Array[] } {
  const other = names.map((nm) => { const o = otherSide(nm); const i = o ? names.indexOf(o) : -1; return i >= 0 ? i : names.indexOf(nm); });
  return {
    examples: examples.map((e) => mirrorDelta(sym, e)),
    weights: weights.map((w) => { const m = new Float64Array(w.length); other.forEach((j, i) => { m[j] = w[i]; }); return m; }),
  };
}
