import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { initCore } from '../../../web/core';
import { parseLiveLinkCsv } from '../../../web/io/llf-csv';
import { cleanWithDatabase, motionDatabase } from '../../../web/record/clean-with-database';
import { seededRandom } from '../../../tests/support/random.mjs';
const ROOT = join(import.meta.dirname, '../../..');
const DATA = join(ROOT, '../shared/data');
await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm')));
const rom = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), 'a.csv').take;
const slate = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv'), 'utf8'), 's.csv').take;
console.log('frames', rom.times.length, slate.times.length, 'rate', (rom.times.length - 1) / rom.times.at(-1), (slate.times.length - 1) / slate.times.at(-1));
const rnd = seededRandom(3);
const gauss = () => Math.sqrt(-2 * Math.log(Math.max(1e-12, rnd()))) * Math.cos(2 * Math.PI * rnd());
for (const [judged, dbTakes, label] of [[slate, [rom], 'slate by rom'], [rom, [slate], 'rom by slate']] as const) {
  const noisy = { ...judged, weights: judged.weights.map((v) => Math.min(1, Math.max(0, v + 0.08 * gauss()))) };
  const db = motionDatabase([...dbTakes], judged.names);
  const t0 = performance.now();
  const r = cleanWithDatabase(noisy, db);
  const mae = (w: Float32Array) => w.reduce((s, v, i) => s + Math.abs(v - judged.weights[i]), 0) / w.length;
  console.log(label, 'noisy', mae(noisy.weights).toFixed(4), 'clean', mae(r.weights).toFixed(4), 'zero', mae(new Float32Array(judged.weights.length)).toFixed(4), ((performance.now() - t0) / 1000).toFixed(1), 's');
}
{
  // covered: database = the even frames, judged = the odd ones with noise
  const pick = (t: typeof rom, odd: number) => { const idx = [...t.times.keys()].filter((i) => i % 2 === odd); const n = t.names.length; return { ...t, times: Float64Array.from(idx, (i) => t.times[i]), weights: Float32Array.from(idx.flatMap((i) => Array.from(t.weights.subarray(i * n, (i + 1) * n)))) }; };
  const even = pick(rom, 0), odd = pick(rom, 1);
  const noisy = { ...odd, weights: odd.weights.map((v) => Math.min(1, Math.max(0, v + 0.08 * gauss()))) };
  const t0 = performance.now();
  const r = cleanWithDatabase(noisy, motionDatabase([even], odd.names));
  const mae = (w: Float32Array) => w.reduce((s, v, i) => s + Math.abs(v - odd.weights[i]), 0) / w.length;
  console.log('covered: noisy', mae(noisy.weights).toFixed(4), 'clean', mae(r.weights).toFixed(4), ((performance.now() - t0) / 1000).toFixed(1), 's');
}
