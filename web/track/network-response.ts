/**
 * How much of each landmark's true motion the landmark network reports: a gain per landmark for
 * x, y and one for depth, learnt from rendered faces at known weights (the closed-loop harness on
 * faces other than the one it is judged on; `tools/models/learn-network-response.mjs`). The
 * network moves the chin and jaw line about 0.4 as far as the face does, the lips about half as
 * far, the eyes nearly all the way; fitted with the rig's own shapes, the missing chin motion made
 * an opening mouth read as half a jawOpen plus mouthLowerDown and jawForward. The tracker fits
 * with each target's shape as the network would report it: the rig's shape scaled landmark by
 * landmark, and for jawOpen a whole shape learnt the same way (`responseColumns`), because the
 * network also lifts the upper face as the mouth opens.
 *
 * @example
 * const fitted = withNetworkResponse(basis, NETWORK_RESPONSE.attention); // the tracker's basis
 * const gains = responseGains(deltas, truths, basis.basis, targets);    // learning it
 */
import type { FaceFitBasis } from '../core';
import learnt from './network-response.json';

/** The learnt gains per landmark network: 3 per landmark of the 468 (x and y share one, then depth). */
export const NETWORK_RESPONSE: Record<'attention' | 'mesh', readonly number[]> = { attention: learnt.attention, mesh: learnt.mesh };

/**
 * Whole tracking shapes learnt per landmark network, for the targets whose motion the network
 * reports in a shape of its own rather than the rig's scaled (`responseColumns`): jawOpen, where
 * the network also lifts the upper face, which the rig's shape read as eyeSquint, eyeWide and
 * brow targets. 3 per landmark of the tracking basis (the 468, then the 2 pupils).
 */
export const RESPONSE_COLUMNS: Record<'attention' | 'mesh', Readonly<Record<string, readonly number[]>>> = learnt.columns;

/**
 * `shapes` (per target, `rows` each) with every row r scaled by `gains[r]` (rows past the gains,
 * such as the pupils, as they are). A copy.
 *
 * @example
 * const prior = scaledRows(rig.basis, rows, gains); // the tracking shapes the gains give
 */
export function scaledRows(shapes: Float32Array, rows: number, gains: ArrayLike<number>): Float32Array {
  const out = shapes.slice();
  const n = Math.min(rows, gains.length);
  for (let o = 0; o < out.length; o += rows) for (let r = 0; r < n; r++) out[o + r] *= gains[r];
  return out;
}

/**
 * `basis` with every target's motion at landmark i scaled by `gains` (3 per landmark; landmarks
 * past the gains, such as the pupils, keep the rig's motion). A copy; `basis` is not changed.
 */
export function withNetworkResponse(basis: FaceFitBasis, gains: ArrayLike<number>): FaceFitBasis {
  return { ...basis, basis: scaledRows(basis.basis, basis.neutral.length, gains) };
}

/**
 * `basis` with the named targets' shapes replaced by `columns` (3 per landmark; rows past a
 * column, such as the pupils, keep the basis's). A copy; `basis` is not changed.
 *
 * @example
 * const fitted = withResponseColumns(withNetworkResponse(basis, gains), RESPONSE_COLUMNS.attention);
 */
export function withResponseColumns(basis: FaceFitBasis, columns: Readonly<Record<string, ArrayLike<number>>>): FaceFitBasis {
  return { ...basis, basis: replacedColumns(basis.basis, basis.neutral.length, basis.names, columns) };
}

/**
 * `shapes` (per target of `names`, `rows` each) with the named targets' shapes replaced by
 * `columns` (rows past a column keep the shape's; unknown names are ignored). A copy.
 *
 * @example
 * const tracking = replacedColumns(scaledRows(rig.basis, rows, gains), rows, names, columns);
 */
export function replacedColumns(shapes: Float32Array, rows: number, names: readonly string[], columns: Readonly<Record<string, ArrayLike<number>>>): Float32Array {
  const out = shapes.slice();
  for (const [name, c] of Object.entries(columns)) {
    const k = names.indexOf(name);
    if (k >= 0) for (let r = 0; r < Math.min(rows, c.length); r++) out[k * rows + r] = c[r];
  }
  return out;
}

export interface ResponseGainOptions {
  /**
   * Prior weight towards a gain of 1 (default 1), in units of the median landmark's evidence: a
   * landmark that the frames barely moved keeps a gain near 1.
   */
  prior?: number;
  /** Landmarks to learn (default 468: the mesh; the pupils are the irises' own). */
  landmarks?: number;
}

/**
 * Learns the gains from frames where the true weights are known: `deltas[f]` is what the fit saw
 * in frame f (the landmarks in the rig's frame less the neutral, 3 per landmark), `truths[f]` the
 * frame's true weights of `targets` (indices into `basis`, the rig's shapes, 3 per landmark per
 * target). Per landmark, the least-squares gain of the seen motion on the true motion, x and y
 * together and depth on its own, shrunk towards 1 by `prior`.
 *
 * @example
 * const gains = responseGains(trace.map((t) => t.delta), trace.map((t) => t.truth), rig.basis, targets);
 */
