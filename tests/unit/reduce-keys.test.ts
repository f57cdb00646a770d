import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { parseLiveLinkCsv } from '../../web/io/llf-csv';
import { reduceKeys } from '../../web/record/reduce-keys';
import { evalKeys } from '../../web/record/key-curves';
import { deleteKey, insertKey, moveKey } from '../../web/record/edit-keys';
import { bakeKeys, maxKeyError } from '../../web/record/bake-keys';
import { createTake, duplicateTake } from '../../web/record/take';

const DATA = process.env.BLENDFACE_DATA ?? join(__dirname, '../../../shared/data');

describe('reduce keys (joint CUBICSPLINE fit)', () => {
  it('keeps a third of the keys or fewer on a real take, within 0.01 at every frame', () => {
    const { take } = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), 'alex_rom_3.csv');
    const keys = reduceKeys(take, { tolerance: 0.01 });
    const fraction = keys.times.length / take.times.length;
    expect(maxKeyError(take, keys)).toBeLessThanOrEqual(0.01);
    expect(fraction).toBeLessThanOrEqual(1 / 3);
    expect(keys.times[0]).toBe(0);
    for (let i = 1; i < keys.times.length; i++) expect(keys.times[i]).toBeGreaterThan(keys.times[i - 1]);
  });

  it('reproduces a smooth curve with few keys, and a tolerance of 0 keeps every frame', () => {
    const times = Array.from({ length: 121 }, (_, i) => i / 60);
    const take = createTake('s', ['a', 'b'], times, times.map((t) => [0.5 + 0.5 * Math.sin(t * 3), t / 2]));
    const keys = reduceKeys(take, { tolerance: 1e-3 });
    expect(keys.times.length).toBeLessThan(20);
    expect(maxKeyError(take, keys)).toBeLessThanOrEqual(1e-3);
    const exact = reduceKeys(take, { tolerance: 0 });
    expect(exact.times.length).toBe(121);
  });

  it('edits keys: insert keeps the curve, move sets the value, delete keeps the ends, bake writes frames', () => {
    const times = Array.from({ length: 61 }, (_, i) => i / 60);
    const take = createTake('e', ['a'], times, times.map((t) => [t]));
    const keys = reduceKeys(take, { tolerance: 1e-4 });
    const before = evalKeys(keys, 1, 0, 0.37);
    const i = insertKey(keys, 1, 0.5);
    expect(keys.times[i]).toBe(0.5);
    expect(evalKeys(keys, 1, 0, 0.37)).toBeCloseTo(before, 3);
    moveKey(keys, 1, i, 0.5, 0, 0.9);
    expect(evalKeys(keys, 1, 0, 0.5)).toBeCloseTo(0.9, 6);
    expect(deleteKey(keys, 1, 0)).toBe(false);
    expect(deleteKey(keys, 1, i)).toBe(true);
    const copy = duplicateTake(take);
    copy.keys = keys;
    bakeKeys(copy);
    expect(copy.weights[30]).toBeCloseTo(0.5, 3);
    expect(take.weights[30]).toBeCloseTo(0.5, 6); // the original take is untouched
  });
});
