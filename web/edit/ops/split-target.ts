/**
 * Split left/right: a symmetric target becomes two, `<name>Left`/`<name>Right` (or `_L`/`_R`… as
 * the rig names its sides), falling off across the mid-plane x = 0 over `width` (rig units; 0 for a
 * hard cut). The halves add back to the target exactly. In-betweens are split with it.
 *
 * @example
 * const { targets, left, right } = splitTarget(model, readTargets(model), 'browDown', { width: 0.01 });
 */
import type { RigModel } from '../../rig/rig-model';
import { splitLeftRight } from '../../core';
import { EditError, nameProblem, shapeDelta, targetNamed, type EditTarget } from '../rig-targets';
import { sideNames } from './side-names';

export interface SplitOptions {
  /** Width of the falloff across the mid-plane, rig units (default 0: a hard cut). */
  width?: number;
  /** Keep the original target beside its halves (default false: the halves replace it). */
  keep?: boolean;
}

/** Fraction of a delta's motion (summed vertex displacement) on the subject's left (x > 0). */
export function leftShare(neutral: Float32Array, delta: Float32Array): number {
  let l = 0, all = 0;
  for (let v = 0; v < delta.length / 3; v++) {
    const m = Math.hypot(delta[v * 3], delta[v * 3 + 1], delta[v * 3 + 2]);
    all += m;
    if (neutral[v * 3] > 0) l += m; else if (neutral[v * 3] === 0) l += m / 2;
  }
  return all > 0 ? l / all : 0.5;
}

export function splitTarget(model: RigModel, targets: EditTarget[], name: string, options: SplitOptions = {}): { targets: EditTarget[]; left: string; right: string } {
  const t = targetNamed(targets, name);
  if (t.drivers) throw new EditError(`"${name}" is a combination target: split its drivers instead`);
  const width = options.width ?? 0;
  if (!(width >= 0) || !Number.isFinite(width)) throw new EditError('the split width must be 0 or more');
  const { left, right } = sideNames(targets.map((x) => x.name), name);
  for (const n of [left, right]) {
    const why = nameProblem(options.keep ? targets : targets.filter((x) => x !== t), n);
    if (why) throw new EditError(`cannot split "${name}": ${why}`);
  }
  const deltas = t.shapes.map((s) => shapeDelta(model, s));
  const share = leftShare(model.neutral, deltas[deltas.length - 1]);
  if (share > 0.98 || share < 0.02) throw new EditError(`"${name}" moves only the ${share > 0.5 ? 'left' : 'right'} side (${(100 * Math.max(share, 1 - share)).toFixed(1)}% of its motion): it has no symmetric counterpart to split off. Use Mirror to make the other side`);
  const halves = deltas.map((d) => splitLeftRight(model.neutral, d, width));
  const make = (n: string, side: 'left' | 'right'): EditTarget => ({ name: n, lo: t.lo, hi: t.hi, group: t.group, shapes: t.shapes.map((s, j) => ({ knot: s.knot, delta: halves[j][side] })) });
  const out = [...targets];
  const i = out.indexOf(t);
  if (options.keep) out.splice(i + 1, 0, make(left, 'left'), make(right, 'right'));
  else out.splice(i, 1, make(left, 'left'), make(right, 'right'));
  return { targets: out, left, right };
}
