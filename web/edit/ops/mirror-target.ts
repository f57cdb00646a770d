/**
 * Mirror / flip: a target's delta flipped to the other side through the rig's mirror map
 * (eyeBlinkLeft → eyeBlinkRight, replacing that target's shapes or making it). A target whose
 * name has no side becomes `<name>Flipped`. A vertex without a twin within the map's tolerance takes
 * the motion of the vertex nearest its mirror image (counted in `strays`); a rig where that vertex
 * is far (3% of its size) is not symmetric, and the mirror is refused.
 *
 * @example
 * const { targets, name } = mirrorTarget(model, readTargets(model), 'eyeBlinkLeft');
 */
import type { RigModel } from '../../rig/rig-model';
import { flipped } from '../../core';
import { nearestMirrorImage } from '../../math/mirror-image';
import { EditError, shapeDelta, targetNamed, uniqueName, type EditTarget } from '../rig-targets';
import { rigMirrorMap } from '../mirror-maps';
import { otherSide } from './side-names';

export interface MirrorOptions {
  /** Mirror map tolerance relative to the rig's size (default: chosen, see `rigMirrorMap`). */
  tolerance?: number;
}

export function mirrorTarget(model: RigModel, targets: EditTarget[], name: string, options: MirrorOptions = {}): { targets: EditTarget[]; name: string; replaced: boolean; strays: number } {
  const t = targetNamed(targets, name);
  if (t.drivers) throw new EditError(`"${name}" is a combination target: mirror its drivers and make the other side's combination`);
  const map = rigMirrorMap(model, options.tolerance);
  const deltas = t.shapes.map((s) => shapeDelta(model, s));
  const { twin, strays, farthest } = withStrays(model.neutral, map.twin);
  if (farthest > MAX_STRAY * map.size) {
    const where = map.unmatched.map((u) => `${u.mesh}: ${u.count}`).join(', ');
    throw new EditError(`the rig is not symmetric across x = 0: some vertices' mirror images are ${(100 * farthest / map.size).toFixed(1)}% of its size from any vertex (unmatched: ${where}), so "${name}" cannot be carried to the other side. Nothing was changed`);
  }
  const shapes = t.shapes.map((s, j) => ({ knot: s.knot, delta: flipped(deltas[j], twin) }));
  const other = otherSide(name);
  const existing = other ? targets.find((x) => x.name === other) : undefined;
  if (existing) {
    if (existing.drivers) throw new EditError(`"${other}" is a combination target: it cannot take a mirrored shape`);
    return { targets: targets.map((x) => (x === existing ? { ...x, shapes } : x)), name: existing.name, replaced: true, strays };
  }
  const n = other ?? uniqueName(targets, `${name}Flipped`);
  const out = [...targets];
  out.splice(targets.indexOf(t) + 1, 0, { name: n, lo: t.lo, hi: t.hi, group: t.group, shapes });
  return { targets: out, name: n, replaced: false, strays };
}

/** A vertex whose mirror image is farther than this share of the rig's size from every vertex makes the rig asymmetric. */
const MAX_STRAY = 0.03;

/**
 * The twins with every unmatched vertex given the vertex nearest its mirror image (whatever the
 * distance), how many needed it, and the farthest such match (rig units).
 */
export function withStrays(neutral: Float32Array, twin: Int32Array): { twin: Int32Array; strays: number; farthest: number } {
  const out = twin.slice();
  let strays = 0, farthest = 0;
  const n = twin.length;
  for (let v = 0; v < n; v++) {
    if (out[v] >= 0) continue;
    strays++;
    const { index, d2 } = nearestMirrorImage(neutral, v, n);
    out[v] = index;
    farthest = Math.max(farthest, Math.sqrt(d2));
  }
  return { twin: out, strays, farthest };
}
