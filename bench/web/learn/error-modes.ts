/**
 * Learns what web/track/error-modes.ts applies: the landmark network's error modes (`errorModes`,
 * the leading weighted principal components of what the tracking shapes leave unexplained) and
 * their stored form (`encodeErrorModes`).
 *
 * @example
 * const modes = errorModes(residuals, rowWeights, { count: 40 });
 */
import type { ErrorModes, StoredErrorModes } from '../../../web/track/error-modes';
import { bytesToBase64 } from '../../../web/io/base64';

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
