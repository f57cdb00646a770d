/// <reference types="vitest/config" />
import { defineConfig } from 'vite';
import { resolve } from 'node:path';

// Cross-origin isolation (COOP/COEP) so SharedArrayBuffer and Wasm threads are available.
const isolation = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  // pre-bundled up front so the dev server never reloads the page when a worker first imports them
  optimizeDeps: { include: ['three', 'lil-gui', '@gltf-transform/core', '@gltf-transform/extensions', '@gltf-transform/functions', 'meshoptimizer', 'onnxruntime-web/wasm'] },
  worker: { format: 'es' },
  server: { headers: isolation, port: 5173, strictPort: false, fs: { allow: ['..'] } },
  preview: { headers: isolation, port: 4173 },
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
