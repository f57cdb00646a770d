// Webcam puppeteering with Chromium's fake camera playing real webcam footage (a Y4M made by
// ffmpeg at test time from ../shared/data/video), and with the camera denied.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { openStudio, DATA, correlation } from '../harness.mjs';
import { CLIP, clipFrameUrls } from '../../tests/support/fixtures.mjs';

/** The angle (degrees) between two unit quaternions (x y z w); `b` the identity by default. */
const angleDeg = (a, b = [0, 0, 0, 1]) => (2 * Math.acos(Math.min(1, Math.abs(a.reduce((t, v, i) => t + v * b[i], 0))))) * 180 / Math.PI;

const y4m = join(mkdtempSync(join(tmpdir(), 'blendface-cam-')), 'face.y4m');
let s;
before(async () => {
  // 14–33 s of the clip: talking with the jaw open now and then (to ~19 s), and two real blinks
  // (at about 24.5 s and 30.5 s)
  execFileSync('ffmpeg', ['-loglevel', 'error', '-y', '-ss', '14', '-i', CLIP, '-t', '19', '-pix_fmt', 'yuv420p', y4m]);
  assert.ok(existsSync(y4m));
  s = await openStudio({ args: ['--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream', `--use-file-for-fake-video-capture=${y4m}`] });
  clipFrames = clipFrameUrls({ start: 14, seconds: 16 });
});
let clipFrames = [];
/** jawOpen per frame of `clipFrames` as tracked over the clip (-1: no face). */
let clipJaw = [];
/** The inner lips' gap per frame of `clipFrames` over the face's height (-1: no face). */
let clipLips = [];
after(async () => { await s?.close(); });

test('a face is found on the first frames the tracker processes after the camera is asked for', async () => {
  // the models preload while the studio is idle; the clock starts when the camera is asked for
  await s.page.evaluate(() => window.blendface.trackerReady());
  await s.page.click('#camera-start');
  await s.page.waitForFunction(() => window.blendface.trackerStats().firstFaceAt > 0, null, { timeout: 10_000 });
  const st = await s.page.evaluate(() => window.blendface.trackerStats());
  const ms = st.firstFaceAt - st.startedAt;
  // counted in frames the tracker processed, not in time: a busy machine processes fewer per second
  console.log(`first face on processed frame ${st.firstFaceFrame} (after ${ms.toFixed(0)} ms here)`);
  assert.ok(st.firstFaceFrame >= 0 && st.firstFaceFrame <= 2, `first face on frame ${st.firstFaceFrame}`);
});

