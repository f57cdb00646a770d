/**
 * Learns what web/track/network-response.ts applies: the landmark network's gain per landmark
 * (`responseGains`) and whole tracking shapes for chosen targets (`responseColumns`), from frames
 * where the true weights are known (the closed-loop harness's renders).
 *
 * @example
 * const gains = responseGains(deltas, truths, basis.basis, targets);
 */
import { solveDense } from '../../../web/math/solve-dense';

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
  // every learnt shape starts as the prior's; kept landmarks' rows are not solved for
  const wanted = learn.map((n) => [n, targets.indexOf(names.indexOf(n))] as const).filter(([, a]) => a >= 0);
  const out: Record<string, Float32Array> = Object.fromEntries(wanted.map(([n, a]) => [n, prior.slice(targets[a] * rows, (targets[a] + 1) * rows)]));
  const kept = new Uint8Array(learnRows);
  for (const i of o.keep ?? []) kept.fill(1, i * 3, Math.min(learnRows, i * 3 + 3));
  // one solve for every row at once: X (m × learnRows) overwrites td
  if (!solveDense(tt, td, m, learnRows)) throw new Error('responseColumns: the targets\' weights are degenerate');
  for (let r = 0; r < learnRows; r++) if (!kept[r]) for (const [n, a] of wanted) out[n][r] = td[a * learnRows + r];
  return out;
}
