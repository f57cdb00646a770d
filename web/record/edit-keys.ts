/**
 * Editing a take's key set, as the timeline does: insert, delete and move keys, and tangent modes
 * (auto: Catmull-Rom, flat, linear; free keeps the tangents as they are).
 *
 * @example
 * const i = insertKey(keys, n, 1.5); moveKey(keys, n, i, 1.6, k, 0.8);
 */
import type { KeySet } from './take';
import { evalKeys } from './key-curves';

/** Recomputes key i's tangents (every target) from its mode: auto (Catmull-Rom), flat, linear; free keeps them. */
export function applyTangentMode(keys: KeySet, n: number, i: number) {
  const K = keys.times.length, mode = keys.modes[i];
  if (mode === 'free') return;
  const T = keys.times, V = keys.values;
  for (let k = 0; k < n; k++) {
    let tin = 0, tout = 0;
    const slope = (a: number, b: number) => (V[b * n + k] - V[a * n + k]) / (T[b] - T[a] || 1);
    if (mode === 'auto') {
      const a = Math.max(0, i - 1), b = Math.min(K - 1, i + 1);
      tin = tout = a === b ? 0 : slope(a, b);
    } else if (mode === 'linear') {
      tin = i > 0 ? slope(i - 1, i) : 0;
      tout = i + 1 < K ? slope(i, i + 1) : 0;
    }
    keys.inTangents[i * n + k] = tin;
    keys.outTangents[i * n + k] = tout;
  }
}

/** Inserts a key at time t with the curve's current values and auto tangents; returns its index. */
export function insertKey(keys: KeySet, n: number, t: number): number {
  const T = keys.times;
  let i = 0;
  while (i < T.length && T[i] < t) i++;
  if (i < T.length && Math.abs(T[i] - t) < 1e-9) return i;
  const vals = Array.from({ length: n }, (_, k) => evalKeys(keys, n, k, t));
  const splice = (a: Float32Array, v: number[]) => { const o = new Float32Array(a.length + n); o.set(a.subarray(0, i * n)); o.set(v, i * n); o.set(a.subarray(i * n), (i + 1) * n); return o; };
  keys.times = Float64Array.from([...T.subarray(0, i), t, ...T.subarray(i)]);
  keys.values = splice(keys.values, vals);
  keys.inTangents = splice(keys.inTangents, new Array(n).fill(0));
  keys.outTangents = splice(keys.outTangents, new Array(n).fill(0));
  keys.modes.splice(i, 0, 'auto');
  applyTangentMode(keys, n, i);
  return i;
}

/** Deletes key i (the first and last keys stay: they bound the take). */
export function deleteKey(keys: KeySet, n: number, i: number): boolean {
  const K = keys.times.length;
  if (i <= 0 || i >= K - 1) return false;
  const cut = (a: Float32Array) => { const o = new Float32Array(a.length - n); o.set(a.subarray(0, i * n)); o.set(a.subarray((i + 1) * n), i * n); return o; };
  keys.times = Float64Array.from([...keys.times.subarray(0, i), ...keys.times.subarray(i + 1)]);
  keys.values = cut(keys.values);
  keys.inTangents = cut(keys.inTangents);
  keys.outTangents = cut(keys.outTangents);
  keys.modes.splice(i, 1);
  return true;
}

/** Moves key i to time t (kept between its neighbours) and sets target k's value there to v. */
export function moveKey(keys: KeySet, n: number, i: number, t: number, k: number, v: number) {
  const T = keys.times, K = T.length;
  if (i > 0 && i < K - 1) T[i] = Math.min(T[i + 1] - 1e-4, Math.max(T[i - 1] + 1e-4, t));
  keys.values[i * n + k] = v;
  for (const j of [i - 1, i, i + 1]) if (j >= 0 && j < K) applyTangentMode(keys, n, j);
}
