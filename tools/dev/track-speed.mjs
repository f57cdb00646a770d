// Dev helper: the tracker benchmark for one landmark model alone (default attention) against
// `vite preview` on :4173, on 150 frames of the webcam clip; argv[3]: ort threads.
import { openBenchPage } from './bench-page.mjs';
import { clipFrameUrls } from '../../tests/support/fixtures.mjs';
const urls = clipFrameUrls({ seconds: 6 });
const { page, close } = await openBenchPage('runTrack');
for (const [id, v, u] of await page.evaluate(([u, m, t]) => window.runTrack(u, m, t), [urls, process.argv[2] ?? 'attention', process.argv[3] ? Number(process.argv[3]) : undefined])) console.log(`BENCH ${id} ${v.toFixed(3)} ${u}`);
await close();
