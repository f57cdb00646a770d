/**
 * Combination (corrective) targets, as Maya's: a delta that switches on with the product of its
 * drivers' weights (e.g. jawOpen × mouthSmileLeft). It starts empty; dial both drivers in and
 * sculpt the fix on it (edit in context divides by the product).
 *
 * @example
 * const { targets, name } = addCombination(readTargets(model), ['jawOpen', 'mouthSmileLeft']);
 */
import { EditError, nameProblem, targetNamed, uniqueName, type EditTarget } from '../rig-targets';

export function addCombination(targets: EditTarget[], drivers: string[], name?: string): { targets: EditTarget[]; name: string } {
  const ds = [...new Set(drivers)];
  if (ds.length < 2) throw new EditError('a combination target needs two or more drivers: select them in the list');
  for (const d of ds) if (targetNamed(targets, d).drivers) throw new EditError(`"${d}" is itself a combination target and cannot drive one`);
  const n = name ?? uniqueName(targets, ds.join('_'));
  const why = nameProblem(targets, n);
  if (why) throw new EditError(why);
  const existing = targets.find((t) => t.drivers && t.drivers.length === ds.length && ds.every((d) => t.drivers!.includes(d)));
  if (existing) throw new EditError(`"${existing.name}" already corrects ${ds.join(' × ')}`);
  return { targets: [...targets, { name: n, lo: 0, hi: 1, drivers: ds, shapes: [{ knot: 1, delta: new Float32Array(0) }] }], name: n };
}
