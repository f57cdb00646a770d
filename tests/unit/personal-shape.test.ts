import { describe, expect, it } from 'vitest';
import { personalShapes, scaledShapes } from '../../web/track/personal-shape';

// a toy tracking basis: 6 landmarks; target 0 moves landmarks 0–1 ("left eye"), target 1 moves
// landmarks 2–3 ("right eye"), target 2 moves landmark 5 only
const n = 6, rows = n * 3;
const basis = new Float32Array(3 * rows);
basis.set([0, -1, 0, 0, -1, 0.2], 0 * rows);
basis.set([0, -1, 0, 0, -1, 0.2], 1 * rows + 6);
basis[2 * rows + 15] = 1;

/** A frame showing `g` × (target 0 + target 1) plus a little motion everywhere. */
const frame = (g: number, noise = 0) => Float32Array.from({ length: rows }, (_, r) => g * (basis[r] + basis[rows + r]) + noise * Math.sin(r * 7.1));

describe('personalShapes', () => {
  it('keeps the frames that moved most, shares the motion by where each target moves, and reports the gain', () => {
    // a face that closes both eyes half as far as the rig for a third of the recording, relaxed otherwise
    const frames = [...Array(8)].map(() => frame(0, 0.01)).concat([...Array(4)].map(() => frame(0.5, 0.01)));
    const { shapes, gains, frames: used } = personalShapes(frames, basis, rows, [0, 1]);
    expect(used).toBe(4);
    expect(gains[0]).toBeCloseTo(0.5, 1);
    expect(gains[1]).toBeCloseTo(0.5, 1);
    // the left target gets the left landmarks only, the right the right ones, nothing elsewhere
    for (let r = 0; r < rows; r++) {
      const left = r < 6, right = r >= 6 && r < 12;
      if (!left) expect(Math.abs(shapes[0][r])).toBeLessThan(0.02);
      if (!right) expect(Math.abs(shapes[1][r])).toBeLessThan(0.02);
    }
    expect(shapes[0][1]).toBeCloseTo(-0.5, 1);
    expect(shapes[1][7]).toBeCloseTo(-0.5, 1);
  });

  it('a face that did not move gives gains near 0 (the tracker refuses those)', () => {
    const frames = [...Array(10)].map(() => frame(0, 0.01));
    const { gains } = personalShapes(frames, basis, rows, [0, 1]);
    for (const g of gains) expect(Math.abs(g)).toBeLessThan(0.05);
  });

  it('a target the capture does not show keeps (nearly) a zero shape where its rig motion is', () => {
    const { shapes, gains } = personalShapes([frame(1)], basis, rows, [2]);
    expect(Math.abs(gains[0])).toBeLessThan(0.02);
    // at its own landmark: the capture's 0 with a hundredth of its own shape; elsewhere its own 0,
    // not the other landmarks' captured motion
    expect(Math.abs(shapes[0][15])).toBeLessThan(0.02);
    expect(shapes[0].every((v, r) => r === 15 || Math.abs(v) < 1e-6)).toBe(true);
  });

  it('where the targets barely move a landmark, each keeps its own tracking shape there, not the capture', () => {
    // target 2 also moves landmark 0 a little (as a learnt tracking shape does far from its region)
    const b = basis.slice();
    b[2 * rows + 1] = 0.005;
    const { shapes } = personalShapes([frame(1)], b, rows, [2]);
    // the capture moves landmark 0 by −1 in y; the shape keeps its own 0.005 there, give or take
    // the capture's share, 0.005² / (0.005² + 0.01) of −1
    expect(Math.abs(shapes[0][1] - 0.005)).toBeLessThan(0.003);
  });
});

describe('scaledShapes', () => {
  it("is the rig's own shape at the captured gain: its direction kept, noise in the capture left out", () => {
    const frames = [...Array(6)].map(() => frame(0.4, 0.05));
    const { gains, shapes } = personalShapes(frames, basis, rows, [0, 1]);
    const scaled = scaledShapes(basis, rows, [0, 1], gains);
    // the frames show 0.4 × each target: the scaled shapes are 0.4 × the rig's (the known truth,
    // within the capture's noise), where the rig moves and nowhere else
    for (const [j, k] of [0, 1].entries()) {
      for (let r = 0; r < rows; r++) expect(Math.abs(scaled[j][r] - 0.4 * basis[k * rows + r])).toBeLessThan(0.03);
    }
    // the captured shape carries the capture's noise off the rig's motion; the scaled one none
    const off = (s: Float32Array) => s.reduce((t, x, r) => t + (basis[r] === 0 ? Math.abs(x) : 0), 0);
    expect(off(shapes[0])).toBeGreaterThan(0.01);
    expect(off(scaled[0])).toBe(0);
  });
});
