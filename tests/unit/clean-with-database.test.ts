import { beforeAll, describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { initCore } from '../../web/core';
import { parseLiveLinkCsv } from '../../web/io/llf-csv';
import { cleanWithDatabase, motionDatabase } from '../../web/record/clean-with-database';
import type { Take } from '../../web/record/take';
import { seededRandom } from '../support/random.mjs';

const ROOT = join(import.meta.dirname, '../..');
const DATA = process.env.BLENDFACE_DATA ?? join(ROOT, '../shared/data');
beforeAll(async () => { await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm'))); });

/** Every other frame of a take (from `odd`), 600 frames at most. */
function alternate(t: Take, odd: number, most = 600): Take {
  const n = t.names.length, idx = [...t.times.keys()].filter((i) => i % 2 === odd).slice(0, most);
  return { ...t, times: Float64Array.from(idx, (i) => t.times[i]), weights: Float32Array.from(idx.flatMap((i) => Array.from(t.weights.subarray(i * n, (i + 1) * n)))) };
}

describe('cleanWithDatabase (Chai et al. 2003)', () => {
  it('cleans a noisy performance against a database that holds such motion', () => {
    const rom = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), 'alex_rom_3.csv').take;
    // the database: the even frames; the judged take: the odd ones, with noise of 0.08 per weight
    const db = motionDatabase([alternate(rom, 0)], rom.names);
    const truth = alternate(rom, 1), rnd = seededRandom(8);
    const gauss = () => Math.sqrt(-2 * Math.log(Math.max(1e-12, rnd()))) * Math.cos(2 * Math.PI * rnd());
    const noisy = { ...truth, weights: truth.weights.map((v) => Math.min(1, Math.max(0, v + 0.08 * gauss()))) };
    const { weights } = cleanWithDatabase(noisy, db);
    const mae = (w: Float32Array) => w.reduce((s, v, i) => s + Math.abs(v - truth.weights[i]), 0) / w.length;
    console.log(`noisy ${mae(noisy.weights).toFixed(4)} → cleaned ${mae(weights).toFixed(4)} (all-zero ${mae(new Float32Array(weights.length)).toFixed(4)})`);
    expect(mae(weights)).toBeLessThan(0.4 * mae(noisy.weights));
    expect(weights.every((v) => v >= 0 && v <= 1)).toBe(true);
  });

  it('leaves the names the database does not have as they were', () => {
    const rom = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), 'alex_rom_3.csv').take;
    const part = alternate(rom, 0, 200);
    const extra: Take = { ...part, names: [...part.names, 'Fcl_ALL_Joy'], weights: Float32Array.from({ length: part.times.length * (part.names.length + 1) }, (_, i) => (i % (part.names.length + 1) === part.names.length ? 0.5 : part.weights[Math.floor(i / (part.names.length + 1)) * part.names.length + (i % (part.names.length + 1))])) };
    const { weights } = cleanWithDatabase(extra, motionDatabase([alternate(rom, 1, 200)], part.names));
    for (let f = 0; f < part.times.length; f++) expect(weights[f * extra.names.length + part.names.length]).toBe(0.5);
  });
});
