import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { canonicalFaceFromPackage, type CanonicalFace } from '../../web/rig/canonical-face';
import { sculptDefaultFace, JAW_ANGLE, type DefaultFace } from '../../web/rig/default-face/sculpt';
import { mirrorTwins } from '../../web/rig/default-face/mesh-tools';
import { ARKIT_NAMES } from '../../web/rig/arkit';

const pkg = join(__dirname, '../../node_modules/@mediapipe/face_mesh');
let canon: CanonicalFace;
let face: DefaultFace;

beforeAll(() => {
  canon = canonicalFaceFromPackage(
    readFileSync(join(pkg, 'face_mesh_solution_packed_assets_loader.js'), 'utf8'),
    readFileSync(join(pkg, 'face_mesh_solution_packed_assets.data')),
  );
  face = sculptDefaultFace(canon);
});

const at = (a: Float32Array, i: number) => [a[i * 3], a[i * 3 + 1], a[i * 3 + 2]];

describe('canonical face', () => {
  it('is MediaPipe’s 468-vertex, 898-triangle mesh of about 15.5 × 17.7 × 10 cm', () => {
    expect(canon.positions.length / 3).toBe(468);
    expect(canon.indices.length / 3).toBe(898);
    const ext = [0, 1, 2].map((k) => {
      let lo = Infinity, hi = -Infinity;
      for (let i = k; i < canon.positions.length; i += 3) { lo = Math.min(lo, canon.positions[i]); hi = Math.max(hi, canon.positions[i]); }
      return hi - lo;
    });
    expect(ext[0]).toBeCloseTo(15.5, 0);
    expect(ext[1]).toBeCloseTo(17.7, 0);
    expect(ext[2]).toBeGreaterThan(9.5);
    expect(ext[2]).toBeLessThan(10.5);
    expect(Math.max(...canon.indices)).toBe(467);
  });
  it('carries the 33-point Procrustes basis', () => {
    expect(canon.procrustes.length).toBe(33);
    expect(canon.procrustes.every((p) => p.id < 468 && p.weight > 0)).toBe(true);
  });
});

describe('built-in rig', () => {
  it('keeps the 468 vertices in network order and opens the eyes and mouth', () => {
    expect(face.face.positions).toBe(canon.positions);
    // 18 mouth + 2 × 14 eye triangles removed, vertices untouched
    expect(face.face.indices.length / 3).toBe(898 - 18 - 28);
  });
  it('has all 52 ARKit targets, with finite deltas, each moving something', () => {
    expect(face.targets.map((t) => t.name)).toEqual([...ARKIT_NAMES]);
    for (const t of face.targets) {
      let moved = 0;
      for (const s of t.shapes) {
        for (const v of s.face) expect(Number.isFinite(v)).toBe(true);
        for (let k = 0; k < s.face.length; k++) moved = Math.max(moved, Math.abs(s.face[k]));
        for (let k = 0; k < s.parts.length; k++) moved = Math.max(moved, Math.abs(s.parts[k]));
      }
      expect(moved, t.name).toBeGreaterThan(0.1); // cm
    }
  });
  it('makes every Right target the exact mirror of its Left one', () => {
    const twin = mirrorTwins(canon.positions);
    for (const t of face.targets.filter((t) => t.name.endsWith('Left'))) {
      const r = face.targets.find((x) => x.name === t.name.replace(/Left$/, 'Right'))!;
      for (let s = 0; s < t.shapes.length; s++) {
        for (let i = 0; i < 468; i++) {
          const [lx, ly, lz] = at(t.shapes[s].face, i);
          const [rx, ry, rz] = at(r.shapes[s].face, twin[i]);
          expect(rx).toBe(-lx);
          expect(ry).toBe(ly);
          expect(rz).toBe(lz);
        }
      }
    }
  });
  it('moves the subject’s own left for Left targets (x > 0)', () => {
    const blink = face.targets.find((t) => t.name === 'eyeBlinkLeft')!.shapes.at(-1)!.face;
    let left = 0, right = 0;
    for (let i = 0; i < 468; i++) (canon.positions[i * 3] > 0 ? (left += Math.abs(blink[i * 3 + 1])) : (right += Math.abs(blink[i * 3 + 1])));
    expect(left).toBeGreaterThan(10 * right);
  });
  it('opens the jaw on an arc about the hinge: the chin keeps its distance to the hinge at every in-between', () => {
    const jaw = face.targets.find((t) => t.name === 'jawOpen')!;
    const chin = 152;
    const p0 = at(canon.positions, chin);
    const r0 = Math.hypot(p0[1] - face.hinge[1], p0[2] - face.hinge[2]);
    for (const s of jaw.shapes) {
      const d = at(s.face, chin);
      const p = [p0[0] + d[0], p0[1] + d[1], p0[2] + d[2]];
      expect(Math.hypot(p[1] - face.hinge[1], p[2] - face.hinge[2])).toBeCloseTo(r0, 4);
      // the angle grows linearly with the knot
      const a0 = Math.atan2(p0[1] - face.hinge[1], p0[2] - face.hinge[2]);
      const a = Math.atan2(p[1] - face.hinge[1], p[2] - face.hinge[2]);
      expect(a0 - a).toBeCloseTo(JAW_ANGLE * s.knot, 4);
    }
    // the chin goes down and back
    const full = at(jaw.shapes.at(-1)!.face, chin);
    expect(full[1]).toBeLessThan(-2.0);
    expect(full[2]).toBeLessThan(0);
  });
  it('closes the upper lid onto the lower-lid line, staying outside the eyeball on the way', () => {
    const blink = face.targets.find((t) => t.name === 'eyeBlinkLeft')!;
    const upper = 386, lower = 374;
    const pu = at(canon.positions, upper), pl = at(canon.positions, lower);
    const full = at(blink.shapes.at(-1)!.face, upper);
    const closedGap = Math.abs(pu[1] + full[1] - (pl[1] + at(blink.shapes.at(-1)!.face, lower)[1]));
    expect(closedGap).toBeLessThan(0.02);
    const { center, radius } = face.eyes.left;
    for (const s of blink.shapes) {
      const d = at(s.face, upper);
      const p = [pu[0] + d[0], pu[1] + d[1], pu[2] + d[2]];
      expect(Math.hypot(p[0] - center[0], p[1] - center[1], p[2] - center[2])).toBeGreaterThanOrEqual(radius);
    }
  });
});
