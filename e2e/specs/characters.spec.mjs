// Bring your own character, through the UI: the Ready Player Me avatar (skinned, full body) and
// files made from it and from the built-in face (posed away from the bind pose, an empty jawOpen,
// separate face/eye nodes, 3 of the 52 ARKit targets, a STEP animation). Head pose on the head,
// pins on the drawn surface, framing, the file's own animations as takes, empty and missing
// targets reported, which targets drags use.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { openStudio, DATA } from '../harness.mjs';
import { RPM, FACE, posedAvatar, emptyTargetAvatar, separateNodesHead, faceWithTargets, stepAnimatedFace } from '../fixtures/characters.mjs';

let s;
before(async () => { s = await openStudio(); });
after(async () => { await s.close(); });

const api = (fn, arg) => s.page.evaluate(fn, arg);
async function open(path) {
  const name = path.split('/').pop();
  await s.page.setInputFiles('#rig-file', path);
  await s.page.waitForFunction((n) => window.blendface.rig()?.label === n, name, { timeout: 30_000 });
}
const quatY = (deg) => [0, Math.sin((deg * Math.PI) / 360), 0, Math.cos((deg * Math.PI) / 360)];
const maxDiff = (a, b) => a.reduce((m, v, i) => Math.max(m, Math.abs(v - b[i])), 0);

async function download(selector) {
  const [d] = await Promise.all([s.page.waitForEvent('download'), s.page.click(selector)]);
  return readFileSync(await d.path());
}

test('avatar: a tracked 10° yaw turns the head bone, not the body; glasses and beanie go with it', async () => {
  await open(RPM);
  assert.deepEqual(await api(() => window.blendface.headInfo().nodes), ['Head']);
  const before = await api(() => ({ feet: window.blendface.drawn('Wolf3D_Outfit_Footwear'), head: window.blendface.drawn('Wolf3D_Head'), glasses: window.blendface.drawn('Wolf3D_Glasses') }));
  await api((q) => window.blendface.setHead(q), quatY(10));
  const after = await api(() => ({ feet: window.blendface.drawn('Wolf3D_Outfit_Footwear'), head: window.blendface.drawn('Wolf3D_Head'), glasses: window.blendface.drawn('Wolf3D_Glasses') }));
  assert.ok(maxDiff(before.feet, after.feet) < 1e-3, `feet moved ${maxDiff(before.feet, after.feet)} m`);
  assert.ok(maxDiff(before.head, after.head) > 0.01, `head moved ${maxDiff(before.head, after.head)} m`);
  assert.ok(maxDiff(before.glasses, after.glasses) > 0.01, 'the glasses follow the head');
  // the core's skinned evaluation is what three.js draws
  assert.ok((await api(() => window.blendface.compareWithThree())) < 1e-5);
  // a neck share moves the neck bone too: the head ends at the same turn
  await s.page.locator('#neck-share').fill('0.3');
  assert.ok((await api(() => window.blendface.compareWithThree())) < 1e-5);
  await s.page.locator('#neck-share').fill('0');
  await api(() => window.blendface.setHead([0, 0, 0, 1]));
});

