/**
 * New target from the current mix: what the face shows now (any mix of weights, drags or a
 * tracked frame; the morph, not the head pose) becomes a target's delta from the neutral. Given
 * the weights that made it, the new target is also an example for personalisation at those
 * weights (sculpt it into the expression the face should have made; ops/personalise-from-examples.ts).
 *
 * @example
 * const { targets, name } = newTargetFromMix(model, readTargets(model), 'halfSmile', { mouthSmileLeft: 0.5 });
 */
import type { RigModel } from '../../rig/rig-model';
import { EditError, nameProblem, uniqueName, type EditTarget } from '../rig-targets';

export function newTargetFromMix(model: RigModel, targets: EditTarget[], name?: string, weights?: Record<string, number>): { targets: EditTarget[]; name: string } {
  const n = name ?? uniqueName(targets, 'mix');
  const why = nameProblem(targets, n);
  if (why) throw new EditError(why);
  const morphed = model.core.morphed();
  const neutral = model.neutral;
  const delta = new Float32Array(neutral.length);
  let moved = false;
  for (let i = 0; i < delta.length; i++) { delta[i] = morphed[i] - neutral[i]; if (delta[i] !== 0) moved = true; }
  if (!moved) throw new EditError('the face is at its neutral: dial in some targets (or drag, or track) first');
  // the weights of ordinary targets only (a combination target's weight follows its drivers')
  const plain = new Set(targets.filter((t) => !t.drivers).map((t) => t.name));
  const example = weights ? Object.fromEntries(Object.entries(weights).filter(([t, w]) => plain.has(t) && w !== 0 && Number.isFinite(w))) : undefined;
  return { targets: [...targets, { name: n, lo: 0, hi: 1, example, shapes: [{ knot: 1, delta }] }], name: n };
}
