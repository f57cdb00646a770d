/**
 * Mirror / flip: a target's delta flipped to the other side through the rig's mirror map
 * (eyeBlinkLeft → eyeBlinkRight, replacing that target's shapes or making it). A target whose
 * name has no side becomes `<name>Flipped`. Refused when a moving vertex has no twin (its motion
 * could not be carried across).
 *
 * @example
 * const { targets, name } = mirrorTarget(model, readTargets(model), 'eyeBlinkLeft');
 */
import type { RigModel } from '../../rig/rig-model';
import { flipped } from '../../core';
import { EditError, shapeDelta, targetNamed, uniqueName, type EditTarget } from '../rig-targets';
import { rigMirrorMap } from '../mirror-maps';
import { otherSide } from './side-names';

export interface MirrorOptions {
  /** Mirror map tolerance relative to each mesh's size (default 1e-4). */
  tolerance?: number;
}

export function mirrorTarget(model: RigModel, targets: EditTarget[], name: string, options: MirrorOptions = {}): { targets: EditTarget[]; name: string; replaced: boolean } {
  const t = targetNamed(targets, name);
  if (t.drivers) throw new EditError(`"${name}" is a combination target: mirror its drivers and make the other side's combination`);
  const map = rigMirrorMap(model, options.tolerance ?? 1e-4);
  const deltas = t.shapes.map((s) => shapeDelta(model, s));
  let stray = 0;
  for (const d of deltas) for (let v = 0; v < map.twin.length; v++) if (map.twin[v] < 0 && (d[v * 3] !== 0 || d[v * 3 + 1] !== 0 || d[v * 3 + 2] !== 0)) stray++;
  if (stray) {
    const where = map.unmatched.map((u) => `${u.mesh}: ${u.count}`).join(', ');
    throw new EditError(`"${name}" moves ${stray} vertices that have no mirror twin (unmatched vertices, ${where}): the mesh is not symmetric enough at this tolerance. Raise the mirror tolerance and try again`);
  }
  const shapes = t.shapes.map((s, j) => ({ knot: s.knot, delta: flipped(deltas[j], map.twin) }));
  const other = otherSide(name);
  const existing = other ? targets.find((x) => x.name === other) : undefined;
  if (existing) {
    if (existing.drivers) throw new EditError(`"${other}" is a combination target: it cannot take a mirrored shape`);
    return { targets: targets.map((x) => (x === existing ? { ...x, shapes } : x)), name: existing.name, replaced: true };
  }
  const n = other ?? uniqueName(targets, `${name}Flipped`);
  const out = [...targets];
  out.splice(targets.indexOf(t) + 1, 0, { name: n, lo: t.lo, hi: t.hi, group: t.group, shapes });
  return { targets: out, name: n, replaced: false };
}
