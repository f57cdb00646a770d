/// <reference types="vitest/config" />
import { defineConfig } from 'vite';
import { resolve } from 'node:path';

import { SECURITY_HEADERS } from './web/security-headers';
import { serveHeaders } from './tools/vite/serve-headers';

// The studio (web/). Served with cross-origin isolation (COOP/COEP, for SharedArrayBuffer and Wasm
// threads) and a content security policy that lets it talk to its own origin only; the benchmark
// lab page is bench/web/vite.config.ts, built into the same dist/ by the e2e and bench runners.
export default defineConfig({
  root: 'web',
  publicDir: '../public',
  // pre-bundled up front so the dev server never reloads the page when a worker first imports them
  optimizeDeps: { include: ['three', 'lil-gui', '@gltf-transform/core', '@gltf-transform/extensions', 'meshoptimizer', 'onnxruntime-web/wasm'] },
  worker: { format: 'es' },
  plugins: [serveHeaders({ '/*': SECURITY_HEADERS })],
  server: { port: 5173, strictPort: false, fs: { allow: ['..'] } },
  preview: { port: 4173 },
  build: {
    outDir: '../dist',
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 2000,
    rollupOptions: { input: { studio: resolve(import.meta.dirname, 'web/index.html') } },
  },
  test: {
    root: '.',
    include: ['tests/unit/**/*.test.ts'],
    environment: 'node',
  },
});
