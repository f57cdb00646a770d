import { describe, expect, it } from 'vitest';
import { NETWORK_RESPONSE, RESPONSE_COLUMNS, withNetworkResponse, withResponseColumns } from '../../web/track/network-response';
import { responseColumns, responseGains } from '../../bench/web/learn/network-response';
import { seededRandom } from '../support/random.mjs';

// a small random rig: 3 targets over 470 landmarks (468 mesh + 2 pupils)
const N = 470, ROWS = N * 3, T = 3;
const rnd = seededRandom(5);
const basis = Float32Array.from({ length: T * ROWS }, (_, i) => (i % ROWS < 300 * 3 ? rnd() - 0.5 : 0));
const truth = Array.from({ length: 400 }, () => Array.from({ length: T }, () => (rnd() < 0.5 ? 0 : rnd())));

describe('responseGains', () => {
  it('recovers how much of each landmark\'s motion was seen, x and y together and depth apart', () => {
    // the "network" reports landmark i's x, y at gxy(i) and its depth at gz(i) of the truth, with noise
    const gxy = (i: number) => 0.3 + 0.7 * ((i * 37) % 100) / 100, gz = (i: number) => 1 - gxy(i) / 2;
    const deltas = truth.map((w) => {
      const d = new Float32Array(ROWS);
      for (let r = 0; r < ROWS; r++) {
        const i = Math.floor(r / 3), g = r % 3 < 2 ? gxy(i) : gz(i);
        let p = 0;
        for (let k = 0; k < T; k++) p += w[k] * basis[k * ROWS + r];
        d[r] = g * p + 0.01 * (rnd() - 0.5);
      }
      return d;
    });
    const g = responseGains(deltas, truth, basis, [0, 1, 2], { prior: 1e-4 });
    expect(g!.length).toBe(468 * 3);
    for (const i of [0, 17, 150, 299]) {
      expect(g[i * 3]).toBeCloseTo(gxy(i), 2);
      expect(g[i * 3 + 1]).toBe(g[i * 3]);
      expect(g[i * 3 + 2]).toBeCloseTo(gz(i), 2);
    }
    // landmarks the targets never move keep a gain of 1 (the prior)
    for (const i of [300, 467]) expect(g[i * 3]).toBe(1);
  });

  it('shrinks towards 1 where the evidence is thin', () => {
    const deltas = truth.map(() => new Float32Array(ROWS)); // nothing seen at all
    const strong = responseGains(deltas, truth, basis, [0, 1, 2], { prior: 0.01 }), weak = responseGains(deltas, truth, basis, [0, 1, 2], { prior: 10 });
    expect(strong[0]).toBeLessThan(0.05);
    expect(weak[0]).toBeGreaterThan(0.5);
  });
});

describe('withNetworkResponse', () => {
  it('scales every target\'s motion landmark by landmark, leaves the pupils and the input alone', () => {
    const b = { neutral: new Float32Array(ROWS), basis, names: ['a', 'b', 'c'], lo: new Float32Array(T), hi: new Float32Array(T).fill(1) };
    const gains = Float32Array.from({ length: 468 * 3 }, (_, r) => (r % 3 === 2 ? 0.25 : 0.5));
    const before = basis.slice();
    const m = withNetworkResponse(b, gains);
    expect(Array.from(basis)).toEqual(Array.from(before));
    for (const k of [0, 2]) for (const r of [0, 1, 2, 400 * 3 + 1, 467 * 3 + 2]) expect(m.basis[k * ROWS + r]).toBeCloseTo(basis[k * ROWS + r] * gains[r], 6);
    for (const r of [468 * 3, 469 * 3 + 2]) expect(m.basis[ROWS + r]).toBe(basis[ROWS + r]);
  });

  it('the learnt response is there for both v1 landmark networks (v2 has none: it earns nothing beside the blendshape scores): the chin moves about half as far as it should', () => {
    for (const g of [NETWORK_RESPONSE.attention!, NETWORK_RESPONSE.mesh!]) {
      expect(g.length).toBe(468 * 3);
      expect(g.every(Number.isFinite)).toBe(true);
      expect(g[152 * 3]).toBeGreaterThan(0.2);
      expect(g[152 * 3]).toBeLessThan(0.6);
    }
    // the attention model's refined eyes follow the lids nearly all the way
    expect(NETWORK_RESPONSE.attention![159 * 3]).toBeGreaterThan(0.7);
  });
});

