// Takes: record from slider moves, play and scrub, list operations, Live Link Face CSV in and out,
// glTF export validated by the Khronos validator and re-imported in three.js, keyframe editing,
// and takes surviving reloads and interrupted recordings.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { openStudio, DATA, validateGltf } from '../harness.mjs';

let s;
before(async () => { s = await openStudio(); });
after(async () => { await s.close(); });

const api = (fn, arg) => s.page.evaluate(fn, arg);
const takes = () => api(() => window.blendface.takes());
const MOCAP = join(DATA, 'mocap');


async function download(selector) {
  const [d] = await Promise.all([s.page.waitForEvent('download'), s.page.click(selector)]);
  const path = await d.path();
  return { name: d.suggestedFilename(), bytes: readFileSync(path) };
}

test('R records slider moves into a take; scrubbing plays it back', async () => {
  const n0 = (await takes()).length;
  await s.page.locator('#canvas').click({ position: { x: 5, y: 5 } });
  await s.page.keyboard.press('r');
  assert.equal(await api(() => window.blendface.recording()), true);
  const field = s.page.locator('[data-target="jawOpen"] input');
  for (const v of ['0.2', '0.5', '0.8', '0.4']) {
    await field.fill(v);
    await field.press('Enter');
    await s.page.waitForTimeout(150);
  }
  await s.page.locator('#canvas').click({ position: { x: 5, y: 5 } });
  await s.page.keyboard.press('r');
  const list = await takes();
  assert.equal(list.length, n0 + 1);
  const take = list.at(-1);
  assert.ok(take.frames > 10, `${take.frames} frames`);
  const curve = await api((id) => window.blendface.takeCurve(id, 'jawOpen'), take.id);
  const values = new Set(curve.values.map((v) => v.toFixed(3)));
  for (const v of ['0.200', '0.500', '0.800']) assert.ok(values.has(v), `recorded ${[...values]}`);
  // scrub: the pose shows the take at that time
  const f = Math.floor(curve.times.length / 2);
  await api((t) => window.blendface.seek(t), curve.times[f]);
  assert.ok(Math.abs((await api(() => window.blendface.weights().jawOpen)) - curve.values[f]) < 1e-6);
  // the scrub bar drives it too
  await s.page.locator('#scrub').fill('0');
  assert.ok(Math.abs((await api(() => window.blendface.weights().jawOpen)) - curve.values[0]) < 1e-6);
});

test('play advances time; rename, duplicate and delete work on the list', async () => {
  await s.page.click('#play');
  await s.page.waitForTimeout(400);
  assert.ok((await api(() => window.blendface.playerTime())) > 0.1);
  await s.page.click('#play');
  const list = await takes();
  const id = list.at(-1).id;
  const row = s.page.locator(`[data-take-id="${id}"]`);
  await row.locator('.take-name').fill('Smile test');
  await row.locator('.take-name').press('Enter');
  assert.equal((await takes()).find((t) => t.id === id).name, 'Smile test');
  await row.locator('.take-duplicate').click();
  assert.equal((await takes()).length, list.length + 1);
  const copy = (await takes()).at(-1);
  assert.equal(copy.name, 'Smile test copy');
  await s.page.locator(`[data-take-id="${copy.id}"] .take-delete`).click();
  assert.equal((await takes()).length, list.length);
});

test('Live Link Face CSVs import with a report; a broken CSV leaves the takes untouched', async () => {
  const before = await takes();
  await s.page.setInputFiles('#csv-file', [join(MOCAP, 'alex_rom_3.csv'), join(MOCAP, 'MySlate_3_Jason_Millers_iPhone.csv')]);
  await s.page.waitForFunction((n) => window.blendface.takes().length === n + 2, before.length);
  const list = await takes();
  for (const t of list.slice(-2)) assert.equal(t.names.length, 52);
  assert.match(await s.page.locator('#take-report').textContent(), /MySlate_3_Jason_Millers_iPhone\.csv: \d+ rows at 60 fps timecode, 52 targets/);
  await s.page.setInputFiles('#csv-file', { name: 'broken.csv', mimeType: 'text/csv', buffer: Buffer.from('Timecode,Foo,Bar\n00:00:00:01.0,1,2\n') });
  await s.page.waitForFunction(() => /no ARKit blendshape columns/.test(window.blendface.message()));
  assert.match(await api(() => window.blendface.message()), /Your takes are unchanged/);
  assert.deepEqual((await takes()).map((t) => t.id), list.map((t) => t.id));
});

test('CSV export writes the Live Link Face format', async () => {
  const { name, bytes } = await download('#export-csv');
  assert.match(name, /\.csv$/);
  const lines = bytes.toString('utf8').trim().split('\n');
  assert.equal(lines[0].split(',').length, 63);
  assert.match(lines[0], /^Timecode,BlendShapeCount,EyeBlinkLeft,/);
  assert.ok(lines.length - 1 >= 300, `${lines.length - 1} rows`);
  assert.match(lines[1], /^\d\d:\d\d:\d\d:\d\d\.\d{3},61,/);
});

