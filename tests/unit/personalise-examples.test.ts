// Personalise from examples on a rig (the editor's operation), where the truth is known: a
// symmetric grid face whose "artist" targets are the rig's targets plus a smooth change; examples
// are the artist rig at chosen weights. The personalised rig must come closer to the artist's at
// the examples and stay put where no example says anything.
import { describe, expect, it, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { initCore } from '../../web/core';
import { personaliseFromExamples } from '../../web/edit/ops/personalise-from-examples';
import { examplesFromObj } from '../../web/edit/ops/examples-from-file';
import { renameTarget } from '../../web/edit/ops/target-list';
import { newTargetFromMix } from '../../web/edit/ops/new-from-mix';
import { parseWeights, formatWeights } from '../../web/ui/edit-panel';
import type { EditTarget } from '../../web/edit/rig-targets';
import type { RigModel } from '../../web/rig/rig-model';

const ROOT = join(import.meta.dirname, '../..');
beforeAll(async () => { await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm'))); });

/** A 21 × 21 grid over x, y ∈ [−1, 1] (symmetric across x = 0) as much of a RigModel as the operations read. */
function gridModel(morphed?: Float32Array): RigModel {
  const n = 21, neutral = new Float32Array(n * n * 3);
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) neutral.set([-1 + (2 * i) / (n - 1), -1 + (2 * j) / (n - 1), 0], (j * n + i) * 3);
  const count = n * n;
  return {
    neutral,
    core: { vertexCount: count, shapeDelta: () => { throw new Error('every shape here has its delta'); }, morphed: () => morphed ?? neutral },
    bindings: [{ mesh: { name: 'face', geometry: { attributes: { position: { count } } } }, offset: 0, influence: new Int32Array(0) }],
  } as unknown as RigModel;
}

/** A bump of height h at (cx, cy) moving along z (and x by hx). */
function bump(model: RigModel, cx: number, cy: number, h: number, hx = 0): Float32Array {
  const p = model.neutral, d = new Float32Array(p.length);
  for (let v = 0; v < p.length / 3; v++) {
    const g = Math.exp(-((p[v * 3] - cx) ** 2 + (p[v * 3 + 1] - cy) ** 2) / 0.08);
    d[v * 3] = hx * g; d[v * 3 + 2] = h * g;
  }
  return d;
}
const add = (...ds: Float32Array[]) => ds.reduce((a, b) => a.map((x, i) => x + b[i]));
const scale = (d: Float32Array, k: number) => d.map((x) => x * k);
const dist = (a: Float32Array, b: Float32Array) => Math.sqrt(a.reduce((s, x, i) => s + (x - b[i]) ** 2, 0));
const target = (name: string, delta: Float32Array, extra: Partial<EditTarget> = {}): EditTarget => ({ name, lo: 0, hi: 1, shapes: [{ knot: 1, delta }], ...extra });

describe('personalise from examples', () => {
  const m = gridModel();
  // the rig's targets: smiles left and right (mirror images), a brow; the artist's smiles rise further and pull out
  const rig = {
    mouthSmileLeft: bump(m, 0.5, -0.5, 0.2), mouthSmileRight: bump(m, -0.5, -0.5, 0.2), browInnerUp: bump(m, 0, 0.6, 0.1),
  };
  const artist = { mouthSmileLeft: bump(m, 0.5, -0.5, 0.35, 0.1), mouthSmileRight: bump(m, -0.5, -0.5, 0.35, -0.1) };
  const targets = () => Object.entries(rig).map(([n, d]) => target(n, d));

  it('an example at known weights moves the targets towards the artist\'s, and its mirror image helps the other side', () => {
    const ex = scale(artist.mouthSmileLeft, 0.8);
    const list = [...targets(), target('smile', ex, { example: { mouthSmileLeft: 0.8 } })];
    const r = personaliseFromExamples(m, list);
    const got = (n: string) => r.targets.find((t) => t.name === n)!.shapes[0].delta!;
    expect(r.mirrored).toBe(true);
    expect(r.report[0].after).toBeLessThan(0.3 * r.report[0].before);
    expect(dist(got('mouthSmileLeft'), artist.mouthSmileLeft)).toBeLessThan(0.3 * dist(rig.mouthSmileLeft, artist.mouthSmileLeft));
    expect(dist(got('mouthSmileRight'), artist.mouthSmileRight)).toBeLessThan(0.3 * dist(rig.mouthSmileRight, artist.mouthSmileRight));
    // the brow, which no example shows, stays within 2% of its motion
    expect(dist(got('browInnerUp'), rig.browInnerUp)).toBeLessThan(0.02 * Math.hypot(...rig.browInnerUp));
    // without mirror images the right side has nothing to learn from
    const one = personaliseFromExamples(m, list, { mirror: false });
    const right = one.targets.find((t) => t.name === 'mouthSmileRight')!.shapes[0].delta!;
    expect(dist(right, rig.mouthSmileRight)).toBeLessThan(0.02 * Math.hypot(...rig.mouthSmileRight));
    // the example stays (with its weights) unless removed; the input list is not modified
    expect(r.targets.find((t) => t.name === 'smile')!.example).toEqual({ mouthSmileLeft: 0.8 });
    expect(personaliseFromExamples(m, list, { removeExamples: true }).targets.map((t) => t.name)).toEqual(['mouthSmileLeft', 'mouthSmileRight', 'browInnerUp']);
    expect(list[0].shapes[0].delta).toBe(rig.mouthSmileLeft);
  });

  it('weights not known are found from the targets', () => {
    const ex = add(scale(rig.mouthSmileLeft, 0.6), scale(rig.browInnerUp, 0.3), bump(m, 0.5, -0.5, 0.02));
    const r = personaliseFromExamples(m, [...targets(), target('mix', ex, { example: {} })]);
    const w = r.report[0].weights;
    expect(w.mouthSmileLeft).toBeGreaterThan(0.5);
    expect(w.mouthSmileLeft).toBeLessThan(0.75);
    expect(w.browInnerUp).toBeGreaterThan(0.2);
    expect(w.browInnerUp).toBeLessThan(0.4);
    expect(w.mouthSmileRight ?? 0).toBeLessThan(0.05);
    expect(r.targets.find((t) => t.name === 'mix')!.example).toEqual(w);
  });

  it('refuses a rig without examples, an example that moves nothing, weights on another example', () => {
    expect(() => personaliseFromExamples(m, targets())).toThrow(/no examples/);
    expect(() => personaliseFromExamples(m, [...targets(), target('still', new Float32Array(m.neutral.length), { example: {} })])).toThrow(/does not move/);
    const a = target('a', rig.mouthSmileLeft, { example: { b: 1 } }), b = target('b', rig.browInnerUp, { example: {} });
    expect(() => personaliseFromExamples(m, [...targets(), a, b])).toThrow(/an example too/);
  });

  it('new from mix records the weights that made it; rename carries example weights along', () => {
    const face = add(m.neutral, scale(rig.mouthSmileLeft, 0.7));
    const made = newTargetFromMix(gridModel(face), targets(), 'pose', { mouthSmileLeft: 0.7, browInnerUp: 0 });
    expect(made.targets.at(-1)!.example).toEqual({ mouthSmileLeft: 0.7 });
    const renamed = renameTarget(made.targets, 'mouthSmileLeft', 'smileL');
    expect(renamed.at(-1)!.example).toEqual({ smileL: 0.7 });
  });

  it('an OBJ of the rig\'s vertices is one example; one with other vertices is refused', () => {
    const ex = scale(artist.mouthSmileLeft, 0.5);
    const p = add(m.neutral, ex);
    const obj = ['# posed', ...Array.from({ length: p.length / 3 }, (_, v) => `v ${p[v * 3]} ${p[v * 3 + 1]} ${p[v * 3 + 2]}`), 'f 1 2 3'].join('\n');
    const r = examplesFromObj(m, targets(), obj, 'grin.obj');
    expect(r.added).toEqual(['grin']);
    const d = r.targets.at(-1)!.shapes[0].delta!;
    expect(dist(d, ex)).toBeLessThan(1e-5);
    expect(r.targets.at(-1)!.example).toEqual({});
    expect(() => examplesFromObj(m, targets(), 'v 0 0 0\nv 1 0 0\n', 'small.obj')).toThrow(/vertex for vertex/);
  });

  it('the Weights field reads name–weight pairs and says which part it cannot read', () => {
    expect(parseWeights('jawOpen 0.3, mouthSmileLeft=0.7; browInnerUp: .25\n')).toEqual({ jawOpen: 0.3, mouthSmileLeft: 0.7, browInnerUp: 0.25 });
    expect(parseWeights('  ')).toEqual({});
    expect(() => parseWeights('jawOpen, 0.3')).toThrow(/"jawOpen" is not/);
    expect(formatWeights({ a: 0.1, b: 0.7 })).toBe('b 0.7, a 0.1');
  });
});
