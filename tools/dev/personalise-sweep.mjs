// Sweeps the personalisation's settings on draws of the artist poses that are not reported
// (seeds 43–83; the bench reports 19, 29, 37, 41): node tools/dev/personalise-sweep.mjs '[{"prior":0.05},{"prior":0.1}]' [seeds]
// with the bench page served (npx vite preview --config bench/web/vite.config.ts --port 4173).
import { readFileSync } from 'node:fs';
import { openBenchPage } from './bench-page.mjs';
import { bareHead, RPM } from '../../tests/support/bare-head.mjs';

const settings = JSON.parse(process.argv[2] ?? '[{}]');
const seeds = process.argv[3] ? JSON.parse(process.argv[3]) : [43, 47, 53, 59, 61, 67, 71, 73, 79, 83];
const { page, close } = await openBenchPage('runPersonaliseSweep');
const bare = readFileSync(await bareHead()).toString('base64'), artist = readFileSync(RPM).toString('base64');
const out = await page.evaluate(([b, a, s, k]) => window.runPersonaliseSweep(b, a, s, k), [bare, artist, settings, seeds]);
const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
out.forEach((r, i) => console.log(`${JSON.stringify(settings[i]).padEnd(40)} ratio mean ${mean(r.ratio).toFixed(4)} [${r.ratio.map((x) => x.toFixed(3)).join(' ')}]  held-out ${mean(r.heldOut).toFixed(4)}`));
await close();