test('over the clip: landmarks stay on the face, weights are finite, jaw and blinks move', async () => {
  // every frame of the clip's 14–30 s at 25 frames/s, decoded and tracked one after another, so the
  // result does not depend on how many frames a (busy) machine would have kept up with
  const frames = await s.page.evaluate(([u, fps]) => window.blendface.trackFrames(u, fps), [clipFrames, 25]);
  assert.equal(frames.length, clipFrames.length);
  const found = frames.filter((f) => f.found);
  clipJaw = frames.map((f) => (f.found ? f.w.jawOpen : -1));
  clipLips = frames.map((f) => (f.found ? f.lips : -1));
  assert.ok(found.length >= 50, `${found.length} of ${frames.length} frames tracked`);
  assert.ok(found.length / frames.length > 0.9, `tracked ${found.length}/${frames.length}`);
  for (let i = 0; i < found.length; i++) {
    const f = found[i];
    const [x0, y0, x1, y1] = f.bbox;
    assert.ok(x0 > -0.05 * f.width && x1 < 1.05 * f.width && y0 > -0.05 * f.height && y1 < 1.05 * f.height, `landmarks inside the frame: ${f.bbox}`);
    const size = (x1 - x0) / f.width;
    assert.ok(size > 0.12 && size < 0.9, `face width ${size}`);
    if (i > 0) assert.ok(Math.hypot(f.nose[0] - found[i - 1].nose[0], f.nose[1] - found[i - 1].nose[1]) < 0.1 * f.width, 'no jump off the face');
    for (const [name, v] of Object.entries(f.w)) assert.ok(Number.isFinite(v), `${name} = ${v}`);
  }
  // the default model (the Face Landmarker's v2): 478 landmarks, each iris centre inside its eye's
  // landmark box, and the blendshape network's 51 ARKit scores beside them
  assert.equal(await s.page.evaluate(() => window.blendface.trackerModel()), 'v2');
  const scores = await s.page.evaluate(() => window.blendface.trackerScores());
  assert.equal(Object.keys(scores).length, 51, Object.keys(scores).join());
  assert.ok(!('tongueOut' in scores) && 'jawOpen' in scores && 'eyeBlinkLeft' in scores);
  for (const [n, v] of Object.entries(scores)) assert.ok(v >= 0 && v <= 1, `${n} = ${v}`);
  for (const f of found) {
    assert.equal(f.n, 478);
    const [ax, ay, bx, by] = f.irises;
    const [x0, y0, x1, y1] = f.bbox;
    assert.ok(ax > x0 && ax < x1 && bx > x0 && bx < x1 && ay > y0 && ay < y1 && by > y0 && by < y1, 'irises on the face');
  }
  const gaze = ['eyeLookInLeft', 'eyeLookOutLeft', 'eyeLookUpLeft', 'eyeLookDownLeft'].map((n) => { const v = found.map((f) => f.w[n]); return Math.max(...v) - Math.min(...v); });
  console.log(`gaze ranges (left eye in/out/up/down): ${gaze.map((g) => g.toFixed(3)).join(' ')}`);
  assert.ok(Math.max(...gaze) > 0.05, 'gaze is read');
  const range = (name) => { const v = found.map((f) => f.w[name]); return Math.max(...v) - Math.min(...v); };
  const report = ['jawOpen', 'eyeBlinkLeft', 'eyeBlinkRight'].map((n) => `${n} ${range(n).toFixed(3)}`).join(', ');
  console.log(`ranges over the clip: ${report}`);
  assert.ok(range('jawOpen') > 0.05, report);
  // the clip's blinks read as blinks, and the blinks follow the lids the network sees (their gap):
  // a blink that rises while the eyes widen is a false one. Every clip frame is tracked (25 frames/s):
  // peaks seen 1.00 / 0.78, r = 0.82 / 0.82.
  const peak = (n) => Math.max(...found.map((f) => f.w[n]));
  for (const n of ['eyeBlinkLeft', 'eyeBlinkRight']) assert.ok(peak(n) >= 0.35, `${n} peaks at ${peak(n).toFixed(2)}; ${report}`);
  const follows = ['Left', 'Right'].map((side) => correlation(found.map((f) => f.w[`eyeBlink${side}`]), found.map((f) => -f.lids[side.toLowerCase()])));
  console.log(`blinks follow the lid gap: r = ${follows.map((r) => r.toFixed(2)).join(' / ')} (left / right); peaks ${peak('eyeBlinkLeft').toFixed(2)} / ${peak('eyeBlinkRight').toFixed(2)}`);
  assert.ok((follows[0] + follows[1]) / 2 > 0.65, `blinks follow the lids: r = ${follows.map((x) => x.toFixed(2)).join(' / ')}`);
  // the rig follows: the pose carries the tracked weights
  const w = await s.page.evaluate(() => [window.blendface.weights().jawOpen, window.blendface.trackerWeights().jawOpen]);
  assert.ok(Math.abs(w[0] - w[1]) < 0.2);
});

test('pause holds the pose, resume goes on', async () => {
  await s.page.click('#camera-pause');
  await s.page.waitForTimeout(200);
  const a = await s.page.evaluate(() => window.blendface.weightArray());
  const n0 = (await s.page.evaluate(() => window.blendface.trackerStats())).frames;
  await s.page.waitForTimeout(500);
  assert.deepEqual(await s.page.evaluate(() => window.blendface.weightArray()), a);
  assert.equal((await s.page.evaluate(() => window.blendface.trackerStats())).frames, n0);
  await s.page.click('#camera-pause');
  await s.page.waitForFunction((n) => window.blendface.trackerStats().frames > n + 3, n0);
  assert.match(await s.page.locator('#camera-readout').textContent(), /fps · latency \d+ ms/);
});

