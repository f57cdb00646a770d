import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { faceBasisFromGltf } from '../../web/track/face-basis';
import { AlternateMirror, fitAffine, flipX, IRIS_TWINS, landmarkTwins, unflip } from '../../web/track/mirror-reading';
import { seededRandom } from '../support/random.mjs';

let neutral: Float32Array;
const rnd = seededRandom(3);
beforeAll(async () => {
  const bytes = readFileSync(join(__dirname, '../../public/generated/canonical-face.glb'));
  const gltf = await new GLTFLoader().parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '');
  neutral = faceBasisFromGltf(gltf).neutral.slice(0, 468 * 3);
});

describe('landmarkTwins', () => {
  it('pairs the mesh landmarks across the midline as MediaPipe numbers them', () => {
    const t = landmarkTwins(neutral);
    // eye corners, mouth corners, the cheeks' contour; the nose tip and the chin are their own
    expect([t[33], t[133], t[61], t[234], t[1], t[152]]).toEqual([263, 362, 291, 454, 1, 152]);
    for (let i = 0; i < 468; i++) {
      expect(t[t[i]]).toBe(i);
      expect(Math.abs(neutral[i * 3] + neutral[t[i] * 3])).toBeLessThan(1e-3);
    }
  });

  it('refuses a face that is not symmetric', () => {
    // three points on one side and one on the other: two of them claim the same twin
    expect(() => landmarkTwins([1, 0, 0, 1.1, 0, 0, 1.2, 0, 0, -1, 0, 0])).toThrow(/not symmetric/);
  });

  it('pairs the irises centre to centre and rim to mirrored rim', () => {
    expect(IRIS_TWINS.length).toBe(10);
    IRIS_TWINS.forEach((j, k) => expect(IRIS_TWINS[j - 468]).toBe(468 + k));
    expect(IRIS_TWINS[0]).toBe(473);
  });
});

describe('flipX and unflip', () => {
  it('flip an HWC image left to right, and twice is the image again', () => {
    const n = 5, img = Float32Array.from({ length: n * n * 3 }, (_, i) => i);
    const f = img.slice();
    flipX(f, n);
    for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) for (let c = 0; c < 3; c++) expect(f[(y * n + x) * 3 + c]).toBe(img[(y * n + n - 1 - x) * 3 + c]);
    flipX(f, n);
    expect(Array.from(f)).toEqual(Array.from(img));
  });

  it('bring a mirrored reading back onto the face, or average it in', () => {
    // two twins (0 ↔ 1) and a point on the midline (2), on a crop 10 px wide
    const twins = [1, 0, 2];
    const face = Float32Array.from([2, 3, 0.5, 7, 4, -0.5, 5, 6, 1]);
    // what the network reads on the flipped crop: landmark j where the face's twin of j appears
    const mirrored = new Float32Array(9);
    for (let j = 0; j < 3; j++) { const i = twins[j]; mirrored.set([10 - face[i * 3], face[i * 3 + 1], face[i * 3 + 2]], j * 3); }
    const out = new Float32Array(9);
    unflip(out, mirrored, twins, 10);
    expect(Array.from(out)).toEqual(Array.from(face));
    const half = Float32Array.from(face, (v) => v + 1);
    unflip(half, mirrored, twins, 10, 0.5);
    half.forEach((v, r) => expect(v).toBeCloseTo(face[r] + 0.5, 6));
  });
});

describe('fitAffine', () => {
  it('recovers an affine map of 3-D points', () => {
    const m = [1.1, -0.2, 0.05, 3, 0.15, 0.9, 0.01, -2, 0.02, -0.03, 1.2, 0.5];
    const p = Float32Array.from({ length: 60 }, () => (rnd() - 0.5) * 20);
    const q = new Float32Array(60);
    for (let i = 0; i < 20; i++) for (let a = 0; a < 3; a++) q[i * 3 + a] = m[a * 4] * p[i * 3] + m[a * 4 + 1] * p[i * 3 + 1] + m[a * 4 + 2] * p[i * 3 + 2] + m[a * 4 + 3];
    fitAffine(p, q).forEach((v, k) => expect(v).toBeCloseTo(m[k], 4));
  });

  it('falls back to the centroids\' translation on a degenerate set', () => {
    const p = Float32Array.from([0, 0, 0, 1, 0, 0, 2, 0, 0]), q = Float32Array.from([5, 1, 0, 6, 1, 0, 7, 1, 0]);
    expect(Array.from(fitAffine(p, q))).toEqual([1, 0, 0, 5, 0, 1, 0, 1, 0, 0, 1, 0]);
  });
});

describe('AlternateMirror', () => {
  // a face of 30 points; each reading is the truth plus a bias that flips sign with the way it was read
  const base = Float32Array.from({ length: 90 }, () => 60 + 80 * rnd());
  const bias = Float32Array.from({ length: 90 }, () => 4 * (rnd() - 0.5));
  const at = (f: number, move: (x: number, a: number) => number) => Float32Array.from(base, (v, r) => move(v, r % 3));

  it('cancels a left/right bias on a still face, from the second frame on', () => {
    const avg = new AlternateMirror();
    for (let f = 0; f < 6; f++) {
      const m = avg.next(), lm = Float32Array.from(base, (v, r) => v + (m ? -1 : 1) * bias[r]);
      avg.push(lm, m);
      const err = Math.max(...lm.map((v, r) => Math.abs(v - base[r])));
      if (f === 0) expect(err).toBeGreaterThan(1);
      else expect(err).toBeLessThan(1e-4);
    }
  });

  it('follows a moving head without lag', () => {
    // the head drifts 3 px a frame and grows 1 % a frame; plain averaging would lag 1.5 px
    const avg = new AlternateMirror();
    const move = (f: number) => (v: number, a: number) => (a < 2 ? 100 + (v - 100) * (1 + 0.01 * f) + 3 * f * (a === 0 ? 1 : 0.5) : v * (1 + 0.01 * f));
    let worst = 0;
    for (let f = 0; f < 8; f++) {
      const truth = at(f, move(f)), m = avg.next();
      const lm = Float32Array.from(truth, (v, r) => v + (m ? -1 : 1) * bias[r]);
      avg.push(lm, m);
      if (f >= 2) worst = Math.max(worst, ...lm.map((v, r) => Math.abs(v - truth[r])));
    }
    expect(worst).toBeLessThan(0.05);
  });

  it('leaves a reading alone when the last one was read the same way, or after reset', () => {
    const avg = new AlternateMirror();
    avg.push(base.slice(), false);
    const same = Float32Array.from(base, (v) => v + 5);
    avg.push(same, false);
    expect(same[0]).toBe(base[0] + 5);
    avg.reset();
    const fresh = Float32Array.from(base, (v) => v - 5);
    avg.push(fresh, true);
    expect(fresh[0]).toBeCloseTo(base[0] - 5, 5);
  });

  it('reads direct, without averaging, when frames come further apart than maxGapMs', () => {
    const avg = new AlternateMirror({ maxGapMs: 50 });
    // 30 frames/s: alternates
    expect([0, 33, 66, 100].map((t) => avg.next(t))).toEqual([false, true, false, true]);
    // 10 frames/s: direct every time, and a reading is never averaged with the last
    const ways = [200, 300, 400].map((t) => avg.next(t));
    expect(ways).toEqual([false, false, false]);
    avg.push(base.slice(), false);
    avg.next(500);
    const later = Float32Array.from(base, (v) => v + 5);
    avg.push(later, false);
    expect(later[0]).toBe(base[0] + 5);
  });
});
