import { describe, expect, it, beforeAll } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import * as THREE from 'three';
import { initCore } from '../../web/core';
import { headSymmetry, mirrorDelta, mirroredExamples } from '../../web/rigging/mirror-examples';

const ROOT = join(import.meta.dirname, '../..');

// the built-in face's skin (symmetric across x = 0) with its smiles, placed in a scene turned,
// moved and scaled; the "landmark" alignment given to headSymmetry is a few degrees off the truth
let face: { positions: Float32Array; smileLeft: Float32Array; smileRight: Float32Array };
const place = new THREE.Matrix4().compose(new THREE.Vector3(0.3, 1.6, -0.2), new THREE.Quaternion().setFromEuler(new THREE.Euler(0.2, 0.6, 0.1)), new THREE.Vector3(12, 12, 12));
const scene = (p: Float32Array) => {
  const out = new Float32Array(p.length), v = new THREE.Vector3();
  for (let i = 0; i < p.length; i += 3) v.fromArray(p, i).applyMatrix4(place).toArray(out, i);
  return out;
};
/** The face's size in the scene: its bounding-box diagonal. */
const sizeOf = (p: Float32Array) => new THREE.Box3().setFromArray(p).getSize(new THREE.Vector3()).length();
const sceneDelta = (d: Float32Array) => {
  const out = new Float32Array(d.length), v = new THREE.Vector3(), m = new THREE.Matrix3().setFromMatrix4(place);
  for (let i = 0; i < d.length; i += 3) v.fromArray(d, i).applyMatrix3(m).toArray(out, i);
  return out;
};
/** The template-frame → scene similarity, its rotation turned `off` radians about z from the truth. */
const sim = (off: number) => {
  const q = new THREE.Quaternion().setFromEuler(new THREE.Euler(0.2, 0.6, 0.1)).multiply(new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 0, 1), off));
  const e = new THREE.Matrix4().makeRotationFromQuaternion(q).elements;
  return { s: 12, r: [e[0], e[4], e[8], e[1], e[5], e[9], e[2], e[6], e[10]], t: [0.3, 1.6, -0.2] as [number, number, number] };
};

beforeAll(async () => {
  await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm')));
  const doc = await new NodeIO().read(join(ROOT, 'public/generated/canonical-face.glb'));
  const mesh = doc.getRoot().listMeshes().find((m) => (m.getExtras().targetNames as string[] | undefined)?.includes('mouthSmileLeft'))!;
  const prim = mesh.listPrimitives()[0], names = mesh.getExtras().targetNames as string[];
  const target = (n: string) => prim.listTargets()[names.indexOf(n)].getAttribute('POSITION')!.getArray() as Float32Array;
  face = { positions: prim.getAttribute('POSITION')!.getArray() as Float32Array, smileLeft: target('mouthSmileLeft'), smileRight: target('mouthSmileRight') };
});

describe('headSymmetry / mirroredExamples (personalisation on a symmetric head)', () => {
  it('finds the plane of a turned, moved head from an alignment 3° off, and pairs its vertices', () => {
    const positions = scene(face.positions);
    const size = sizeOf(positions);
    const sym = headSymmetry({ head: { positions } as never, sim: sim(3 * Math.PI / 180), report: { size } as never })!;
    expect(sym).not.toBeNull();
    const truth = new THREE.Vector3(1, 0, 0).transformDirection(place);
    expect(Math.acos(Math.min(1, Math.abs(truth.dot(new THREE.Vector3(...sym.normal))))) * 180 / Math.PI).toBeLessThan(0.05);
    expect(sym.paired).toBeGreaterThan(0.99);
    // twins are mirror images in the face's own frame
    let worst = 0;
    sym.twin.forEach((q, v) => { if (q >= 0) worst = Math.max(worst, Math.abs(face.positions[q * 3] + face.positions[v * 3]) + Math.abs(face.positions[q * 3 + 1] - face.positions[v * 3 + 1])); });
    expect(worst).toBeLessThan(1e-4);
    // the left smile, mirrored, is the right one; mirroring twice gives it back
    const left = sceneDelta(face.smileLeft), right = sceneDelta(face.smileRight);
    const m = mirrorDelta(sym, left);
    let e = 0, n = 0;
    for (let i = 0; i < m.length; i++) { e += (m[i] - right[i]) ** 2; n += right[i] ** 2; }
    expect(Math.sqrt(e / n)).toBeLessThan(0.01);
    const back = mirrorDelta(sym, m);
    expect(Math.max(...back.map((x, i) => Math.abs(x - left[i])))).toBeLessThan(1e-6);
    // the mirrored examples carry their weights to the other side's targets
    const names = ['mouthSmileLeft', 'mouthSmileRight', 'jawOpen'];
    const out = mirroredExamples(sym, names, [left], [Float64Array.of(0.8, 0, 0.3)]);
    expect(out.examples.length).toBe(1);
    expect(out.examples[0]).toEqual(m);
    expect(Array.from(out.weights[0])).toEqual([0, 0.8, 0.3]);
  });

  it('gives none for a lopsided head', () => {
    // one side of the face widened by a fifth
    const lopsided = Float32Array.from(face.positions, (x, i) => (i % 3 === 0 && x > 0 ? 1.2 * x : x));
    expect(headSymmetry({ head: { positions: scene(lopsided) } as never, sim: sim(0), report: { size: sizeOf(face.positions) * 12 } as never })).toBeNull();
  });
});
