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
  assert.ok(r['quality.head_deg'] < 6, `head error ${r['quality.head_deg']}°`);
  assert.ok(r['quality.mae_jawOpen'] < 0.3, `jawOpen MAE ${r['quality.mae_jawOpen']}`);
  assert.ok(r['quality.mae_mean'] < 0.4, `mean MAE ${r['quality.mae_mean']}`);
});
