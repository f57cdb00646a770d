/**
 * The rig's X-symmetry map in the core's vertex numbering: each mesh's own map (a vertex's twin is
 * in the same mesh, found from its bind-pose positions across x = 0), offset into the concatenated
 * vertex list. Tolerance defaults to 1e-4 of each mesh's size; vertices without a twin are counted
 * per mesh.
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
}

const cache = new WeakMap<RigModel, Map<number, RigMirrorMap>>();

/** The map for `model` with tolerance `relative` × each mesh's bounding-box diagonal (cached per rig). */
export function rigMirrorMap(model: RigModel, relative = 1e-4): RigMirrorMap {
  let byTol = cache.get(model);
  if (!byTol) cache.set(model, (byTol = new Map()));
  const hit = byTol.get(relative);
  if (hit) return hit;
  const nv = model.core.vertexCount;
  const twin = new Int32Array(nv).fill(-1);
  const unmatched: RigMirrorMap['unmatched'] = [];
  let worst = 0;
  for (const b of model.bindings) {
    const n = b.mesh.geometry.attributes.position.count;
    const pos = model.neutral.subarray(b.offset * 3, (b.offset + n) * 3);
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < n; i++) for (let a = 0; a < 3; a++) { lo[a] = Math.min(lo[a], pos[i * 3 + a]); hi[a] = Math.max(hi[a], pos[i * 3 + a]); }
    const size = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
    const m = mirrorMap(pos, relative * size);
    for (let i = 0; i < n; i++) if (m.twin[i] >= 0) twin[b.offset + i] = b.offset + m.twin[i];
    if (m.unmatched) unmatched.push({ mesh: b.mesh.name || 'unnamed mesh', count: m.unmatched });
    worst = Math.max(worst, m.worst);
  }
  const out = { twin, unmatched, worst };
  byTol.set(relative, out);
  return out;
}
