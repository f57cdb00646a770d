// Runs the end-to-end specs: builds the studio (vite build), serves it with `vite preview` on a free
// local port (COOP/COEP headers on), and runs e2e/specs/*.spec.mjs with node's test runner against it.
import { spawn } from 'node:child_process';
import { readdirSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { buildDist, startPreview } from './server.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
buildDist(root);
const server = await startPreview(root);
const only = process.argv.slice(2);
const specs = readdirSync(join(root, 'e2e/specs')).filter((f) => f.endsWith('.spec.mjs')).filter((f) => !only.length || only.some((o) => f.includes(o))).map((f) => join(root, 'e2e/specs', f));
const child = spawn(process.execPath, ['--test', '--test-concurrency=1', '--test-reporter=spec', ...specs], {
  cwd: root, stdio: 'inherit', env: { ...process.env, BLENDFACE_URL: server.url },
});
const code = await new Promise((r) => child.on('exit', r));
server.stop();
process.exit(code ?? 1);
