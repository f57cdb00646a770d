// Diagnostics: runs the closed loop with options (JSON) against `vite preview` on :4173 and prints
// the summary, landmark error by region and (with "trace") per-frame truth/fit of the quality targets.
import { writeFileSync } from 'node:fs';
import { openBenchPage, photoUrl } from './bench-page.mjs';
const { page, close } = await openBenchPage('runClosedLoop', { onConsole: (m) => { if (m.type() === 'error' || m.type() === 'warning') console.log('[console]', m.text()); } });
const url = photoUrl();
const opt = JSON.parse(process.argv[2] ?? '{}');
const t0 = Date.now();
const r = await page.evaluate(([u, o]) => window.runClosedLoop(u, o), [url, opt]);
const f = (o) => Object.entries(o).map(([k, v]) => `${k}=${v.toFixed(3)}`).join(' ');
console.log(JSON.stringify(opt), `mean=${r.maeMean.toFixed(3)} head=${r.headDeg.toFixed(2)} tracked=${r.tracked}/${r.frames}`);
console.log('  mae', f(r.mae));
console.log('  slope', f(r.slope));
console.log(`  frontal=${r.maeFrontal.toFixed(3)} side=${r.maeSide.toFixed(3)} jitter=${r.jitter.toFixed(4)} jitterHead=${r.jitterHeadDeg.toFixed(3)} spurious=${r.spurious.toFixed(3)}`);
console.log('  px ', f(r.landmarkPx));
r.snapshots?.forEach((sn, i) => { writeFileSync(`/tmp/snap${i}.png`, Buffer.from(sn.png.split(',')[1], 'base64')); console.log(`  /tmp/snap${i}.png`, f(sn.got)); });
if (process.argv[3]) writeFileSync(process.argv[3], JSON.stringify(r.rig ? { trace: r.trace, rig: r.rig } : r.trace));
console.log('took', (Date.now() - t0) / 1000, 's');
await close();
