// The benchmark lab page (bench/web/bench.html): the browser benchmarks, the closed-loop quality
// harness and the network-response learner. Built into the studio's dist/ after the studio
// (`e2e/server.mjs`), so it loads the same models and runtime files; `vite preview` with this config
// serves both pages. Dev: `npx vite --config bench/web/vite.config.ts` → /bench.html?suite=…
import { defineConfig } from 'vite';
import { resolve } from 'node:path';

import { CONTENT_SECURITY_POLICY, SECURITY_HEADERS } from '../../web/security-headers';
import { serveHeaders } from '../../tools/vite/serve-headers';

const root = resolve(import.meta.dirname, '../..');

/** The lab page's headers: the studio's, except that it may evaluate code strings (MediaPipe's own runtime, the speed baseline, does; the studio never loads it). */
const BENCH_HEADERS: Record<string, string> = {
  ...SECURITY_HEADERS,
  'Content-Security-Policy': CONTENT_SECURITY_POLICY.replace("script-src 'self' 'wasm-unsafe-eval'", "script-src 'self' 'wasm-unsafe-eval' 'unsafe-eval'"),
};

export default defineConfig(({ command }) => ({
  root: import.meta.dirname,
  // the studio's build has already copied public/ into dist/
  publicDir: command === 'serve' ? resolve(root, 'public') : false,
  optimizeDeps: { include: ['three', '@gltf-transform/core', '@gltf-transform/extensions', 'meshoptimizer', 'onnxruntime-web/wasm'] },
  worker: { format: 'es' as const },
  plugins: [serveHeaders({ '/*': SECURITY_HEADERS, '/bench.html': BENCH_HEADERS })],
  server: { port: 5174, strictPort: false, fs: { allow: [root] } },
  preview: { port: 4173 },
  build: {
    outDir: resolve(root, 'dist'),
    emptyOutDir: false,
    target: 'es2022',
    chunkSizeWarningLimit: 2000,
    rollupOptions: { input: { bench: resolve(import.meta.dirname, 'bench.html') } },
  },
}));
