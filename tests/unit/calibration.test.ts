import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { initCore, type FaceFitBasis } from '../../web/core';
import { faceBasisFromGltf } from '../../web/track/face-basis';
import { trackingFit, type TrackingFit } from '../../web/track/tracking-fit';
import { HeadFilter } from '../../web/track/head-filter';
import { AUTO_NEUTRAL_QUIETEST, AUTO_NEUTRAL_WINDOW, Calibration, MIN_SCORE_RISE } from '../../web/track/calibration';

const ROOT = join(import.meta.dirname, '../..');
let basis: FaceFitBasis;
beforeAll(async () => {
  await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm')));
  const bytes = readFileSync(join(ROOT, 'public/generated/canonical-face.glb'));
  basis = faceBasisFromGltf(await new GLTFLoader().parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer, ''));
});

// the blendshape network's labels: '_neutral' and the ARKit names
const labels = () => ['_neutral', ...basis.names];
/** Scores with every expression at `rest`, and the given ones set. */
const scores = (rest: number, set: Record<string, number> = {}) => Float32Array.from(labels(), (n) => set[n] ?? (n === '_neutral' ? 1 : rest));
/** The built-in face's neutral landmarks (observations of a relaxed face, in the rig's frame), moved by `w` of the tracking shapes. */
const face = (t: TrackingFit, w: Record<string, number> = {}) => {
  const o = Float32Array.from(t.basis.neutral);
  const rows = o.length;
  for (const [n, x] of Object.entries(w)) { const k = t.basis.names.indexOf(n); for (let r = 0; r < rows; r++) o[r] += x * t.basis.basis[k * rows + r]; }
  return o;
};
/** One tracked frame through the calibration, as the tracker runs it. */
const frame = (cal: Calibration, t: TrackingFit, obs: Float32Array, s: Float32Array, ms: number) => {
  cal.frameStarted(ms);
  cal.beforeFit(obs, ms, s);
  const status = t.fit.fit(obs);
  if (status === 0 || (status & ~1) === 0) cal.fitted();
  cal.frameEnded(ms);
};

