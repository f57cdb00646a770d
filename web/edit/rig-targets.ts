/**
 * The rig's targets as the editor works on them: names, ranges, groups, combination drivers and
 * shapes, each shape either unchanged (`from`: its index among the loaded rig's shapes, so its
 * morph attributes are reused as they are) or new (`delta`: dense x y z per core vertex). Every
 * editing operation (`ops/`) takes a list of these and returns a new one; `writeTargets` puts a
 * list into the scene.
 *
 * @example
 * const targets = readTargets(model);
 * const next = renameTarget(targets, 'jawOpen', 'jaw_open');
 */
import type { RigModel } from '../rig/rig-model';
import { shapeCoefficients } from '../rig/inbetweens';

export interface EditShape {
  knot: number;
  /** Index of the loaded rig's shape this one is, unchanged. */
  from?: number;
  /** A new or edited delta (x y z per core vertex; empty for all zeros); wins over `from`. */
  delta?: Float32Array;
}

export interface EditTarget {
  name: string;
  lo: number;
  hi: number;
  group?: string;
  /** Combination target: the names of the targets whose weights' product drives it. */
  drivers?: string[];
  /** An example expression for personalisation (ops/personalise-from-examples.ts): the approximate weights of the targets it shows ({} when not known). */
  example?: Record<string, number>;
  shapes: EditShape[];
}

/** The loaded rig's targets, every shape by reference (nothing copied). */
export function readTargets(model: RigModel): EditTarget[] {
  let s = 0;
  return model.targets.map((t) => ({
    name: t.name, lo: t.lo, hi: t.hi, group: t.group, drivers: t.drivers ? [...t.drivers] : undefined, example: t.example ? { ...t.example } : undefined,
    shapes: t.knots.map((knot) => ({ knot, from: s++ })),
  }));
}

/** A shape's delta (dense, x y z per core vertex): its own, or a copy of the loaded rig's. */
export function shapeDelta(model: RigModel, shape: EditShape): Float32Array {
  if (shape.delta) return shape.delta.length ? shape.delta : new Float32Array(model.core.vertexCount * 3);
  if (shape.from === undefined) throw new Error('a shape with neither a delta nor a source');
  return model.core.shapeDelta(shape.from);
}

/** A target's delta at weight `w` (its shapes' hat-function blend, Eq 2.3), dense. */
export function targetDeltaAt(model: RigModel, target: EditTarget, w: number): Float32Array {
  const c = new Array<number>(target.shapes.length).fill(0);
  shapeCoefficients(target.shapes.map((s) => s.knot), w, c);
  const out = new Float32Array(model.core.vertexCount * 3);
  target.shapes.forEach((s, j) => {
    if (!c[j]) return;
    const d = shapeDelta(model, s);
    for (let i = 0; i < out.length; i++) out[i] += c[j] * d[i];
  });
  return out;
}

/** Why `name` cannot name a target among `targets` (besides `except`), or '' when it can. */
export function nameProblem(targets: EditTarget[], name: string, except?: EditTarget): string {
  if (!name.trim()) return 'a target needs a name';
  if (name !== name.trim()) return 'a name cannot start or end with spaces';
  if (/@-?\d*\.?\d+$/.test(name)) return `"${name}" ends like an in-between (name@weight); choose another name`;
  if (name.length > 120) return 'names are at most 120 characters';
  if (targets.some((t) => t !== except && t.name === name)) return `a target named "${name}" exists already`;
  return '';
}

/** `base`, or `base2`, `base3`… whichever no target has. */
export function uniqueName(targets: EditTarget[], base: string): string {
  const taken = new Set(targets.map((t) => t.name));
  if (!taken.has(base)) return base;
  for (let i = 2; ; i++) if (!taken.has(`${base}${i}`)) return `${base}${i}`;
}

/** The target named `name`, or an error naming it. */
export function targetNamed(targets: EditTarget[], name: string): EditTarget {
  const t = targets.find((x) => x.name === name);
  if (!t) throw new EditError(`there is no target "${name}"`);
  return t;
}

/** An edit the editor refuses, with the reason to show (the rig is left as it was). */
export class EditError extends Error {}
