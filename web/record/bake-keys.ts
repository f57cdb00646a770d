/**
 * Baking key curves back into a take's frames, and how far the curves are from the frames.
 *
 * @example
 * if (maxKeyError(take, keys) <= 0.01) bakeKeys(take, keys); // frames ← curves
 */
import type { KeySet, Take } from './take';
import { evalKeys } from './key-curves';

/** Largest |curve − frame| over every target and frame. */
export function maxKeyError(take: Take, keys: KeySet): number {
  const n = take.names.length;
  let worst = 0;
  for (let f = 0; f < take.times.length; f++) for (let k = 0; k < n; k++) worst = Math.max(worst, Math.abs(evalKeys(keys, n, k, take.times[f]) - take.weights[f * n + k]));
  return worst;
}

/** Rewrites the take's frames from its key curves. */
export function bakeKeys(take: Take, keys = take.keys) {
  if (!keys) return;
  const n = take.names.length;
  for (let f = 0; f < take.times.length; f++) for (let k = 0; k < n; k++) take.weights[f * n + k] = evalKeys(keys, n, k, take.times[f]);
}
