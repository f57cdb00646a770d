// The rig editor with real mouse strokes and real clicks: sculpting (grab, X-symmetry, smooth, mask),
// undo/redo byte-exact, target operations (split, mirror, new from mix, combination, PCA), Save rig
// validator-clean and reproducing every vertex on reload, unsaved edits surviving a reload, and bad
// input refused with a message and no lost work.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { openStudio, strokeFromVertex, DATA, ROOT, validateGltf } from '../harness.mjs';

const MOUTH_CORNER_LEFT = 291; // subject's left (viewer's right)
const CHEEK_LEFT = 425;
const RPM = join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb');
const KHRONOS = join(DATA, 'rigs/khronos');
let s;
before(async () => { s = await openStudio({ viewport: { width: 1280, height: 900 } }); await openEditor(); });
after(async () => { await s.close(); });

const api = (fn, arg) => s.page.evaluate(fn, arg);
const message = () => api(() => window.blendface.message());
const clearMessage = () => api(() => window.blendface.clearMessage());
const delta = (name, knot) => api(([n, k]) => window.blendface.shapeDelta(n, k), [name, knot]);
const names = () => api(() => window.blendface.names());
async function openEditor() {
  await s.page.evaluate(() => { document.getElementById('edit-panel').open = true; document.getElementById('rig-panel').open = false; });
}
const select = (...n) => s.page.selectOption('#edit-list', n);
const setWeights = (w) => api((w) => { const b = window.blendface; b.setAll(b.names().map((n) => w[n] ?? 0)); }, w);


const stroke = (vertex, dx, dy, steps) => strokeFromVertex(s.page, vertex, dx, dy, steps);

async function setBrush(brush, { radius = 40, strength = 0.5, symmetric = true } = {}) {
  await s.page.selectOption('#sculpt-brush', brush);
  await s.page.locator('#sculpt-radius').fill(String(radius));
  await s.page.locator('#sculpt-strength').fill(String(strength));
  await s.page.setChecked('#sculpt-symmetric', symmetric);
  await s.page.setChecked('#sculpt-on', true);
}

const moved = (a, b, v) => Math.hypot(a[v * 3] - b[v * 3], a[v * 3 + 1] - b[v * 3 + 1], a[v * 3 + 2] - b[v * 3 + 2]);

test('a grab stroke moves the vertices under the brush only, mirrored exactly to the other side; undo/redo restore the deltas byte for byte', async () => {
  await select('jawOpen');
  await setWeights({ jawOpen: 1 });
  await setBrush('grab', { radius: 70 });
  const before = await delta('jawOpen');
  const drawn = await api(() => window.blendface.evaluated());
  const radius = 70 * (await api((i) => window.blendface.unitsPerPixel(i), CHEEK_LEFT));
  await stroke(CHEEK_LEFT, 25, -15);
  const afterStroke = await delta('jawOpen');
  const { twin } = await api(() => window.blendface.mirrorMap());
  const c = [drawn[CHEEK_LEFT * 3], drawn[CHEEK_LEFT * 3 + 1], drawn[CHEEK_LEFT * 3 + 2]];
  const dist = (v) => Math.hypot(drawn[v * 3] - c[0], drawn[v * 3 + 1] - c[1], drawn[v * 3 + 2] - c[2]);
  let inside = 0, worstMirror = 0;
  const nv = before.length / 3;
  for (let v = 0; v < nv; v++) {
    if (moved(afterStroke, before, v) < 1e-7) continue;
    const near = dist(v) < radius * 1.1, mirrorNear = twin[v] >= 0 && dist(twin[v]) < radius * 1.1;
    assert.ok(near || mirrorNear, `vertex ${v} moved ${moved(afterStroke, before, v)} but is ${(dist(v) / radius).toFixed(2)} radii from the brush`);
    if (near) {
      inside++;
      // its twin moved by the mirrored amount (x negated)
      const t = twin[v];
      const d = [afterStroke[v * 3] - before[v * 3], afterStroke[v * 3 + 1] - before[v * 3 + 1], afterStroke[v * 3 + 2] - before[v * 3 + 2]];
      const e = [afterStroke[t * 3] - before[t * 3], afterStroke[t * 3 + 1] - before[t * 3 + 1], afterStroke[t * 3 + 2] - before[t * 3 + 2]];
      worstMirror = Math.max(worstMirror, Math.hypot(d[0] + e[0], d[1] - e[1], d[2] - e[2]));
    }
  }
  assert.ok(inside >= 5, `${inside} vertices moved under the brush`);
  assert.ok(worstMirror <= 1e-5, `mirror mismatch ${worstMirror}`);
  // the centre vertex moved most, towards the drag (screen right = +x, up = +y for the front view)
  const dc = [afterStroke[CHEEK_LEFT * 3] - before[CHEEK_LEFT * 3], afterStroke[CHEEK_LEFT * 3 + 1] - before[CHEEK_LEFT * 3 + 1]];
  assert.ok(dc[0] > 0 && dc[1] > 0, `centre moved ${dc}`);
  assert.match(await api(() => document.title), /^● /, 'the title shows the unsaved marker');
  await s.page.keyboard.press('Control+z');
  assert.deepEqual(await delta('jawOpen'), before, 'undo restores the delta exactly');
  await s.page.keyboard.press('Control+Shift+z');
  assert.deepEqual(await delta('jawOpen'), afterStroke, 'redo restores the stroke exactly');
  await s.page.keyboard.press('Control+z');
  assert.equal(await api(() => document.title.startsWith('●')), false, 'back at the file as loaded: nothing unsaved');
});