describe('responseColumns', () => {
  // the "network" reports target 1 in a shape of its own (its motion plus a lift of landmarks it
  // leaves still, such as the upper face when the jaw opens); targets 0 and 2 as the basis has them
  const own = Float32Array.from({ length: ROWS }, (_, r) => basis[ROWS + r] + (r >= 320 * 3 && r < 400 * 3 && r % 3 === 1 ? 0.2 : 0));
  const seen = (noise: number) => truth.map((w) => {
    const d = new Float32Array(ROWS);
    for (let r = 0; r < ROWS; r++) d[r] = w[0] * basis[r] + w[1] * own[r] + w[2] * basis[2 * ROWS + r] + noise * (rnd() - 0.5);
    return d;
  });

  it('recovers the shape the frames show for the kept target, telling it apart from the targets moving with it', () => {
    const c = responseColumns(seen(0.01), truth, basis, [0, 1, 2], ['b'], ['a', 'b', 'c'], { strength: 1e-4 });
    expect(Object.keys(c)).toEqual(['b']);
    expect(c.b.length).toBe(ROWS);
    for (const r of [0, 5, 299 * 3 + 1, 320 * 3 + 1, 399 * 3 + 1, 467 * 3]) expect(c.b[r]).toBeCloseTo(own[r], 2);
    // rows past the learnt landmarks (the pupils) keep the prior's shape
    for (const r of [468 * 3, 469 * 3 + 2]) expect(c.b[r]).toBe(basis[ROWS + r]);
  });

  it('landmarks it is told to keep keep the prior\'s shape', () => {
    const c = responseColumns(seen(0.01), truth, basis, [0, 1, 2], ['b'], ['a', 'b', 'c'], { strength: 1e-4, keep: [330, 331] });
    for (const r of [330 * 3, 330 * 3 + 1, 331 * 3 + 2]) expect(c.b[r]).toBe(basis[ROWS + r]);
    expect(c.b[332 * 3 + 1]).toBeCloseTo(own[332 * 3 + 1], 2); // the lift, learnt next to them
  });

  it('keeps the prior shape where the evidence is thin, and names it does not know are left out', () => {
    const none = truth.map(() => Array.from({ length: T }, () => 0));
    const c = responseColumns(seen(0), none, basis, [0, 1, 2], ['b', 'zz'], ['a', 'b', 'c']);
    expect(Object.keys(c)).toEqual(['b']);
    for (const r of [0, 5, 320 * 3 + 1]) expect(c.b[r]).toBeCloseTo(basis[ROWS + r], 5);
  });
});

describe('withResponseColumns', () => {
  it('replaces the named targets\' shapes, keeps the rest, the pupils past a short column and the input', () => {
    const b = { neutral: new Float32Array(ROWS), basis, names: ['a', 'b', 'c'], lo: new Float32Array(T), hi: new Float32Array(T).fill(1) };
    const before = basis.slice();
    const col = Float32Array.from({ length: 468 * 3 }, (_, r) => r / 1000);
    const m = withResponseColumns(b, { b: col, nope: col });
    expect(Array.from(basis)).toEqual(Array.from(before));
    for (const r of [0, 7, 467 * 3 + 2]) expect(m.basis[ROWS + r]).toBeCloseTo(col[r], 6);
    for (const r of [468 * 3, 469 * 3 + 2]) expect(m.basis[ROWS + r]).toBe(basis[ROWS + r]);
    for (const r of [0, 7, 1000]) { expect(m.basis[r]).toBe(basis[r]); expect(m.basis[2 * ROWS + r]).toBe(basis[2 * ROWS + r]); }
  });

  it('the learnt jawOpen shapes: the chin drops, and the upper face lifts a little as the network reports it', () => {
    const UPPER = [159, 386, 105, 334, 6]; // lids, brows, nose bridge
    for (const m of ['attention', 'mesh'] as const) {
      const c = RESPONSE_COLUMNS[m]!.jawOpen;
      expect(c.length).toBe(470 * 3);
      expect(c.every(Number.isFinite)).toBe(true);
      expect(c[152 * 3 + 1]).toBeLessThan(-0.2); // the chin, rig y up
      const lift = UPPER.reduce((t, i) => t + c[i * 3 + 1], 0) / UPPER.length;
      expect(lift).toBeGreaterThan(0.03);
    }
  });
});
