// Personalise from examples as a user runs it on the built-in face, by each route an example comes
// by: a pose of sliders made a target (New from mix) and sculpted with real mouse strokes; a frame of
// a Live Link Face take; an OBJ of the face made elsewhere, its weights not known. Personalise must
// make the rig reproduce each example far better than before, leave the targets no example shows
// as they were, be one undo step, and refuse bad weights with a message and nothing changed; the
// examples and their weights are saved with the rig.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { readFileSync } from 'node:fs';
import { openStudio, strokeFromVertex, DATA, validateGltf } from '../harness.mjs';

const MOUTH_CORNER_LEFT = 291; // subject's left (viewer's right)
let s;
before(async () => {
  s = await openStudio({ viewport: { width: 1280, height: 900 } });
  await s.page.evaluate(() => { document.getElementById('edit-panel').open = true; document.getElementById('rig-panel').open = false; });
});
after(async () => { await s.close(); });

const api = (fn, arg) => s.page.evaluate(fn, arg);
const message = () => api(() => window.blendface.message());
const delta = (name) => api((n) => window.blendface.shapeDelta(n), name);
const setWeights = (w) => api((w) => { const b = window.blendface; b.setAll(b.names().map((n) => w[n] ?? 0)); }, w);
const norm = (a) => Math.sqrt(a.reduce((s, x) => s + x * x, 0));
const diff = (a, b) => Math.sqrt(a.reduce((s, x, i) => s + (x - b[i]) ** 2, 0));

/** ‖rig(w) − neutral − example‖ / ‖example‖ (over the vertices `near` picks, default all): how far the rig's targets at `w` are from the example. */
async function fitError(example, w, near = () => true) {
  await setWeights(w);
  const [m, n] = await Promise.all([api(() => window.blendface.morphed()), api(() => window.blendface.neutral())]);
  let e = 0, d = 0;
  for (let v = 0; v < n.length / 3; v++) {
    if (!near(v)) continue;
    for (let a = v * 3; a < v * 3 + 3; a++) { e += (m[a] - n[a] - example[a]) ** 2; d += example[a] ** 2; }
  }
  return Math.sqrt(e / d);
}
/** Whether vertex v moves more than `share` of the most any vertex moves in `delta`. */
function moving(delta, share) {
  const len = (v) => Math.hypot(delta[v * 3], delta[v * 3 + 1], delta[v * 3 + 2]);
  let most = 0;
  for (let v = 0; v < delta.length / 3; v++) most = Math.max(most, len(v));
  return (v) => len(v) > share * most;
}

/** Presses Personalise and waits for what it says when done (it runs in a worker). */
async function personalise() {
  await s.page.click('#personalise-go');
  const h = await s.page.waitForFunction(() => { const m = window.blendface.message(); return /^Personalised|^Personalise[: ]|cancelled/.test(m) && m; }, null, { timeout: 60_000 });
  return h.jsonValue();
}

const stroke = (vertex, dx, dy, steps) => strokeFromVertex(s.page, vertex, dx, dy, steps);

const POSE = { mouthSmileLeft: 0.7, mouthSmileRight: 0.7, jawOpen: 0.2 };

