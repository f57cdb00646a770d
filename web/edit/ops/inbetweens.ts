/**
 * In-betweens (survey §2.3, Eq 2.3 as the core evaluates it): add a shape at a weight, move its
 * knot, delete it. A new in-between starts as the target's own delta at that weight (nothing
 * changes until you sculpt it) or as the current mix.
 *
 * @example
 * let t = addInbetween(model, targets, 'jawOpen', 0.5);          // then sculpt it at jawOpen = 0.5
 * t = moveInbetween(t, 'jawOpen', 0.5, 0.4);
 */
import type { RigModel } from '../../rig/rig-model';
import { EditError, targetDeltaAt, targetNamed, type EditTarget } from '../rig-targets';

function checkKnot(t: EditTarget, knot: number, except?: number) {
  if (!Number.isFinite(knot) || knot === 0) throw new EditError('an in-between sits at a weight other than 0');
  if (knot < t.lo - 1e-6 || knot > t.hi + 1e-6) throw new EditError(`an in-between of "${t.name}" sits within its range (${t.lo} to ${t.hi})`);
  if (t.shapes.some((s) => s.knot !== except && Math.abs(s.knot - knot) < 1e-4)) throw new EditError(`"${t.name}" already has a shape at ${knot}`);
}

/** Adds an in-between to target `name` at weight `knot`: its delta at that weight, or `delta` (e.g. the current mix). */
export function addInbetween(model: RigModel, targets: EditTarget[], name: string, knot: number, delta?: Float32Array): EditTarget[] {
  const t = targetNamed(targets, name);
  if (t.drivers) throw new EditError('combination targets have no in-betweens');
  checkKnot(t, knot);
  const d = delta ?? targetDeltaAt(model, t, knot);
  const shapes = [...t.shapes, { knot, delta: d }].sort((a, b) => a.knot - b.knot);
  return targets.map((x) => (x === t ? { ...x, shapes } : x));
}

/** Moves the shape of `name` at `from` to knot `to` (it keeps its delta). */
export function moveInbetween(targets: EditTarget[], name: string, from: number, to: number): EditTarget[] {
  const t = targetNamed(targets, name);
  const s = t.shapes.find((x) => Math.abs(x.knot - from) < 1e-6);
  if (!s) throw new EditError(`"${name}" has no shape at ${from}`);
  checkKnot(t, to, s.knot);
  const shapes = t.shapes.map((x) => (x === s ? { ...x, knot: to } : x)).sort((a, b) => a.knot - b.knot);
  return targets.map((x) => (x === t ? { ...x, shapes } : x));
}

/** Deletes the shape of `name` at `knot` (a target keeps at least one shape). */
export function deleteInbetween(targets: EditTarget[], name: string, knot: number): EditTarget[] {
  const t = targetNamed(targets, name);
  if (t.shapes.length < 2) throw new EditError(`"${name}" has only this shape: delete the target instead`);
  const shapes = t.shapes.filter((x) => Math.abs(x.knot - knot) >= 1e-6);
  if (shapes.length === t.shapes.length) throw new EditError(`"${name}" has no shape at ${knot}`);
  return targets.map((x) => (x === t ? { ...x, shapes } : x));
}
