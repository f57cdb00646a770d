/**
 * Target list edits: rename, delete, duplicate, reorder, slider range, region group. Each returns
 * a new list (the input is left as it was) or throws an `EditError` saying why not.
 *
 * @example
 * let t = renameTarget(targets, 'Key 1', 'smile');
 * t = setRange(t, ['smile'], -1, 1);
 */
import { EditError, nameProblem, targetNamed, uniqueName, type EditTarget } from '../rig-targets';
import { MAX_RANGE } from '../../rig/rig-model';

const copy = (t: EditTarget): EditTarget => ({ ...t, drivers: t.drivers ? [...t.drivers] : undefined, example: t.example ? { ...t.example } : undefined, shapes: t.shapes.map((s) => ({ ...s })) });

/** Renames a target (names stay unique; combination targets follow their renamed drivers, examples their renamed weights). */
export function renameTarget(targets: EditTarget[], from: string, to: string): EditTarget[] {
  const t = targetNamed(targets, from);
  const why = nameProblem(targets, to, t);
  if (why) throw new EditError(why);
  return targets.map((x) => {
    const c = copy(x);
    if (x === t) c.name = to;
    if (c.drivers) c.drivers = c.drivers.map((d) => (d === from ? to : d));
    if (c.example && from in c.example) c.example = Object.fromEntries(Object.entries(c.example).map(([n, w]) => [n === from ? to : n, w]));
    return c;
  });
}

/** Deletes targets; refuses to leave a combination target without one of its drivers. */
export function removeTargets(targets: EditTarget[], names: string[]): EditTarget[] {
  const gone = new Set(names);
  for (const n of names) targetNamed(targets, n);
  for (const t of targets) {
    if (gone.has(t.name) || !t.drivers) continue;
    const lost = t.drivers.filter((d) => gone.has(d));
    if (lost.length) throw new EditError(`${lost.join(' and ')} drive${lost.length === 1 ? 's' : ''} the combination target "${t.name}": delete it too, or first`);
  }
  return targets.filter((t) => !gone.has(t.name)).map(copy);
}

/** Duplicates a target right after itself as `<name>Copy` (or `<name>Copy2`…). */
export function duplicateTarget(targets: EditTarget[], name: string): { targets: EditTarget[]; name: string } {
  const t = targetNamed(targets, name);
  const c = copy(t);
  c.name = uniqueName(targets, `${name}Copy`);
  const out = targets.map(copy);
  out.splice(targets.indexOf(t) + 1, 0, c);
  return { targets: out, name: c.name };
}

/** Moves targets `names` by `by` places (negative: up), keeping their order among themselves. */
export function moveTargets(targets: EditTarget[], names: string[], by: number): EditTarget[] {
  const out = targets.map(copy);
  const set = new Set(names);
  const step = by < 0 ? -1 : 1;
  for (let n = 0; n < Math.abs(by); n++) {
    const idx = out.map((t, i) => (set.has(t.name) ? i : -1)).filter((i) => i >= 0);
    if (step < 0 ? idx[0] === 0 : idx[idx.length - 1] === out.length - 1) break;
    for (const i of step < 0 ? idx : idx.reverse()) [out[i], out[i + step]] = [out[i + step], out[i]];
  }
  return out;
}

/** Sets the slider range of targets (lo < hi, within ±MAX_RANGE; negative weights allowed). */
export function setRange(targets: EditTarget[], names: string[], lo: number, hi: number): EditTarget[] {
  if (!(Number.isFinite(lo) && Number.isFinite(hi) && lo < hi)) throw new EditError('a range needs a minimum below its maximum');
  if (Math.abs(lo) > MAX_RANGE || Math.abs(hi) > MAX_RANGE) throw new EditError(`ranges stay within ±${MAX_RANGE}`);
  const set = new Set(names);
  for (const n of names) targetNamed(targets, n);
  return targets.map((t) => (set.has(t.name) ? { ...copy(t), lo, hi } : copy(t)));
}

/** Assigns targets to a region group ('' puts them back in the group their name implies). */
export function setGroup(targets: EditTarget[], names: string[], group: string): EditTarget[] {
  const set = new Set(names);
  for (const n of names) targetNamed(targets, n);
  const g = group.trim().slice(0, 40);
  return targets.map((t) => (set.has(t.name) ? { ...copy(t), group: g || undefined } : copy(t)));
}