test('GLB export (LINEAR) is validator-clean and three.js reproduces the recorded weights', async () => {
  const { name, bytes } = await download('#export-glb');
  assert.match(name, /\.glb$/);
  const v = await validateGltf(bytes, name);
  assert.deepEqual([v.errors, v.warnings], [0, 0], v.messages.join('\n'));
  const id = await api(() => window.blendface.selectedTake());
  const r = await api(([b, id]) => window.blendface.reimportCheck(b, id), [Array.from(bytes), id]);
  assert.ok(r.worst <= 1e-4, JSON.stringify(r));
  assert.equal(r.meshes, 2);
});

test('Reduce keys, edit keys on the timeline, export CUBICSPLINE GLB and .gltf: validator-clean', async () => {
  const id = await api(() => window.blendface.selectedTake());
  const frames = (await takes()).find((t) => t.id === id).frames;
  await s.page.click('#reduce-keys');
  await s.page.waitForFunction((id) => window.blendface.takes().find((t) => t.id === id).keys > 0, id);
  const keys = (await takes()).find((t) => t.id === id).keys;
  assert.ok(keys < frames / 3, `${keys} keys of ${frames} frames`);
  // double-click the timeline to insert a key, then delete it with the Delete key
  const box = await s.page.locator('#timeline').boundingBox();
  await s.page.mouse.dblclick(box.x + box.width * 0.437, box.y + box.height / 2);
  assert.equal((await takes()).find((t) => t.id === id).keys, keys + 1);
  await s.page.keyboard.press('Delete');
  assert.equal((await takes()).find((t) => t.id === id).keys, keys);
  await s.page.selectOption('#interpolation', 'CUBICSPLINE');
  const glb = await download('#export-glb');
  assert.deepEqual(await validateGltf(glb.bytes, glb.name).then((v) => [v.errors, v.warnings]), [0, 0]);
  const cubic = await api(([b, id]) => window.blendface.reimportCheck(b, id), [Array.from(glb.bytes), id]);
  assert.ok(cubic.worst <= 0.02, JSON.stringify(cubic));
  const gltf = await download('#export-gltf');
  assert.match(gltf.name, /\.gltf$/);
  assert.deepEqual(await validateGltf(gltf.bytes.toString('utf8'), gltf.name).then((v) => [v.errors, v.warnings]), [0, 0]);
  await s.page.selectOption('#interpolation', 'LINEAR');
});

test('a take exports onto a loaded character rig by its own names, keeping its animations', async () => {
  const dir = join(DATA, 'rigs/khronos/MorphStressTest');
  await s.page.setInputFiles('#rig-file', ['MorphStressTest.gltf', 'MorphStressTest.bin', 'Base_AO.png', 'TinyGrid.png', 'ColorSwatches.png'].map((f) => join(dir, f)));
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'MorphStressTest.gltf');
  // a take with the rig's own names, recorded from slider moves
  await s.page.locator('#canvas').click({ position: { x: 5, y: 5 } });
  await s.page.keyboard.press('r');
  const field = s.page.locator('[data-target="Key 3"] input');
  for (const v of ['0.3', '0.9']) { await field.fill(v); await field.press('Enter'); await s.page.waitForTimeout(120); }
  await s.page.locator('#canvas').click({ position: { x: 5, y: 5 } });
  await s.page.keyboard.press('r');
  const { name, bytes } = await download('#export-glb');
  const v = await validateGltf(bytes, name);
  assert.deepEqual([v.errors, v.warnings], [0, 0], v.messages.join('\n'));
  const id = await api(() => window.blendface.selectedTake());
  const r = await api(([b, id]) => window.blendface.reimportCheck(b, id), [Array.from(bytes), id]);
  assert.ok(r.worst <= 1e-4, JSON.stringify(r));
  assert.equal(r.animations.length, 4, r.animations.join()); // its 3 + ours
});

test('takes survive a reload, and a reload mid-recording loses less than a second', async () => {
  const ids = (await takes()).map((t) => t.id);
  await s.page.locator('#canvas').click({ position: { x: 5, y: 5 } });
  await s.page.keyboard.press('r');
  const t0 = Date.now();
  for (let i = 0; i < 12; i++) { await api((v) => window.blendface.set('Key 1', v), (i % 5) / 5); await s.page.waitForTimeout(200); }
  const elapsed = (Date.now() - t0) / 1000;
  await s.page.reload();
  await s.page.waitForFunction(() => window.blendface?.ready);
  await api(() => window.blendface.ready);
  await s.page.waitForFunction((n) => window.blendface.takes().length >= n + 1, ids.length);
  const after = await takes();
  for (const id of ids) assert.ok(after.some((t) => t.id === id), `take ${id} survived`);
  const recovered = after.find((t) => !ids.includes(t.id));
  assert.ok(recovered, 'the interrupted recording came back');
  assert.equal(recovered.source, 'recovered');
  assert.ok(recovered.duration >= elapsed - 1, `recovered ${recovered.duration.toFixed(2)} s of ${elapsed.toFixed(2)} s`);
  assert.match(await api(() => window.blendface.message()), /Recovered 1 take/);
});

test('nothing left the origin', () => {
  assert.deepEqual(s.offOrigin(), []);
  assert.deepEqual(s.errors, []);
});
