// Marker mocap in the studio: a real C3D and TRC take through the take import become ARKit takes
// (solved on the built-in face) that play on the rig; broken marker files get a message and the
// takes stay.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { openStudio, DATA, correlation } from '../harness.mjs';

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
  // beside each, where the rig puts it at the solved pose: the solve's miss, small against the jaw's travel
  assert.equal(d.fit.length, 41);
  const misses = d.points.map((p, i) => Math.hypot(p[0] - d.fit[i][0], p[1] - d.fit[i][1], p[2] - d.fit[i][2])).sort((a, b) => a - b);
  console.log(`the rig's markers off the take's at the widest jaw: median ${(100 * misses[20] / size).toFixed(2)}%, worst ${(100 * misses[40] / size).toFixed(2)}% of its size`);
  assert.ok(misses[20] < 0.03 * size, `median miss ${misses[20] / size}`);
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

test('the Mocap panel solves a marker take again on the actor\'s blendshapes, and maps it through reference pairs posed on the rig', async () => {
  let take = (await api(() => window.blendface.takes())).find((t) => t.name === 'animface_Jaw');
  if (!take) {
    const n0 = await api(() => window.blendface.settled());
    await s.page.setInputFiles('#csv-file', join(MARKERS, 'animface_Jaw.c3d'));
    await settle(n0);
    take = (await api(() => window.blendface.takes())).find((t) => t.name === 'animface_Jaw');
  }
  const status = () => api(() => document.getElementById('mocap-status').textContent);
  await api(() => { document.getElementById('mocap-panel').open = true; });
  // nothing selected: the panel says so and its buttons are off
  await s.page.click(`[data-take-id="${take.id}"]`);
  await s.page.waitForFunction(() => !document.getElementById('mocap-resolve').disabled);
  await s.page.selectOption('#mocap-method', 'ribera');
  await s.page.click('#mocap-resolve');
  await s.page.waitForFunction(() => /^Solved|^Could not/.test(document.getElementById('mocap-status').textContent), null, { timeout: 120000 });
  assert.match(await status(), /Solved "animface_Jaw" \(actor blendshapes; head from ForeHead_M, ForeHead_L, ForeHead_R, NoseTop\).*rebuild its markers to [\d.]+ mm RMS \(the character's own shapes: [\d.]+ mm\)/);
  const mm = (await status()).match(/to ([\d.]+) mm RMS \(the character's own shapes: ([\d.]+) mm/).slice(1).map(Number);
  assert.ok(mm[0] < mm[1], `the actor's blendshapes rebuild the markers better: ${mm}`);
  const ribera = (await api(() => window.blendface.takes())).find((t) => t.name === 'animface_Jaw (actor blendshapes)');
  assert.equal(ribera?.frames, 1590);
  const jawOf = (id) => api((id) => { const t = window.blendface.takeData(id); const k = t.names.indexOf('jawOpen'); return Array.from({ length: t.frames }, (_, f) => t.weights[f * t.names.length + k]); }, id);
  const jr = await jawOf(ribera.id);
  assert.ok(Math.max(...jr) > 0.3 && Math.min(...jr) < 0.05, 'the jaw opens and closes');

  // the head markers are the user's to pick: the skull's four are chosen; two are too few
  await s.page.click(`[data-take-id="${take.id}"]`);
  assert.deepEqual(await api(() => Array.from(document.getElementById('mocap-head').selectedOptions, (o) => o.value)), ['ForeHead_M', 'ForeHead_L', 'ForeHead_R', 'NoseTop']);
  assert.equal(await api(() => document.getElementById('mocap-head').options.length), 41);
  await s.page.selectOption('#mocap-head', ['ForeHead_L', 'ForeHead_R']);
  await s.page.selectOption('#mocap-method', 'joint');
  await s.page.click('#mocap-resolve');
  assert.match(await status(), /Pick at least 3 head markers \(2 picked\)/);
  await s.page.selectOption('#mocap-head', ['ForeHead_L', 'ForeHead_R', 'ForeHead_M']);
  await s.page.click('#mocap-resolve');
  await s.page.waitForFunction(() => /^Solved|^Could not/.test(document.getElementById('mocap-status').textContent), null, { timeout: 120000 });
  assert.match(await status(), /Solved "animface_Jaw" \(joint; head from ForeHead_M, ForeHead_L, ForeHead_R\)/);
  const three = (await api(() => window.blendface.takes())).at(-1);
  const j3 = await jawOf(three.id);
  assert.ok(Math.max(...j3) > 0.3 && Math.min(...j3) < 0.05, 'the jaw still opens and closes');
  await s.page.click(`[data-take-id="${three.id}"] .take-delete`);

  // reference pairs: on the original take, pause on frames and pose a jaw half again as open
  await s.page.click(`[data-take-id="${take.id}"]`);
  const jaw = await jawOf(take.id);
  await s.page.click('#mocap-clear-pairs');
  const seek = async (f) => { await s.page.locator('#scrub').fill(String(f / 60)); await s.page.locator('#scrub').dispatchEvent('input'); };
  await seek(0);
  await s.page.click('#mocap-add-pair');
  const takesBefore = (await api(() => window.blendface.takes())).length;
  await s.page.click('#mocap-apply-pairs');
  assert.match(await status(), /needs at least 3 pairs \(there is 1\)/);
  assert.equal((await api(() => window.blendface.takes())).length, takesBefore, 'no take is added');
  // six more frames spread over the opening, as a user picks them (the take is mostly closed: by
  // the jaw's value, not by time)
  const top = Math.max(...jaw);
  const frames = [0.05, 0.2, 0.4, 0.6, 0.8, 1].map((q) => jaw.reduce((best, v, f) => (Math.abs(v - q * top) < Math.abs(jaw[best] - q * top) ? f : best), 0));
  const posed = {};
  for (const f of frames) {
    await seek(f);
    posed[f] = Math.min(1, 1.5 * jaw[f]);
    await api((v) => window.blendface.set('jawOpen', v), posed[f]);
    await s.page.click('#mocap-add-pair');
  }
  assert.equal(await api(() => document.getElementById('mocap-pairs').textContent), '7 pairs');
  await s.page.click('#mocap-apply-pairs');
  assert.match(await status(), /Mapped "animface_Jaw" onto this rig's 52 targets from 7 pairs: leave-one-out error [\d.]+ \(λ/);
  const mapped = (await api(() => window.blendface.takes())).find((t) => t.name === 'animface_Jaw (pairs)');
  const jm = await jawOf(mapped.id);
  console.log(`${await status()} At the pairs: ${frames.map((f) => `${posed[f].toFixed(2)} → ${jm[f].toFixed(2)}`).join(', ')}`);
  // the pairs come back near what was posed (a ridge, not an interpolation), and the mapped jaw
  // follows the take's (opening wider, as posed)
  for (const f of frames) assert.ok(Math.abs(jm[f] - posed[f]) < 0.1, `frame ${f}: mapped ${jm[f]} vs posed ${posed[f]}`);
  const mean = (v) => v.reduce((a, b) => a + b, 0) / v.length;
  const mj = mean(jaw), mmj = mean(jm);
  let sxy = 0, sxx = 0, syy = 0;
  for (let f = 0; f < jaw.length; f++) { sxy += (jaw[f] - mj) * (jm[f] - mmj); sxx += (jaw[f] - mj) ** 2; syy += (jm[f] - mmj) ** 2; }
  const r = sxy / Math.sqrt(sxx * syy);
  assert.ok(r > 0.9, `the mapped jaw follows the take's: r ${r}`);
  const open = [...jaw.keys()].filter((f) => jaw[f] > 0.2);
  const wider = mean(open.map((f) => jm[f])) / mean(open.map((f) => jaw[f]));
  assert.ok(wider > 1.25, `and opens wider where the jaw is open, as posed (1.5×): ${wider}×`);
  await s.page.screenshot({ path: join(process.env.SHOT_DIR ?? '/tmp', 'mocap-panel.png') });
  assert.deepEqual(s.errors, []);
});

test('Clean with database cleans any take against the other takes, with K and the window shown', async () => {
  const takes = await api(() => window.blendface.takes());
  const joint = takes.find((t) => t.name === 'animface_Jaw');
  const ribera = takes.find((t) => t.name === 'animface_Jaw (actor blendshapes)');
  assert.ok(joint && ribera, 'the earlier tests made the takes');
  await api(() => { document.getElementById('mocap-panel').open = true; });
  await s.page.click(`[data-take-id="${ribera.id}"]`);
  await s.page.waitForFunction(() => !document.getElementById('clean-take').disabled);
  assert.equal(await s.page.inputValue('#clean-k'), '24');
  assert.equal(await s.page.inputValue('#clean-window'), '0.2');
  await s.page.click('#clean-take');
  await s.page.waitForFunction(() => /^Cleaned|^Could not/.test(document.getElementById('mocap-status').textContent), null, { timeout: 120000 });
  assert.match(await api(() => document.getElementById('mocap-status').textContent), /Cleaned "animface_Jaw \(actor blendshapes\)" against \d+ other takes \(\d+ frames; K 24, window ±0.2 s\)/);
  const cleaned = (await api(() => window.blendface.takes())).find((t) => t.name === 'animface_Jaw (actor blendshapes) (cleaned)');
  assert.equal(cleaned?.frames, ribera.frames);
  // the database holds the same performance solved another way: cleaning pulls the take towards it
  const w = (id) => api((id) => window.blendface.takeData(id), id);
  const [a, b, c] = [await w(joint.id), await w(ribera.id), await w(cleaned.id)];
  const gap = (x, y) => { let e = 0; for (let i = 0; i < x.weights.length; i++) e += Math.abs(x.weights[i] - y.weights[i]); return e / x.weights.length; };
  console.log(`actor-blendshape take vs the joint solve: ${gap(b, a).toFixed(4)} before cleaning, ${gap(c, a).toFixed(4)} after`);
  assert.ok(gap(c, a) < 0.8 * gap(b, a), `cleaned ${gap(c, a)} vs raw ${gap(b, a)}`);
  assert.deepEqual(s.errors, []);
});

test('Place markers: a marker dragged to another point of the face sits there, is kept over a reload, solves the take with it, and resets', async () => {
  let take = (await api(() => window.blendface.takes())).find((t) => t.name === 'animface_Jaw');
  await api(() => { document.getElementById('mocap-panel').open = true; });
  await s.page.click(`[data-take-id="${take.id}"]`);
  await s.page.waitForFunction(() => !document.getElementById('mocap-place').disabled);
  const status = () => api(() => document.getElementById('mocap-status').textContent);
  const before = await api(() => window.blendface.takeMarkers(0));
  await s.page.click('#mocap-place');
  assert.equal(await s.page.getAttribute('#mocap-place', 'aria-pressed'), 'true');
  assert.match(await status(), /Drag a marker of "animface_Jaw" to another point of the face \(41 markers/);
  // drag the left mouth corner 40 px towards the chin, with the mouse
  const from = await api(() => window.blendface.placedMarkerAt('Mouth_Lend'));
  assert.ok(from, 'the marker is drawn');
  const weightsBefore = await api(() => window.blendface.weights());
  await s.page.mouse.move(from[0], from[1]);
  await s.page.mouse.down();
  for (let k = 1; k <= 8; k++) await s.page.mouse.move(from[0], from[1] + 5 * k);
  await s.page.mouse.up();
  const to = await api(() => window.blendface.placedMarkerAt('Mouth_Lend'));
  assert.ok(Math.hypot(to[0] - from[0], to[1] - from[1] - 40) < 3, `dropped under the pointer: ${to} (from ${from})`);
  assert.deepEqual(await api(() => window.blendface.weights()), weightsBefore, 'placing a marker does not pose the rig (no pin, no orbit)');
  assert.match(await status(), /Placed "Mouth_Lend" \(1 marker placed by hand, kept in this browser for this marker set\)/);
  assert.deepEqual(Object.keys(await api(() => window.blendface.markerPlacement())), ['Mouth_Lend']);
  await s.page.screenshot({ path: join(process.env.SHOT_DIR ?? '/tmp', 'mocap-place.png') });
  // Solve again uses the new place: the corner's rest point moved, every other marker stayed
  await s.page.selectOption('#mocap-method', 'joint');
  await s.page.click('#mocap-resolve');
  await s.page.waitForFunction(() => /^Solved|^Could not/.test(document.getElementById('mocap-status').textContent), null, { timeout: 120000 });
  assert.equal(await s.page.getAttribute('#mocap-place', 'aria-pressed'), 'false', 'a new take selected ends placing');
  const solved = (await api(() => window.blendface.takes())).at(-1);
  assert.equal(solved.name, 'animface_Jaw (joint)');
  const after = await api(() => window.blendface.takeMarkers(0));
  const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  const moved = Object.keys(before).filter((l) => before[l] && after[l] && dist(before[l], after[l]) > 1e-5);
  assert.deepEqual(moved, ['Mouth_Lend']);
  // kept over a reload, and used by the next import of the same marker set
  await s.page.reload();
  await s.page.waitForFunction(() => window.blendface?.ready);
  await api(() => window.blendface.ready);
  const n0 = await api(() => window.blendface.settled());
  await s.page.setInputFiles('#csv-file', join(MARKERS, 'animface_Jaw.c3d'));
  await settle(n0);
  take = (await api(() => window.blendface.takes())).at(-1);
  await s.page.click(`[data-take-id="${take.id}"]`);
  const again = await api(() => window.blendface.takeMarkers(0));
  assert.ok(dist(again.Mouth_Lend, after.Mouth_Lend) < 1e-5, 'the reimported take puts the corner where it was dragged');
  assert.ok(dist(again.Chin, before.Chin) < 1e-5);
  // Reset places: forgotten, and the next import lands where the correspondence puts it
  await api(() => { document.getElementById('mocap-panel').open = true; });
  await s.page.click('#mocap-place-reset');
  assert.match(await status(), /Forgot 1 place dragged by hand/);
  assert.deepEqual(await api(() => window.blendface.markerPlacement()), {});
  const n1 = await api(() => window.blendface.settled());
  await s.page.setInputFiles('#csv-file', join(MARKERS, 'animface_Jaw.c3d'));
  await settle(n1);
  await s.page.click(`[data-take-id="${(await api(() => window.blendface.takes())).at(-1).id}"]`);
  const reset = await api(() => window.blendface.takeMarkers(0));
  assert.ok(dist(reset.Mouth_Lend, before.Mouth_Lend) < 1e-5);
  assert.deepEqual(s.errors, []);
});

test('reference pairs map an ARKit take onto a rig with other targets (Khronos "Key 1..8"), the take shown as performed beside it', async () => {
  const n0 = await api(() => window.blendface.settled());
  await s.page.setInputFiles('#csv-file', join(DATA, 'mocap/alex_rom_3.csv'));
  await settle(n0);
  const take = (await api(() => window.blendface.takes())).at(-1);
  assert.equal(take.name, 'alex_rom_3');
  const dir = join(DATA, 'rigs/khronos/MorphStressTest');
  await s.page.setInputFiles('#rig-file', ['MorphStressTest.gltf', 'MorphStressTest.bin', 'Base_AO.png', 'TinyGrid.png', 'ColorSwatches.png'].map((f) => join(dir, f)));
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'MorphStressTest.gltf');
  await api(() => { document.getElementById('mocap-panel').open = true; });
  await s.page.click(`[data-take-id="${take.id}"]`);
  await s.page.waitForFunction(() => !document.getElementById('mocap-add-pair').disabled);
  assert.equal(await s.page.locator('#mocap-place').isDisabled(), true, 'not a marker take: nothing to place');
  const status = () => api(() => document.getElementById('mocap-status').textContent);
  const data = await api((id) => window.blendface.takeData(id), take.id);
  const col = (name) => Array.from({ length: data.frames }, (_, f) => data.weights[f * data.names.length + data.names.indexOf(name)]);
  const jaw = col('jawOpen'), blink = col('eyeBlinkLeft');
  const rate = data.frames / take.duration;
  const seek = async (f) => { await s.page.locator('#scrub').fill(String(f / rate)); await s.page.locator('#scrub').dispatchEvent('input'); };
  // the take plays on the built-in face in the preview: its pixels change with the jaw
  const preview = () => api(() => document.getElementById('source-preview').toDataURL());
  const wide = jaw.indexOf(Math.max(...jaw)), shut = jaw.findIndex((v, f) => v < 0.02 && blink[f] < 0.05);
  await seek(shut);
  const p0 = await preview();
  await seek(wide);
  await s.page.waitForFunction(() => !document.getElementById('source-preview').hidden);
  assert.notEqual(await preview(), p0, 'the preview shows the take at the frame');
  assert.ok((await api(() => window.blendface.sourcePreviewDriven())).includes('jawOpen'));
  await api(() => { document.getElementById('rig-panel').open = false; document.getElementById('mocap-panel').scrollIntoView(); });
  await s.page.screenshot({ path: join(process.env.SHOT_DIR ?? '/tmp', 'mocap-pairs-khronos.png') });
  // a user's pairs: Key 1 posed as the jaw, Key 2 as the left blink, on frames spread over both
  await s.page.click('#mocap-clear-pairs');
  const picks = new Set([shut, wide]);
  for (const q of [0.25, 0.5, 0.75]) picks.add(jaw.reduce((b, v, f) => (Math.abs(v - q * jaw[wide]) < Math.abs(jaw[b] - q * jaw[wide]) ? f : b), 0));
  for (const q of [0.5, 1]) picks.add(blink.reduce((b, v, f) => (Math.abs(v - q * Math.max(...blink)) < Math.abs(blink[b] - q * Math.max(...blink)) ? f : b), 0));
  for (const f of picks) {
    await seek(f);
    await api(([a, b]) => { window.blendface.set('Key 1', a); window.blendface.set('Key 2', b); }, [jaw[f], blink[f]]);
    await s.page.click('#mocap-add-pair');
  }
  assert.match(await status(), /^Paired frame \d+ of "alex_rom_3" with the pose as it is now\.$/);
  await s.page.click('#mocap-apply-pairs');
  assert.match(await status(), /Mapped "alex_rom_3" onto this rig's 8 targets from \d+ pairs: leave-one-out error [\d.]+/);
  const mapped = (await api(() => window.blendface.takes())).find((t) => t.name === 'alex_rom_3 (pairs)');
  assert.deepEqual(mapped.names, await api(() => window.blendface.names()));
  const out = await api((id) => window.blendface.takeData(id), mapped.id);
  const key = (k) => Array.from({ length: out.frames }, (_, f) => out.weights[f * out.names.length + out.names.indexOf(k)]);
  const rj = correlation(jaw, key('Key 1')), rb = correlation(blink, key('Key 2'));
  console.log(`ARKit → Key 1..8 from ${picks.size} pairs: Key 1 follows jawOpen r ${rj.toFixed(3)}, Key 2 follows eyeBlinkLeft r ${rb.toFixed(3)}; Key 3 max ${Math.max(...key('Key 3')).toFixed(3)}`);
  assert.ok(rj > 0.8 && rb > 0.8, `r ${rj}, ${rb}`);
  assert.ok(Math.max(...key('Key 3')) < 0.05, 'a key no pair used stays still');
  // the map plays on this rig: at the wide frame Key 1 is up
  await s.page.click(`[data-take-id="${mapped.id}"]`);
  await seek(wide);
  assert.ok((await api(() => window.blendface.weights()))['Key 1'] > 0.5 * jaw[wide]);
  assert.deepEqual(s.errors, []);
});
