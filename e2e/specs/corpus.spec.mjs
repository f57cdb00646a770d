// The bad-input corpus (tests/corpus/generate.mjs, ≥ 300 cases made at test time) through the
// studio's own file inputs: each case a clean load or a message in the user's terms, no page error,
// no hang, the previous rig and every take intact (tests/corpus/check.mjs).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { openStudio, ROOT } from '../harness.mjs';
import { corpus } from '../../tests/corpus/generate.mjs';
import { runCase } from '../../tests/corpus/check.mjs';

let s, cases;
before(async () => {
  cases = await corpus();
  s = await openStudio();
  // a take that must survive everything
  await s.page.evaluate(() => window.blendface.addTake({ name: 'keep me', names: ['jawOpen'], times: [0, 0.5, 1], rows: [[0], [1], [0]] }));
});
after(async () => { await s?.close(); });

test('every corpus case loads cleanly or is refused with a message, losing nothing', async () => {
  assert.ok(cases.length >= 300, `${cases.length} cases`);
  const failed = [], results = [];
  for (const c of cases) {
    const r = await runCase(s.page, s.errors, c);
    results.push(r);
    if (!r.ok) failed.push(`${r.name}: ${r.problems.join('; ')}`);
  }
  // every case's outcome, to read: test-results/corpus.json
  mkdirSync(join(ROOT, 'test-results'), { recursive: true });
  writeFileSync(join(ROOT, 'test-results/corpus.json'), JSON.stringify(results, null, 1));
  const slowest = results.reduce((a, b) => (b.ms > a.ms ? b : a));
  console.log(`corpus: ${cases.length} cases, ${failed.length} failures, ${results.filter((r) => r.message).length} with a message; slowest "${slowest.name}" ${slowest.ms} ms`);
  assert.deepEqual(failed, []);
  assert.deepEqual(s.offOrigin(), []);
});
