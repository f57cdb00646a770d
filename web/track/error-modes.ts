/**
 * The landmark network's errors that no expression explains, as a handful of shapes ("error
 * modes"), learnt from rendered faces at known weights: what the network reports less what the
 * tracking shapes (network-response.ts) say it should, over thousands of frames of faces other
 * than the one the closed loop is judged on, and the main directions of that misfit (weighted
 * principal components). The tracker fits them beside the targets, unbounded and with an L2
 * weight from how far the network strays along each (a Gaussian prior: the fit's least squares
 * become generalised least squares with the network's error covariance), so a motion that looks
 * like one of the network's usual errors is not read as an expression. The eyes and the cheeks
 * (wherever the blinks or cheekPuff move the face) are left out of the modes: there the blinks'
 * and the puff's only evidence would be taken from them.
 *
 * @example
 * const fitBasis = withErrorModes(tracker.basis, ERROR_MODES.attention); // what the fit solves
 * const modes = errorModes(residuals, rowWeights, { count: 40 });           // learning them
 */
import type { FaceFitBasis } from '../core';
import learnt from './error-modes.json';
import { base64ToBytes, bytesToBase64 } from '../io/base64';

export interface ErrorModes {
  /** Each mode's shape, 3 per landmark of the tracking basis (the rows' weighted norm is 1). */
  shapes: ArrayLike<number>[];
  /** Each mode's L2 weight in the fit (the strength × the landmark noise's variance over the mode's). */
  l2: ArrayLike<number>;
}

/** The stored form: per mode its largest magnitude and its shape as int8 (base64), and its L2 weight. */
export interface StoredErrorModes { rows: number; scale: number[]; l2: number[]; shapes: string }

/**
 * The modes back from their stored form (`encodeErrorModes`); undefined: null.
 *
 * @example
 * const modes = decodeErrorModes(JSON.parse(text).attention);
 */
export function decodeErrorModes(s: StoredErrorModes | undefined): ErrorModes | null {
  if (!s) return null;
  const q = new Int8Array(base64ToBytes(s.shapes).buffer);
  const shapes = s.scale.map((m, k) => Float32Array.from(q.subarray(k * s.rows, (k + 1) * s.rows), (v) => (v / 127) * m));
  return { shapes, l2: Float32Array.from(s.l2) };
}

/**
 * The stored form of `modes`: int8 per value, scaled per mode (within 0.4% of each mode's largest
 * value; on the closed loop the stored modes score as the exact ones).
 *
 * @example
 * const json = JSON.stringify({ attention: encodeErrorModes(modes) });
 */
export function encodeErrorModes(modes: ErrorModes): StoredErrorModes {
  const rows = modes.shapes[0]?.length ?? 0;
  const q = new Int8Array(rows * modes.shapes.length);
  const scale = modes.shapes.map((m, k) => {
    let top = 0;
    for (let r = 0; r < rows; r++) top = Math.max(top, Math.abs(m[r]));
    top ||= 1;
    for (let r = 0; r < rows; r++) q[k * rows + r] = Math.round((m[r] / top) * 127);
    return Number(top.toPrecision(6));
  });
  return { rows, scale, l2: Array.from(modes.l2, (v) => Number(v.toPrecision(4))), shapes: bytesToBase64(new Uint8Array(q.buffer)) };
}

/** The learnt error modes per landmark network (`tools/models/learn-network-response.mjs`). */
export const ERROR_MODES: Record<'attention' | 'mesh', ErrorModes | null> = {
  attention: decodeErrorModes((learnt as { attention?: StoredErrorModes }).attention),
  mesh: decodeErrorModes((learnt as { mesh?: StoredErrorModes }).mesh),
};

/** Name prefix of the error modes' columns in the fit's basis (never a rig target's name). */
export const ERROR_MODE_PREFIX = '~error ';

/**
 * `basis` with the error modes appended as unbounded columns named `~error 0`, `~error 1`, … (the
 * targets keep their indices). A copy; `basis` is not changed. The fit's L2 weights for them are
 * `modes.l2`, and their L1 must be 0.
 */
export function withErrorModes(basis: FaceFitBasis, modes: ErrorModes): FaceFitBasis {
  const rows = basis.neutral.length, n = basis.names.length, k = modes.shapes.length;
  const out = new Float32Array(rows * (n + k));
  out.set(basis.basis.subarray(0, rows * n));
  modes.shapes.forEach((m, j) => { for (let r = 0; r < Math.min(rows, m.length); r++) out[(n + j) * rows + r] = m[r]; });
  return {
    ...basis,
    basis: out,
    names: [...basis.names, ...modes.shapes.map((_, j) => `${ERROR_MODE_PREFIX}${j}`)],
    lo: Float32Array.from([...basis.lo, ...new Array(k).fill(-Infinity)]),
    hi: Float32Array.from([...basis.hi, ...new Array(k).fill(Infinity)]),
  };
}

