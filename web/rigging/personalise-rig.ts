/**
 * Personalises an auto-rig from example shapes of the same head (Li et al. 2010, survey §3.2):
 * the transferred targets are the prior, the examples (the file's own expressions, sculpts, poses
 * from a take) are reproduced at weights that are refined alternately with the targets. Examples
 * without weights start from none (the weights are then found from the prior); an example named
 * like a target counts as that target at weight 1. In-betweens follow their target's change,
 * scaled by their knot. On a symmetric head each example's mirror image is an example too
 * (mirror-examples.ts).
 *
 * @example
 * const { deltas, weights } = personaliseRig(rig, [...sceneDeltas(head)].map(([name, delta]) => ({ name, delta })));
 * applyShapes(rig, deltas);
 */
import { personaliseTargets, type PersonaliseOptions } from '../core';
import type { AutoRig } from './auto-rig';
import { headSymmetry, mirroredExamples } from './mirror-examples';

export interface Example {
  name: string;
  /** Scene-space displacement per head vertex (x y z). */
  delta: Float32Array;
  /** Approximate weight per target name, if known. */
  weights?: Record<string, number>;
}

export interface PersonaliseRigOptions extends PersonaliseOptions {
  /** Add each example's mirror image when the head is symmetric (default true). */
  mirror?: boolean;
}

export function personaliseRig(rig: AutoRig, examples: Example[], o: PersonaliseRigOptions = {}): { deltas: Float32Array[]; examples: string[]; weights: Record<string, number>[]; mirrored: boolean; paired: number } {
  const shapes = rig.template.shapes;
  const main = rig.template.targets.map((t) => shapes.findIndex((s) => s.target === t.name && s.knot === 1));
  const names = rig.template.targets.map((t) => t.name);
  const prior = main.map((k) => rig.deltas[k]);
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
  const sym = o.mirror === false || !known.length ? null : headSymmetry(rig);
  const mirrored = sym ? mirroredExamples(sym, names, known.map((j) => examples[j].delta), known.map((j) => given[j])) : null;
  const input = {
    examples: [...examples.map((e) => e.delta), ...(mirrored?.examples ?? [])],
    weights: [...given, ...(mirrored?.weights ?? [])],
  };
  // a target's amplitude is only told apart from the weights when the weights are given
  const mine = personaliseTargets(prior, input.examples, input.weights, { ...o, rounds: o.rounds ?? (unknown ? 4 : 1), amplitude: o.amplitude ?? !unknown });
  const deltas = rig.deltas.map((d, k) => {
    const s = shapes[k], t = names.indexOf(s.target);
    if (main[t] === k) return mine[t];
    const out = new Float32Array(d.length);
    for (let i = 0; i < d.length; i++) out[i] = d[i] + s.knot * (mine[t][i] - prior[t][i]);
    return out;
  });
  return { deltas, examples: examples.map((e) => e.name), mirrored: !!mirrored, paired: sym?.paired ?? 0, weights: given.map((w) => Object.fromEntries(names.map((n, i) => [n, w[i]]).filter(([, x]) => (x as number) > 0))) };
}
