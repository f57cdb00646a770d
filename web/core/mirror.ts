import { mirror_map } from './pkg/blendface_core.js';
import { guard } from './memory';

/** A mesh's X-symmetry map: each vertex's twin across x = 0 (itself on the mid-plane, -1 when none is within the tolerance). */
export interface MirrorMap {
  twin: Int32Array;
  /** Vertices without a twin. */
  unmatched: number;
  /** The largest distance between a mirrored vertex and its twin. */
  worst: number;
}

/**
 * The X-symmetry map of `positions` (x y z per vertex), from the positions themselves: a vertex's
 * twin is the vertex nearest its mirror image (−x, y, z), kept within `tolerance` (the positions'
 * units). Works on meshes in any vertex order and on nearly symmetric ones.
 *
 * @example
 * const { twin, unmatched } = mirrorMap(neutral, 1e-4 * faceSize);
 */
export function mirrorMap(positions: Float32Array, tolerance: number): MirrorMap {
  const twin = guard(() => mirror_map(positions, tolerance));
  let unmatched = 0, worst = 0;
  twin.forEach((t, i) => {
    if (t < 0) { unmatched++; return; }
    worst = Math.max(worst, Math.hypot(positions[t * 3] + positions[i * 3], positions[t * 3 + 1] - positions[i * 3 + 1], positions[t * 3 + 2] - positions[i * 3 + 2]));
  });
  return { twin, unmatched, worst };
}

