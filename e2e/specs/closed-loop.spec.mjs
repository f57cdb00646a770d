// The closed-loop harness (web/bench/closed-loop.ts) end to end: the canonical face rendered at
// known weights and head poses, textured with a real photo, fed to the tracker frame by frame.
// The full run is `npm run bench` (quality.* figures); here a shorter run must stay sane.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { openStudio, correlation } from '../harness.mjs';
import { CLIP, photoDataUrl } from '../../tests/support/fixtures.mjs';

// These tests pin the landmark fit's layers (network response, error modes, personal shapes,
// calibration) on the network they were built and tuned with (the attention model), with the
// blendshape scores out of the fit: on this face, the built-in one, the blendshape network reads
// poorly (held-out MAE 0.179, as MediaPipe's own), so with the scores in, the shipped default scores
// 0.179 here against 0.121 for the landmarks alone, while off this face it is far better (0.109 vs
// 0.185 on the avatar judge; docs/tracking.md). The shipped default is gated in avatar-judge.spec.mjs.
const LANDMARK_FIT = { model: 'attention', blendshapeEvidence: 0 };

let s;
before(async () => { s = await openStudio({ query: 'bench.html?suite=none', page: 'bench' }); });
after(async () => { await s?.close(); });

test('the tracker recovers head pose and weights from rendered frames of a photo-textured face', async () => {
  const photo = photoDataUrl();
  const lines = await s.page.evaluate(([u, f]) => window.runQuality(u, 72, f), [photo, LANDMARK_FIT]);
  const r = Object.fromEntries(lines.map(([id, v]) => [id, v]));
  console.log(lines.map(([id, v]) => `${id}=${v.toFixed(3)}`).join(' '));
  assert.equal(r['quality.tracked_fraction'], 1);
  // bounds relative to doing nothing on the same frames (every weight 0, the head facing the
  // camera), so a tracker that does nothing fails: the mean error at most 0.6× the do-nothing one,
  // on the tuned seed and on the held-out seeds, and every judged target better than doing nothing
  // by a fifth at least (seen: the left smile 0.75× on seed 7, the others 0.2–0.5×)
  assert.ok(r['quality.mae_mean'] <= 0.6 * r['quality.zero_mae_mean'], `mean MAE ${r['quality.mae_mean']} vs doing nothing ${r['quality.zero_mae_mean']}`);
  assert.ok(r['quality.heldout_vs_zero'] <= 0.6, `held-out: ${r['quality.heldout_mae_mean']} vs doing nothing ${r['quality.heldout_zero_mae_mean']}`);
  for (const id of Object.keys(r).filter((k) => k.startsWith('quality.mae_') && r[k.replace('quality.mae_', 'quality.zero_mae_')] !== undefined && !/mean/.test(k))) {
    const zero = r[id.replace('quality.mae_', 'quality.zero_mae_')];
    assert.ok(r[id] <= 0.8 * zero, `${id} ${r[id]} vs doing nothing ${zero}`);
  }
  // per target on the held-out seeds (six runs): at most 0.6× doing nothing (seen 0.20× for the
  // jaw to 0.58× for the right smile), but for two targets this fit does not read that well here:
  // the left smile (seen 1.02×: the attention network's landmarks move the left mouth corner
  // when the right eye shuts, with or without the learnt layers) and the puff (0.95×: the network
  // reports 5–24% of its motion); those two must not get worse than doing nothing by a tenth
  const weak = new Set(['mouthSmileLeft', 'cheekPuff']);
  for (const id of Object.keys(r).filter((k) => k.startsWith('quality.heldout_mae_') && !/mean/.test(k))) {
    const zero = r[id.replace('quality.heldout_mae_', 'quality.heldout_zero_mae_')];
    const bound = weak.has(id.replace('quality.heldout_mae_', '')) ? 1.1 : 0.6;
    assert.ok(r[id] <= bound * zero, `${id} ${r[id]} vs doing nothing ${zero} (bound ${bound}×)`);
  }
  assert.ok(r['quality.head_deg'] <= 0.5 * r['quality.zero_head_deg'] && r['quality.heldout_head_deg'] <= 0.5 * r['quality.heldout_zero_head_deg'], `head error ${r['quality.head_deg']}° / ${r['quality.heldout_head_deg']}° vs facing the camera ${r['quality.zero_head_deg']}° / ${r['quality.heldout_zero_head_deg']}°`);
  // gaze: the rig's own eyes turning, read from the irises
  assert.ok(r['quality.gaze_mae'] < 0.2, `gaze MAE ${r['quality.gaze_mae']}`);
  // eye widening, which MediaPipe's own head reads at ≤ 0.05, comes back (seen 0.22–0.68 per eye)
  const wide = (r['quality.fault_slope_eyeWideLeft'] + r['quality.fault_slope_eyeWideRight']) / 2;
  assert.ok(wide > 0.1, `eyeWide slope ${wide}`);
  // one eye closing at a time: the eyes read alike (seen 0.92–0.97; 0.72–0.74 before the mirrored
  // reading, MediaPipe's "right eye reads smaller")
  assert.ok(r['quality.blink_right_vs_left'] > 0.8 && r['quality.blink_right_vs_left'] < 1.25, `right/left ${r['quality.blink_right_vs_left']}`);
  // where the error is: with the true x, y (and the network's depth) it falls to a fraction (seen 0.04 vs 0.17)
  assert.ok(r['quality.network_depth_mae_mean'] < 0.5 * r['quality.mae_mean'], `true x, y: ${r['quality.network_depth_mae_mean']} vs ${r['quality.mae_mean']}`);
});

