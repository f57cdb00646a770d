import { describe, expect, it } from 'vitest';
import { NETWORK_RESPONSE, responseGains, withNetworkResponse } from '../../web/track/network-response';

// a small random rig: 3 targets over 470 landmarks (468 mesh + 2 pupils)
const N = 470, ROWS = N * 3, T = 3;
let seed = 5;
const rnd = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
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
    expect(g.length).toBe(468 * 3);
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

  it('the learnt response is there for both landmark networks: the chin moves about half as far as it should', () => {
    for (const g of [NETWORK_RESPONSE.attention, NETWORK_RESPONSE.mesh]) {
      expect(g.length).toBe(468 * 3);
      expect(g.every(Number.isFinite)).toBe(true);
      expect(g[152 * 3]).toBeGreaterThan(0.2);
      expect(g[152 * 3]).toBeLessThan(0.6);
    }
    // the attention model's refined eyes follow the lids nearly all the way
    expect(NETWORK_RESPONSE.attention[159 * 3]).toBeGreaterThan(0.7);
  });
});
