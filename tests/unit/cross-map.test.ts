import { describe, expect, it, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { initCore } from '../../web/core';
import { fitCrossMap } from '../../web/mocap/cross-map';
import { seededRandom } from '../support/random.mjs';

const ROOT = join(import.meta.dirname, '../..');
beforeAll(async () => { await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm'))); });

/** A smooth, nonlinear map between two rigs' weights (six source targets → three target ones). */
const truth = (s: number[]) => [s[0] * s[1], Math.sqrt(s[2]), ((s[3] + s[4]) / 2) ** 2 * (1 - 0.5 * s[5])];
const mae = (a: ArrayLike<number>[], b: ArrayLike<number>[]) => a.reduce((t, x, i) => t + Array.from(x).reduce((u, v, c) => u + Math.abs(v - b[i][c]), 0) / x.length, 0) / a.length;

describe('cross-mapping by example (Deng et al. 2006, Eq 4.4/4.5)', () => {
  it('maps one rig\'s weights to another\'s from 40 pairs, far better than the pairs\' mean', () => {
    const rnd = seededRandom(3);
    const draw = () => Array.from({ length: 6 }, () => rnd());
    const train = Array.from({ length: 40 }, draw), test = Array.from({ length: 200 }, draw);
    const map = fitCrossMap(train, train.map(truth), { components: 0 });
    const got = test.map((s) => map.apply(s)), want = test.map(truth);
    const mean = [0, 1, 2].map((c) => train.reduce((t, s) => t + truth(s)[c], 0) / train.length);
    const baseline = mae(test.map(() => mean), want);
    const err = mae(got, want);
    console.log(`weights → weights: MAE ${err.toFixed(4)} vs the pairs' mean ${baseline.toFixed(4)}; λ ${map.lambda}, LOO ${map.looError.toFixed(4)}, σ ${map.sigma.toFixed(3)}`);
    expect(err).toBeLessThan(0.5 * baseline);
    // the leave-one-out figure is an honest estimate of the error on new frames (RMS vs MAE: same order)
    expect(map.looError).toBeGreaterThan(0.5 * err);
    expect(map.looError).toBeLessThan(4 * err);
    // outputs stay within the weights' bounds
    for (const w of got) for (const v of w) { expect(v).toBeGreaterThanOrEqual(0); expect(v).toBeLessThanOrEqual(1); }
  });

  it('reduces weight vectors of any length by PCA too (a 61-column Live Link Face row)', () => {
    const rnd = seededRandom(5);
    const draw = () => Array.from({ length: 6 }, () => rnd());
    const wide = (s: number[]) => Array.from({ length: 61 }, (_, i) => s[i % 6] * (i < 52 ? 1 : 0.1));
    const train = Array.from({ length: 30 }, draw), test = Array.from({ length: 100 }, draw);
    const map = fitCrossMap(train.map(wide), train.map(truth), { components: 4 });
    expect(map.components).toBe(4);
    const mean = [0, 1, 2].map((c) => train.reduce((t, s) => t + truth(s)[c], 0) / train.length);
    expect(mae(test.map((s) => map.apply(wide(s))), test.map(truth))).toBeLessThan(0.8 * mae(test.map(() => mean), test.map(truth)));
  });

  it('reduces marker motion by PCA first: three hidden face controls seen through 60 noisy coordinates', () => {
    const rnd = seededRandom(11);
    const gauss = () => Math.sqrt(-2 * Math.log(rnd())) * Math.cos(2 * Math.PI * rnd());
    const mix = Array.from({ length: 60 }, () => [gauss(), gauss(), gauss()]);
    const frame = (z: number[]) => mix.map((m) => m[0] * z[0] + m[1] * z[1] + m[2] * z[2] + 0.01 * gauss());
    const draw = () => [rnd(), rnd(), rnd()];
    const out = (z: number[]) => [z[0], z[1] * z[2], 0.5 * (1 + Math.sin(3 * z[0] - 1.5))];
    const train = Array.from({ length: 30 }, draw), test = Array.from({ length: 100 }, draw);
    const map = fitCrossMap(train.map(frame), train.map(out), { components: 4 });
    expect(map.components).toBe(4);
    const err = mae(test.map((z) => map.apply(frame(z))), test.map(out));
    const mean = [0, 1, 2].map((c) => train.reduce((t, z) => t + out(z)[c], 0) / train.length);
    const baseline = mae(test.map(() => mean), test.map(out));
    console.log(`markers → weights: MAE ${err.toFixed(4)} vs the pairs' mean ${baseline.toFixed(4)}; λ ${map.lambda}, LOO ${map.looError.toFixed(4)}`);
    expect(err).toBeLessThan(0.5 * baseline);
  });

  it('with noisy pairs, leave-one-out picks a ridge λ above the smallest', () => {
    const rnd = seededRandom(5);
    const draw = () => Array.from({ length: 6 }, () => rnd());
    const train = Array.from({ length: 40 }, draw);
    const noisy = train.map((s) => truth(s).map((v) => v + 0.15 * (rnd() - 0.5)));
    const map = fitCrossMap(train, noisy, { components: 0 });
    // at the chosen width, the smallest λ is worse than the chosen one
    const atWidth = map.looByLambda.filter((t) => t.width === map.looByLambda.find((x) => x.error === map.looError)!.width);
    expect(map.lambda).toBeGreaterThan(atWidth[0].lambda);
    expect(map.looError).toBeLessThan(atWidth[0].error);
  });

  it('too few pairs, or pairs that are all alike, get a message', () => {
    expect(() => fitCrossMap([[0, 1], [1, 0]], [[0], [1]], { components: 0 })).toThrow(/at least 3/);
    expect(() => fitCrossMap([[1, 1], [1, 1], [1, 1]], [[0], [1], [0.5]], { components: 0 })).toThrow(/alike/);
  });
});
