// Streamed tracking (Tracker.trackSequence: the next frame queued in the worker while one is
// fitted, as `npm run bench` measures throughput) gives what frame-by-frame tracking gives.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { openStudio } from '../harness.mjs';
import { clipFrameUrls } from '../../tests/support/fixtures.mjs';

let s;
before(async () => { s = await openStudio({ query: 'bench.html?suite=none', page: 'bench' }); });
after(async () => { await s?.close(); });

test('streamed tracking of a real clip matches frame-by-frame tracking, frame for frame', async () => {
  // 3 s of the webcam clip from 22 s (a blink at about 24.5 s)
  const urls = clipFrameUrls({ start: 22, seconds: 3 });
  const r = await s.page.evaluate((u) => window.runStreamCheck(u), urls);
  console.log(JSON.stringify(r));
  assert.equal(r.frames, urls.length);
  assert.ok(r.foundOne >= 0.9 * r.frames, `found ${r.foundOne}/${r.frames}`);
  assert.equal(r.foundStream, r.foundOne);
  assert.ok(r.maxLandmarkDiff <= 1e-3, `landmarks differ by ${r.maxLandmarkDiff} px`);
  assert.ok(r.maxWeightDiff <= 1e-4, `weights differ by ${r.maxWeightDiff}`);
});
