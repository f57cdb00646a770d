/** The browser half of `npm run bench`: runs each suite and publishes `BENCH` lines on window. */
import { initCore } from '../core';
import { evalBench } from './eval-bench';
import { solveBench } from './solve-bench';
import { exportBench } from './export-bench';
import type { Line } from './timing';

const out = document.getElementById('out')!;
const results: Line[] = [];
(async () => {
  await initCore();
  const want = new URLSearchParams(location.search).get('suite') ?? 'all';
  try {
    if (want === 'all' || want === 'eval') results.push(...evalBench());
    if (want === 'all' || want === 'solve') results.push(...(await solveBench()));
    if (want === 'all' || want === 'export') results.push(...(await exportBench()));
    out.textContent = results.map(([id, v, u]) => `BENCH ${id} ${v.toPrecision(4)} ${u}`).join('\n');
    (window as unknown as { benchResults: Line[] }).benchResults = results;
  } catch (e) {
    out.textContent = `failed: ${(e as Error).stack}`;
    (window as unknown as { benchError: string }).benchError = String(e);
  }
})();
