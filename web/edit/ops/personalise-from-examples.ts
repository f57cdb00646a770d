/**
 * Personalise from examples (Li et al. 2010, survey §3.2) on the loaded rig: targets marked as
 * examples (made by *New from mix* at a pose of sliders, drags or a take's frame and then sculpted,
 * or read from a file) show how the face really looks at their approximate weights; the rig's other
 * targets are moved, as little as they can be, so that the rig reproduces those examples. Weights
 * not known are found from the targets first and refined alternately with them. On a rig that is
 * symmetric across x = 0, each example with weights counts a second time as its mirror image. The
 * examples stay in the rig (with the weights they were reproduced at) unless `removeExamples`.
 *
 * @example
 * const r = personaliseFromExamples(model, readTargets(model), { examples: ['mix'] });
 * r.report; // [{ name: 'mix', before: 0.41, after: 0.08, weights: { mouthSmileLeft: 0.7, … } }]
 */
import type { PersonaliseOptions } from '../../core';
import type { RigModel } from '../../rig/rig-model';
import { personaliseJob, solvePersonalise, type Example, type PersonaliseJob } from '../../rigging/personalise-rig';
import type { HeadSymmetry } from '../../rigging/mirror-examples';
import { rigMirrorMap } from '../mirror-maps';
import { EditError, shapeDelta, targetDeltaAt, targetNamed, type EditTarget } from '../rig-targets';

export interface PersonaliseFromExamplesOptions extends PersonaliseOptions {
  /** The example targets to learn from (default: every target marked as an example). */
  examples?: string[];
  /** Add each example's mirror image when the rig is symmetric across x = 0 (default true). */
  mirror?: boolean;
  /** Delete the examples from the rig afterwards (default false). */
  removeExamples?: boolean;
}

/** How well the rig reproduces one example: ‖rig(w) − example‖ / ‖example‖ before and after, at the weights used. */
export interface ExampleFit { name: string; before: number; after: number; weights: Record<string, number> }

/** The rig's targets that are examples (marked, and not combination targets). */
export function exampleTargets(targets: EditTarget[]): EditTarget[] {
  return targets.filter((t) => t.example && !t.drivers);
}

/** What `personaliseFromExamples` returns. */
export interface PersonalisedRig { targets: EditTarget[]; report: ExampleFit[]; mirrored: boolean }

/**
 * The personalisation put together on the rig's targets, its solve still to run (here with
 * `personaliseFromExamples`, or in a worker: `finish(await personaliseInWorker(plan.job))`). Throws
 * an `EditError` saying why when there is nothing to personalise from.
 *
 * @example
 * const plan = planPersonalise(model, readTargets(model));
 * const result = plan.finish(await personaliseInWorker(plan.job, signal));
 */
export function planPersonalise(model: RigModel, targets: EditTarget[], o: PersonaliseFromExamplesOptions = {}): { job: PersonaliseJob; examples: string[]; finish(mine: Float32Array[]): PersonalisedRig } {
  const chosen = o.examples ? o.examples.map((n) => targetNamed(targets, n)) : exampleTargets(targets);
  if (!chosen.length) throw new EditError('no examples: pose the face, press New from mix, sculpt it into the expression it should be, and choose it as an example');
  for (const t of chosen) {
    if (!t.example || t.drivers) throw new EditError(`"${t.name}" is not an example`);
    if (!t.shapes.some((s) => s.knot === 1)) throw new EditError(`the example "${t.name}" has no shape at weight 1`);
  }
  const isExample = new Set(chosen.map((t) => t.name));
  const prior = targets.filter((t) => !t.drivers && !isExample.has(t.name));
  if (!prior.length) throw new EditError('the rig has no targets besides the examples to personalise');
  const examples: Example[] = chosen.map((t) => {
    const delta = shapeDelta(model, t.shapes.find((s) => s.knot === 1)!);
    if (!delta.some((x) => x !== 0)) throw new EditError(`the example "${t.name}" does not move the face`);
    for (const n of Object.keys(t.example!)) if (isExample.has(n)) throw new EditError(`the example "${t.name}" has a weight on "${n}", which is an example too`);
    return { name: t.name, delta, weights: t.example };
  });
  const shapes = prior.flatMap((t, i) => t.shapes.map((s) => ({ target: i, knot: s.knot, shape: s })));
  const set = { names: prior.map((t) => t.name), shapes, deltas: shapes.map((s) => shapeDelta(model, s.shape)) };
  const job = personaliseJob(set, examples, o.mirror === false ? null : () => rigSymmetry(model), o);
  return {
    job,
    examples: chosen.map((t) => t.name),
    finish: (mine) => {
      const p = job.finish(mine);
      // the personalised targets, each shape replaced only where it changed
      let k = 0;
      const next = new Map(prior.map((t) => [t, { ...t, shapes: t.shapes.map((s) => { const d = p.deltas[k], old = set.deltas[k++]; return d === old ? s : { knot: s.knot, delta: d }; }) }]));
      const report = examples.map((e, j): ExampleFit => ({
        name: e.name, weights: p.weights[j],
        before: fitError(model, prior, e.delta, p.weights[j]),
        after: fitError(model, prior.map((t) => next.get(t)!), e.delta, p.weights[j]),
      }));
      const out = targets.flatMap((t) => {
        if (isExample.has(t.name)) return o.removeExamples ? [] : [{ ...t, example: p.weights[chosen.indexOf(t)] }];
        return [next.get(t) ?? t];
      });
      return { targets: out, report, mirrored: p.mirrored };
    },
  };
}

/** Personalises the rig's targets from its examples at once (see the file comment and `planPersonalise`). */
export function personaliseFromExamples(model: RigModel, targets: EditTarget[], o: PersonaliseFromExamplesOptions = {}): PersonalisedRig {
  const plan = planPersonalise(model, targets, o);
  return plan.finish(solvePersonalise(plan.job));
}

/** ‖Σ_t targets(w_t) − example‖ / ‖example‖, the rig evaluated with its in-betweens. */
function fitError(model: RigModel, targets: EditTarget[], example: Float32Array, weights: Record<string, number>): number {
  const sum = new Float32Array(example.length);
  for (const t of targets) {
    const w = weights[t.name];
    if (!w) continue;
    const d = targetDeltaAt(model, t, w);
    for (let i = 0; i < sum.length; i++) sum[i] += d[i];
  }
  let e = 0, n = 0;
  for (let i = 0; i < sum.length; i++) { e += (sum[i] - example[i]) ** 2; n += example[i] ** 2; }
  return Math.sqrt(e / n);
}

/** The rig's symmetry across x = 0 (its bind-pose space), or null when fewer than 90% of its vertices have a twin. */
function rigSymmetry(model: RigModel): HeadSymmetry | null {
  const m = rigMirrorMap(model);
  const nv = model.core.vertexCount;
  const unpaired = m.unmatched.reduce((s, u) => s + u.count, 0);
  if (unpaired > 0.1 * nv) return null;
  return { twin: m.twin, normal: [1, 0, 0], offset: 0, paired: 1 - unpaired / nv };
}