test('avatar: an exported take with head motion plays in three.js AnimationMixer exactly as in the studio', async () => {
  await open(RPM);
  const times = Array.from({ length: 30 }, (_, i) => i / 30);
  const id = await api((t) => window.blendface.addTake({
    name: 'turning', names: ['jawOpen', 'eyeBlinkLeft', 'mouthSmileRight'], times: t,
    rows: t.map((x) => [Math.sin(x * 3) ** 2, x, 1 - x]),
    rotation: t.map((x) => { const a = 0.35 * Math.sin(x * 4); return [0.1 * Math.sin(a), Math.sin(a), 0, Math.cos(a)].map((v, i, q) => v / Math.hypot(...q)); }),
  }), times);
  const bytes = await download('#export-glb');
  const r = await api(([b, i]) => window.blendface.playbackCheck(b, i, [0, 7, 15, 22, 29]), [[...bytes], id]);
  assert.ok(!r.error, r.error);
  assert.ok(r.channels.includes('Head.quaternion'), r.channels.join());
  assert.ok(!r.channels.some((c) => /^(Armature|Hips)\./.test(c)), 'nothing on the armature root');
  assert.ok(r.moved > 0.05, `the take moves the face (${r.moved})`);
  console.log(`three.js AnimationMixer playback vs studio: worst ${r.worst.toExponential(2)} of the face size (the take moves it ${r.moved.toFixed(3)})`);
  assert.ok(r.worst <= 1e-4, `three.js playback differs by ${r.worst} of the face size`);
  // and the file's own animation comes back as a take when it is opened again
  const n0 = (await api(() => window.blendface.takes())).length;
  await s.page.setInputFiles('#rig-file', { name: 'turning.glb', mimeType: 'model/gltf-binary', buffer: bytes });
  await s.page.waitForFunction((n) => window.blendface.takes().length > n, n0);
  const t = (await api(() => window.blendface.takes())).at(-1);
  assert.equal(t.name, 'turning');
  const c0 = await api((i) => window.blendface.takeCurve(i, 'jawOpen'), id);
  const c1 = await api((i) => window.blendface.takeCurve(i, 'jawOpen'), t.id);
  assert.equal(c1.times.length, c0.times.length);
  assert.ok(maxDiff(c0.values, c1.values) < 1e-5, 'weights round-trip');
  const h0 = await api((i) => window.blendface.takeHead(i, 15), id), h1 = await api((i) => window.blendface.takeHead(i, 15), t.id);
  assert.ok(Math.abs(Math.abs(h0.reduce((a, v, k) => a + v * h1[k], 0)) - 1) < 1e-5, `head rotation round-trips: ${h0} vs ${h1}`);
});

test('avatar: with a neck share and head translation on, an exported take still plays back in three.js as in the studio', async () => {
  await open(RPM);
  await s.page.locator('#neck-share').fill('0.3');
  await s.page.check('#head-translate');
  const times = Array.from({ length: 20 }, (_, i) => i / 20);
  // the head turns and moves (translation in rig units, as a recording would carry it)
  const id = await api((t) => window.blendface.addTake({
    name: 'lean', names: ['jawOpen'], times: t, rows: t.map((x) => [x]),
    rotation: t.map((x) => { const a = 0.3 * Math.sin(x * 5); return [0, Math.sin(a), 0, Math.cos(a)]; }),
    translation: t.map((x) => [0.02 * x, 0.01 * Math.sin(x * 3), 0]),
  }), times);
  const bytes = await download('#export-glb');
  const r = await api(([b, i]) => window.blendface.playbackCheck(b, i, [0, 6, 13, 19]), [[...bytes], id]);
  assert.ok(!r.error, r.error);
  assert.ok(r.channels.includes('Neck.quaternion') && r.channels.includes('Head.quaternion') && r.channels.includes('Head.position'), r.channels.join());
  assert.ok(r.worst <= 1e-4, `three.js playback differs by ${r.worst} of the face size`);
  await s.page.locator('#neck-share').fill('0');
  await s.page.uncheck('#head-translate');
});

test('separate face and eye nodes: the head turns as one, about the face, eyes stay in their sockets', async () => {
  await open(await separateNodesHead());
  const info = await api(() => window.blendface.headInfo());
  assert.deepEqual(info.nodes, ['HeadGroup']);
  const d = (m) => { const f = m.face, e = m.inner; return Math.hypot(f[0] - e[0], f[1] - e[1], f[2] - e[2]); };
  const grab = () => api(() => ({ face: window.blendface.drawn('FaceNode') ?? window.blendface.drawn('Face'), inner: window.blendface.drawn('InnerNode') ?? window.blendface.drawn('Inner') }));
  const m0 = await grab();
  await api((q) => window.blendface.setHead(q), quatY(25));
  const m1 = await grab();
  assert.ok(Math.abs(d(m0) - d(m1)) <= 1e-4, `eye-to-face distance changed by ${Math.abs(d(m0) - d(m1))}`);
  // it turned about the face, not the group's far origin: the face's centre barely moves
  const centre = (p) => [0, 1, 2].map((a) => p.filter((_, i) => i % 3 === a).reduce((x, y) => x + y, 0) / (p.length / 3));
  const c0 = centre(m0.face), c1 = centre(m1.face);
  assert.ok(Math.hypot(c0[0] - c1[0], c0[1] - c1[1], c0[2] - c1[2]) < 0.01, 'turns about the face centre');
  assert.ok(maxDiff(m0.face, m1.face) > 0.01, 'the face turned');
  await api(() => window.blendface.setHead([0, 0, 0, 1]));
});

