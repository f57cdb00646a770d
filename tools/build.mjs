// Builds everything the studio serves that is not checked in:
//   1. the Rust core → wasm32 (SIMD) → wasm-bindgen (web target) → wasm-opt, into web/core/pkg/
//   2. the built-in rig (canonical face + 52 ARKit targets) → public/generated/canonical-face.glb
//   3. decoders (meshopt, basis, draco) copied from npm packages → public/generated/libs/
// Usage: node tools/build.mjs [--skip-wasm] [--skip-rig]
import { execFileSync } from 'node:child_process';
import { cpSync, mkdirSync, existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const args = new Set(process.argv.slice(2));
const run = (cmd, argv, env = {}) => execFileSync(cmd, argv, { cwd: root, stdio: 'inherit', env: { ...process.env, ...env } });

if (!args.has('--skip-wasm')) {
  console.log('[build] wasm-core → wasm32');
  run('cargo', ['build', '--release', '--lib', '--target', 'wasm32-unknown-unknown', '--manifest-path', 'wasm-core/Cargo.toml'], {
    RUSTFLAGS: '-C target-feature=+simd128',
  });
  const wasm = join(root, 'wasm-core/target/wasm32-unknown-unknown/release/blendface_core.wasm');
  const pkg = join(root, 'web/core/pkg');
  mkdirSync(pkg, { recursive: true });
  run('wasm-bindgen', ['--target', 'web', '--out-dir', pkg, '--out-name', 'blendface_core', wasm]);
  const opt = join(root, 'node_modules/binaryen/bin/wasm-opt');
  run(process.execPath, [opt, '-O3', '--enable-simd', '--enable-bulk-memory', '--enable-nontrapping-float-to-int', '--enable-sign-ext', '--enable-mutable-globals', '--enable-reference-types', '--enable-multivalue',
    join(pkg, 'blendface_core_bg.wasm'), '-o', join(pkg, 'blendface_core_bg.wasm')]);
}

const gen = join(root, 'public/generated');
mkdirSync(join(gen, 'libs'), { recursive: true });
const three = join(root, 'node_modules/three/examples/jsm/libs');
cpSync(join(three, 'basis'), join(gen, 'libs/basis'), { recursive: true });
cpSync(join(three, 'draco/gltf'), join(gen, 'libs/draco'), { recursive: true });

if (!args.has('--skip-rig')) {
  console.log('[build] built-in rig → public/generated/canonical-face.glb');
  run(process.execPath, [join(root, 'node_modules/vite-node/vite-node.mjs'), 'tools/build-default-rig.ts']);
}
if (!existsSync(join(gen, 'canonical-face.glb'))) console.warn('[build] warning: no built-in rig yet');
