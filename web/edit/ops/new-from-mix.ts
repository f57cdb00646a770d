/**
 * New target from the current mix: what the face shows now (any mix of weights, drags or a
 * tracked frame; the morph, not the head pose) becomes a target's delta from the neutral.
 *
 * @example
 * const { targets, name } = newTargetFromMix(model, readTargets(model), 'halfSmile');
 */
import type { RigModel } from '../../rig/rig-model';
import { EditError, nameProblem, uniqueName, type EditTarget } from '../rig-targets';

export function newTargetFromMix(model: RigModel, targets: EditTarget[], name?: string): { targets: EditTarget[]; name: string } {
  const n = name ?? uniqueName(targets, 'mix');
  const why = nameProblem(targets, n);
  if (why) throw new EditError(why);
  const morphed = model.core.morphed();
  const neutral = model.neutral;
  const delta = new Float32Array(neutral.length);
  let moved = false;
  for (let i = 0; i < delta.length; i++) { delta[i] = morphed[i] - neutral[i]; if (delta[i] !== 0) moved = true; }
  if (!moved) throw new EditError('the face is at its neutral: dial in some targets (or drag, or track) first');
  return { targets: [...targets, { name: n, lo: 0, hi: 1, shapes: [{ knot: 1, delta }] }], name: n };
}