test('separate nodes: an exported head turn plays back in three.js with the eyes in place (rotation and pivot translation on the group)', async () => {
  const times = Array.from({ length: 20 }, (_, i) => i / 20);
  const id = await api((t) => window.blendface.addTake({ name: 'nod', names: ['jawOpen'], times: t, rows: t.map((x) => [x]), rotation: t.map((x) => { const a = 0.3 * Math.sin(x * 5); return [Math.sin(a), 0.3 * Math.sin(a), 0, Math.cos(a)].map((v, i, q) => v / Math.hypot(...q)); }) }), times);
  const bytes = await download('#export-glb');
  const r = await api(([b, i]) => window.blendface.playbackCheck(b, i, [0, 5, 10, 19]), [[...bytes], id]);
  assert.ok(!r.error, r.error);
  assert.ok(r.channels.includes('HeadGroup.quaternion') && r.channels.includes('HeadGroup.position'), r.channels.join());
  assert.ok(r.worst <= 1e-4, `three.js playback differs by ${r.worst} of the face size`);
  assert.ok(r.moved > 0.05);
});

test('CUBICSPLINE exports come back as takes with the same values at every frame', async () => {
  await open(FACE);
  const times = Array.from({ length: 40 }, (_, i) => i / 30);
  const id = await api((t) => window.blendface.addTake({ name: 'cubic', names: ['jawOpen', 'mouthSmileLeft'], times: t, rows: t.map((x) => [0.5 + 0.5 * Math.sin(x * 4), x / 2]) }), times);
  await s.page.selectOption('#interpolation', 'CUBICSPLINE');
  const bytes = await download('#export-glb');
  await s.page.selectOption('#interpolation', 'LINEAR');
  const n0 = (await api(() => window.blendface.takes())).length;
  await s.page.setInputFiles('#rig-file', { name: 'cubic.glb', mimeType: 'model/gltf-binary', buffer: bytes });
  await s.page.waitForFunction((n) => window.blendface.takes().length > n, n0);
  const t = (await api(() => window.blendface.takes())).at(-1);
  const orig = await api((i) => window.blendface.takeCurve(i, 'jawOpen'), id);
  const back = await api((i) => window.blendface.takeCurve(i, 'jawOpen'), t.id);
  assert.ok(back.times.length > orig.times.length, 'sampled between the keys');
  let worst = 0;
  for (let f = 0; f < orig.times.length; f++) {
    const j = back.times.findIndex((x) => Math.abs(x - orig.times[f]) < 1e-6);
    assert.ok(j >= 0, `frame time ${orig.times[f]} kept`);
    worst = Math.max(worst, Math.abs(back.values[j] - orig.values[f]));
  }
  assert.ok(worst < 1e-5, `CUBICSPLINE keys come back within ${worst}`);
});

test('a Live Link Face take through Import CSV and Export CSV keeps its timecodes and eye angles', async () => {
  const csv = join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv');
  const n0 = (await api(() => window.blendface.takes())).length;
  await s.page.setInputFiles('#csv-file', csv);
  await s.page.waitForFunction((n) => window.blendface.takes().length > n, n0);
  const out = (await download('#export-csv')).toString('utf8').trim().split('\n');
  const src = readFileSync(csv, 'utf8').trim().split('\n');
  const header = src[0].split(',');
  assert.deepEqual(out[0].split(','), header);
  const first = out[1].split(','), orig = src[1].split(',');
  assert.equal(first[0], orig[0], 'start timecode kept');
  for (const c of ['LeftEyeYaw', 'RightEyePitch', 'JawOpen', 'HeadYaw']) {
    const k = header.indexOf(c);
    assert.ok(Math.abs(Number(first[k]) - Number(orig[k])) <= 1e-6, `${c}: ${first[k]} vs ${orig[k]}`);
  }
});

