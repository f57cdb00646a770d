/**
 * Marking personalisation examples and giving their approximate weights (see
 * personalise-from-examples.ts). Each returns a new list or throws an `EditError` saying why not.
 *
 * @example
 * let t = markExamples(targets, ['halfSmile'], true);   // an example, weights not known ({})
 * t = setExampleWeights(t, 'halfSmile', { mouthSmileLeft: 0.5 });
 */
import { EditError, targetNamed, type EditTarget } from '../rig-targets';

/** Marks targets as examples (keeping weights they had; `{}` when new) or makes them ordinary targets again. */
export function markExamples(targets: EditTarget[], names: string[], on: boolean): EditTarget[] {
  return targets.map((x) => {
    if (!names.includes(x.name)) return x;
    if (on && x.drivers) throw new EditError(`"${x.name}" is a combination target, not an expression`);
    return { ...x, example: on ? (x.example ?? {}) : undefined };
  });
}

/** Sets an example's weights ({}: not known); each must be on an ordinary target of the rig, within its range. */
export function setExampleWeights(targets: EditTarget[], name: string, weights: Record<string, number>): EditTarget[] {
  const ex = targetNamed(targets, name);
  if (!ex.example) throw new EditError(`"${name}" is not an example: press Use as example first`);
  for (const [n, x] of Object.entries(weights)) {
    const t = targets.find((y) => y.name === n);
    if (!t) throw new EditError(`the rig has no target "${n}"`);
    if (t === ex || t.example || t.drivers) throw new EditError(`"${n}" is ${t === ex ? 'the example itself' : t.drivers ? 'a combination target' : 'an example too'}: weights go on the rig's ordinary targets`);
    if (!Number.isFinite(x) || x < t.lo || x > t.hi) throw new EditError(`${n}'s weight ${x} is outside its range [${t.lo}, ${t.hi}]`);
  }
  return targets.map((y) => (y === ex ? { ...y, example: weights } : y));
}
