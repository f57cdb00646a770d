/**
 * Key-set curves: cubic Hermite interpolation of a take's shared keys, with glTF CUBICSPLINE
 * semantics (values and in/out tangents per key per target, tangents in units per second).
 *
 * @example
 * const w = evalKeys(take.keys, take.names.length, k, 1.25); // target k's weight at 1.25 s
 */
import type { KeySet } from './take';

/** The cubic Hermite basis on s ∈ [0, 1]: value at the start, tangent at the start, value at the end, tangent at the end. */
export const h00 = (s: number) => (1 + 2 * s) * (1 - s) * (1 - s);
export const h10 = (s: number) => s * (1 - s) * (1 - s);
export const h01 = (s: number) => s * s * (3 - 2 * s);
export const h11 = (s: number) => s * s * (s - 1);

/** Cubic Hermite value of target k at time t (glTF CUBICSPLINE semantics). */
export function evalKeys(keys: KeySet, n: number, k: number, t: number): number {
  const T = keys.times;
  const K = T.length;
  if (K === 0) return 0;
  if (t <= T[0]) return keys.values[k];
  if (t >= T[K - 1]) return keys.values[(K - 1) * n + k];
  let lo = 0, hi = K - 1;
  while (hi - lo > 1) { const m = (lo + hi) >> 1; if (T[m] <= t) lo = m; else hi = m; }
  const h = T[hi] - T[lo], s = (t - T[lo]) / h;
  return h00(s) * keys.values[lo * n + k] + h10(s) * h * keys.outTangents[lo * n + k] + h01(s) * keys.values[hi * n + k] + h11(s) * h * keys.inTangents[hi * n + k];
}