test('a posed skinned rig: a click pins the drawn surface (≤ 1 px) and a drag moves it', async () => {
  await open(await posedAvatar());
  await api(() => window.blendface.renderNow());
  // a lower-lip vertex the jaw moves, as drawn
  const v = await api(() => {
    const b = window.blendface;
    const r = b.rig();
    // pick the vertex jawOpen moves most among the face's, by trying it
    b.set('jawOpen', 0);
    const p0 = b.drawn('Wolf3D_Head');
    b.set('jawOpen', 1);
    const p1 = b.drawn('Wolf3D_Head');
    b.set('jawOpen', 0);
    let best = 0, bi = 0;
    for (let i = 0; i < p0.length / 3; i++) { const d = Math.hypot(p1[i * 3] - p0[i * 3], p1[i * 3 + 1] - p0[i * 3 + 1], p1[i * 3 + 2] - p0[i * 3 + 2]); if (d > best) { best = d; bi = i; } }
    return { i: bi, vertices: r.vertices };
  });
  const offset = await api(() => window.blendface.meshOffset('Wolf3D_Head'));
  const at = await api(([i]) => window.blendface.vertexScreen(i), [v.i + offset]);
  await s.page.mouse.click(at.x, at.y);
  assert.equal(await api(() => window.blendface.pinCount()), 1);
  const pin = await api(() => window.blendface.pinScreen(0));
  console.log(`posed rig: pin ${Math.hypot(pin.x - at.x, pin.y - at.y).toFixed(3)} px from the click`);
  assert.ok(Math.hypot(pin.x - at.x, pin.y - at.y) <= 1, `pin ${JSON.stringify(pin)} vs click ${JSON.stringify(at)}`);
  // drag the pin down: the mouth opens
  await s.page.mouse.move(pin.x, pin.y);
  await s.page.mouse.down();
  for (let k = 1; k <= 8; k++) await s.page.mouse.move(pin.x, pin.y + k * 3);
  await s.page.mouse.up();
  const w = await api(() => window.blendface.weights());
  const moved = Object.entries(w).filter(([, x]) => x > 0.01);
  assert.ok(moved.length > 0, 'the drag moved some weight');
  assert.ok(moved.every(([n]) => !/viseme/.test(n)), `drags leave visemes alone on an ARKit rig: ${moved.map(([n]) => n)}`);
  const after = await api(() => window.blendface.pinScreen(0));
  assert.ok(after.y - pin.y > 10, `the pin followed the pointer down (${after.y - pin.y} px)`);
  // drags restricted to the jaw: the same drag moves jaw targets only
  await api(() => { const b = window.blendface; b.setAll(b.names().map(() => 0)); });
  await s.page.selectOption('#drag-set', 'region:jaw');
  const p2 = await api(() => window.blendface.pinScreen(0));
  await s.page.mouse.move(p2.x, p2.y);
  await s.page.mouse.down();
  for (let k = 1; k <= 8; k++) await s.page.mouse.move(p2.x, p2.y + k * 3);
  await s.page.mouse.up();
  const wj = Object.entries(await api(() => window.blendface.weights())).filter(([, x]) => x > 1e-4).map(([n]) => n);
  assert.ok(wj.length > 0 && wj.every((n) => /^jaw/.test(n)), `jaw only: ${wj}`);
  await s.page.selectOption('#drag-set', 'default');
  await s.page.click('#clear-pins');
});

test('framing: the face fills the view on load and on Frame; Whole body shows the feet', async () => {
  await open(RPM);
  const faceHeight = () => api(() => {
    const b = window.blendface, f = b.framing().face;
    const top = b.rootToScreen([(f[0] + f[3]) / 2, f[4], (f[2] + f[5]) / 2]), bottom = b.rootToScreen([(f[0] + f[3]) / 2, f[1], (f[2] + f[5]) / 2]);
    return (bottom.y - top.y) / document.getElementById('canvas').clientHeight;
  });
  assert.ok((await faceHeight()) > 0.4, `face is ${await faceHeight()} of the view`);
  await s.page.click('#whole-body');
  const feet = await api(() => { const b = window.blendface, p = b.drawn('Wolf3D_Outfit_Footwear'); return b.rootToScreen([p[0], p[1], p[2]]); });
  const box = await s.page.locator('#canvas').boundingBox();
  assert.ok(feet.y < box.y + box.height && feet.y > box.y, 'the feet are in view');
  assert.ok((await faceHeight()) < 0.2);
  await s.page.click('#whole-body');
  await s.page.click('#frame');
  assert.ok((await faceHeight()) > 0.4);
});

