import { openBenchPage, photoUrl } from './bench-page.mjs';
const { page, close } = await openBenchPage('runQuality');
const url = photoUrl();
const t0 = Date.now();
const r = await page.evaluate(([u, n, fit]) => window.runQuality(u, n, fit), [url, Number(process.argv[2] ?? 120), JSON.parse(process.argv[3] ?? '{}')]);
if (process.argv[4] === 'short') console.log(process.argv[3], r.filter(([id]) => /mean|head/.test(id)).map(([id, v]) => `${id}=${v.toFixed(3)}`).join(' ')); else for (const [id, v, u] of r) console.log(`BENCH ${id} ${v.toFixed(3)} ${u}`);
console.log('took', (Date.now() - t0) / 1000, 's');
await close();
