/**
 * The core's target operations on dense deltas (x y z per vertex): left/right splits, flips to the
 * other side, principal components. Pure functions; the rig editor (`web/edit/`) builds on them.
 *
 * @example
 * const { left, right } = splitLeftRight(neutral, delta, 0.02);  // left + right === delta
 * const other = flipped(left, mirrorMap(neutral, 1e-5).twin);
 */
import { split_left_right, mirrored, PcaCore } from './pkg/blendface_core.js';
import { guard } from './memory';

/**
 * Splits `delta` into the subject's left (+x) and right halves across x = 0 of `neutral`, with a
 * smoothstep falloff `width` wide (0: a hard cut). The halves add back to `delta` exactly.
 */
export function splitLeftRight(neutral: Float32Array, delta: Float32Array, width: number): { left: Float32Array; right: Float32Array } {
  const both = guard(() => split_left_right(neutral, delta, width));
  return { left: both.subarray(0, delta.length), right: both.subarray(delta.length) };
}

/** `delta` flipped to the other side: each vertex takes its twin's delta with x negated (0 without a twin). */
export function flipped(delta: Float32Array, twin: Int32Array): Float32Array {
  return guard(() => mirrored(delta, twin));
}

/** The principal components of a set of targets (see `pca`). */
export interface PcaResult {
  /** Every eigenvalue of the targets' Gram matrix, descending (variance per component). */
  variance: Float64Array;
  /** The kept components: unit-norm, mutually orthogonal dense deltas. */
  components: Float32Array[];
  /** Per target, its coordinates on the kept components (target-major, `components.length` each). */
  coords: Float32Array;
  /** Per target, the largest vertex error of its rebuild from the kept components (rig units). */
  error: Float32Array;
}

/**
 * PCA of dense deltas (survey §2.2.2) about the neutral, keeping `k` components.
 *
 * @example
 * const { variance, error } = pca(targets.map((t) => t.delta), 20);
 */
export function pca(deltas: Float32Array[], k: number): PcaResult {
  const n = deltas.length, len = deltas[0]?.length ?? 0;
  const all = new Float32Array(n * len);
  deltas.forEach((d, i) => all.set(d, i * len));
  const raw = guard(() => new PcaCore(all, n, k));
  try {
    const kept = raw.kept();
    return { variance: raw.variance(), components: Array.from({ length: kept }, (_, j) => raw.component(j)), coords: raw.coords(), error: raw.error() };
  } finally {
    raw.free();
  }
}
