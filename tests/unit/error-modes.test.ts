import { describe, expect, it } from 'vitest';
import { ERROR_MODES, ERROR_MODE_PREFIX, decodeErrorModes, withErrorModes } from '../../web/track/error-modes';
import { encodeErrorModes, errorModes } from '../../bench/web/learn/error-modes';
import * as L from '../../web/rig/default-face/landmarks';
import { seededRandom } from '../support/random.mjs';

const rnd = seededRandom(11);
const gauss = () => Math.sqrt(-2 * Math.log(rnd() + 1e-12)) * Math.cos(2 * Math.PI * rnd());
const N = 60, ROWS = N * 3;
const unit = (v: Float64Array, w: ArrayLike<number>) => { let n = 0; v.forEach((x, r) => (n += w[r] * x * x)); return v.map((x) => x / Math.sqrt(n)); };
const weights = Float32Array.from({ length: ROWS }, (_, r) => (r % 3 === 2 ? 0.25 : 1 + (r % 7) / 7));

describe('errorModes', () => {
  // residuals: two planted error directions (variances 4 and 1) and a little noise; landmarks 50–59 never err
  const u = [0, 1].map(() => unit(Float64Array.from({ length: ROWS }, (_, r) => (r < 50 * 3 ? gauss() : 0)), weights));
  // made orthogonal (in the weighted inner product), as principal directions are
  let d = 0;
  for (let r = 0; r < ROWS; r++) d += weights[r] * u[0][r] * u[1][r];
  u[1] = unit(u[1].map((x, r) => x - d * u[0][r]), weights);
  const residuals = Array.from({ length: 800 }, () => {
    const a = 2 * gauss(), b = gauss();
    return Float32Array.from({ length: ROWS }, (_, r) => 0.3 + a * u[0][r] + b * u[1][r] + 0.01 * gauss());
  });
  const cos = (m: ArrayLike<number>, v: Float64Array) => { let d = 0, n = 0, p = 0; for (let r = 0; r < ROWS; r++) { d += weights[r] * m[r] * v[r]; n += weights[r] * m[r] * m[r]; p += weights[r] * v[r] * v[r]; } return Math.abs(d) / Math.sqrt(n * p); };

  it('finds the directions the errors take, largest first, with a weaker prior on the larger', () => {
    const m = errorModes(residuals, weights, { count: 3 });
    expect(m.shapes.length).toBe(3);
    expect(cos(m.shapes[0], u[0])).toBeGreaterThan(0.999);
    expect(cos(m.shapes[1], u[1])).toBeGreaterThan(0.999);
    // the L2 weights: strength × leftover variance per row / the mode's variance
    expect(m.l2[0]).toBeLessThan(m.l2[1]);
    expect(m.l2[1] / m.l2[0]).toBeGreaterThan(3);
    expect(m.l2[1] / m.l2[0]).toBeLessThan(5.5);
    expect(m.l2[2]).toBeGreaterThan(100 * m.l2[1]); // the third is only noise
    // the shapes have a weighted norm of 1, and a stronger prior scales the L2 weights
    let n = 0;
    for (let r = 0; r < ROWS; r++) n += weights[r] * m.shapes[0][r] ** 2;
    expect(n).toBeCloseTo(1, 4);
    const strong = errorModes(residuals, weights, { count: 3, strength: 400 });
    expect(strong.l2[0] / m.l2[0]).toBeCloseTo(2, 3);
  });

  it('leaves out the landmarks it is told to skip, and the constant offset', () => {
    const skip = [3, 4, 20];
    const m = errorModes(residuals, weights, { count: 2, skip });
    for (const i of skip) for (const s of m.shapes) expect(Array.from(s).slice(i * 3, i * 3 + 3)).toEqual([0, 0, 0]);
    // elsewhere the largest direction as before
    const rest = u[0].map((x, r) => (skip.includes(Math.floor(r / 3)) ? 0 : x));
    expect(cos(m.shapes[0], rest)).toBeGreaterThan(0.99);
  });
});

describe('stored error modes', () => {
  it('survive encoding within 0.4% of each mode\'s largest value', () => {
    const modes = { shapes: [Float32Array.from({ length: ROWS }, gauss), Float32Array.from({ length: ROWS }, () => 1e-3 * gauss())], l2: Float32Array.of(0.0123456, 7.5) };
    const back = decodeErrorModes(JSON.parse(JSON.stringify(encodeErrorModes(modes))))!;
    modes.shapes.forEach((s, k) => {
      const top = Math.max(...Array.from(s, Math.abs));
      for (let r = 0; r < ROWS; r++) expect(Math.abs(back.shapes[k][r] - s[r])).toBeLessThanOrEqual(0.004 * top + 1e-9);
    });
    expect(back.l2[0]).toBeCloseTo(0.01235, 5);
    expect(decodeErrorModes(undefined)).toBeNull();
  });

  it('are learnt for both v1 networks, and leave the eyes and cheeks to the blinks and the puff', () => {
    for (const model of ['attention', 'mesh'] as const) {
      const m = ERROR_MODES[model]!;
      expect(m.shapes.length).toBe(40);
      expect(m.shapes.every((s) => s.length === 470 * 3)).toBe(true);
      // largest error first: the L2 weights grow
      for (let k = 1; k < 40; k++) expect(m.l2[k]).toBeGreaterThanOrEqual(m.l2[k - 1]);
      // the lids' middles (every blink moves them)
      for (const i of [...L.LEFT_EYE_UPPER.slice(2, 7), ...L.RIGHT_EYE_UPPER.slice(2, 7)]) for (const s of m.shapes) expect(Math.hypot(s[i * 3], s[i * 3 + 1], s[i * 3 + 2])).toBe(0);
      // and they do move the rest of the face (the lips)
      expect(m.shapes.some((s) => L.LIPS_OUTER_UPPER.some((i) => Math.abs(s[i * 3 + 1]) > 0))).toBe(true);
    }
  });
});

describe('withErrorModes', () => {
  it('appends the modes as unbounded columns, keeping the targets and the basis as they were', () => {
    const basis = { neutral: new Float32Array(ROWS), basis: Float32Array.from({ length: 2 * ROWS }, gauss), names: ['jawOpen', 'eyeBlinkLeft'], lo: Float32Array.of(0, 0), hi: Float32Array.of(1, 1) };
    const copy = basis.basis.slice();
    const modes = { shapes: [Float32Array.from({ length: ROWS }, gauss)], l2: Float32Array.of(0.1) };
    const out = withErrorModes(basis, modes);
    expect(out.names).toEqual(['jawOpen', 'eyeBlinkLeft', `${ERROR_MODE_PREFIX}0`]);
    expect(Array.from(out.lo)).toEqual([0, 0, -Infinity]);
    expect(Array.from(out.hi)).toEqual([1, 1, Infinity]);
    expect(Array.from(out.basis.subarray(0, 2 * ROWS))).toEqual(Array.from(copy));
    expect(Array.from(out.basis.subarray(2 * ROWS))).toEqual(Array.from(modes.shapes[0]));
    expect(Array.from(basis.basis)).toEqual(Array.from(copy));
    expect(basis.names.length).toBe(2);
  });
});
