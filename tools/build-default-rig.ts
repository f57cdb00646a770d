// Builds the studio's built-in rig: MediaPipe's canonical face (read from the @mediapipe/face_mesh
// package, not committed) with the 52 sculpted ARKit targets → public/generated/canonical-face.glb
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { canonicalFaceFromPackage } from '../web/rig/canonical-face';
import { sculptDefaultFace } from '../web/rig/default-face/sculpt';
import { defaultFaceDocument } from '../web/rig/default-face/to-gltf';

const root = join(import.meta.dirname ?? __dirname, '..');
const pkg = join(root, 'node_modules/@mediapipe/face_mesh');
const canon = canonicalFaceFromPackage(
  readFileSync(join(pkg, 'face_mesh_solution_packed_assets_loader.js'), 'utf8'),
  readFileSync(join(pkg, 'face_mesh_solution_packed_assets.data')),
);
const t0 = performance.now();
const face = sculptDefaultFace(canon);
const glb = await new NodeIO().writeBinary(defaultFaceDocument(face));
mkdirSync(join(root, 'public/generated'), { recursive: true });
writeFileSync(join(root, 'public/generated/canonical-face.glb'), glb);
// the 33-point rigid basis for head pose, used by tracking
writeFileSync(join(root, 'public/generated/procrustes-basis.json'), JSON.stringify(canon.procrustes));
console.log(`[rig] ${canon.positions.length / 3} vertices, ${face.targets.length} targets, ${(glb.byteLength / 1024).toFixed(0)} KiB in ${(performance.now() - t0).toFixed(0)} ms`);