test('the fast landmark model tracks too, with gaze held at 0 and no blendshape scores; the v1 attention model; back to v2', async () => {
  await s.page.selectOption('#camera-model', 'mesh');
  await s.page.waitForFunction(() => window.blendface.trackerModel() === 'mesh' && window.blendface.trackerStats().found > 3, null, { timeout: 20_000 });
  const frames = (await s.page.evaluate(() => window.blendface.collectTracking(3000, 8))).filter((f) => f.found);
  assert.ok(frames.length >= 5, `${frames.length} frames`);
  for (const f of frames) {
    assert.equal(f.n, 468);
    for (const n of Object.keys(f.w).filter((k) => k.startsWith('eyeLook'))) assert.equal(f.w[n], 0, n);
  }
  const moving = Object.keys(frames[0].w).filter((n) => { const v = frames.map((f) => f.w[n]); return Math.max(...v) - Math.min(...v) > 0.05; });
  assert.ok(moving.length > 0, 'still tracking expressions');
  assert.deepEqual(await s.page.evaluate(() => window.blendface.trackerScores()), {}, 'the 468-point model cannot feed the blendshape network');
  await s.page.selectOption('#camera-model', 'attention');
  await s.page.waitForFunction(() => window.blendface.trackerModel() === 'attention' && window.blendface.trackerStats().found > 3, null, { timeout: 20_000 });
  const v1 = (await s.page.evaluate(() => window.blendface.collectTracking(2000, 4))).filter((f) => f.found);
  assert.ok(v1.length >= 2 && v1.every((f) => f.n === 478), 'the attention model: 478 points');
  assert.equal(Object.keys(await s.page.evaluate(() => window.blendface.trackerScores())).length, 51, 'its points feed the blendshape network too');
  await s.page.selectOption('#camera-model', 'v2');
  await s.page.waitForFunction(() => window.blendface.trackerModel() === 'v2' && window.blendface.trackerStats().found > 3, null, { timeout: 20_000 });
});

test('a neutral is found automatically from the first relaxed frames; Calibrate neutral replaces it, and the readout says which', async () => {
  // the camera has been tracking the clip's relaxed face since the first test
  await s.page.waitForFunction(() => /Neutral found automatically/.test(document.querySelector('#camera-readout').textContent), null, { timeout: 30_000 });
  const auto = (await s.page.evaluate(() => window.blendface.collectTracking(2000, 4))).filter((f) => f.found);
  assert.ok(auto.length > 0 && auto.every((f) => f.calibrated && f.autoNeutral), 'the automatic neutral is in use');
  const means = (frames) => { const f = frames.filter((x) => x.found); return Object.fromEntries(Object.keys(f[0].w).map((n) => [n, f.reduce((t, x) => t + x.w[n], 0) / f.length])); };
  const mean = (frames) => Object.values(means(frames)).reduce((a, b) => a + b, 0);
  const before = mean(await s.page.evaluate(() => window.blendface.collectTracking(3000, 8)));
  await s.page.click('#camera-calibrate');
  await s.page.waitForFunction(() => /Neutral calibrated from \d+ frames/.test(window.blendface.message()), null, { timeout: 30_000 });
  const afterFrames = await s.page.evaluate(() => window.blendface.collectTracking(6000, 12));
  const after = mean(afterFrames);
  const range = (n) => { const v = afterFrames.filter((f) => f.found).map((f) => f.w[n]); return Math.max(...v) - Math.min(...v); };
  console.log(`sum of mean weights: ${before.toFixed(2)} with the automatic neutral, ${after.toFixed(2)} after Calibrate neutral; blink ranges after: ${range('eyeBlinkLeft').toFixed(2)} ${range('eyeBlinkRight').toFixed(2)}`);
  // both are neutrals of the same face: the automatic one (relaxed frames picked by their scores)
  // reads the clip about as quietly as the pressed one (taken on whatever the clip shows then);
  // seen 0.66 automatic, 1.10 pressed
  assert.ok(before < after + 0.5, `automatic ${before} vs pressed ${after}`);
  assert.ok(afterFrames.filter((f) => f.found).every((f) => f.calibrated && !f.autoNeutral), 'the pressed neutral replaced the automatic one');
  await s.page.waitForFunction(() => { const t = document.querySelector('#camera-readout').textContent; return !/Not calibrated/.test(t) && !/Neutral found automatically/.test(t); });
});