export interface ErrorModeOptions {
  /** How many modes (default 40). */
  count?: number;
  /**
   * The prior's strength (default 200): each mode's L2 weight is this × the leftover per-row
   * variance (after the modes) over the mode's own variance. Larger: the modes explain less.
   */
  strength?: number;
  /** Landmarks left out of the modes (their rows are 0 in every mode). */
  skip?: readonly number[];
}

/**
 * Learns error modes from residuals (per frame, 3 per landmark of the tracking basis: what the
 * network reported less what the tracking shapes at the true weights give) and the fit's row
 * weights: the leading principal components of the weighted, centred residuals, by subspace
 * iteration on their covariance.
 *
 * @example
 * const modes = errorModes(frames.map((f) => f.residual), tracker.rowWeights, { count: 40 });
 */
export function errorModes(residuals: ArrayLike<number>[], rowWeights: ArrayLike<number>, o: ErrorModeOptions = {}): ErrorModes {
  const rows = rowWeights.length, count = Math.min(o.count ?? 40, rows), strength = o.strength ?? 200;
  const sw = Float64Array.from(rowWeights, (w) => Math.sqrt(Math.max(0, w)));
  for (const i of o.skip ?? []) sw.fill(0, i * 3, Math.min(rows, i * 3 + 3));
  const used: number[] = [];
  for (let r = 0; r < rows; r++) if (sw[r] > 0) used.push(r);
  const m = used.length, nf = residuals.length;
  // the weighted residuals, centred, and their covariance (m × m)
  const mean = new Float64Array(m);
  residuals.forEach((d) => used.forEach((r, j) => (mean[j] += (d[r] * sw[r]) / nf)));
  const cov = new Float64Array(m * m), x = new Float64Array(m);
  for (const d of residuals) {
    used.forEach((r, j) => (x[j] = d[r] * sw[r] - mean[j]));
    for (let a = 0; a < m; a++) {
      const xa = x[a] / nf;
      if (!xa) continue;
      const row = a * m;
      for (let b = a; b < m; b++) cov[row + b] += xa * x[b];
    }
  }
  for (let a = 0; a < m; a++) for (let b = 0; b < a; b++) cov[a * m + b] = cov[b * m + a];
  let total = 0;
  for (let a = 0; a < m; a++) total += cov[a * m + a];
  // subspace iteration: V ← orth(C V), then the Rayleigh–Ritz values
  const V = Array.from({ length: count }, (_, k) => Float64Array.from({ length: m }, (_, j) => Math.sin((k + 1) * (j + 1) * 0.7183 + k)));
  const orth = () => {
    for (let k = 0; k < count; k++) {
      const v = V[k];
      for (let i = 0; i < k; i++) { let d = 0; for (let j = 0; j < m; j++) d += v[j] * V[i][j]; for (let j = 0; j < m; j++) v[j] -= d * V[i][j]; }
      let n = 0; for (let j = 0; j < m; j++) n += v[j] * v[j];
      n = Math.sqrt(n) || 1; for (let j = 0; j < m; j++) v[j] /= n;
    }
  };
  const mul = (v: Float64Array) => { const out = new Float64Array(m); for (let a = 0; a < m; a++) { let s = 0; const row = a * m; for (let b = 0; b < m; b++) s += cov[row + b] * v[b]; out[a] = s; } return out; };
  orth();
  for (let it = 0; it < 100; it++) { for (let k = 0; k < count; k++) V[k] = mul(V[k]); orth(); }
  const variance = V.map((v) => { const cv = mul(v); let s = 0; for (let j = 0; j < m; j++) s += v[j] * cv[j]; return s; });
  const order = variance.map((_, k) => k).sort((a, b) => variance[b] - variance[a]);
  const left = Math.max(total - variance.reduce((a, b) => a + b, 0), 1e-12) / m;
  return {
    shapes: order.map((k) => { const s = new Float32Array(rows); used.forEach((r, j) => (s[r] = V[k][j] / sw[r])); return s; }),
    l2: Float32Array.from(order, (k) => (strength * left) / Math.max(variance[k], 1e-12)),
  };
}
