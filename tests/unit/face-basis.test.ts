import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { GLTFLoader, type GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { faceBasisFromGltf, landmarkWeights, FIT_LANDMARKS } from '../../web/track/face-basis';
import type { FaceFitBasis } from '../../web/core';

let gltf: GLTF;
let basis: FaceFitBasis;
beforeAll(async () => {
  const bytes = readFileSync(join(__dirname, '../../public/generated/canonical-face.glb'));
  gltf = await new GLTFLoader().parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '');
  basis = faceBasisFromGltf(gltf);
});

const column = (b: FaceFitBasis, name: string) => b.basis.subarray(b.names.indexOf(name) * FIT_LANDMARKS * 3, (b.names.indexOf(name) + 1) * FIT_LANDMARKS * 3);
const norm = (c: Float32Array, from: number, to: number) => Math.hypot(...c.subarray(from * 3, to * 3));

describe('tracking basis of the built-in face', () => {
  it('has the 468 mesh landmarks and two pupils, the first on landmark 33’s side', () => {
    expect(basis.neutral.length).toBe(FIT_LANDMARKS * 3);
    const x33 = basis.neutral[33 * 3], xa = basis.neutral[468 * 3], xb = basis.neutral[469 * 3];
    expect(Math.sign(xa)).toBe(Math.sign(x33));
    expect(Math.sign(xb)).toBe(-Math.sign(x33));
    // each pupil sits inside its eye's corners, in front of the face's centre
    expect(Math.abs(xa)).toBeGreaterThan(1.5);
    expect(Math.abs(xa)).toBeLessThan(5);
    expect(basis.neutral[468 * 3 + 2]).toBeGreaterThan(0);
  });

  it('reads gaze from the pupils alone, and only the gaze targets move them', () => {
    const out = column(basis, 'eyeLookOutLeft');
    expect(norm(out, 0, 468)).toBe(0); // the lids follow in the rig, but not in the fit
    const left = Math.sign(basis.neutral[468 * 3]) > 0 ? 468 : 469; // Left is +x
    expect(norm(out, left, left + 1)).toBeGreaterThan(0.3);
    expect(norm(out, 937 - left, 938 - left)).toBe(0);
    for (const n of ['eyeBlinkLeft', 'jawOpen', 'browInnerUp', 'mouthSmileRight']) expect(norm(column(basis, n), 468, 470), n).toBeLessThan(1e-6);
    // looking out turns the left pupil towards +x, up turns it up
    expect(out[left * 3]).toBeGreaterThan(0);
    expect(column(basis, 'eyeLookUpLeft')[left * 3 + 1]).toBeGreaterThan(0);
  });

  it('holds tongueOut (no landmarks see it), and gaze too without irises', () => {
    const hi = (b: FaceFitBasis, n: string) => b.hi[b.names.indexOf(n)];
    expect(hi(basis, 'tongueOut')).toBe(0);
    expect(hi(basis, 'eyeLookInRight')).toBe(1);
    const plain = faceBasisFromGltf(gltf, { iris: false });
    expect(hi(plain, 'eyeLookInRight')).toBe(0);
    expect(hi(plain, 'jawOpen')).toBe(1);
  });

  it('weighs rows: contours 10×, depth ¼, pupil depth 0, pupils 0 without irises', () => {
    const w = landmarkWeights();
    expect(w.length).toBe(FIT_LANDMARKS * 3);
    expect([w[3], w[4], w[5]]).toEqual([1, 1, 0.25]); // the nose tip: a plain landmark
    expect([w[61 * 3], w[61 * 3 + 2]]).toEqual([10, 2.5]); // a mouth corner
    expect([w[468 * 3], w[468 * 3 + 1], w[468 * 3 + 2]]).toEqual([10, 10, 0]);
    expect(landmarkWeights(10, { iris: false })[469 * 3]).toBe(0);
  });
});