export function responseGains(deltas: ArrayLike<number>[], truths: ArrayLike<number>[], basis: Float32Array, targets: number[], o: ResponseGainOptions = {}): Float32Array {
  const n = o.landmarks ?? 468, prior = o.prior ?? 1;
  const rows = deltas.length ? deltas[0].length : n * 3;
  const num = new Float64Array(n * 2), den = new Float64Array(n * 2);
  const p = new Float64Array(n * 3);
  deltas.forEach((d, f) => {
    p.fill(0);
    targets.forEach((k, j) => { const w = truths[f][j]; if (w) for (let r = 0; r < n * 3; r++) p[r] += w * basis[k * rows + r]; });
    for (let i = 0; i < n; i++) for (let a = 0; a < 3; a++) {
      const r = i * 3 + a, g = i * 2 + (a < 2 ? 0 : 1);
      num[g] += d[r] * p[r];
      den[g] += p[r] * p[r];
    }
  });
  const median = (v: number[]) => { const s = v.filter((x) => x > 0).sort((x, y) => x - y); return s.length ? s[s.length >> 1] : 1; };
  const sXY = prior * median(Array.from({ length: n }, (_, i) => den[i * 2])), sZ = prior * median(Array.from({ length: n }, (_, i) => den[i * 2 + 1]));
  const gains = new Float32Array(n * 3);
  for (let i = 0; i < n; i++) {
    const xy = (num[i * 2] + sXY) / (den[i * 2] + sXY), z = (num[i * 2 + 1] + sZ) / (den[i * 2 + 1] + sZ);
    gains.set([xy, xy, z], i * 3);
  }
  return gains;
}

export interface ResponseColumnOptions {
  /**
   * Prior weight towards `prior`'s shapes (default 0.15), in units of the median target's evidence
   * (its Σ w² over the frames): a target the frames barely used keeps the prior's shape.
   */
  strength?: number;
  /** Landmarks to learn (default 468, the mesh; rows past them, such as the pupils, keep the prior's). */
  landmarks?: number;
  /** Landmarks that keep the prior's shape whatever the frames show (default none). */
  keep?: readonly number[];
}

/**
 * Learns whole tracking shapes for the targets named in `learn` from frames where the true weights are
 * known (as `responseGains`: `deltas[f]` what the fit saw, `truths[f]` the true weights of
 * `targets`): the ridge regression of the seen motion on every target's weight at once (so
 * co-active targets are told apart), shrunk towards `prior` (the tracking basis, 3 per landmark
 * per target, in the basis's target order); landmarks in `o.keep` keep the prior's shape.
 * Returns each learnt target's shape, 3 per landmark (names not among `targets` are left out).
 *
 * @example
 * const { jawOpen } = responseColumns(deltas, truths, withNetworkResponse(rig, gains).basis, targets, ['jawOpen'], names);
 */
export function responseColumns(deltas: ArrayLike<number>[], truths: ArrayLike<number>[], prior: Float32Array, targets: number[], learn: string[], names: string[], o: ResponseColumnOptions = {}): Record<string, Float32Array> {
  const m = targets.length, landmarkRows = (o.landmarks ?? 468) * 3, rows = deltas.length ? deltas[0].length : landmarkRows;
  const learnRows = Math.min(rows, landmarkRows);
  // normal equations: (TᵀT + λI) X = TᵀD + λP, one right-hand side per row
  const tt = new Float64Array(m * m), td = new Float64Array(m * learnRows);
  deltas.forEach((d, f) => {
    const t = truths[f];
    for (let a = 0; a < m; a++) {
      const ta = t[a];
      if (!ta) continue;
      for (let b = 0; b < m; b++) tt[a * m + b] += ta * t[b];
      for (let r = 0; r < learnRows; r++) td[a * learnRows + r] += ta * d[r];
    }
  });
  const diag = Array.from({ length: m }, (_, a) => tt[a * m + a]).filter((x) => x > 0).sort((x, y) => x - y);
  const lambda = (o.strength ?? 0.15) * (diag.length ? diag[diag.length >> 1] : 1);
  for (let a = 0; a < m; a++) {
    tt[a * m + a] += lambda;
    for (let r = 0; r < learnRows; r++) td[a * learnRows + r] += lambda * prior[targets[a] * rows + r];
  }
  // Cholesky of the m×m system, then every row's solve
  const L = new Float64Array(m * m);
  for (let i = 0; i < m; i++) for (let j = 0; j <= i; j++) {
    let v = tt[i * m + j];
    for (let k = 0; k < j; k++) v -= L[i * m + k] * L[j * m + k];
    L[i * m + j] = i === j ? Math.sqrt(v) : v / L[j * m + j];
  }
  // each learnt shape starts as the prior's; kept landmarks' rows are not solved for
  const wanted = learn.map((n) => [n, targets.indexOf(names.indexOf(n))] as const).filter(([, a]) => a >= 0);
  const out: Record<string, Float32Array> = Object.fromEntries(wanted.map(([n, a]) => [n, prior.slice(targets[a] * rows, (targets[a] + 1) * rows)]));
  const kept = new Uint8Array(learnRows);
  for (const i of o.keep ?? []) kept.fill(1, i * 3, Math.min(learnRows, i * 3 + 3));
  const x = new Float64Array(m);
  for (let r = 0; r < learnRows; r++) {
    if (kept[r]) continue;
    for (let i = 0; i < m; i++) { let v = td[i * learnRows + r]; for (let k = 0; k < i; k++) v -= L[i * m + k] * x[k]; x[i] = v / L[i * m + i]; }
    for (let i = m - 1; i >= 0; i--) { let v = x[i]; for (let k = i + 1; k < m; k++) v -= L[k * m + i] * x[k]; x[i] = v / L[i * m + i]; }
    for (const [n, a] of wanted) out[n][r] = x[a];
  }
  return out;
}
