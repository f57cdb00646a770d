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