test('smooth lowers the delta\'s Laplacian energy; a masked region does not move under a grab', async () => {
  await select('jawOpen');
  await setWeights({ jawOpen: 1 });
  await setBrush('smooth', { radius: 80, strength: 1 });
  // a first stroke sets the core up for sculpting; the energy is read before the second
  await stroke(CHEEK_LEFT, 1, 1, 2);
  const e0 = await api(() => window.blendface.laplacian('jawOpen'));
  await stroke(MOUTH_CORNER_LEFT, 40, 10, 12);
  const e1 = await api(() => window.blendface.laplacian('jawOpen'));
  assert.ok(e1 < e0 * 0.98, `Laplacian energy ${e0} → ${e1}`);
  // mask the left cheek, then grab there: the masked vertices stay put
  await setBrush('mask', { radius: 80, strength: 1 });
  await stroke(CHEEK_LEFT, 40, 40, 12);
  const mask = await api(() => window.blendface.mask());
  const masked = mask.map((m, v) => (m >= 0.999 ? v : -1)).filter((v) => v >= 0);
  assert.ok(masked.length >= 3, `${masked.length} vertices fully masked`);
  const before = await delta('jawOpen');
  // a grab wider than the masked patch: only what the mask leaves free moves
  await setBrush('grab', { radius: 160, strength: 1 });
  await stroke(CHEEK_LEFT, 20, 20);
  const after = await delta('jawOpen');
  for (const v of masked) assert.ok(moved(after, before, v) === 0, `masked vertex ${v} moved`);
  const free = before.length / 3;
  let any = 0;
  for (let v = 0; v < free; v++) if (moved(after, before, v) > 0) any++;
  assert.ok(any > 0, 'unmasked vertices under the brush still move');
  await s.page.click('#mask-clear');
  await s.page.setChecked('#sculpt-on', false);
  for (let i = 0; i < 3; i++) await s.page.keyboard.press('Control+z');
});

test('sculpting a target at weight 0 is refused with a message; the rig is unchanged', async () => {
  await select('mouthFunnel');
  await setWeights({});
  await setBrush('grab');
  const before = await delta('mouthFunnel');
  await clearMessage();
  await stroke(MOUTH_CORNER_LEFT, 20, 0);
  assert.match(await message(), /Dial "mouthFunnel" in first/);
  assert.deepEqual(await delta('mouthFunnel'), before);
  await s.page.setChecked('#sculpt-on', false);
});