test('Calibrate expressions: seven guided steps, each skippable; refused when the mouth stays shut, learnt when it opens wide', async () => {
  // the step runs on decoded frames fed one after another (live frames paused), so what it sees
  // is the same on any machine: first the clip's most closed-mouth frame held for 4 s, then its
  // most open-mouthed frames (from the run over the clip above) for 4 s
  await s.page.waitForFunction(() => /Calibrate expressions/.test(document.querySelector('#camera-readout').textContent));
  assert.equal(await s.page.locator('#camera-expressions').isDisabled(), false);
  assert.deepEqual(await s.page.evaluate(() => window.blendface.trackerPersonal()), []);
  const byJaw = clipJaw.map((v, i) => [v, i]).filter(([v]) => v >= 0).sort((x, y) => x[0] - y[0]);
  // the shut mouth: the frame whose inner lips are nearest (many frames read jawOpen 0)
  const byLips = clipLips.map((v, i) => [v, i]).filter(([v]) => v >= 0).sort((x, y) => x[0] - y[0]);
  const shut = Array(100).fill(clipFrames[byLips[0][1]]);
  const wide = byJaw.slice(-10).map(([, i]) => clipFrames[i]);
  const open = Array.from({ length: 100 }, (_, k) => wide[k % wide.length]);
  console.log(`jawOpen over the clip: shut frame ${clipJaw[byLips[0][1]].toFixed(2)} (lip gap ${byLips[0][0].toFixed(3)} of the face), widest ten ${byJaw.slice(-10).map(([v]) => v.toFixed(2)).join(' ')}`);
  await s.page.click('#camera-pause');
  assert.equal(await s.page.locator('#camera-skip').isVisible(), false, 'Skip step shows only during the steps');
  // the first step (mouth open) made with `frames`; the other six skipped as each is asked for
  const step = async (frames) => {
    await s.page.evaluate(() => window.blendface.clearMessage());
    await s.page.click('#camera-expressions');
    await s.page.waitForFunction(() => /^Step 1 of 7, mouth open: open your mouth/i.test(window.blendface.message()), null, { timeout: 6_000 });
    assert.equal(await s.page.locator('#camera-expressions').isDisabled(), true, 'no second run while one is going');
    await s.page.evaluate(([u, fps]) => window.blendface.trackFrames(u, fps), [frames, 25]);
    for (const [i, label] of ['smile', 'pucker', 'brows up', 'blink', 'puff', 'sneer'].entries()) {
      await s.page.waitForFunction((p) => window.blendface.message().startsWith(p), `Step ${i + 2} of 7, ${label}:`, { timeout: 6_000 });
      await s.page.click('#camera-skip');
    }
    await s.page.waitForFunction(() => /Too little movement for|calibrated:/.test(window.blendface.message()), null, { timeout: 6_000 });
    assert.equal(await s.page.locator('#camera-skip').isVisible(), false);
    return s.page.evaluate(() => ({ msg: window.blendface.message(), personal: window.blendface.trackerPersonal(), gains: window.blendface.trackerShapeGains() }));
  };
  const refused = await step(shut);
  console.log(`shut mouth: ${refused.msg}`);
  assert.match(refused.msg, /Too little movement for: mouth open\. Skipped: smile, pucker, brows up, blink, puff, sneer\. Press Calibrate expressions to try again/);
  assert.deepEqual(refused.personal, []);
  const learnt = await step(open);
  console.log(`wide open: ${learnt.msg} (gain ${JSON.stringify(learnt.gains)})`);
  assert.match(learnt.msg, /Expressions calibrated: mouth open\. Skipped: smile, pucker, brows up, blink, puff, sneer\./);
  assert.deepEqual(learnt.personal, ['jawOpen']);
  assert.ok(learnt.gains.jawOpen >= 0.25 && learnt.gains.jawOpen < 2, `jawOpen gain ${learnt.gains.jawOpen}`);
  await s.page.click('#camera-pause');
  // live tracking goes on with the learnt shape, weights finite
  const frames = (await s.page.evaluate(() => window.blendface.collectTracking(3000, 8))).filter((f) => f.found);
  assert.ok(frames.length > 5);
  for (const f of frames) for (const [n, v] of Object.entries(f.w)) assert.ok(Number.isFinite(v), `${n} = ${v}`);
});

