// Builds the studio and the benchmark lab page into dist/ (`buildDist`) and serves them with `vite preview` on a
// free loopback port (`startPreview`).
import { execFileSync, spawn } from 'node:child_process';
import { createServer } from 'node:net';
import { join } from 'node:path';

const freePort = () => new Promise((resolve) => {
  const s = createServer().listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => resolve(p)); });
});

/** `vite build` of the studio, then of the benchmark lab page beside it, into dist/ (what `startPreview` serves). */
export function buildDist(root, logLevel = 'warn') {
  for (const config of ['vite.config.ts', LAB_CONFIG]) execFileSync(process.execPath, [join(root, 'node_modules/vite/bin/vite.js'), 'build', '--config', config, '--logLevel', logLevel], { cwd: root, stdio: 'inherit' });
}

/** The lab page's config: its preview serves dist/ with the studio's headers, and the lab page's own on /bench.html. */
const LAB_CONFIG = 'bench/web/vite.config.ts';

export async function startPreview(root) {
  const port = await freePort();
  const child = spawn(process.execPath, [join(root, 'node_modules/vite/bin/vite.js'), 'preview', '--config', LAB_CONFIG, '--host', '127.0.0.1', '--port', String(port), '--strictPort'], { cwd: root, stdio: ['ignore', 'pipe', 'inherit'] });
  const url = `http://127.0.0.1:${port}/`;
  for (let i = 0; i < 100; i++) {
    try { if ((await fetch(url)).ok) break; } catch { /* not up yet */ }
    await new Promise((r) => setTimeout(r, 100));
  }
  return { url, stop: () => child.kill() };
}