test('split sums back to the target (1e-6), a mirror of a mirror is the identity, a one-sided target is not split', async () => {
  const jaw = await api(() => window.blendface.rig().targets.find((t) => t.name === 'jawOpen').knots);
  const whole = await Promise.all(jaw.map((k) => delta('jawOpen', k)));
  await select('jawOpen');
  await s.page.locator('#edit-split-width').fill('0.5');
  await s.page.click('#edit-split');
  const n = await names();
  assert.ok(n.includes('jawOpenLeft') && n.includes('jawOpenRight') && !n.includes('jawOpen'), n.join(','));
  let worst = 0, leftMoves = 0, rightMoves = 0;
  for (let j = 0; j < jaw.length; j++) {
    const [l, r] = [await delta('jawOpenLeft', jaw[j]), await delta('jawOpenRight', jaw[j])];
    for (let i = 0; i < l.length; i++) worst = Math.max(worst, Math.abs(l[i] + r[i] - whole[j][i]));
    for (let i = 0; i < l.length; i++) { leftMoves += Math.abs(l[i]); rightMoves += Math.abs(r[i]); }
  }
  assert.ok(worst <= 1e-6, `halves differ from the whole by ${worst}`);
  assert.ok(leftMoves > 0.3 * rightMoves && rightMoves > 0.3 * leftMoves, 'both halves move');
  await s.page.keyboard.press('Control+z');
  assert.ok((await names()).includes('jawOpen'));
  // one-sided
  await clearMessage();
  await select('eyeBlinkLeft');
  await s.page.click('#edit-split');
  assert.match(await message(), /moves only the left side.*no symmetric counterpart/);
  // mirror twice
  const left = await delta('eyeBlinkLeft');
  await s.page.click('#edit-mirror');
  assert.match(await message(), /Replaced "eyeBlinkRight"/);
  await select('eyeBlinkRight');
  await s.page.click('#edit-mirror');
  const back = await delta('eyeBlinkLeft');
  assert.ok(back.every((v, i) => Math.abs(v - left[i]) <= 1e-6), 'mirror of the mirror is the target');
  await s.page.keyboard.press('Control+z');
  await s.page.keyboard.press('Control+z');
});

test('new from mix equals the evaluated face; a combination target evaluates as the product of its drivers', async () => {
  await setWeights({ jawOpen: 0.5, mouthSmileLeft: 0.7, browInnerUp: 0.3 });
  const face = await api(() => window.blendface.morphed());
  await s.page.setChecked('#edit-zero', true);
  await s.page.click('#edit-from-mix');
  const w = await api(() => window.blendface.weights());
  assert.equal(w.mix, 1);
  assert.equal(w.jawOpen, 0);
  const now = await api(() => window.blendface.morphed());
  assert.ok(now.every((v, i) => Math.abs(v - face[i]) <= 1e-5), 'the new target at 1 reproduces the mix');
  await s.page.keyboard.press('Control+z');
  // combination: jawOpen × mouthSmileLeft, sculpted while both are on
  await select('jawOpen', 'mouthSmileLeft');
  await s.page.click('#edit-combination');
  assert.ok((await names()).includes('jawOpen_mouthSmileLeft'));
  await select('jawOpen_mouthSmileLeft');
  await setWeights({ jawOpen: 1, mouthSmileLeft: 1 });
  await setBrush('grab', { radius: 40 });
  await stroke(MOUTH_CORNER_LEFT, 15, -15);
  await s.page.setChecked('#sculpt-on', false);
  const fix = await delta('jawOpen_mouthSmileLeft');
  assert.ok(fix.some((v) => v !== 0), 'the stroke went into the combination target');
  await setWeights({ jawOpen: 0.5, mouthSmileLeft: 0.6 });
  const withFix = await api(() => window.blendface.morphed());
  await s.page.keyboard.press('Control+z'); // the sculpt
  await setWeights({ jawOpen: 0.5, mouthSmileLeft: 0.6 });
  const without = await api(() => window.blendface.morphed());
  let worst = 0;
  for (let i = 0; i < fix.length; i++) worst = Math.max(worst, Math.abs(withFix[i] - without[i] - 0.3 * fix[i]));
  assert.ok(worst <= 1e-5, `combination off its product by ${worst}`);
  await s.page.keyboard.press('Control+z'); // the combination
  assert.ok(!(await names()).includes('jawOpen_mouthSmileLeft'));
});

