/**
 * "Reduce keys": turns a dense take into one shared key set (glTF keeps all of a mesh's weights in
 * one sampler, so a key exists for every target at once) with cubic Hermite tangents fitted per
 * target — glTF CUBICSPLINE. Keys are added where the fit misses most until every target of every
 * frame is within `tolerance`. Evaluating: key-curves.ts; editing: edit-keys.ts; baking: bake-keys.ts.
 *
 * @example
 * const keys = reduceKeys(take, { tolerance: 0.01 });
 * keys.times.length / take.times.length;   // ≈ 0.3 on real mocap
 * bakeKeys(take, keys);                    // frames ← curves
 */
import type { KeySet, Take, TangentMode } from './take';
import { evalKeys, h00, h01, h10, h11 } from './key-curves';
import { deleteKey } from './edit-keys';
import { solveDense } from '../math/solve-dense';

export interface ReduceOptions {
  /** Largest allowed |curve − frame| for any target at any frame (default 0.01). */
  tolerance?: number;
  /** Weak pull of each key towards its frame value and finite-difference tangent (default 1e-6; keeps short segments well posed). */
  smoothing?: number;
}


/**
 * Least-squares fit of every key's value and tangent (per target) to all frames, for keys at the
 * frames `idx`: each frame depends on the two keys around it, so the normal equations are block
 * tridiagonal (2×2 blocks: value, tangent) and the same matrix serves every target.
 */
function fitKeys(times: Float64Array, w: Float32Array, n: number, idx: number[], smoothing: number, keys: KeySet) {
  const K = idx.length;
  const kt = Float64Array.from(idx, (f) => times[f]);
  // blocks: D[i] (2×2, symmetric) and U[i] (2×2, couples i and i+1); right-hand sides r[i] (2 × n)
  const D = new Float64Array(K * 4), U = new Float64Array(K * 4), r = new Float64Array(K * 2 * n);
  const addFrame = (i: number, f: number, pl: [number, number], pr: [number, number] | null) => {
    D[i * 4] += pl[0] * pl[0]; D[i * 4 + 1] += pl[0] * pl[1]; D[i * 4 + 3] += pl[1] * pl[1];
    for (let k = 0; k < n; k++) { const y = w[f * n + k]; r[(i * 2) * n + k] += pl[0] * y; r[(i * 2 + 1) * n + k] += pl[1] * y; }
    if (!pr) return;
    const j = i + 1;
    D[j * 4] += pr[0] * pr[0]; D[j * 4 + 1] += pr[0] * pr[1]; D[j * 4 + 3] += pr[1] * pr[1];
    U[i * 4] += pl[0] * pr[0]; U[i * 4 + 1] += pl[0] * pr[1]; U[i * 4 + 2] += pl[1] * pr[0]; U[i * 4 + 3] += pl[1] * pr[1];
    for (let k = 0; k < n; k++) { const y = w[f * n + k]; r[(j * 2) * n + k] += pr[0] * y; r[(j * 2 + 1) * n + k] += pr[1] * y; }
  };
  for (let i = 0; i + 1 < K; i++) {
    const h = kt[i + 1] - kt[i];
    for (let f = idx[i]; f < idx[i + 1]; f++) {
      const s = (times[f] - kt[i]) / h;
      addFrame(i, f, [h00(s), h10(s) * h], [h01(s), h11(s) * h]);
    }
  }
  addFrame(K - 1, idx[K - 1], [1, 0], null);
  // weak priors keep every block well posed: values towards their frame, tangents towards finite differences
  const eps = Math.max(1e-9, smoothing);
  for (let i = 0; i < K; i++) {
    const a = Math.max(0, i - 1), b = Math.min(K - 1, i + 1);
    D[i * 4] += eps; D[i * 4 + 3] += eps;
    for (let k = 0; k < n; k++) {
      r[(i * 2) * n + k] += eps * w[idx[i] * n + k];
      r[(i * 2 + 1) * n + k] += eps * ((w[idx[b] * n + k] - w[idx[a] * n + k]) / (kt[b] - kt[a] || 1));
    }
  }
  // block Thomas: L_i = U_{i-1}ᵀ; C_i = M⁻¹ U_i; g_i = M⁻¹ (r_i − L_i g_{i−1}), M = D_i − L_i C_{i−1}
  const C = new Float64Array(K * 4), g = new Float64Array(K * 2 * n);
  for (let i = 0; i < K; i++) {
    let m0 = D[i * 4], m1 = D[i * 4 + 1], m2 = D[i * 4 + 1], m3 = D[i * 4 + 3];
    if (i > 0) {
      const u = i - 1; // L = Uᵀ of block u
      const l0 = U[u * 4], l1 = U[u * 4 + 2], l2 = U[u * 4 + 1], l3 = U[u * 4 + 3];
      const c = C.subarray(u * 4, u * 4 + 4);
      m0 -= l0 * c[0] + l1 * c[2]; m1 -= l0 * c[1] + l1 * c[3]; m2 -= l2 * c[0] + l3 * c[2]; m3 -= l2 * c[1] + l3 * c[3];
      for (let k = 0; k < n; k++) {
        const g0 = g[(u * 2) * n + k], g1 = g[(u * 2 + 1) * n + k];
        r[(i * 2) * n + k] -= l0 * g0 + l1 * g1;
        r[(i * 2 + 1) * n + k] -= l2 * g0 + l3 * g1;
      }
    }
    const det = m0 * m3 - m1 * m2;
    const i0 = m3 / det, i1 = -m1 / det, i2 = -m2 / det, i3 = m0 / det;
    if (i + 1 < K) {
      const u0 = U[i * 4], u1 = U[i * 4 + 1], u2 = U[i * 4 + 2], u3 = U[i * 4 + 3];
      C[i * 4] = i0 * u0 + i1 * u2; C[i * 4 + 1] = i0 * u1 + i1 * u3; C[i * 4 + 2] = i2 * u0 + i3 * u2; C[i * 4 + 3] = i2 * u1 + i3 * u3;
    }
    for (let k = 0; k < n; k++) {
      const a = r[(i * 2) * n + k], b = r[(i * 2 + 1) * n + k];
      g[(i * 2) * n + k] = i0 * a + i1 * b;
      g[(i * 2 + 1) * n + k] = i2 * a + i3 * b;
    }
  }
  for (let i = K - 2; i >= 0; i--) {
    const c = C.subarray(i * 4, i * 4 + 4);
    for (let k = 0; k < n; k++) {
      const x0 = g[((i + 1) * 2) * n + k], x1 = g[((i + 1) * 2 + 1) * n + k];
      g[(i * 2) * n + k] -= c[0] * x0 + c[1] * x1;
      g[(i * 2 + 1) * n + k] -= c[2] * x0 + c[3] * x1;
    }
  }
  keys.times = kt;
  keys.values = new Float32Array(K * n);
  keys.inTangents = new Float32Array(K * n);
  for (let i = 0; i < K; i++) for (let k = 0; k < n; k++) { keys.values[i * n + k] = g[(i * 2) * n + k]; keys.inTangents[i * n + k] = g[(i * 2 + 1) * n + k]; }
  keys.outTangents = keys.inTangents.slice();
  keys.modes = new Array<TangentMode>(K).fill('free');
}

