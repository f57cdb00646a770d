/// <reference types="vitest/config" />
import { defineConfig } from 'vite';
import { resolve } from 'node:path';

import { SECURITY_HEADERS, BENCH_HEADERS } from './web/security-headers';

// The same headers for the dev server, `vite preview` and (as `_headers`) any static host that reads
// that file: cross-origin isolation (COOP/COEP, for SharedArrayBuffer and Wasm threads) and a content
// security policy that lets the studio talk to its own origin only.
type Middlewares = { middlewares: { use(fn: (req: { url?: string }, res: { setHeader(k: string, v: string): void }, next: () => void) => void): void } };
const setHeaders = (server: Middlewares): void => {
  server.middlewares.use((req, res, next) => {
    // the benchmark page runs MediaPipe's own runtime beside ours, which evaluates code strings
    for (const [k, v] of Object.entries(req.url?.startsWith('/bench.html') ? BENCH_HEADERS : SECURITY_HEADERS)) res.setHeader(k, v);
    next();
  });
};
const headersFile = {
  name: 'blendface-headers-file',
  configureServer: setHeaders,
  configurePreviewServer: setHeaders,
  generateBundle(this: { emitFile(f: { type: 'asset'; fileName: string; source: string }): void }) {
    const block = (path: string, h: Record<string, string>) => `${path}\n${Object.entries(h).map(([k, v]) => `  ${k}: ${v}`).join('\n')}\n`;
    this.emitFile({ type: 'asset', fileName: '_headers', source: block('/*', SECURITY_HEADERS) + block('/bench.html', BENCH_HEADERS) });
  },
};

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  // pre-bundled up front so the dev server never reloads the page when a worker first imports them
  optimizeDeps: { include: ['three', 'lil-gui', '@gltf-transform/core', '@gltf-transform/extensions', 'meshoptimizer', 'onnxruntime-web/wasm'] },
  worker: { format: 'es' },
  plugins: [headersFile],
  server: { port: 5173, strictPort: false, fs: { allow: ['..'] } },
  preview: { port: 4173 },
  build: {
    outDir: '../dist',
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 2000,
    rollupOptions: { input: { studio: resolve(import.meta.dirname, 'web/index.html'), bench: resolve(import.meta.dirname, 'web/bench.html') } },
  },
  test: {
    root: '.',
    include: ['tests/unit/**/*.test.ts'],
    environment: 'node',
  },
});