test('in-betweens: one added at a weight leaves the face as it was, takes a sculpt at that weight, moves and deletes', async () => {
  const knots0 = await api(() => window.blendface.rig().targets.find((t) => t.name === 'jawOpen').knots);
  await setWeights({ jawOpen: 0.6 });
  const face = await api(() => window.blendface.morphed());
  await select('jawOpen');
  await s.page.locator('#edit-knot').fill('0.6');
  await s.page.click('#edit-add-knot');
  const knots = await api(() => window.blendface.rig().targets.find((t) => t.name === 'jawOpen').knots);
  assert.deepEqual(knots, [...knots0, 0.6].sort((a, b) => a - b));
  const now = await api(() => window.blendface.morphed());
  assert.ok(now.every((v, i) => Math.abs(v - face[i]) <= 1e-5), 'adding an in-between changes nothing until it is sculpted');
  // sculpted at 0.6: that shape changes, the full-weight one does not
  const full = await delta('jawOpen', 1), at06 = await delta('jawOpen', 0.6);
  await setWeights({ jawOpen: 0.6 });
  await setBrush('grab', { radius: 60 });
  await stroke(MOUTH_CORNER_LEFT, 10, 10);
  await s.page.setChecked('#sculpt-on', false);
  assert.deepEqual(await delta('jawOpen', 1), full);
  assert.notDeepEqual(await delta('jawOpen', 0.6), at06);
  // move its knot, then delete it
  await s.page.selectOption('#edit-knots', '0.6');
  await s.page.locator('#edit-knot').fill('0.65');
  await s.page.click('#edit-move-knot');
  assert.ok((await api(() => window.blendface.rig().targets.find((t) => t.name === 'jawOpen').knots)).includes(0.65));
  await s.page.selectOption('#edit-knots', '0.65');
  await s.page.click('#edit-delete-knot');
  assert.deepEqual(await api(() => window.blendface.rig().targets.find((t) => t.name === 'jawOpen').knots), knots0);
  for (let i = 0; i < 4; i++) await s.page.keyboard.press('Control+z');
  assert.deepEqual(await api(() => window.blendface.rig().targets.find((t) => t.name === 'jawOpen').knots), knots0);
});

test('PCA with K = all targets reproduces every target (1e-5 of the face) and draws its variance chart', async () => {
  await s.page.locator('#pca-k').fill('52');
  await s.page.click('#pca-analyse');
  const a = await api(() => { const p = window.blendface.edit.analyse(52); return { error: p.error, explained: p.explained, n: p.names.length }; });
  const size = await api(() => { const p = window.blendface.neutral(); let lo = Infinity, hi = -Infinity; for (let i = 1; i < p.length; i += 3) { lo = Math.min(lo, p[i]); hi = Math.max(hi, p[i]); } return hi - lo; });
  assert.equal(a.n, 52);
  assert.ok(Math.max(...a.error) <= 1e-5 * size, `worst rebuild error ${Math.max(...a.error)} (face ${size})`);
  assert.ok(Math.abs(a.explained[a.explained.length - 1] - 1) < 1e-9);
  assert.equal(await s.page.locator('#pca-chart').isVisible(), true);
  assert.match(await s.page.locator('#pca-note').textContent(), /52 components explain 100\.0%/);
});

