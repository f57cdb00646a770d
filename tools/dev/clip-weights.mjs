// Dev helper: the webcam clip's tracked weights (ranges, means, antagonist co-activation) against `vite
// preview` on :4173; argv[2]: tracker options as JSON (e.g. '{"poseDepth":0.5}'), argv[3]: seconds (default 20).
import { openBenchPage } from './bench-page.mjs';
import { clipFrameUrls } from '../../tests/support/fixtures.mjs';
const urls = clipFrameUrls({ seconds: process.argv[3] ?? 20 });
const { page, close } = await openBenchPage('runClip');
const r = await page.evaluate(([u, o]) => window.runClip(u, o), [urls, JSON.parse(process.argv[2] ?? '{}')]);
const f = (o) => Object.entries(o).filter(([, v]) => v > 0.02).map(([k, v]) => `${k}=${v.toFixed(2)}`).join(' ');
console.log(process.argv[2] ?? '{}', `frames=${r.frames} summed=${r.summed.toFixed(2)}`);
console.log('  range', f(r.range));
console.log('  mean ', f(r.mean));
console.log('  coactive', f(r.coactive));
console.log('  blink follows lid gap', `left=${r.blinkFollows.left.toFixed(2)} right=${r.blinkFollows.right.toFixed(2)}`);
await close();