test('after the guided mouth-open step the jaw reads better and the rest no worse', async () => {
  // 240 frames: shorter runs have too few blinks and jaw openings to compare
  const photo = photoDataUrl();
  const plain = await s.page.evaluate(([u, f]) => window.runClosedLoop(u, { frames: 240, jitterFrames: 0, fit: f }), [photo, LANDMARK_FIT]);
  const personal = await s.page.evaluate(([u, f]) => window.runClosedLoop(u, { frames: 240, jitterFrames: 0, expressions: [['jawOpen']], fit: f }), [photo, LANDMARK_FIT]);
  const blinks = (r) => (r.mae.eyeBlinkLeft + r.mae.eyeBlinkRight) / 2;
  console.log(`jaw ${plain.mae.jawOpen.toFixed(3)} plain, ${personal.mae.jawOpen.toFixed(3)} after; blinks ${blinks(plain).toFixed(3)} → ${blinks(personal).toFixed(3)}; all eight: ${plain.maeMean.toFixed(3)} → ${personal.maeMean.toFixed(3)}`);
  // seen 0.069 → 0.062 (seeds 3, 7, 11: 0.061 → 0.055): the face's own jaw shape
  assert.ok(personal.mae.jawOpen < 0.95 * plain.mae.jawOpen, 'the captured jaw shape helps');
  // the blinks are not captured: they may move a little with the jaw's new shape, no more
  assert.ok(blinks(personal) < 1.15 * blinks(plain), 'the blinks keep their error');
  assert.ok(personal.maeMean < 1.03 * plain.maeMean, 'and the other targets do not pay for it');
});

test('a wide open mouth reads as jawOpen, not as squinting, widened or upturned eyes', async () => {
  // the network lifts the upper face as the mouth opens; fitted with the rig's jaw shape (scaled),
  // a full jawOpen read both eyeSquints at 1 and both eyeWides at 0.6–0.7; with the learnt jaw
  // shape, seen 0.55 / 0.28 and 0.35 / under 0.2, and eyeLookUp 0.34 / under 0.2 (0.57 / 0.47
  // while the learnt shape left the pupils where the rig has them)
  const photo = photoDataUrl();
  const r = await s.page.evaluate(([u, f]) => window.runClosedLoop(u, { frames: 0, jitterFrames: 0, snapshots: [{ weights: {} }, { weights: { jawOpen: 1 } }], snapshotTop: 52, fit: f }), [photo, LANDMARK_FIT]);
  const got = r.snapshots[1].got, w = (n) => got[n] ?? 0;
  console.log('jawOpen 1 reads', Object.entries(got).map(([n, v]) => `${n} ${v.toFixed(2)}`).join(', '));
  assert.ok(w('jawOpen') > 0.8, `jawOpen ${w('jawOpen')}`);
  for (const n of ['eyeSquintLeft', 'eyeSquintRight']) assert.ok(w(n) < 0.7, `${n} ${w(n)}`);
  for (const n of ['eyeWideLeft', 'eyeWideRight']) assert.ok(w(n) < 0.5, `${n} ${w(n)}`);
  for (const n of ['eyeLookUpLeft', 'eyeLookUpRight']) assert.ok(w(n) < 0.45, `${n} ${w(n)}`);
});