describe('Calibration', () => {
  it('makes an automatic neutral from the first relaxed frame, and from the quietest of the first frames when none reads relaxed', async () => {
    const t = trackingFit(basis, [{ id: 1, weight: 1 }, { id: 33, weight: 1 }, { id: 263, weight: 1 }, { id: 152, weight: 1 }]);
    const relaxed = new Calibration(t, new HeadFilter(), labels);
    frame(relaxed, t, face(t), scores(0.6), 0);
    // a loud first frame: a neutral from it for now
    expect(relaxed.calibrated && relaxed.automatic).toBe(true);
    expect(relaxed.scoreNeutral![1]).toBeCloseTo(0.6, 5);
    // the first relaxed frame replaces it
    frame(relaxed, t, face(t), scores(0.1), 33);
    expect(relaxed.calibrated && relaxed.automatic).toBe(true);
    expect(relaxed.scoreNeutral![1]).toBeCloseTo(0.1, 5);

    // a face the network always reads as half expressed: from its first frame, then from the
    // quietest of the first frames, the last time at the end of the window
    const t2 = trackingFit(basis, [{ id: 1, weight: 1 }, { id: 33, weight: 1 }, { id: 263, weight: 1 }, { id: 152, weight: 1 }]);
    const busy = new Calibration(t2, new HeadFilter(), labels);
    const level = (f: number) => 0.9 - 0.02 * f;
    frame(busy, t2, face(t2), scores(level(0)), 0);
    expect(busy.calibrated && busy.automatic).toBe(true);
    expect(busy.scoreNeutral![1]).toBeCloseTo(level(0), 5);
    for (let f = 1; f < AUTO_NEUTRAL_WINDOW; f++) {
      frame(busy, t2, face(t2), scores(level(f)), f * 33);
      // the steps between keep the neutral they made: at 5 frames, the quietest two (the 4th and 5th)
      if (f === 4) expect(busy.scoreNeutral![1]).toBeCloseTo((level(3) + level(4)) / 2, 5);
    }
    // at the window's end, the quietest five (the last five: 0.62…0.54), not the loud ones
    const last = Array.from({ length: AUTO_NEUTRAL_QUIETEST }, (_, i) => level(AUTO_NEUTRAL_WINDOW - 1 - i)).sort((a, b) => a - b);
    expect(busy.scoreNeutral![1]).toBeCloseTo(last[(AUTO_NEUTRAL_QUIETEST - 1) >> 1], 5);
    // one more loud frame changes nothing: the window is over
    frame(busy, t2, face(t2), scores(0.9), 600);
    expect(busy.scoreNeutral![1]).toBeCloseTo(last[(AUTO_NEUTRAL_QUIETEST - 1) >> 1], 5);
    // made again from the next frames when asked (the field of view changed)
    busy.restartAutomatic();
    frame(busy, t2, face(t2), scores(0.7), 633);
    expect(busy.automatic).toBe(true);
    expect(busy.scoreNeutral![1]).toBeCloseTo(0.7, 5);
    // a pressed neutral is not made again automatically
    const pressed = busy.neutral(3, Infinity);
    for (let f = 0; f < 3; f++) frame(busy, t2, face(t2), scores(0.2), 700 + f * 33);
    await pressed;
    busy.restartAutomatic();
    frame(busy, t2, face(t2), scores(0.6), 800);
    expect(busy.automatic).toBe(false);
    expect(busy.scoreNeutral![1]).toBeCloseTo(0.2, 5);
    // no labels: no automatic neutral
    const none = new Calibration(t2, new HeadFilter(), null);
    frame(none, t2, face(t2), scores(0), 0);
    expect(none.calibrated).toBe(false);
  });

  it('an expression step learns a score scale where the network read it, a shape gain where the landmarks moved, and refuses what neither showed', async () => {
    const t = trackingFit(basis, [{ id: 1, weight: 1 }, { id: 33, weight: 1 }, { id: 263, weight: 1 }, { id: 152, weight: 1 }]);
    const cal = new Calibration(t, new HeadFilter(), labels, false);
    const neutral = cal.neutral(8, Infinity);
    for (let f = 0; f < 8; f++) frame(cal, t, face(t), scores(0.05), f * 33);
    await neutral;
    expect(cal.scoreNeutral![labels().indexOf('mouthSmileLeft')]).toBeCloseTo(0.05, 5);

    // a smile the landmarks do not show, read by the network at 0.55 (0.5 over the neutral's 0.05)
    const smile = cal.expression(['mouthSmileLeft', 'mouthSmileRight'], 300, 'gain');
    for (let f = 0; f < 12; f++) frame(cal, t, face(t), scores(0.05, { mouthSmileLeft: 0.55, mouthSmileRight: 0.05 + MIN_SCORE_RISE / 2 }), 300 + f * 33);
    const r = await smile;
    expect(r.learnt).toEqual(['mouthSmileLeft']);
    expect(r.weak).toEqual(['mouthSmileRight']);
    const k = basis.names.indexOf('mouthSmileLeft');
    expect(cal.scoreGains[k]).toBeCloseTo(2, 4);
    expect(cal.scoreGains[basis.names.indexOf('mouthSmileRight')]).toBe(1);
    expect(cal.shapeGains.has('mouthSmileLeft')).toBe(false);
    // a jaw the landmarks show at 0.8 of the rig's and the network does not read
    const jaw = cal.expression(['jawOpen'], 300, 'shape');
    for (let f = 0; f < 12; f++) frame(cal, t, face(t, { jawOpen: 0.8 }), scores(0.05), 800 + f * 33);
    const j = await jaw;
    expect(j.learnt).toEqual(['jawOpen']);
    expect(cal.shapeGains.get('jawOpen')).toBeGreaterThan(0.6);
    expect(cal.scoreGains[basis.names.indexOf('jawOpen')]).toBe(1);
    expect([...cal.personal].sort()).toEqual(['jawOpen', 'mouthSmileLeft']);
    // a skipped step resolves at once with nothing learnt or refused
    const puff = cal.expression(['cheekPuff'], 300, 'gain');
    cal.skipCapture();
    expect(await puff).toEqual({ frames: 0, learnt: [], weak: [] });
    expect(cal.recording).toBe(false);
  });
});
