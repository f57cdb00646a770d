// Marker mocap in the studio: a real C3D and TRC take through the take import become ARKit takes
// (solved on the built-in face) that play on the rig; broken marker files get a message and the
// takes stay.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { openStudio, DATA } from '../harness.mjs';

const MARKERS = join(DATA, 'mocap/markers');
let s;
before(async () => { s = await openStudio(); });
after(async () => { await s.close(); });
const api = (fn, arg) => s.page.evaluate(fn, arg);
const settle = async (n) => s.page.waitForFunction((n) => window.blendface.settled() > n, n, { timeout: 120000 });

test('the AnimFace Jaw take (C3D) imports as an ARKit take that opens and closes the jaw, with the head pose; its TRC gives the same', async () => {
  const n0 = await api(() => window.blendface.settled());
  await s.page.setInputFiles('#csv-file', join(MARKERS, 'animface_Jaw.c3d'));
  await settle(n0);
  assert.match(await api(() => window.blendface.message()), /Imported the marker take "animface_Jaw".*41 markers × 1590 frames at 60 Hz.*head from ForeHead_M, ForeHead_L, ForeHead_R, NoseTop/);
  const take = (await api(() => window.blendface.takes())).at(-1);
  assert.equal(take.frames, 1590);
  const jaw = await api((id) => { const t = window.blendface.takeData(id); const k = t.names.indexOf('jawOpen'); const v = []; for (let f = 0; f < t.frames; f++) v.push(t.weights[f * t.names.length + k]); return v; }, take.id);
  const lo = Math.min(...jaw), hi = Math.max(...jaw);
  assert.ok(hi > 0.3, `the jaw opens (max jawOpen ${hi.toFixed(3)})`);
  assert.ok(lo < 0.05, `and closes (min ${lo.toFixed(3)})`);
  // its markers are drawn over the face as it plays, and sit on the face as drawn
  await s.page.locator('#scrub').fill(String(jaw.indexOf(hi) / 60));
  await s.page.locator('#scrub').dispatchEvent('input');
  const d = await api(() => window.blendface.markersDrawn());
  assert.equal(d.points.length, 41);
  const size = (() => { const lo = [Infinity, Infinity, Infinity], up = [-Infinity, -Infinity, -Infinity]; for (const p of d.face) for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[k]); up[k] = Math.max(up[k], p[k]); } return Math.hypot(up[0] - lo[0], up[1] - lo[1], up[2] - lo[2]); })();
  const gaps = d.points.map((p) => Math.min(...d.face.map((q) => Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2])))).sort((a, b) => a - b);
  console.log(`markers off the drawn face at the widest jaw: median ${(100 * gaps[20] / size).toFixed(2)}%, worst ${(100 * gaps[40] / size).toFixed(2)}% of its size`);
  assert.ok(gaps[20] < 0.03 * size && gaps[40] < 0.1 * size, `markers ${gaps[20]}…${gaps[40]} from the face (size ${size})`);
  // TRC of the same take: the same weights
  const n1 = await api(() => window.blendface.settled());
  await s.page.setInputFiles('#csv-file', join(MARKERS, 'animface_Jaw.trc'));
  await settle(n1);
  const trc = (await api(() => window.blendface.takes())).at(-1);
  const jaw2 = await api((id) => { const t = window.blendface.takeData(id); const k = t.names.indexOf('jawOpen'); const v = []; for (let f = 0; f < t.frames; f++) v.push(t.weights[f * t.names.length + k]); return v; }, trc.id);
  let worst = 0;
  for (let f = 0; f < jaw.length; f++) worst = Math.max(worst, Math.abs(jaw[f] - jaw2[f]));
  assert.ok(worst < 1e-3, `C3D and TRC differ by ${worst}`);
});

test('a truncated C3D, a wrong processor type and a TRC without markers get messages; the takes stay', async () => {
  const before = (await api(() => window.blendface.takes())).length;
  const real = readFileSync(join(MARKERS, 'animface_Jaw.c3d'));
  const bad = [
    ['short.c3d', real.subarray(0, 3000), /truncated/],
    ['proc.c3d', Buffer.from(real).fill(99, 512 + 3, 512 + 4), /processor type 99/],
    ['empty.trc', Buffer.from('PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tNumMarkers\n60\t0\nFrame#\tTime\n\n'), /names no markers/],
  ];
  for (const [name, buffer, re] of bad) {
    const n = await api(() => window.blendface.settled());
    await s.page.setInputFiles('#csv-file', { name, mimeType: 'application/octet-stream', buffer: Buffer.from(buffer) });
    await settle(n);
    assert.match(await api(() => window.blendface.message()), re);
    assert.match(await api(() => window.blendface.message()), /Your takes are unchanged/);
  }
  assert.equal((await api(() => window.blendface.takes())).length, before);
});