test('a blink during Calibrate neutral is left out of the neutral: the eyes read as after a clean calibration', async () => {
  // 5 of the 20 calibration frames with both eyes shut; averaging every frame made the open eye
  // the neutral's half-shut one (blinks 0.096/0.100 → 0.173/0.153 on seeds 3, 7, 11)
  const photo = photoDataUrl();
  const clean = await s.page.evaluate(([u, f]) => window.runClosedLoop(u, { frames: 120, jitterFrames: 0, fit: f }), [photo, LANDMARK_FIT]);
  const blinked = await s.page.evaluate(([u, f]) => window.runClosedLoop(u, { frames: 120, jitterFrames: 0, blinkWhileCalibrating: true, fit: f }), [photo, LANDMARK_FIT]);
  const blinks = (r) => (r.mae.eyeBlinkLeft + r.mae.eyeBlinkRight) / 2;
  console.log(`blinks ${blinks(clean).toFixed(3)} clean, ${blinks(blinked).toFixed(3)} with a blink while calibrating; all eight ${clean.maeMean.toFixed(3)} → ${blinked.maeMean.toFixed(3)}`);
  assert.ok(blinks(blinked) < 1.1 * blinks(clean) + 0.01, 'the blink is not in the neutral');
  assert.ok(blinked.maeMean < 1.05 * clean.maeMean + 0.005);
});

test('with the true landmarks (the rendered vertices, projected) the fit itself is near exact, head turned ±30°', async () => {
  // separates the fit (perspective, pose, solver) from what the network sees
  const photo = photoDataUrl();
  const r = await s.page.evaluate(([u, f]) => window.runClosedLoop(u, { frames: 72, oracle: true, fit: f }), [photo, LANDMARK_FIT]);
  console.log(`oracle: mae_mean ${r.maeMean.toFixed(4)}, head ${r.headDeg.toFixed(2)}°`, JSON.stringify(r.mae));
  assert.ok(r.maeMean < 0.03, `mean MAE ${r.maeMean}`);
  for (const [n, v] of Object.entries(r.mae)) assert.ok(v < 0.05, `${n} ${v}`);
  assert.ok(r.headDeg < 1.5, `head ${r.headDeg}°`);
  // the weak-perspective view the fit used before would not pass: the same frames, a far-off focal length
  const weak = await s.page.evaluate(([u, f]) => window.runClosedLoop(u, { frames: 72, oracle: true, knownFocal: false, focalPx: 1e6, fit: f }), [photo, LANDMARK_FIT]);
  console.log(`oracle, perspective not undone: mae_mean ${weak.maeMean.toFixed(4)}`);
  assert.ok(weak.maeMean > 2 * r.maeMean, 'undoing perspective matters');
});

