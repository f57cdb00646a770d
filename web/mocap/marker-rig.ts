/**
 * The rig marker takes are solved on: the built-in face (its glTF document) as a core rig, its skin
 * as the surface markers land on, its landmarks where the marker roles sit. Its targets are the 52
 * ARKit ones, so a solved take plays on any ARKit character by name.
 *
 * @example
 * const rig = canonicalRig(await new WebIO().readBinary(bytes));
 * retargetMarkers(take, rig.core, rig.surface);
 */
import type { Document } from '@gltf-transform/core';
import { CoreRig, type CoreTarget } from '../core';
import { groupShapes } from '../rig/inbetweens';
import { CANONICAL_ROLE_VERTEX } from './marker-roles';
import type { MarkerSurface } from './correspond';

export interface CanonicalRig { core: CoreRig; names: string[]; surface: MarkerSurface; neutral: Float32Array }

export function canonicalRig(doc: Document): CanonicalRig {
  const mesh = doc.getRoot().listMeshes()[0];
  const prims = mesh.listPrimitives();
  const names = (mesh.getExtras() as { targetNames: string[] }).targetNames;
  const counts = prims.map((p) => p.getAttribute('POSITION')!.getCount());
  const nv = counts.reduce((a, b) => a + b, 0);
  const neutral = new Float32Array(nv * 3);
  let o = 0;
  for (const p of prims) { neutral.set(p.getAttribute('POSITION')!.getArray() as Float32Array, o * 3); o += p.getAttribute('POSITION')!.getCount(); }
  const shapeDelta = (j: number) => {
    const d = new Float32Array(nv * 3);
    let q = 0;
    for (const p of prims) {
      const a = p.listTargets()[j].getAttribute('POSITION')!;
      const arr = new Float32Array(a.getCount() * 3);
      for (let i = 0; i < a.getCount(); i++) { const e = a.getElement(i, [0, 0, 0]); arr.set(e, i * 3); }
      d.set(arr, q * 3);
      q += a.getCount();
    }
    return d;
  };
  const groups = groupShapes(names);
  const targets: CoreTarget[] = groups.map((g) => ({ name: g.name, shapes: g.knots.map((knot, i) => ({ knot, delta: shapeDelta(g.shapeIdx[i]) })) }));
  const core = CoreRig.create(neutral, targets);
  const skin = prims[0];
  const tris = Uint32Array.from(skin.getIndices()!.getArray() as ArrayLike<number>);
  const surface: MarkerSurface = { positions: neutral.subarray(0, counts[0] * 3), triangles: tris, landmark: CANONICAL_ROLE_VERTEX };
  return { core, names: groups.map((g) => g.name), surface, neutral };
}

