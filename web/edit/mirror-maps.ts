/**
 * The rig's X-symmetry map in the core's vertex numbering, over all its meshes together in their
 * bind-pose space (so a left eye mesh pairs with the right one): a vertex's twin is the vertex
 * nearest its mirror image across x = 0 within a tolerance, relative to the rig's size. Without a
 * tolerance given, the smallest of 1e-4, 1e-3 and 5e-3 that pairs all but 1% of the vertices is
 * used (scans and sculpts are rarely symmetric to the last digit); the vertices left without a twin
 * are counted per mesh.
 *
 * @example
 * const m = rigMirrorMap(model);
 * m.twin[v];        // v's twin (core index) or -1
 * m.unmatched;      // [{ mesh: 'Wolf3D_Head', count: 12 }]
 */
import { mirrorMap } from '../core';
import type { RigModel } from '../rig/rig-model';

export interface RigMirrorMap {
  twin: Int32Array;
  /** Meshes with vertices that have no twin, and how many. */
  unmatched: { mesh: string; count: number }[];
  /** Largest distance between a mirrored vertex and its twin (rig units). */
  worst: number;
  /** The tolerance used, relative to the rig's size. */
  tolerance: number;
  /** The rig's size: its bind-pose bounding-box diagonal. */
  size: number;
}

const cache = new WeakMap<RigModel, Map<number, RigMirrorMap>>();
const AUTO = [1e-4, 1e-3, 5e-3];

/** The map for `model` (cached per rig and tolerance); `relative` × the rig's bounding-box diagonal, or chosen as above. */
export function rigMirrorMap(model: RigModel, relative?: number): RigMirrorMap {
  let byTol = cache.get(model);
  if (!byTol) cache.set(model, (byTol = new Map()));
  const key = relative ?? -1;
  const hit = byTol.get(key);
  if (hit) return hit;
  let out: RigMirrorMap;
  if (relative !== undefined) out = build(model, relative);
  else {
    const nv = model.core.vertexCount;
    out = build(model, AUTO[0]);
    for (const tol of AUTO.slice(1)) {
      if (out.unmatched.reduce((n, u) => n + u.count, 0) <= 0.01 * nv) break;
      out = build(model, tol);
    }
  }
  byTol.set(key, out);
  return out;
}

function build(model: RigModel, relative: number): RigMirrorMap {
  const pos = model.neutral;
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < pos.length; i += 3) for (let a = 0; a < 3; a++) { lo[a] = Math.min(lo[a], pos[i + a]); hi[a] = Math.max(hi[a], pos[i + a]); }
  const size = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  const m = mirrorMap(pos, relative * size);
  const unmatched: RigMirrorMap['unmatched'] = [];
  for (const b of model.bindings) {
    const n = b.mesh.geometry.attributes.position.count;
    let count = 0;
    for (let i = 0; i < n; i++) if (m.twin[b.offset + i] < 0) count++;
    if (count) unmatched.push({ mesh: b.mesh.name || 'unnamed mesh', count });
  }
  return { twin: m.twin, unmatched, worst: m.worst, tolerance: relative, size };
}