test('Save rig on the edited built-in face: validator-clean GLB and .gltf, and the reloaded file reproduces every vertex', async () => {
  await select('mouthSmileLeft');
  await s.page.locator('#edit-name').fill('smileL');
  await s.page.click('#edit-rename');
  await select('jawOpen');
  await s.page.locator('#edit-split-width').fill('0.3');
  await s.page.click('#edit-split');
  const w = { jawOpenLeft: 0.7, jawOpenRight: 0.4, smileL: 0.8, browInnerUp: 0.5, eyeBlinkLeft: 0.3 };
  await setWeights(w);
  const before = await api(() => window.blendface.evaluated());
  const [d] = await Promise.all([s.page.waitForEvent('download'), s.page.click('#save-glb')]);
  const bytes = readFileSync(await d.path());
  const v = await validateGltf(bytes, 'edited.glb');
  assert.equal(v.errors, 0, v.messages.join('\n'));
  assert.equal(v.warnings, 0, v.messages.join('\n'));
  const gltf = await api(() => window.blendface.edit.save('gltf'));
  const vg = await validateGltf(gltf, 'edited.gltf');
  assert.equal(vg.errors + vg.warnings, 0, vg.messages.join('\n'));
  assert.equal(await api(() => document.title.startsWith('●')), false, 'saved: nothing unsaved');
  await s.page.setInputFiles('#rig-file', { name: 'edited.glb', mimeType: 'model/gltf-binary', buffer: bytes });
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'edited.glb');
  const n = await names();
  assert.ok(n.includes('smileL') && n.includes('jawOpenLeft') && !n.includes('jawOpen'));
  await setWeights(w);
  const after = await api(() => window.blendface.evaluated());
  assert.equal(after.length, before.length);
  let worst = 0;
  for (let i = 0; i < after.length; i++) worst = Math.max(worst, Math.abs(after[i] - before[i]));
  assert.ok(worst <= 1e-5, `reloaded rig differs by ${worst}`);
});

test('unsaved edits survive a reload (IndexedDB), shown in the title; saving while a stroke is held is refused', async () => {
  await s.page.reload();
  await s.page.waitForFunction(() => window.blendface?.ready);
  await s.page.evaluate(() => window.blendface.ready);
  await openEditor();
  await select('cheekPuff');
  await s.page.locator('#edit-name').fill('puff');
  await s.page.click('#edit-rename');
  await s.page.waitForTimeout(600); // the edits are written a moment after the edit
  await s.page.reload();
  await s.page.waitForFunction(() => window.blendface?.ready);
  await s.page.evaluate(() => window.blendface.ready);
  await s.page.waitForFunction(() => window.blendface.names().includes('puff'), null, { timeout: 10000 });
  assert.match(await message(), /Restored your unsaved edits/);
  assert.match(await api(() => document.title), /^● /);
  await openEditor();
  // a stroke held down: saving is refused, the rig and its edits stay
  await select('puff');
  await setWeights({ puff: 1 });
  await setBrush('grab');
  const p = await api((i) => window.blendface.vertexScreen(i), CHEEK_LEFT);
  await s.page.mouse.move(p.x, p.y);
  await s.page.mouse.down();
  await s.page.mouse.move(p.x + 10, p.y);
  assert.equal(await api(() => window.blendface.edit.save('glb')), null);
  assert.match(await message(), /stroke is in progress.*edits are kept/);
  await s.page.mouse.up();
  assert.ok((await names()).includes('puff'));
  await s.page.setChecked('#sculpt-on', false);
  // back to the file as loaded, so later specs start clean
  while (await api(() => !document.getElementById('undo').disabled)) await s.page.click('#undo');
  await s.page.waitForTimeout(600);
});

test('the Ready Player Me avatar: a grab stroke on the head, then Save rig is validator-clean and keeps its skin and meshes', async () => {
  await s.page.setInputFiles('#rig-file', RPM);
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'rpm_avatar_arkit52_visemes.glb', null, { timeout: 60000 });
  await openEditor();
  await select('mouthSmileLeft');
  await setWeights({ mouthSmileLeft: 1 });
  const before = await delta('mouthSmileLeft');
  // a vertex the smile moves, on the head mesh, seen from the front
  const v = await api(() => { const d = window.blendface.shapeDelta('mouthSmileLeft'); let best = 0, bi = 0; for (let i = 0; i < d.length / 3; i++) { const m = Math.hypot(d[i * 3], d[i * 3 + 1], d[i * 3 + 2]); if (m > best) { best = m; bi = i; } } return bi; });
  await setBrush('grab', { radius: 25, symmetric: false });
  await stroke(v, 12, -12);
  await s.page.setChecked('#sculpt-on', false);
  const after = await delta('mouthSmileLeft');
  let n = 0;
  for (let i = 0; i < after.length / 3; i++) if (moved(after, before, i) > 0) n++;
  assert.ok(n > 0, 'the stroke moved vertices of the avatar');
  const bytes = await api(async () => Array.from(await window.blendface.edit.save('glb')));
  const val = await validateGltf(Uint8Array.from(bytes), 'avatar-edited.glb');
  assert.equal(val.errors, 0, val.messages.join('\n'));
  // the avatar's own file has 11 warnings (no tangents for a normal-mapped material, skinned meshes
  // under a parent node); the saved file keeps the file's structure and adds none
  const own = await validateGltf(readFileSync(RPM), 'avatar.glb');
  assert.equal(val.warnings, own.warnings, val.messages.join('\n'));
  assert.deepEqual(new Set(val.messages.map((m) => m.split(' ')[0])), new Set(own.messages.map((m) => m.split(' ')[0])));
  const json = JSON.parse(new TextDecoder().decode(Uint8Array.from(bytes).subarray(20, 20 + new DataView(Uint8Array.from(bytes).buffer).getUint32(12, true))));
  const orig = readFileSync(RPM);
  const oj = JSON.parse(new TextDecoder().decode(orig.subarray(20, 20 + orig.readUInt32LE(12))));
  assert.equal(json.skins?.length, oj.skins?.length);
  assert.equal(json.meshes.length, oj.meshes.length);
  assert.equal(json.materials.length, oj.materials.length);
});