/** The joint fit: the fewest shared keys (greedy) whose CUBICSPLINE curves stay within tolerance. */
export function reduceKeys(take: Take, options: ReduceOptions = {}): KeySet {
  const tol = options.tolerance ?? 0.01, smoothing = options.smoothing ?? 1e-6;
  const { times, weights: w } = take;
  const n = take.names.length, F = times.length;
  const keys: KeySet = { times: new Float64Array(0), values: new Float32Array(0), inTangents: new Float32Array(0), outTangents: new Float32Array(0), modes: [] };
  if (F === 0) return keys;
  let idx = F > 1 ? [0, F - 1] : [0];
  let errScratch = new Float64Array(0);
  for (let iter = 0; iter < 64; iter++) {
    fitKeys(times, w, n, idx, smoothing, keys);
    // each segment that misses somewhere gets a key at its worst frame within its middle half
    // (least squares spreads the error, so the worst frame often sits right beside a key)
    const add: number[] = [];
    for (let i = 0; i + 1 < idx.length; i++) {
      const a = idx[i], b = idx[i + 1];
      let worst = tol, worstMid = -1, at = -1;
      const q = (b - a) / 4;
      // every |curve − frame| of the segment, computed once
      const err = errScratch.length >= (b - a + 1) * n ? errScratch : (errScratch = new Float64Array((b - a + 1) * n * 2));
      for (let f = a; f <= b; f++) for (let k = 0; k < n; k++) err[(f - a) * n + k] = Math.abs(evalKeys(keys, n, k, times[f]) - w[f * n + k]);
      for (let f = a; f <= b; f++) {
        for (let k = 0; k < n; k++) {
          const e = err[(f - a) * n + k];
          if (e > worst) { worst = e; at = f; }
          if (f > a && f < b && f >= a + q && f <= b - q && e > tol && (worstMid < 0 || e > err[(worstMid - a) * n + k])) worstMid = f;
        }
      }
      if (at < 0) continue;
      const pick = worstMid >= 0 ? worstMid : b - a > 1 ? (a + b) >> 1 : -1;
      if (pick > a && pick < b) add.push(pick);
    }
    if (!add.length) break;
    idx = [...idx, ...add].sort((a, b) => a - b);
  }
  // greedy insertion overshoots: sweep once more and drop every key whose neighbours can absorb it
  for (let sweep = 0; sweep < 2; sweep++) {
    let removed = 0;
    for (let i = 1; i < keys.times.length - 1; i++) if (tryRemoveKey(times, w, n, keys, i, tol)) { removed++; i--; }
    if (!removed) break;
  }
  return keys;
}