test('the committed network response (web/track/network-response.json) is what learning it again finds', async () => {
  // a shorter run than tools/models/learn-network-response.mjs: one of its four faces, 300 frames
  const png = join(mkdtempSync(join(tmpdir(), 'blendface-face-')), 'at2s.png');
  execFileSync('ffmpeg', ['-loglevel', 'error', '-ss', '2', '-i', CLIP, '-frames:v', '1', png]);
  const face = `data:image/png;base64,${readFileSync(png).toString('base64')}`;
  const { gains, columns, errorModes } = await s.page.evaluate((u) => window.learnResponse([u], { frames: 300, model: 'attention' }), face);
  const json = JSON.parse(readFileSync(new URL('../../web/track/network-response.json', import.meta.url), 'utf8'));
  const committed = json.attention;
  const xy = (g) => g.filter((_, r) => r % 3 === 0);
  const a = xy(gains), b = xy(committed), mean = (v) => v.reduce((t, x) => t + x, 0) / v.length;
  const r = correlation(a, b);
  const chin = [152, 148, 377], lips = [13, 14, 0, 17];
  console.log(`relearnt vs committed: r = ${r.toFixed(3)}, chin ${mean(chin.map((i) => a[i])).toFixed(2)} vs ${mean(chin.map((i) => b[i])).toFixed(2)}, lips ${mean(lips.map((i) => a[i])).toFixed(2)} vs ${mean(lips.map((i) => b[i])).toFixed(2)}`);
  assert.ok(r > 0.8, `correlation ${r}`);
  for (const ids of [chin, lips]) assert.ok(Math.abs(mean(ids.map((i) => a[i])) - mean(ids.map((i) => b[i]))) < 0.15, `${ids}`);
  // and the jaw's whole shape: the same motion, the upper face lifting as much
  const jaw = columns.jawOpen, jawCommitted = json.columns.attention.jawOpen;
  const upper = [159, 386, 105, 334, 6], lift = (c) => mean(upper.map((i) => c[i * 3 + 1]));
  const rj = correlation(jaw.slice(0, 468 * 3), jawCommitted.slice(0, 468 * 3));
  console.log(`jawOpen shape relearnt vs committed: r = ${rj.toFixed(3)}, upper face lift ${lift(jaw).toFixed(3)} vs ${lift(jawCommitted).toFixed(3)}`);
  assert.ok(rj > 0.8, `jaw shape correlation ${rj}`);
  // seen 0.070 vs 0.115 (one face, 300 frames, against four faces, 2400)
  assert.ok(lift(jaw) > 0.4 * lift(jawCommitted) && lift(jaw) < 2.5 * lift(jawCommitted), "the upper face lifts with the jaw");
  // and the network's error modes (web/track/error-modes.json): the committed largest ones lie
  // mostly in the space of the relearnt ones
  const modes = (m) => { const q = Int8Array.from(atob(m.shapes), (c) => c.charCodeAt(0)); return m.scale.map((sc, k) => Array.from(q.subarray(k * m.rows, (k + 1) * m.rows), (v) => (v / 127) * sc)); };
  const relearnt = orthonormal(modes(errorModes)), committedModes = modes(JSON.parse(readFileSync(new URL('../../web/track/error-modes.json', import.meta.url), 'utf8')).attention);
  const captured = committedModes.slice(0, 5).map((m) => { const n = dot(m, m); return relearnt.reduce((t, u) => t + dot(m, u) ** 2, 0) / n; });
  console.log(`committed error modes 1–5 within the relearnt ones: ${captured.map((c) => c.toFixed(2)).join(' ')}`);
  // seen 0.97–1.00 (40 random directions would hold 0.03)
  assert.ok(mean(captured) > 0.8, `${captured}`);
});

const dot = (a, b) => a.reduce((t, x, i) => t + x * b[i], 0);
function orthonormal(vs) {
  const out = [];
  for (const v of vs) {
    const u = v.slice();
    for (const o of out) { const d = dot(u, o); for (let i = 0; i < u.length; i++) u[i] -= d * o[i]; }
    const n = Math.sqrt(dot(u, u));
    if (n > 1e-9) out.push(u.map((x) => x / n));
  }
  return out;
}

test('fitted beside the targets, the network\'s error modes lower the weight error and the false activations', async () => {
  const photo = photoDataUrl();
  const run = (fit) => s.page.evaluate(([u, f]) => window.runClosedLoop(u, { frames: 240, jitterFrames: 0, fit: f }).then((r) => ({ mean: r.maeMean, spurious: r.spurious, mae: r.mae })), [photo, { ...LANDMARK_FIT, ...fit }]);
  const without = await run({ errorModes: null }), withModes = await run({});
  console.log(`error modes: mean ${without.mean.toFixed(3)} → ${withModes.mean.toFixed(3)}, weight on targets not in play ${without.spurious.toFixed(2)} → ${withModes.spurious.toFixed(2)}`);
  // seen 0.144 → 0.130 and 3.6 → 1.6 (seed 7)
  assert.ok(withModes.mean < 0.95 * without.mean, 'the weight error falls');
  assert.ok(withModes.spurious < 0.7 * without.spurious, 'fewer targets fire that are not in play');
});
