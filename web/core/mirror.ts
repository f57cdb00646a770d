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
  const out = guard(() => mirror_map(positions, tolerance));
  const n = out.length - 2;
  return { twin: out.slice(0, n), unmatched: out[n], worst: new Float32Array(new Int32Array([out[n + 1]]).buffer)[0] };
}
