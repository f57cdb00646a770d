/**
 * Personalises a rig's targets from example shapes of the same head (Li et al. 2010, survey §3.2):
 * the targets as they are (transferred, or the rig's own) are the prior, the examples (the file's
 * own expressions, sculpts, poses from a take) are reproduced at weights that are refined
 * alternately with the targets. Examples without weights start from none (the weights are then
 * found from the prior); an example named like a target counts as that target at weight 1.
 * In-betweens follow their target's change, scaled by their knot. On a symmetric head each
 * example's mirror image is an example too (mirror-examples.ts).
 *
 * @example
 * const { deltas, weights } = personaliseRig(rig, [...sceneDeltas(head)].map(([name, delta]) => ({ name, delta })));
 * applyShapes(rig, deltas);
 */
import { personaliseTargets, type PersonaliseOptions } from '../core';
import type { AutoRig } from './auto-rig';
import { headSymmetry, mirroredExamples, type HeadSymmetry } from './mirror-examples';

export interface Example {
  name: string;
  /** Displacement per vertex from the neutral (x y z), in the shapes' space. */
  delta: Float32Array;
  /** Approximate weight per target name, if known. */
  weights?: Record<string, number>;
}

export interface PersonaliseRigOptions extends PersonaliseOptions {
  /** Add each example's mirror image when the head is symmetric (default true). */
  mirror?: boolean;
}

/** A rig's shapes as the personalisation sees them: target names, and per shape its target (index into `names`), knot and delta. */
export interface ShapeSet {
  names: string[];
  shapes: { target: number; knot: number }[];
  deltas: Float32Array[];
}

export interface Personalised {
  /** Every shape's new delta, in the set's order. */
  deltas: Float32Array[];
  examples: string[];
  /** Per example, the weights it was reproduced at (given, or found), the ones not 0 by name. */
  weights: Record<string, number>[];
  mirrored: boolean;
}

/** A personalisation put together and waiting for its solve (`personaliseTargets` here or in a worker). */
export interface PersonaliseJob {
  prior: Float32Array[];
  examples: Float32Array[];
  /** One row per example (the mirror images' after them), refined in place by the solve. */
  weights: Float64Array[];
  options: PersonaliseOptions;
  /** The result, from the solve's targets (one per prior target). */
  finish(mine: Float32Array[]): Personalised;
}

/**
 * The personalisation of the targets of `set` that have a shape at knot 1, put together (those
 * shapes are the prior; a target's other shapes follow its change scaled by their knot, targets
 * without one are left as they are). `symmetry` is asked for only when an example with weights
 * will be mirrored. `solvePersonalise` solves it on this thread, `personaliseInWorker` off it.
 *
 * @example
 * const job = personaliseJob({ names, shapes, deltas }, examples, () => sym);
 * const p = job.finish(await personaliseInWorker(job, signal));
 */
export function personaliseJob(set: ShapeSet, examples: Example[], symmetry: (() => HeadSymmetry | null) | null, o: PersonaliseOptions = {}): PersonaliseJob {
  const main = set.names.map((_, t) => set.shapes.findIndex((s) => s.target === t && s.knot === 1));
  const used = main.flatMap((k, t) => (k >= 0 ? [t] : []));
  const names = used.map((t) => set.names[t]);
  const prior = used.map((t) => set.deltas[main[t]]);
  const given = examples.map((e) => {
    const w = new Float64Array(names.length);
    names.forEach((n, i) => { w[i] = e.weights?.[n] ?? (e.name === n ? 1 : 0); });
    return w;
  });
  // examples with no weights get theirs from the prior, alternating with the targets (4 rounds: the
  // first only finds weights); given weights are kept as they are (1 round), since refining them
  // against the transferred targets measured worse (docs/autorig.md)
  const unknown = given.some((w) => w.every((x) => x === 0));
  // the mirror images of the examples whose weights are given (one without weights would get its
  // image's weights from the same prior: no new information, only more pull away from the prior)
  const known = examples.flatMap((e, j) => (given[j].some((x) => x > 0) ? [j] : []));
  const sym = symmetry && known.length ? symmetry() : null;
  const mirrored = sym ? mirroredExamples(sym, names, known.map((j) => examples[j].delta), known.map((j) => given[j])) : null;
  const slot = new Map(used.map((t, i) => [t, i]));
  return {
    prior,
    examples: [...examples.map((e) => e.delta), ...(mirrored?.examples ?? [])],
    weights: [...given, ...(mirrored?.weights ?? [])],
    // a target's amplitude is only told apart from the weights when the weights are given
    options: { ...o, rounds: o.rounds ?? (unknown ? 4 : 1), amplitude: o.amplitude ?? !unknown },
    finish: (mine) => {
      const deltas = set.deltas.map((d, k) => {
        const s = set.shapes[k], i = slot.get(s.target);
        if (i === undefined) return d;
        if (main[s.target] === k) return mine[i];
        const out = new Float32Array(d.length);
        for (let v = 0; v < d.length; v++) out[v] = d[v] + s.knot * (mine[i][v] - prior[i][v]);
        return out;
      });
      return { deltas, examples: examples.map((e) => e.name), mirrored: !!mirrored, weights: given.map((w) => Object.fromEntries(names.map((n, i) => [n, w[i]]).filter(([, x]) => x !== 0))) };
    },
  };
}

/** Runs a job's solve here, on this thread (`personaliseInWorker` runs it off it). */
export function solvePersonalise(job: PersonaliseJob): Float32Array[] {
  return job.prior.length ? personaliseTargets(job.prior, job.examples, job.weights, job.options) : [];
}

/** `personaliseJob` on an auto-rig: the transferred targets are the prior, the head's plane of symmetry mirrors the examples (`paired`: the share of its vertices paired, 0 when it was not needed). */
export function personaliseRigJob(rig: AutoRig, examples: Example[], o: PersonaliseRigOptions = {}): PersonaliseJob & { paired: number } {
  const names = rig.template.targets.map((t) => t.name);
  const shapes = rig.template.shapes.map((s) => ({ target: names.indexOf(s.target), knot: s.knot }));
  let paired = 0;
  // personaliseJob asks for the symmetry while it runs, so `paired` is known when it returns
  const sym = o.mirror === false ? null : () => { const h = headSymmetry(rig); paired = h?.paired ?? 0; return h; };
  const job = personaliseJob({ names, shapes, deltas: rig.deltas }, examples, sym, o);
  return { ...job, paired };
}

/** Personalises an auto-rig's targets at once (see `personaliseRigJob`). */
export function personaliseRig(rig: AutoRig, examples: Example[], o: PersonaliseRigOptions = {}): Personalised & { paired: number } {
  const job = personaliseRigJob(rig, examples, o);
  return { ...job.finish(solvePersonalise(job)), paired: job.paired };
}