test('the camera drives a full-body avatar: its head bone turns, its feet stay; Stop leaves nothing stale', async () => {
  const rpm = join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb');
  await s.page.setInputFiles('#rig-file', rpm);
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'rpm_avatar_arkit52_visemes.glb', null, { timeout: 30_000 });
  const feet0 = await s.page.evaluate(() => window.blendface.drawn('Wolf3D_Outfit_Footwear'));
  // decoded frames of the clip, tracked one after another: the same on any machine
  const frames = (await s.page.evaluate(([u, fps]) => window.blendface.trackFrames(u, fps), [clipFrames.slice(0, 40), 25])).filter((f) => f.found);
  assert.ok(frames.length > 5, `${frames.length} frames`);
  // the avatar's own ARKit targets follow the face, its visemes are left alone
  const w = await s.page.evaluate(() => window.blendface.weights());
  assert.ok(Object.entries(w).some(([n, v]) => !/viseme|^mouthOpen$|^mouthSmile$/.test(n) && v > 0.02), 'ARKit targets driven');
  assert.ok(Object.entries(w).filter(([n]) => /viseme/.test(n)).every(([, v]) => v === 0), 'visemes are not driven by the camera');
  // the tracked head turns (the characters spec checks that a head turn lands on the bone alone)
  const angles = [];
  for (let k = 0; k < 10; k++) {
    angles.push(angleDeg(await s.page.evaluate(() => window.blendface.headPose())));
    await s.page.waitForTimeout(100);
  }
  assert.ok(Math.max(...angles) > 1, `head turned ${Math.max(...angles).toFixed(2)}°`);
  const feet1 = await s.page.evaluate(() => window.blendface.drawn('Wolf3D_Outfit_Footwear'));
  const feetMoved = feet0.reduce((m, v, i) => Math.max(m, Math.abs(v - feet1[i])), 0);
  assert.ok(feetMoved < 1e-3, `feet moved ${feetMoved}`);
  assert.ok((await s.page.evaluate(() => window.blendface.compareWithThree())) < 1e-5, 'the core draws the tracked head as three.js does');
  // restricted to the eyes, the camera leaves every other target where it was
  await s.page.selectOption('#camera-set', 'region:eyes');
  // tracked frame by frame (a blink at about 24.5 s of the clip), so a busy machine sees the same
  const held = (await s.page.evaluate(([u, fps]) => window.blendface.trackFrames(u, fps), [clipFrames.slice(250, 290), 25])).filter((f) => f.found);
  assert.ok(held.length > 30, `${held.length} of 40 frames tracked`);
  // what the pose shows after each frame (the tracker itself still solves every target)
  const ws = held.map((f) => f.pose);
  const changed = (n) => Math.max(...ws.map((x) => x[n])) - Math.min(...ws.map((x) => x[n]));
  const names = Object.keys(ws[0]);
  assert.deepEqual(names.filter((n) => !/^eye/.test(n) && changed(n) > 0), [], 'only eye targets move');
  assert.ok(names.some((n) => /^eye/.test(n) && changed(n) > 0.05), 'eye targets still follow the camera');
  await s.page.selectOption('#camera-set', 'default');
  // Stop: the readout no longer shows fps, calibration buttons are off, and a late frame changes nothing
  await s.page.click('#camera-start');
  await s.page.waitForTimeout(300);
  assert.doesNotMatch(await s.page.locator('#camera-readout').textContent(), /fps/);
  assert.equal(await s.page.locator('#camera-expressions').isDisabled(), true);
  assert.equal(await s.page.locator('#camera-calibrate').isDisabled(), true);
  await s.page.click('#camera-start');
  await s.page.waitForFunction(() => window.blendface.trackerActive());
});

test('no request left the origin', () => {
  assert.deepEqual(s.offOrigin(), []);
  assert.deepEqual(s.errors, []);
});