test('targets transfer from another file with the same vertices; a file with other vertices is refused', async () => {
  // the avatar as edited (its sculpted smile) is the other file; the stroke is then undone here
  const bytes = Buffer.from(await api(async () => Array.from(await window.blendface.edit.bytes('glb'))));
  const sculpted = await delta('mouthSmileLeft');
  await s.page.keyboard.press('Control+z');
  const artist = await delta('mouthSmileLeft');
  assert.notDeepEqual(artist, sculpted);
  await clearMessage();
  await s.page.setInputFiles('#transfer-file', { name: 'avatar-edited.glb', mimeType: 'model/gltf-binary', buffer: bytes });
  await s.page.waitForFunction(() => /ready to copy targets from/.test(window.blendface.message()), null, { timeout: 60000 });
  await s.page.selectOption('#transfer-list', ['mouthSmileLeft']);
  await s.page.click('#transfer-go');
  assert.match(await message(), /Copied 1 target.*replaced: mouthSmileLeft/);
  const got = await delta('mouthSmileLeft');
  assert.ok(got.every((v, i) => Math.abs(v - sculpted[i]) <= 1e-6), 'the transferred target is the other file\'s');
  await s.page.keyboard.press('Control+z');
  assert.deepEqual(await delta('mouthSmileLeft'), artist);
  // the built-in face has other vertices
  const puff = await delta('cheekPuff');
  await clearMessage();
  await s.page.setInputFiles('#transfer-file', join(ROOT, 'public/generated/canonical-face.glb'));
  await s.page.waitForFunction(() => /ready to copy targets from/.test(window.blendface.message()), null, { timeout: 60000 });
  await s.page.selectOption('#transfer-list', ['cheekPuff']);
  await s.page.click('#transfer-go');
  assert.match(await message(), /differ in topology/);
  assert.deepEqual(await delta('cheekPuff'), puff, 'the refused transfer changed nothing');
});