test('an empty jawOpen is greyed, left out of drags, and its stand-in can be accepted', async () => {
  await open(await emptyTargetAvatar('jawOpen'));
  assert.deepEqual((await api(() => window.blendface.emptyTargets())).sort(), ['jawOpen', 'viseme_sil']);
  assert.equal(await s.page.locator('[data-target="jawOpen"][data-empty]').count(), 1);
  const text = await s.page.locator('#rig-panel').innerText();
  assert.match(text, /51 of the 52 ARKit targets/);
  assert.match(text, /empty.*jawOpen/s);
  assert.match(text, /cannot drive: jawOpen/);
  // a take's jawOpen reaches nothing until the stand-in is accepted, then drives mouthOpen
  const id = await api(() => window.blendface.addTake({ name: 'talk', names: ['jawOpen'], times: [0, 0.5, 1], rows: [[0], [0.8], [0.2]] }));
  await api(() => window.blendface.seek(0.5));
  assert.equal(await api(() => window.blendface.weights().mouthOpen), 0);
  await s.page.click('.rig-standin[data-stand-in="jawOpen"]');
  await api(() => window.blendface.seek(0.5));
  assert.ok(Math.abs((await api(() => window.blendface.weights().mouthOpen)) - 0.8) < 1e-6);
  assert.match(await s.page.locator('#rig-panel').innerText(), /mouthOpen stands in for jawOpen/);
  void id;
  // a drag on the lower lip never uses the empty target
  await api(() => { const b = window.blendface; b.setAll(b.names().map(() => 0)); });
  const lip = await api(() => window.blendface.vertexScreen(window.blendface.meshOffset('Wolf3D_Head') + 1500));
  await s.page.mouse.click(lip.x, lip.y);
  if ((await api(() => window.blendface.pinCount())) === 1) {
    const p = await api(() => window.blendface.pinScreen(0));
    await s.page.mouse.move(p.x, p.y);
    await s.page.mouse.down();
    for (let k = 1; k <= 6; k++) await s.page.mouse.move(p.x + k, p.y + k * 3);
    await s.page.mouse.up();
    const w = await api(() => window.blendface.weights());
    assert.equal(w.jawOpen, 0);
    assert.ok(Object.values(w).some((x) => x > 0.01), 'the drag moved other targets');
  }
  await s.page.click('#clear-pins');
});

test('a rig with 3 of the 52 ARKit targets says what the camera and takes cannot drive', async () => {
  await open(await faceWithTargets());
  const text = await s.page.locator('#rig-panel').innerText();
  assert.match(text, /3 of the 52 ARKit targets/);
  assert.match(text, /Missing: .*mouthSmileLeft/s);
  // the panel is readable as it is: it is not a small scroll box
  const box = await s.page.locator('#rig-panel').boundingBox();
  assert.ok(box.height > 80, `rig panel ${box.height} px tall`);
});

test('a STEP animation becomes a take that holds each key until the next', async () => {
  const n0 = (await api(() => window.blendface.takes())).length;
  await open(await stepAnimatedFace());
  await s.page.waitForFunction((n) => window.blendface.takes().length > n, n0);
  const t = (await api(() => window.blendface.takes())).at(-1);
  assert.equal(t.name, 'Steps');
  await s.page.click(`li[data-take-id="${t.id}"] .take-info`);
  for (const [time, want] of [[0.25, 0], [0.49, 0], [0.51, 1], [0.99, 1], [1, 0.25]]) {
    await api((x) => window.blendface.seek(x), time);
    const w = await api(() => window.blendface.weights().jawOpen);
    assert.ok(Math.abs(w - want) < 1e-4, `jawOpen at ${time}: ${w}, want ${want}`);
  }
});

test('a file with several animations asks once, then imports them all', async () => {
  await open(FACE);
  const ids = [];
  for (const name of ['one', 'two']) ids.push(await api((n) => window.blendface.addTake({ name: n, names: ['jawOpen'], times: [0, 1], rows: [[0], [n === 'one' ? 1 : 0.5]] }), name));
  await s.page.check('#export-all');
  const bytes = await download('#export-glb');
  await s.page.uncheck('#export-all');
  const n0 = (await api(() => window.blendface.takes())).length;
  await s.page.setInputFiles('#rig-file', { name: 'two-takes.glb', mimeType: 'model/gltf-binary', buffer: bytes });
  await s.page.waitForSelector('#message[data-kind=ask]');
  assert.match(await api(() => window.blendface.message()), /animations/);
  await s.page.click('.message-choices button:text("Import")');
  await s.page.waitForFunction((n) => window.blendface.takes().length >= n + 2, n0);
  // the redo button follows the history: a fresh rig has nothing to redo
  assert.equal(await s.page.locator('#redo').isDisabled(), true);
});

test('nothing left the origin', () => {
  assert.deepEqual(s.offOrigin(), []);
  assert.deepEqual(s.errors, []);
});
