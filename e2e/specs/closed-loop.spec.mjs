// The closed-loop harness (web/bench/closed-loop.ts) end to end: the canonical face rendered at
// known weights and head poses, textured with a real photo, fed to the tracker frame by frame.
// The full run is `npm run bench` (quality.* figures); here a shorter run must stay sane.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { openStudio, DATA } from '../harness.mjs';

let s;
before(async () => { s = await openStudio({ query: 'bench.html?suite=none', page: 'bench' }); });
after(async () => { await s?.close(); });

test('the tracker recovers head pose and weights from rendered frames of a photo-textured face', async () => {
  const photo = `data:image/png;base64,${readFileSync(join(DATA, 'images/astronaut.png')).toString('base64')}`;
  const lines = await s.page.evaluate((u) => window.runQuality(u, 72), photo);
  const r = Object.fromEntries(lines.map(([id, v]) => [id, v]));
  console.log(lines.map(([id, v]) => `${id}=${v.toFixed(3)}`).join(' '));
  assert.equal(r['quality.tracked_fraction'], 1);
  assert.ok(r['quality.head_deg'] < 5, `head error ${r['quality.head_deg']}°`);
  assert.ok(r['quality.mae_jawOpen'] < 0.2, `jawOpen MAE ${r['quality.mae_jawOpen']}`);
  assert.ok(r['quality.mae_mean'] < 0.3, `mean MAE ${r['quality.mae_mean']}`);
  // gaze: the rig's own eyes turning, read from the irises
  assert.ok(r['quality.gaze_mae'] < 0.2, `gaze MAE ${r['quality.gaze_mae']}`);
  // eye widening, which MediaPipe's own head reads at ≤ 0.05, comes back (seen 0.22–0.68 per eye)
  const wide = (r['quality.fault_slope_eyeWideLeft'] + r['quality.fault_slope_eyeWideRight']) / 2;
  assert.ok(wide > 0.1, `eyeWide slope ${wide}`);
  // one eye closing at a time: the right eye may read smaller, but not by half (seen 0.74)
  assert.ok(r['quality.blink_right_vs_left'] > 0.5 && r['quality.blink_right_vs_left'] < 2, `right/left ${r['quality.blink_right_vs_left']}`);
  // where the error is: with the true x, y (and the network's depth) it falls to a fraction (seen 0.04 vs 0.17)
  assert.ok(r['quality.network_depth_mae_mean'] < 0.5 * r['quality.mae_mean'], `true x, y: ${r['quality.network_depth_mae_mean']} vs ${r['quality.mae_mean']}`);
});

test('after the guided expression calibration (eyes closed, mouth wide open, a smile, raised brows) those targets read better', async () => {
  // 240 frames: shorter runs have too few blinks and jaw openings to compare
  const photo = `data:image/png;base64,${readFileSync(join(DATA, 'images/astronaut.png')).toString('base64')}`;
  const plain = await s.page.evaluate((u) => window.runClosedLoop(u, { frames: 240, jitterFrames: 0 }), photo);
  const personal = await s.page.evaluate((u) => window.runClosedLoop(u, { frames: 240, jitterFrames: 0, expressions: true }), photo);
  const mean = (r, names) => names.reduce((t, n) => t + r.mae[n], 0) / names.length;
  const eyesJaw = ['jawOpen', 'eyeBlinkLeft', 'eyeBlinkRight'], smileBrows = ['mouthSmileLeft', 'mouthSmileRight', 'browInnerUp'];
  console.log(`jaw and blinks: ${mean(plain, eyesJaw).toFixed(3)} plain, ${mean(personal, eyesJaw).toFixed(3)} after; smile and brows: ${mean(plain, smileBrows).toFixed(3)} → ${mean(personal, smileBrows).toFixed(3)}; all eight: ${plain.maeMean.toFixed(3)} → ${personal.maeMean.toFixed(3)}`);
  assert.ok(mean(personal, eyesJaw) < 0.9 * mean(plain, eyesJaw), 'the personal shapes help');
  assert.ok(mean(personal, smileBrows) < 0.95 * mean(plain, smileBrows), 'the personal gains help');
  assert.ok(personal.maeMean < plain.maeMean, 'and the other targets do not pay for it');
});

test('with the true landmarks (the rendered vertices, projected) the fit itself is near exact, head turned ±30°', async () => {
  // separates the fit (perspective, pose, solver) from what the network sees
  const photo = `data:image/png;base64,${readFileSync(join(DATA, 'images/astronaut.png')).toString('base64')}`;
  const r = await s.page.evaluate((u) => window.runClosedLoop(u, { frames: 72, oracle: true }), photo);
  console.log(`oracle: mae_mean ${r.maeMean.toFixed(4)}, head ${r.headDeg.toFixed(2)}°`, JSON.stringify(r.mae));
  assert.ok(r.maeMean < 0.03, `mean MAE ${r.maeMean}`);
  for (const [n, v] of Object.entries(r.mae)) assert.ok(v < 0.05, `${n} ${v}`);
  assert.ok(r.headDeg < 1.5, `head ${r.headDeg}°`);
  // the weak-perspective view the fit used before would not pass: the same frames, a far-off focal length
  const weak = await s.page.evaluate((u) => window.runClosedLoop(u, { frames: 72, oracle: true, knownFocal: false, focalPx: 1e6 }), photo);
  console.log(`oracle, perspective not undone: mae_mean ${weak.maeMean.toFixed(4)}`);
  assert.ok(weak.maeMean > 2 * r.maeMean, 'undoing perspective matters');
});