test('on the avatar, mirror carries a Left target onto the artist\'s Right one closely; the split preview colours the face and goes away', async () => {
  await clearMessage();
  const artist = await delta('mouthSmileRight');
  await select('mouthSmileLeft');
  await s.page.click('#edit-mirror');
  assert.match(await message(), /Replaced "mouthSmileRight".*nearest mirrored vertex/);
  const ours = await delta('mouthSmileRight');
  let peak = 0, sum = 0, n = 0;
  for (let v = 0; v < ours.length / 3; v++) {
    const m = Math.hypot(artist[v * 3], artist[v * 3 + 1], artist[v * 3 + 2]);
    peak = Math.max(peak, m);
    if (m > 0) { sum += Math.hypot(ours[v * 3] - artist[v * 3], ours[v * 3 + 1] - artist[v * 3 + 1], ours[v * 3 + 2] - artist[v * 3 + 2]); n++; }
  }
  assert.ok(sum / n < 0.02 * peak, `mean difference ${(sum / n / peak).toFixed(4)} of the smile's peak motion`);
  await s.page.keyboard.press('Control+z');
  assert.deepEqual(await delta('mouthSmileRight'), artist);
  // the preview swaps in coloured geometry and puts the meshes' own back
  await s.page.locator('#edit-split-width').fill('0.02');
  await s.page.setChecked('#edit-split-preview', true);
  const coloured = await api(() => window.blendface.previewColours());
  assert.ok(coloured.left > 100 && coloured.right > 100, `left ${coloured.left}, right ${coloured.right}`);
  await s.page.setChecked('#edit-split-preview', false);
  assert.deepEqual(await api(() => window.blendface.previewColours()), { left: 0, right: 0 });
  // the avatar as edited, saved and opened again, evaluates the same (skinned, every mesh)
  await select('mouthSmileLeft');
  await s.page.click('#edit-mirror');
  const w = { mouthSmileLeft: 0.7, mouthSmileRight: 0.6, jawOpen: 0.4, eyeBlinkLeft: 0.5 };
  await setWeights(w);
  const before = await api(() => window.blendface.evaluated());
  const bytes = Buffer.from(await api(async () => Array.from(await window.blendface.edit.bytes('glb'))));
  await s.page.setInputFiles('#rig-file', { name: 'avatar-edited.glb', mimeType: 'model/gltf-binary', buffer: bytes });
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'avatar-edited.glb', null, { timeout: 60000 });
  await setWeights(w);
  const after = await api(() => window.blendface.evaluated());
  assert.equal(after.length, before.length);
  let worst = 0;
  for (let i = 0; i < after.length; i++) worst = Math.max(worst, Math.abs(after[i] - before[i]));
  assert.ok(worst <= 1e-5, `the reloaded avatar differs by ${worst}`);
});

for (const sample of readdirSync(KHRONOS).sort()) {
  test(`Khronos ${sample}: rename and duplicate a target, Save rig is validator-clean and reloads the same`, async () => {
    const dir = join(KHRONOS, sample);
    await s.page.setInputFiles('#rig-file', readdirSync(dir).filter((f) => !/\.md$/i.test(f)).map((f) => join(dir, f)));
    await s.page.waitForFunction((l) => window.blendface.rig()?.label === l, `${sample}.gltf`, { timeout: 30000 });
    await openEditor();
    const first = (await names())[0];
    await select(first);
    await s.page.click('#edit-duplicate');
    await select(first);
    await s.page.locator('#edit-name').fill('renamed');
    await s.page.click('#edit-rename');
    const n = await names();
    assert.ok(n.includes('renamed') && n.includes(`${first}Copy`), n.join(','));
    await setWeights(Object.fromEntries(n.map((x, i) => [x, 0.2 + 0.1 * (i % 5)])));
    const before = await api(() => window.blendface.evaluated());
    const bytes = await api(async () => Array.from(await window.blendface.edit.save('glb')));
    const val = await validateGltf(Uint8Array.from(bytes), `${sample}.glb`);
    assert.equal(val.errors, 0, val.messages.join('\n'));
    assert.equal(val.warnings, 0, val.messages.join('\n'));
    await s.page.setInputFiles('#rig-file', { name: `${sample}-edited.glb`, mimeType: 'model/gltf-binary', buffer: Buffer.from(bytes) });
    await s.page.waitForFunction((l) => window.blendface.rig()?.label === l, `${sample}-edited.glb`);
    assert.deepEqual(await names(), n);
    await setWeights(Object.fromEntries(n.map((x, i) => [x, 0.2 + 0.1 * (i % 5)])));
    const after = await api(() => window.blendface.evaluated());
    let worst = 0;
    for (let i = 0; i < after.length; i++) worst = Math.max(worst, Math.abs(after[i] - before[i]));
    assert.ok(worst <= 1e-5, `reloaded rig differs by ${worst}`);
  });
}

test('deleting every target is refused: a rig keeps at least one; the targets stay', async () => {
  const n = await names();
  await s.page.selectOption('#edit-list', n);
  await clearMessage();
  await s.page.click('#edit-delete');
  assert.match(await message(), /keeps at least one target/);
  assert.deepEqual(await names(), n);
});
