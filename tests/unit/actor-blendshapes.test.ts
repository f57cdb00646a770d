import { beforeAll, describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { initCore } from '../../web/core';
import { actorBlendshapes } from '../../web/mocap/actor-blendshapes';
import { seededRandom } from '../support/random.mjs';

const ROOT = join(import.meta.dirname, '../..');
beforeAll(async () => { await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm'))); });

describe('actorBlendshapes (Ribera et al. 2017)', () => {
  it("finds an actor's own blendshapes from a range of motion where each expression is shown", () => {
    // 4 local targets on 12 markers; the actor moves twice as far on target 0 and half as far on
    // target 2, and target 3 points another way on its markers
    const K = 4, M = 12, R = M * 3, rnd = seededRandom(4);
    const S = new Float32Array(K * R), truth = new Float32Array(K * R);
    for (let k = 0; k < K; k++) for (let m = 3 * k; m < 3 * k + 4 && m < M; m++) for (let a = 0; a < 3; a++) S[k * R + m * 3 + a] = rnd() - 0.3;
    truth.set(S);
    for (let r = 0; r < R; r++) { truth[r] *= 2; truth[2 * R + r] *= 0.5; }
    for (let m = 9; m < 12; m++) truth[3 * R + m * 3 + 2] += 0.4;
    // the range of motion: each target alone at full weight for 10 frames, then 60 random mixes
    const frames: number[][] = [];
    for (let k = 0; k < K; k++) for (let i = 0; i < 10; i++) frames.push(Array.from({ length: K }, (_, j) => (j === k ? 1 : 0)));
    for (let i = 0; i < 60; i++) frames.push(Array.from({ length: K }, () => (rnd() < 0.5 ? rnd() : 0)));
    const F = frames.length, motion = new Float32Array(F * R);
    frames.forEach((w, f) => { for (let r = 0; r < R; r++) for (let k = 0; k < K; k++) motion[f * R + r] += w[k] * truth[k * R + r] + 0.002 * (rnd() - 0.5); });
    const got = actorBlendshapes(motion, F, S, [true, true, true, true]);
    const err = (B: Float32Array) => { let e = 0, t = 0; for (let i = 0; i < B.length; i++) { e += (B[i] - truth[i]) ** 2; t += truth[i] ** 2; } return Math.sqrt(e / t); };
    console.log(`actor shapes: error ${err(got.basis).toFixed(3)} vs the character's ${err(S).toFixed(3)}; rebuild ${got.characterRms.toFixed(4)} → ${got.rms.map((x) => x.toFixed(4)).join(' → ')}`);
    // closer to the actor's than the character's shapes are (seen 0.28 vs 0.46: target 3, whose
    // direction differs, is guessed from a mixed frame, and the alternation does not undo it)
    expect(err(got.basis)).toBeLessThan(0.75 * err(S));
    // Eq 4.6 picked a frame showing the target alone for the three that only change amplitude
    for (let k = 0; k < 3; k++) expect(Math.floor(got.guessFrame[k] / 10)).toBe(k);
    expect(got.rms.at(-1)!).toBeLessThan(0.8 * got.characterRms);
  });

  it('a target the markers do not see keeps the character\'s shape', () => {
    const K = 2, R = 6;
    const S = Float32Array.from([1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0]);
    const motion = Float32Array.from([2, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0]);
    const got = actorBlendshapes(motion, 2, S, [true, false]);
    expect(Array.from(got.basis.subarray(R, 2 * R))).toEqual([0, 0, 0, 0, 1, 0]);
    expect(got.guessFrame[1]).toBe(-1);
  });
});