/**
 * Removes key i if, with its neighbours' values and tangents refitted (the keys two away held
 * fixed), every frame between those stays within tolerance. Returns whether it was removed.
 */
function tryRemoveKey(times: Float64Array, w: Float32Array, n: number, keys: KeySet, i: number, tol: number): boolean {
  const K = keys.times.length;
  const a = Math.max(0, i - 2), b = Math.min(K - 1, i + 2);
  const order: number[] = [];
  for (let j = a; j <= b; j++) if (j !== i) order.push(j);
  const free = order.filter((j) => j !== a && j !== b);
  const m = free.length * 2;
  const col = (j: number) => free.indexOf(j);
  const T = keys.times;
  // frames in [T[a], T[b]]
  let f0 = 0;
  { let lo = 0, hi = times.length - 1; while (lo < hi) { const mid = (lo + hi) >> 1; if (times[mid] < T[a] - 1e-12) lo = mid + 1; else hi = mid; } f0 = lo; }
  const frames: number[] = [];
  for (let f = f0; f < times.length && times[f] <= T[b] + 1e-12; f++) frames.push(f);
  const A = new Float64Array(m * m), B = new Float64Array(m * n);
  const basis = (f: number) => {
    const t = times[f];
    let s = 0;
    while (s + 2 < order.length && t > T[order[s + 1]]) s++;
    const j0 = order[s], j1 = order[s + 1];
    const h = T[j1] - T[j0], u = Math.min(1, Math.max(0, (t - T[j0]) / h));
    return { j0, j1, c: [h00(u), h10(u) * h, h01(u), h11(u) * h] };
  };
  if (m > 0) {
    for (const f of frames) {
      const { j0, j1, c } = basis(f);
      const idx = [col(j0) >= 0 ? col(j0) * 2 : -1, col(j0) >= 0 ? col(j0) * 2 + 1 : -1, col(j1) >= 0 ? col(j1) * 2 : -1, col(j1) >= 0 ? col(j1) * 2 + 1 : -1];
      for (let p = 0; p < 4; p++) {
        if (idx[p] < 0) continue;
        for (let q = 0; q < 4; q++) if (idx[q] >= 0) A[idx[p] * m + idx[q]] += c[p] * c[q];
        for (let k = 0; k < n; k++) {
          // residual after the fixed keys' part
          let y = w[f * n + k];
          if (col(j0) < 0) y -= c[0] * keys.values[j0 * n + k] + c[1] * keys.outTangents[j0 * n + k];
          if (col(j1) < 0) y -= c[2] * keys.values[j1 * n + k] + c[3] * keys.inTangents[j1 * n + k];
          B[idx[p] * n + k] += c[p] * y;
        }
      }
    }
    for (let d = 0; d < m; d++) A[d * m + d] += 1e-12;
    if (!solveDense(A, B, m, n)) return false;
  }
  const val = (j: number, k: number) => (col(j) >= 0 ? B[col(j) * 2 * n + k] : keys.values[j * n + k]);
  const tin = (j: number, k: number) => (col(j) >= 0 ? B[(col(j) * 2 + 1) * n + k] : keys.inTangents[j * n + k]);
  const tout = (j: number, k: number) => (col(j) >= 0 ? B[(col(j) * 2 + 1) * n + k] : keys.outTangents[j * n + k]);
  for (const f of frames) {
    const { j0, j1, c } = basis(f);
    for (let k = 0; k < n; k++) {
      const v = c[0] * val(j0, k) + c[1] * tout(j0, k) + c[2] * val(j1, k) + c[3] * tin(j1, k);
      if (Math.abs(v - w[f * n + k]) > tol) return false;
    }
  }
  // commit: refitted neighbours, key i gone
  for (const j of free) for (let k = 0; k < n; k++) {
    keys.values[j * n + k] = val(j, k);
    keys.inTangents[j * n + k] = keys.outTangents[j * n + k] = tin(j, k);
  }
  deleteKey(keys, n, i);
  return true;
}
