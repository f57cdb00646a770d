import { describe, expect, it, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { initCore } from '../../web/core';
import { readC3d } from '../../web/io/read-c3d';
import { parseLiveLinkCsv } from '../../web/io/llf-csv';
import { canonicalRig, otherActorJudge, sameFaceJudge } from '../../bench/judges/marker-judge';

const ROOT = join(import.meta.dirname, '../..');
const DATA = process.env.BLENDFACE_DATA ?? join(ROOT, '../shared/data');
beforeAll(async () => { await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm'))); });

/** The built-in face as the solve's rig, the AnimFace Jaw take (marker places) and the held-out curves. */
async function load() {
  const rig = canonicalRig(await new NodeIO().read(join(ROOT, 'public/generated/canonical-face.glb')));
  const animface = readC3d(new Uint8Array(readFileSync(join(DATA, 'mocap/markers/animface_Jaw.c3d'))), 'animface_Jaw.c3d');
  const { take } = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), 'alex_rom_3.csv');
  return { rig, animface, take };
}

describe('marker retargeting, same face (synthetic with truth)', () => {
  it('recovers a real ARKit performance from markers sampled on the rig, with head motion and 0.5 mm noise', async () => {
    const { rig, animface, take } = await load();
    const r = sameFaceJudge(rig, animface, take, { frames: 300 });
    console.log(`same-face MAE ${r.maeMean.toFixed(4)} (all-zero ${r.zeroMean.toFixed(4)}); seen ${r.seen}: ${r.maeSeen.toFixed(4)} (all-zero ${r.zeroSeen.toFixed(4)}); jawOpen ${r.mae.jawOpen.toFixed(4)}; head markers ${r.headMarkers.join(', ')}`);
    // beats doing nothing clearly on what the markers see, and on the jaw the take works most
    expect(r.maeSeen).toBeLessThan(0.75 * r.zeroSeen);
    expect(r.maeMean).toBeLessThan(0.85 * r.zeroMean);
    expect(r.mae.jawOpen).toBeLessThan(0.03);
    expect(r.headMarkers).toEqual(['ForeHead_M', 'ForeHead_L', 'ForeHead_R', 'NoseTop']);
  });
  it('without head motion or noise the markers give the performance back far better than doing nothing', async () => {
    const { rig, animface, take } = await load();
    const still = sameFaceJudge(rig, animface, take, { frames: 200, headMotion: false, noiseMm: 0 });
    const moving = sameFaceJudge(rig, animface, take, { frames: 200, headMotion: true, noiseMm: 0 });
    expect(still.maeSeen).toBeLessThan(0.5 * still.zeroSeen);
    // the head fitted with the expression: rigid motion costs (almost) nothing
    expect(Math.abs(moving.maeSeen - still.maeSeen)).toBeLessThan(0.01);
  });
});

describe('marker retargeting, another actor (synthetic with truth)', () => {
  it("Deng et al.'s cross-map from 20 pairs beats the direct solve on a face that is not the character's", async () => {
    const { rig, animface, take } = await load();
    const r = otherActorJudge(rig, animface, take, { frames: 300 });
    const same = otherActorJudge(rig, animface, take, { frames: 300, actor: { mouthWiden: 0, jawLonger: 0, jawMotion: 1, browLeft: 1, browRight: 1 } });
    console.log(`other actor: direct ${r.direct.toFixed(4)}, Deng ${r.deng.toFixed(4)} (raw ${r.dengRaw.toFixed(4)}), zero ${r.zero.toFixed(4)}, LOO ${r.looError.toFixed(4)} λ ${r.lambda}; unwarped: direct ${same.direct.toFixed(4)}`);
    // the warp is what hurts the direct solve (seen 0.082 on 600 frames vs 0.074 on the rig's own face)
    expect(r.direct).toBeGreaterThan(same.direct);
    expect(r.deng).toBeLessThan(0.7 * r.direct);
    expect(r.deng).toBeLessThan(0.5 * r.zero);
    expect(r.scored).toBeGreaterThan(150);
    expect(r.looError).toBeGreaterThan(0);
    expect(r.looError).toBeLessThan(0.3);
  });
});

describe('markers placed by hand', () => {
  it('a placed marker sits where it was put, the others where the correspondence puts them; the place is kept per marker set', async () => {
    const { rig, animface } = await load();
    const { retargetMarkers } = await import('../../web/mocap/retarget-markers');
    const { loadPlacement, savePlacement } = await import('../../web/mocap/marker-placement');
    const few = { ...animface, frames: 30, xyz: animface.xyz.subarray(0, 30 * animface.labels.length * 3), valid: animface.valid.subarray(0, 30 * animface.labels.length) };
    const auto = retargetMarkers(few, rig.core, rig.surface);
    const m = animface.labels.indexOf('Mouth_Lend');
    // the triangle of another marker (the chin's), at its middle
    const chin = auto.autoPoints[animface.labels.indexOf('Chin')];
    const store = new Map<string, string>();
    const storage = { getItem: (k: string) => store.get(k) ?? null, setItem: (k: string, v: string) => { store.set(k, v); }, removeItem: (k: string) => { store.delete(k); } };
    savePlacement(animface.labels, { Mouth_Lend: { vertices: chin.vertices, bary: [1 / 3, 1 / 3, 1 / 3] } }, storage);
    // the same set in another column order finds it; bad entries are dropped
    expect(Object.keys(loadPlacement([...animface.labels].reverse(), Infinity, storage))).toEqual(['Mouth_Lend']);
    expect(loadPlacement(animface.labels, 10, storage)).toEqual({});
    const placed = loadPlacement(animface.labels, rig.surface.positions.length / 3, storage);
    const r = retargetMarkers(few, rig.core, rig.surface, { placed });
    const P = rig.surface.positions, at = (f: number, k: number) => Array.from(r.targets.subarray((f * animface.labels.length + k) * 3, (f * animface.labels.length + k) * 3 + 3));
    const centre = [0, 1, 2].map((a) => chin.vertices.reduce((s, v) => s + P[v * 3 + a] / 3, 0));
    at(0, m).forEach((x, a) => expect(x).toBeCloseTo(centre[a], 5));
    expect(r.correspondence.points[m]).toEqual({ vertices: chin.vertices, bary: [1 / 3, 1 / 3, 1 / 3] });
    // every other marker where it was
    animface.labels.forEach((_, k) => { if (k !== m) expect(r.correspondence.points[k]).toEqual(auto.correspondence.points[k]); });
    // and the solve changes with it (the mouth corner now rides on the chin)
    let diff = 0;
    for (let i = 0; i < r.weights.length; i++) diff = Math.max(diff, Math.abs(r.weights[i] - auto.weights[i]));
    expect(diff).toBeGreaterThan(1e-3);
    savePlacement(animface.labels, {}, storage);
    expect(store.size).toBe(0);
  });
});

describe('the solve as steps', () => {
  it('run with the page given turns, the actor-blendshape solve reports rising progress to 1 and gives what the straight run gives', async () => {
    const { rig, animface } = await load();
    const { retargetMarkers, retargetSteps } = await import('../../web/mocap/retarget-markers');
    const { runStepsAsync } = await import('../../web/math/steps');
    const few = { ...animface, frames: 200, xyz: animface.xyz.subarray(0, 200 * animface.labels.length * 3), valid: animface.valid.subarray(0, 200 * animface.labels.length) };
    const straight = retargetMarkers(few, rig.core, rig.surface, { method: 'ribera' });
    const seen: number[] = [];
    const stepped = await runStepsAsync(retargetSteps(few, rig.core, rig.surface, { method: 'ribera' }), (p) => seen.push(p), 0);
    expect(Array.from(stepped.weights)).toEqual(Array.from(straight.weights));
    expect(seen.length).toBeGreaterThan(5);
    for (let i = 1; i < seen.length; i++) expect(seen[i]).toBeGreaterThanOrEqual(seen[i - 1]);
    expect(seen[0]).toBeLessThan(0.2);
    expect(seen.at(-1)).toBe(1);
  });
});