test('a sculpted pose: New from mix records its weights, a stroke makes it the face\'s own smile, Personalise makes the rig reproduce it; undo puts the targets back', async () => {
  await setWeights(POSE);
  await s.page.setChecked('#edit-zero', true);
  await s.page.click('#edit-from-mix');
  assert.match(await s.page.locator('#edit-list option[value="mix"]').textContent(), /^★ mix/, 'the new target is marked as an example');
  assert.equal(await s.page.inputValue('#example-weights'), 'mouthSmileLeft 0.7, mouthSmileRight 0.7, jawOpen 0.2');
  // sculpt the example (it is dialled in at 1): the mouth corners pulled up and out, both sides
  await s.page.selectOption('#sculpt-brush', 'grab');
  await s.page.locator('#sculpt-radius').fill('45');
  await s.page.setChecked('#sculpt-symmetric', true);
  await s.page.setChecked('#sculpt-on', true);
  await stroke(MOUTH_CORNER_LEFT, 14, -16);
  await s.page.setChecked('#sculpt-on', false);
  const example = await delta('mix');
  const smile = await delta('mouthSmileLeft'), brow = await delta('browInnerUp');
  // where the pose's targets move, they take the sculpt; beyond, the targets keep to themselves (Li et al.'s locality)
  const region = moving(smile, 0.25);
  const before = await fitError(example, POSE), beforeNear = await fitError(example, POSE, region);
  assert.ok(before > 0.15, `the sculpt made the example differ from the rig's smile (${before.toFixed(3)})`);

  // Cancel while it runs (the second press, at once) leaves the rig as it was
  await api(() => { const b = document.getElementById('personalise-go'); b.click(); b.click(); });
  assert.match(await api(() => document.getElementById('personalise-go').textContent), /^Personalise$/);
  assert.match(await message(), /Personalise cancelled: the rig is as it was/);
  assert.deepEqual(await delta('mouthSmileLeft'), smile);
  assert.match(await personalise(), /Personalised the targets from 1 example and their mirror images/);
  const after = await fitError(example, POSE), afterNear = await fitError(example, POSE, region);
  console.log(`sculpted example: rig error ${before.toFixed(3)} → ${after.toFixed(3)}; where the smile moves ${beforeNear.toFixed(3)} → ${afterNear.toFixed(3)}`);
  assert.ok(after < 0.7 * before, `the rig comes closer to the example: ${before.toFixed(3)} → ${after.toFixed(3)}`);
  assert.ok(afterNear < 0.35 * beforeNear, `where the smile moves, the rig reproduces the example: ${beforeNear.toFixed(3)} → ${afterNear.toFixed(3)}`);
  const note = await s.page.locator('#personalise-note').textContent();
  const [, b, a] = /mix: the rig's error (\d+)% → (\d+)%/.exec(note) ?? [];
  assert.ok(Number(a) < Number(b), note);
  // a target no example shows stays where it was; the example stays, with its weights
  assert.ok(diff(await delta('browInnerUp'), brow) < 0.01 * norm(brow), 'browInnerUp did not move');
  assert.ok(diff(await delta('mouthSmileLeft'), smile) > 0.05 * norm(smile), 'the smile changed');
  assert.ok((await api(() => window.blendface.names())).includes('mix'));
  // Pose dials in the example's weights, the example itself at 0: the rig's own version of it
  await setWeights({ mix: 1 });
  await s.page.selectOption('#edit-list', 'mix');
  await s.page.click('#example-pose');
  const posed = await api(() => window.blendface.weights());
  assert.equal(posed.mix, 0);
  for (const [n, x] of Object.entries(POSE)) assert.ok(Math.abs(posed[n] - x) < 1e-6, `${n} ${posed[n]}`);
  assert.equal(Object.values(posed).filter((x) => x !== 0).length, 3);
  assert.match(await message(), /The rig at "mix"'s weights/);
  // one undo step back to the targets as they were
  await s.page.keyboard.press('Control+z');
  assert.deepEqual(await delta('mouthSmileLeft'), smile);
  await s.page.keyboard.press('Control+y');
  assert.ok(diff(await delta('mouthSmileLeft'), smile) > 0.05 * norm(smile), 'redo personalises again');
  await s.page.keyboard.press('Control+z');
});

test('weights typed in are checked: a name the rig lacks or a weight out of range is refused and nothing changes', async () => {
  await s.page.selectOption('#edit-list', 'mix');
  for (const [text, why] of [['jawOpenn 0.3', /no target "jawOpenn"/], ['jawOpen 1.5', /outside its range/], ['jawOpen, 0.2', /is not a target name and a weight/], ['mix 0.5', /the example itself/]]) {
    await s.page.fill('#example-weights', text);
    await s.page.click('#example-set-weights');
    assert.match(await message(), why, text);
  }
  await s.page.fill('#example-weights', 'mouthSmileLeft 0.8, mouthSmileRight 0.8');
  await s.page.click('#example-set-weights');
  assert.match(await message(), /"mix" is the face at mouthSmileLeft 0.8, mouthSmileRight 0.8/);
  await s.page.selectOption('#edit-list', 'jawOpen');
  await s.page.selectOption('#edit-list', 'mix');
  assert.equal(await s.page.inputValue('#example-weights'), 'mouthSmileLeft 0.8, mouthSmileRight 0.8');
  // no longer an example: Personalise has none to learn from and says how to make one
  await s.page.click('#example-unmark');
  assert.match(await personalise(), /no examples: pose the face, press New from mix/);
  await s.page.click('#edit-delete');
});

test('a frame of a Live Link Face take is an example at that frame\'s weights', async () => {
  await s.page.setInputFiles('#csv-file', join(DATA, 'mocap/alex_rom_3.csv'));
  await s.page.waitForFunction(() => window.blendface.takes().some((t) => /alex_rom_3/.test(t.name)), null, { timeout: 60_000 });
  const take = (await api(() => window.blendface.takes())).find((t) => /alex_rom_3/.test(t.name));
  // the frame where the jaw is open widest
  const jaw = await api((id) => window.blendface.takeCurve(id, 'jawOpen'), take.id);
  const f = jaw.values.indexOf(Math.max(...jaw.values));
  await api((t) => window.blendface.seek(t), jaw.times[f]);
  const w = await api(() => window.blendface.weights());
  await s.page.setChecked('#edit-zero', false);
  await s.page.click('#edit-from-mix');
  const ex = await api(() => window.blendface.rig().targets.find((t) => t.name === 'mix').example);
  const given = Object.entries(w).filter(([, x]) => x !== 0);
  assert.ok(given.length >= 5, `the frame has ${given.length} weights on`);
  for (const [n, x] of given) assert.ok(Math.abs(ex[n] - x) < 1e-6, `${n}: ${ex[n]} vs the frame's ${x}`);
  assert.ok(ex.jawOpen > 0.3, `jawOpen ${ex.jawOpen}`);
  await s.page.click('#edit-delete');
});

test('an OBJ of the face made elsewhere is an example; its weights are found, and Personalise brings the rig to it', async () => {
  // the face (the built-in face is one glTF mesh in two primitives: all its vertices, as a tool that
  // merges primitives writes them) at a smile lifted further than the rig's, with the brows raised
  const obj = await api(() => {
    const b = window.blendface, n = b.neutral(), smile = b.shapeDelta('mouthSmileLeft'), brow = b.shapeDelta('browInnerUp');
    const lines = [];
    for (let v = 0; v < n.length / 3; v++) {
      const p = [0, 1, 2].map((a) => n[v * 3 + a] + 0.6 * smile[v * 3 + a] + 0.3 * brow[v * 3 + a] + (a === 1 ? 0.15 * Math.max(0, smile[v * 3 + 1]) : 0));
      lines.push(`v ${p.join(' ')}`);
    }
    return lines.join('\n');
  });
  await s.page.setInputFiles('#examples-file', { name: 'grin.obj', mimeType: 'text/plain', buffer: Buffer.from(obj) });
  await s.page.waitForFunction(() => /Examples from file|Added/.test(window.blendface.message()), null, { timeout: 30_000 });
  assert.match(await message(), /Added 1 example from "grin.obj" \(grin\)/);
  const example = await delta('grin');
  const before = await fitError(example, { mouthSmileLeft: 0.6, browInnerUp: 0.3 });
  assert.match(await personalise(), /Personalised the targets from 1 example in/);
  const note = await s.page.locator('#personalise-note').textContent();
  // the example keeps the weights it was found at (shown in its Weights field)
  const found = await api(() => window.blendface.rig().targets.find((t) => t.name === 'grin').example);
  await s.page.selectOption('#edit-list', 'grin');
  assert.match(await s.page.inputValue('#example-weights'), /^mouthSmileLeft 0\.\d+, browInnerUp 0\.\d+/);
  assert.ok(found.mouthSmileLeft > 0.45 && found.mouthSmileLeft < 1, `mouthSmileLeft found at ${found.mouthSmileLeft} (${note})`);
  assert.ok(found.browInnerUp > 0.15 && found.browInnerUp < 0.45, `browInnerUp found at ${found.browInnerUp}`);
  assert.ok(!(found.mouthSmileRight > 0.1), `mouthSmileRight found at ${found.mouthSmileRight}`);
  const atFound = await fitError(example, found);
  const [, b, a] = /grin: the rig's error (\d+)% → (\d+)%/.exec(note) ?? [];
  console.log(`OBJ example: ${note}; at the weights it was made at the rig was ${before.toFixed(3)} off`);
  assert.ok(Number(a) < 0.7 * Number(b), `the rig comes closer to the OBJ at the weights found: ${note}`);
  assert.ok(Math.abs(atFound - Number(a) / 100) < 0.01, `the note's figure is the rig's (${atFound.toFixed(3)})`);
  // once more, removing the example as asked
  await s.page.keyboard.press('Control+z');
  await s.page.setChecked('#personalise-remove', true);
  assert.match(await personalise(), /Personalised/);
  assert.ok(!(await api(() => window.blendface.names())).includes('grin'), 'the example was removed as asked');
  // a file with other vertices is refused, the rig unchanged
  const n0 = (await api(() => window.blendface.names())).length;
  await s.page.setInputFiles('#examples-file', { name: 'other.obj', mimeType: 'text/plain', buffer: Buffer.from('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n') });
  const refused = await (await s.page.waitForFunction(() => { const m = window.blendface.message(); return /Examples from file:/.test(m) && m; }, null, { timeout: 30_000 })).jsonValue();
  assert.match(refused, /no mesh of "other.obj" has the vertices of one of this rig.s meshes \(it has 3; the rig 468, 2528\)/);
  assert.equal((await api(() => window.blendface.names())).length, n0);
  await s.page.setChecked('#personalise-remove', false);
});

test('examples and their weights are saved with the rig: Save rig is validator-clean, the reloaded file has them, and its morph targets are examples for another rig', async () => {
  await setWeights({ jawOpen: 0.4, mouthFunnel: 0.5 });
  await s.page.setChecked('#edit-zero', true);
  await s.page.click('#edit-from-mix');
  const [d] = await Promise.all([s.page.waitForEvent('download'), s.page.click('#save-glb')]);
  const bytes = readFileSync(await d.path());
  const v = await validateGltf(bytes, 'with-example.glb');
  assert.equal(v.errors + v.warnings, 0, v.messages.join('\n'));
  await s.page.setInputFiles('#rig-file', { name: 'with-example.glb', mimeType: 'model/gltf-binary', buffer: bytes });
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'with-example.glb');
  const ex = await api(() => window.blendface.rig().targets.find((t) => t.name === 'mix')?.example);
  assert.ok(Math.abs(ex.jawOpen - 0.4) < 1e-6 && Math.abs(ex.mouthFunnel - 0.5) < 1e-6 && Object.keys(ex).length === 2, JSON.stringify(ex));
  await s.page.evaluate(() => { document.getElementById('edit-panel').open = true; });
  assert.match(await s.page.locator('#edit-list option[value="mix"]').textContent(), /^★ mix/);
  // the same file as examples for a rig without "mix": its morph target of that name is one, the 52 named like this rig's are left out
  await s.page.selectOption('#edit-list', 'mix');
  await s.page.click('#edit-delete');
  await s.page.setInputFiles('#examples-file', { name: 'with-example.glb', mimeType: 'model/gltf-binary', buffer: bytes });
  const said = await (await s.page.waitForFunction(() => { const m = window.blendface.message(); return /Added|Examples from file:/.test(m) && m; }, null, { timeout: 30_000 })).jsonValue();
  assert.match(said, /Added 1 example from "with-example.glb" \(mix\); left out 61 named like this rig's targets/);
  const rebuilt = await api(() => { const b = window.blendface, n = b.neutral(), d = b.shapeDelta('mix'); return d.map((x, i) => x + n[i]); });
  await setWeights({ mix: 1 });
  const shown = await api(() => window.blendface.morphed());
  await setWeights({ jawOpen: 0.4, mouthFunnel: 0.5 });
  const posed = await api(() => window.blendface.morphed());
  assert.ok(diff(shown, posed) < 1e-4 * norm(posed) && diff(rebuilt, posed) < 1e-4 * norm(posed), 'the example read from the file is the pose it was made from');
  assert.deepEqual(await api(() => window.blendface.rig().targets.find((t) => t.name === 'mix').example), {}, 'its weights are not known');
});
