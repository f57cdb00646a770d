import { describe, expect, it, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { initCore, splitLeftRight, flipped, mirrorMap, pca } from '../../web/core';
import { renameTarget, removeTargets, duplicateTarget, moveTargets, setRange, setGroup } from '../../web/edit/ops/target-list';
import { addCombination } from '../../web/edit/ops/combination';
import { moveInbetween, deleteInbetween } from '../../web/edit/ops/inbetweens';
import { sideNames, otherSide } from '../../web/edit/ops/side-names';
import { EditError, nameProblem, type EditTarget } from '../../web/edit/rig-targets';
import { seededRandom } from '../support/random.mjs';

const ROOT = join(import.meta.dirname, '../..');
beforeAll(async () => { await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm'))); });

const t = (name: string, extra: Partial<EditTarget> = {}): EditTarget => ({ name, lo: 0, hi: 1, shapes: [{ knot: 1, from: 0 }], ...extra });
const rig = () => [t('jawOpen', { shapes: [{ knot: 0.5, from: 0 }, { knot: 1, from: 1 }] }), t('mouthSmileLeft'), t('fix', { drivers: ['jawOpen', 'mouthSmileLeft'] })];

describe('target list operations', () => {
  it('rename keeps names unique, refuses in-between-like names and carries combination drivers along', () => {
    const r = renameTarget(rig(), 'jawOpen', 'jaw');
    expect(r.map((x) => x.name)).toEqual(['jaw', 'mouthSmileLeft', 'fix']);
    expect(r[2].drivers).toEqual(['jaw', 'mouthSmileLeft']);
    expect(() => renameTarget(rig(), 'jawOpen', 'fix')).toThrow(/exists already/);
    expect(() => renameTarget(rig(), 'jawOpen', 'jaw@0.5')).toThrow(/in-between/);
    expect(() => renameTarget(rig(), 'nope', 'x')).toThrow(EditError);
    expect(nameProblem(rig(), ' padded')).toMatch(/spaces/);
  });
  it('the input list is never modified', () => {
    const a = rig();
    const copy = JSON.stringify(a);
    renameTarget(a, 'jawOpen', 'jaw');
    setRange(a, ['jawOpen'], -1, 1);
    moveTargets(a, ['fix'], -2);
    expect(JSON.stringify(a)).toBe(copy);
  });
  it('delete refuses to orphan a combination target, unless it goes too', () => {
    expect(() => removeTargets(rig(), ['jawOpen'])).toThrow(/drives the combination target "fix"/);
    expect(removeTargets(rig(), ['jawOpen', 'fix']).map((x) => x.name)).toEqual(['mouthSmileLeft']);
  });
  it('duplicate, reorder, range and group', () => {
    const d = duplicateTarget(rig(), 'jawOpen');
    expect(d.name).toBe('jawOpenCopy');
    expect(d.targets.map((x) => x.name)).toEqual(['jawOpen', 'jawOpenCopy', 'mouthSmileLeft', 'fix']);
    expect(duplicateTarget(d.targets, 'jawOpen').name).toBe('jawOpenCopy2');
    expect(moveTargets(rig(), ['fix'], -1).map((x) => x.name)).toEqual(['jawOpen', 'fix', 'mouthSmileLeft']);
    expect(moveTargets(rig(), ['jawOpen'], -1).map((x) => x.name)).toEqual(['jawOpen', 'mouthSmileLeft', 'fix']);
    expect(moveTargets(rig(), ['jawOpen', 'mouthSmileLeft'], 5).map((x) => x.name)).toEqual(['fix', 'jawOpen', 'mouthSmileLeft']);
    const r = setRange(rig(), ['jawOpen'], -1, 2);
    expect([r[0].lo, r[0].hi]).toEqual([-1, 2]);
    expect(() => setRange(rig(), ['jawOpen'], 1, 1)).toThrow(/minimum below its maximum/);
    expect(() => setRange(rig(), ['jawOpen'], 0, 1e6)).toThrow(/within/);
    expect(setGroup(rig(), ['jawOpen', 'fix'], ' mouth ').map((x) => x.group)).toEqual(['mouth', undefined, 'mouth']);
    expect(setGroup(setGroup(rig(), ['jawOpen'], 'x'), ['jawOpen'], '')[0].group).toBeUndefined();
  });
  it('combination targets need two primary drivers and are not made twice', () => {
    const c = addCombination(rig().slice(0, 2), ['jawOpen', 'mouthSmileLeft']);
    expect(c.name).toBe('jawOpen_mouthSmileLeft');
    expect(c.targets.at(-1)!.drivers).toEqual(['jawOpen', 'mouthSmileLeft']);
    expect(() => addCombination(rig(), ['jawOpen'])).toThrow(/two or more/);
    expect(() => addCombination(rig(), ['jawOpen', 'fix'])).toThrow(/itself a combination/);
    expect(() => addCombination(rig(), ['mouthSmileLeft', 'jawOpen'])).toThrow(/already corrects/);
  });
  it('in-between knots move within the range, never onto 0 or another knot; the last shape stays', () => {
    expect(moveInbetween(rig(), 'jawOpen', 0.5, 0.3)[0].shapes.map((s) => s.knot)).toEqual([0.3, 1]);
    expect(() => moveInbetween(rig(), 'jawOpen', 0.5, 0)).toThrow(/other than 0/);
    expect(() => moveInbetween(rig(), 'jawOpen', 0.5, 1)).toThrow(/already has a shape/);
    expect(() => moveInbetween(rig(), 'jawOpen', 0.5, 2)).toThrow(/within its range/);
    expect(deleteInbetween(rig(), 'jawOpen', 0.5)[0].shapes.map((s) => s.knot)).toEqual([1]);
    expect(() => deleteInbetween(rig(), 'mouthSmileLeft', 1)).toThrow(/only this shape/);
  });
  it('side names follow the rig\'s own convention', () => {
    expect(sideNames(['eyeBlinkLeft', 'eyeBlinkRight'], 'browDown')).toEqual({ left: 'browDownLeft', right: 'browDownRight' });
    expect(sideNames(['Blink_L', 'Blink_R', 'Smile'], 'Brow')).toEqual({ left: 'Brow_L', right: 'Brow_R' });
    expect(sideNames(['blink.L', 'blink.R'], 'brow')).toEqual({ left: 'brow.L', right: 'brow.R' });
    expect(sideNames([], 'x')).toEqual({ left: 'xLeft', right: 'xRight' });
    expect(otherSide('eyeBlinkLeft')).toBe('eyeBlinkRight');
    expect(otherSide('Blink_R')).toBe('Blink_L');
    expect(otherSide('jawOpen')).toBeNull();
  });
});

describe('split, flip and PCA in the core (Node)', () => {
  const rnd = seededRandom(5);
  // a symmetric cloud: points and their mirror images, shuffled by construction order
  const half = 300;
  const pos = new Float32Array(half * 6);
  for (let i = 0; i < half; i++) {
    const x = 0.01 + rnd(), y = rnd() - 0.5, z = rnd() - 0.5;
    pos.set([x, y, z], i * 6);
    pos.set([-x, y, z], i * 6 + 3);
  }
  const delta = Float32Array.from({ length: pos.length }, () => rnd() - 0.5);
  it('the halves of a split add back to the delta (1e-6) and fall off across x = 0', () => {
    for (const width of [0, 0.2, 1]) {
      const { left, right } = splitLeftRight(pos, delta, width);
      for (let i = 0; i < delta.length; i++) expect(Math.abs(left[i] + right[i] - delta[i])).toBeLessThanOrEqual(1e-6);
      // far on the right (x < −width/2), nothing goes left
      for (let v = 0; v < pos.length / 3; v++) if (pos[v * 3] < -width / 2 - 1e-6) expect(Math.abs(left[v * 3 + 1])).toBe(0);
    }
  });
  it('a flip of a flip is the delta', () => {
    const { twin, unmatched } = mirrorMap(pos, 1e-5);
    expect(unmatched).toBe(0);
    const back = flipped(flipped(delta, twin), twin);
    expect(Array.from(back)).toEqual(Array.from(delta));
  });
  it('PCA with every component rebuilds every target; fewer components leave an error', () => {
    const targets = Array.from({ length: 10 }, () => Float32Array.from({ length: 600 }, () => rnd() - 0.5));
    const all = pca(targets, 10);
    expect(all.components.length).toBe(10);
    expect(Math.max(...all.error)).toBeLessThan(1e-5);
    const few = pca(targets, 3);
    expect(Math.min(...few.error)).toBeGreaterThan(1e-3);
    expect(Array.from(few.variance)).toEqual(Array.from(all.variance));
  });
});