test('the camera\'s field of view: a bad one is refused with a message, a good one is kept across a reload and undoes an off-centre face\'s perspective', async () => {
  const st = await openStudio();
  try {
    const p = st.page;
    await p.evaluate(() => window.blendface.trackerReady());
    assert.equal(await p.inputValue('#camera-fov'), '60');
    for (const bad of ['5', '500', '']) {
      await p.fill('#camera-fov', bad);
      await p.dispatchEvent('#camera-fov', 'change');
      assert.match(await p.evaluate(() => window.blendface.message()), /from 20 to 120/, bad);
      assert.equal(await p.inputValue('#camera-fov'), '60', 'the field goes back');
      assert.equal(await p.evaluate(() => window.blendface.trackerFieldOfView()), 60);
    }
    // one frame of the clip on the left of an image twice as wide: the face is seen from about 30°
    // off the camera's axis under 100°, 8° under 30°, and the head reads turned by the difference
    // unless the field of view is right. A change of it makes the automatic neutral again, so the
    // face is first shown centred (15 frames: the neutral's window), where the field of view
    // hardly matters, and then off-centre. With that personal neutral the head reads about half
    // the rays' difference apart (seen 12.5° of 22.5°; with no neutral yet, 22.5°)
    const wide = await p.evaluate(async (src) => {
      const img = new Image(); img.src = src; await img.decode();
      const c = document.createElement('canvas'); c.width = img.width * 2; c.height = img.height;
      const g = c.getContext('2d'); g.fillStyle = '#808080'; g.fillRect(0, 0, c.width, c.height); g.drawImage(img, 0, 0);
      const url = c.toDataURL('image/jpeg', 0.95);
      g.fillRect(0, 0, c.width, c.height); g.drawImage(img, img.width / 2, 0);
      return { url, centred: c.toDataURL('image/jpeg', 0.95), width: c.width };
    }, clipFrames[0]);
    const headAt = async (fov) => {
      await p.fill('#camera-fov', String(fov));
      await p.dispatchEvent('#camera-fov', 'change');
      assert.match(await p.evaluate(() => window.blendface.message()), new RegExp(`Field of view ${fov}°`));
      assert.equal(await p.evaluate(() => window.blendface.trackerFieldOfView()), fov);
      let f;
      for (let i = 0; i < 15; i++) await p.evaluate((u) => window.blendface.trackImage(u), wide.centred);
      for (let i = 0; i < 8; i++) f = await p.evaluate((u) => window.blendface.trackImage(u), wide.url);
      assert.ok(f.found, `face found at ${fov}°`);
      // the face's centre off the image's centre (px), and the image's half width
      let x = 0; for (let i = 0; i < 468; i++) x += f.landmarks[i * 3] / 468;
      return { q: await p.evaluate(() => window.blendface.headPose()), dx: Math.abs(x - wide.width / 2), half: wide.width / 2 };
    };
    const a = await headAt(100), b = await headAt(30);
    const deg = angleDeg(a.q, b.q);
    const ray = (h, fov) => Math.atan(h.dx / (h.half / Math.tan((fov * Math.PI) / 360))) * 180 / Math.PI;
    const expected = ray(a, 100) - ray(b, 30);
    console.log(`head turned ${deg.toFixed(1)}° between 100° and 30° of field of view (the rays to the face differ by ${expected.toFixed(1)}°)`);
    assert.ok(deg > 0.4 * expected && deg < 1.3 * expected, `the head reads ${deg}° apart, the rays ${expected}°`);
    await p.reload();
    await p.waitForFunction(() => window.blendface && window.blendface.ready);
    await p.evaluate(() => window.blendface.ready);
    assert.equal(await p.inputValue('#camera-fov'), '30', 'kept across a reload');
    assert.equal(await p.evaluate(() => window.blendface.trackerFieldOfView()), 30);
  } finally {
    await st.close();
  }
});

test('a denied camera gets a clear message and the studio keeps working', async () => {
  const d = await openStudio({ args: ['--deny-permission-prompts'] });
  try {
    await d.page.click('#camera-start');
    await d.page.waitForFunction(() => /Camera access was denied|No camera was found/.test(window.blendface.message()), null, { timeout: 10_000 });
    assert.match(await d.page.locator('#camera-start').textContent(), /Start camera/);
    // still posable
    assert.equal(await d.page.evaluate(() => window.blendface.set('jawOpen', 0.5)), true);
    assert.equal(await d.page.evaluate(() => window.blendface.weights().jawOpen), 0.5);
  } finally {
    await d.close();
  }
});
