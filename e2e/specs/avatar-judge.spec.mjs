// The out-of-rig tracking judge on a few frames (the full run is `npm run bench`): the Ready Player
// Me avatar rendered at real Live Link Face weights into Blendface's tracker and, beside it,
// MediaPipe's Face Landmarker (tasks-vision), which must find the face, read 52 blendshapes, and
// send nothing to any host but ours.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { openStudio, DATA } from '../harness.mjs';

let s;
before(async () => { s = await openStudio({ query: 'bench.html?suite=none', page: 'bench' }); });
after(async () => { await s?.close(); });

test('the avatar judge runs both trackers on the same frames, scores them beside doing nothing, and nothing leaves the origin', async () => {
  const glb = readFileSync(join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb')).toString('base64');
  const rom = readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), talk = readFileSync(join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv'), 'utf8');
  const r = await s.page.evaluate(([g, a, b]) => window.runAvatar(g, a, b, { step: 60, maxFrames: 20 }), [glb, rom, talk]);
  const v = Object.fromEntries(r.lines.map(([id, x]) => [id, x]));
  console.log(r.lines.map(([id, x]) => `${id}=${x.toFixed(3)}`).join(' '));
  for (const id of ['quality.avatar_mae_mean', 'quality.avatar_mp_mae_mean', 'quality.avatar_zero_mae_mean', 'quality.avatar_head_deg']) assert.ok(Number.isFinite(v[id]), id);
  // MediaPipe read the faces: its 52 scores came back for the judged targets, and they move
  assert.ok(Object.keys(r.mediapipe).length >= 50, `${Object.keys(r.mediapipe).length} targets scored`);
  assert.ok(v['quality.avatar_mp_mae_mean'] > 0 && v['quality.avatar_mp_mae_mean'] < 0.5);
  // both follow the head far better than facing the camera would (23°)
  assert.ok(v['quality.avatar_head_deg'] < 10, `head ${v['quality.avatar_head_deg']}°`);
  // the shipped tracker off its own face: the eight headline targets well read, calibrated or not
  // (a do-nothing tracker fails these), and about as well as MediaPipe over all 51 (seen on these
  // frames: 0.109 calibrated, 0.114 uncalibrated, MediaPipe 0.119)
  const zero8 = v['quality.avatar_zero_headline_mae_mean'];
  assert.ok(v['quality.avatar_headline_mae_mean'] <= 0.9 * zero8, `headline ${v['quality.avatar_headline_mae_mean']} vs doing nothing ${zero8}`);
  assert.ok(v['quality.avatar_uncalibrated_headline_mae_mean'] <= 0.9 * zero8, `uncalibrated headline ${v['quality.avatar_uncalibrated_headline_mae_mean']} vs doing nothing ${zero8}`);
  for (const id of ['quality.avatar_mae_mean', 'quality.avatar_uncalibrated_mae_mean']) assert.ok(v[id] <= 1.1 * v['quality.avatar_mp_mae_mean'], `${id} ${v[id]} vs MediaPipe ${v['quality.avatar_mp_mae_mean']}`);
  // and better than holding its own reading of the still neutral face on every frame (the
  // neutral-only tracker, which the automatic neutral brings near all-zero; seen 0.106 calibrated,
  // 0.115 uncalibrated against 0.117 on these 20 frames; 0.104 / 0.106 against 0.120 on the full judge)
  for (const id of ['quality.avatar_mae_mean', 'quality.avatar_uncalibrated_mae_mean']) assert.ok(v[id] < v['quality.avatar_neutral_only_mae_mean'], `${id} ${v[id]} vs neutral-only ${v['quality.avatar_neutral_only_mae_mean']}`);
  // and its blendshape network reads what MediaPipe's does on the same frames (labels and points right)
  assert.ok(v['quality.avatar_network_mae_mean'] < 1.15 * v['quality.avatar_mp_mae_mean'], `network ${v['quality.avatar_network_mae_mean']}`);
  // Calibrate expressions, the avatar performing the seven steps: the jaw, smile, pucker and blink
  // steps are learnt; the puff, which neither network reads on this avatar (MediaPipe's score 0.00
  // at cheekPuff = 1), is refused; the jaw, blinks and inner brow then read nearer their true
  // scale (seen slopes 0.59 → 0.84, 0.55 → 0.93, 0.55 → 0.97) at no cost to the eight headline
  // targets (0.098 → 0.096)
  const step = Object.fromEntries(r.steps.map((x) => [x.label, x]));
  for (const l of ['mouth open', 'smile', 'pucker', 'blink']) assert.ok(step[l].learnt.length > 0 && !step[l].weak.length, `${l}: ${JSON.stringify(step[l])}`);
  assert.deepEqual(step.puff.learnt, [], 'the puff step is refused');
  assert.deepEqual(step.puff.weak, ['cheekPuff']);
  const slope = (t, n) => t[n].slope;
  for (const n of ['jawOpen', 'eyeBlinkLeft', 'eyeBlinkRight', 'browInnerUp']) assert.ok(slope(r.personal, n) > slope(r.perTarget, n) + 0.1, `${n}: slope ${slope(r.perTarget, n)} → ${slope(r.personal, n)}`);
  assert.ok(v['quality.avatar_personal_headline_mae_mean'] <= 1.02 * v['quality.avatar_headline_mae_mean'], `headline ${v['quality.avatar_headline_mae_mean']} → ${v['quality.avatar_personal_headline_mae_mean']}`);
  assert.deepEqual(s.offOrigin(), [], 'a request left for another host');
  assert.deepEqual(s.errors, []);
});
