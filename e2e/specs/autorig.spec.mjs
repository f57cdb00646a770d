// Auto-rig as a user runs it: the Ready Player Me avatar with every target stripped goes through
// *Auto-rig…* (pick the file, the landmarks found on a render, Go), comes back as a 52-target rig
// the sliders drive, its eyes and teeth carried; its file and *Save rig* are validator-clean and
// nothing leaves the origin. Cancel and a broken file leave the current rig as it was; a head the
// network sees no face on gets the manual route. The quality against the artist's own targets is
// judged in the bench page with the bench's judge (bench/judges/autorig-judge.ts).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { openStudio, validateGltf } from '../harness.mjs';
import { bareHead, RPM } from '../../tests/support/bare-head.mjs';

let s;
before(async () => { s = await openStudio({ viewport: { width: 1280, height: 900 } }); });
after(async () => { await s.close(); });

const api = (fn, arg) => s.page.evaluate(fn, arg);
const status = () => api(() => ({ text: document.getElementById('autorig-status').textContent, kind: document.getElementById('autorig-status').dataset.kind }));
const rigLabel = () => api(() => window.blendface.rig()?.label);

/** The rigged file the dialog wrote ('rigged') or *Save rig*'s bytes ('saved'), carried out as base64. */
async function bytesOf(which) {
  const b64 = await s.page.evaluate(async (w) => {
    const bytes = w === 'rigged' ? window.blendface.autoRig.lastFile : await window.blendface.edit.bytes('glb');
    const url = await new Promise((resolve) => { const r = new FileReader(); r.onload = () => resolve(r.result); r.readAsDataURL(new Blob([bytes])); });
    return url.slice(url.indexOf(',') + 1);
  }, which);
  return Buffer.from(b64, 'base64');
}


/** A UV sphere as OBJ text: a head-sized ball with no face on it. */
function ballObj(n = 24) {
  const v = [], f = [];
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) {
    const th = (Math.PI * j) / n, ph = (2 * Math.PI * i) / n;
    v.push(`v ${(10 * Math.sin(th) * Math.cos(ph)).toFixed(4)} ${(12 * Math.cos(th)).toFixed(4)} ${(10 * Math.sin(th) * Math.sin(ph)).toFixed(4)}`);
  }
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) {
    const a = j * (n + 1) + i + 1, b = a + n + 1;
    f.push(`f ${a} ${b} ${a + 1}`, `f ${a + 1} ${b} ${b + 1}`);
  }
  return `${v.join('\n')}\n${f.join('\n')}\n`;
}

test('a broken head file is refused with a message and the current rig stays', async () => {
  const before = await rigLabel();
  await s.page.click('#auto-rig');
  await s.page.setInputFiles('#autorig-file', { name: 'broken.glb', mimeType: 'model/gltf-binary', buffer: Buffer.from('glTF\u0002\u0000\u0000\u0000garbage that is no GLB at all') });
  await s.page.waitForFunction(() => document.getElementById('autorig-status').dataset.kind === 'error');
  const st = await status();
  assert.match(st.text, /broken\.glb/);
  assert.match(st.text, /Nothing else was changed/);
  assert.equal(await api(() => document.getElementById('autorig-go').disabled), true);
  assert.equal(await rigLabel(), before);
});

test('a head with no face on it gets the manual route: eight named points clicked on the render', async () => {
  await s.page.setInputFiles('#autorig-file', { name: 'ball.obj', mimeType: 'text/plain', buffer: Buffer.from(ballObj()) });
  await s.page.waitForFunction(() => /Click: /.test(document.getElementById('autorig-status').textContent), null, { timeout: 120_000 });
  assert.match((await status()).text, /No face was found/);
  assert.match((await status()).text, /right eye, outer corner/);
  // eight clicks on the ball (the middle of the render), each asking for the next point
  const box = await s.page.locator('#autorig-view').boundingBox();
  const at = [[0.42, 0.42], [0.47, 0.42], [0.53, 0.42], [0.58, 0.42], [0.5, 0.5], [0.44, 0.58], [0.56, 0.58], [0.5, 0.66]];
  for (const [i, [x, y]] of at.entries()) {
    assert.equal(await api(() => document.getElementById('autorig-go').disabled), true, `Go is enabled before point ${i + 1}`);
    await s.page.mouse.click(box.x + x * box.width, box.y + y * box.height);
  }
  assert.match((await status()).text, /All points placed/);
  assert.equal(await api(() => document.getElementById('autorig-go').disabled), false);
});

test('the avatar stripped of its targets is auto-rigged through the dialog: 52 targets on its own meshes, eyes and teeth carried', async () => {
  const before = await rigLabel();
  await s.page.setInputFiles('#autorig-file', await bareHead());
  await s.page.waitForFunction(() => !document.getElementById('autorig-go').disabled || document.getElementById('autorig-status').dataset.kind === 'error', null, { timeout: 120_000 });
  const found = await status();
  assert.notEqual(found.kind, 'error', found.text);
  const on = Number(/(\d+) of 468 landmarks/.exec(found.text)?.[1]);
  assert.ok(on >= 420, `only ${on} of 468 landmarks on the head`);
  // Cancel straight after Go: nothing changes, Go is offered again
  await api(() => { document.getElementById('autorig-go').click(); document.getElementById('autorig-cancel').click(); });
  await s.page.waitForFunction(() => /Cancelled/.test(document.getElementById('autorig-status').textContent));
  assert.equal(await rigLabel(), before);
  assert.equal(await api(() => document.getElementById('autorig-go').disabled), false);
  // Go, watching the progress bar move
  const seen = api(() => new Promise((resolve) => {
    const p = document.getElementById('autorig-progress'), values = new Set();
    const tick = () => { if (!p.hidden) values.add(Math.round(p.value * 10)); if (window.blendface.rig()?.label === 'rpm-bare-rigged.glb') resolve([...values]); else requestAnimationFrame(tick); };
    tick();
  }));
  await s.page.click('#autorig-go');
  const progress = await seen;
  assert.ok(progress.length >= 3, `the progress bar showed only ${progress}`);
  await s.page.waitForFunction(() => document.querySelector('[data-target="jawOpen"] input'));
  assert.equal(await api(() => document.getElementById('autorig').hidden), true);
  const names = await api(() => window.blendface.names());
  assert.equal(names.length, 52);
  for (const n of ['jawOpen', 'eyeBlinkLeft', 'mouthSmileRight', 'tongueOut', 'cheekPuff']) assert.ok(names.includes(n), n);
  // every target but tongueOut and the gaze (the eyes turn, not the skin) moves the head; the back of the head and the weights' bounds hold
  const r = await api(() => {
    const rig = window.blendface.autoRig.last;
    const moves = Object.fromEntries(rig.template.shapes.filter((t) => t.knot === 1).map((t, _, all) => {
      const d = rig.deltas[rig.template.shapes.indexOf(t)];
      let m = 0;
      for (let i = 0; i < d.length; i += 3) m = Math.max(m, Math.hypot(d[i], d[i + 1], d[i + 2]));
      return [t.target, m / rig.report.size];
    }));
    const motion = (p, target) => {
      const d = p.deltas[rig.template.shapes.findIndex((t) => t.target === target && t.knot === 1)];
      let m = 0;
      for (let i = 0; i < d.length; i += 3) m = Math.max(m, Math.hypot(d[i], d[i + 1], d[i + 2]));
      return m / rig.report.size;
    };
    const teeth = rig.parts.filter((p) => /teeth/i.test(p.mesh.name)).map((p) => motion(p, 'jawOpen'));
    // the upper teeth stay when the jaw opens, the lower ones go with it: the share of teeth vertices that move
    const teethMoving = rig.parts.filter((p) => /teeth/i.test(p.mesh.name)).map((p) => {
      const d = p.deltas[rig.template.shapes.findIndex((t) => t.target === 'jawOpen' && t.knot === 1)];
      let k = 0;
      for (let i = 0; i < d.length; i += 3) if (Math.hypot(d[i], d[i + 1], d[i + 2]) > 1e-3 * rig.report.size) k++;
      return k / (d.length / 3);
    });
    const eyes = rig.parts.filter((p) => /eye/i.test(p.mesh.name)).map((p) => [motion(p, 'eyeLookUpLeft'), motion(p, 'eyeLookUpRight')]);
    const b = window.blendface;
    b.set('jawOpen', 2);
    return { moves, teeth, teethMoving, eyes, jaw: b.weights().jawOpen, fit: rig.report.fitRms / rig.report.size };
  });
  for (const [n, m] of Object.entries(r.moves)) if (n !== 'tongueOut' && !n.startsWith('eyeLook')) assert.ok(m > 0.004, `${n} moves the head only ${m} of its size`);
  assert.ok(r.teeth.length >= 1 && r.teeth.every((m) => m > 0.01), `the teeth do not follow jawOpen: ${r.teeth}`);
  assert.ok(r.teethMoving.every((f) => f > 0.2 && f < 0.8), `share of teeth vertices moving with jawOpen: ${r.teethMoving}`);
  // each eye turns with its own eyeLookUp and not with the other's
  assert.equal(r.eyes.length, 2);
  assert.ok(r.eyes.every(([l, rr]) => Math.max(l, rr) > 0.002 && Math.min(l, rr) === 0), `the eyes' motion at eyeLookUpLeft/Right: ${JSON.stringify(r.eyes)}`);
  assert.ok(r.eyes[0][0] > 0 !== r.eyes[1][0] > 0, 'eyeLookUpLeft turns exactly one eye');
  assert.equal(r.jaw, 1, 'weights stay within their bounds');
  assert.ok(r.fit < 0.005, `registration fit ${r.fit}`);
  // the rigged file and Save rig are validator-clean and open as the same rig
  const file = await bytesOf('rigged');
  const v = await validateGltf(file, 'rpm-bare-rigged.glb');
  assert.equal(v.errors, 0, v.messages.join('\n'));
  const saved = await bytesOf('saved');
  const w = await validateGltf(saved, 'saved.glb');
  assert.equal(w.errors, 0, w.messages.join('\n'));
  assert.deepEqual(s.offOrigin(), []);
  assert.deepEqual(s.errors, []);
});

test('the rigged avatar takes examples from the artist\'s own file: its visemes and extra shapes are examples (the ARKit ones and the still viseme_sil left out), their weights found, and Personalise makes the rig reproduce them better', async () => {
  assert.equal(await rigLabel(), 'rpm-bare-rigged.glb');
  await api(() => { document.getElementById('edit-panel').open = true; });
  await s.page.setInputFiles('#examples-file', RPM);
  const added = await (await s.page.waitForFunction(() => { const m = window.blendface.message(); return /Added|Examples from file:/.test(m) && m; }, null, { timeout: 60_000 })).jsonValue();
  // the file's 14 moving visemes and its mouthOpen and mouthSmile; its 52 ARKit targets and viseme_sil (all zeros) left out
  assert.match(added, /^Added 16 examples from "rpm_avatar_arkit52_visemes\.glb" \(mouthOpen, viseme_PP, (viseme_\w+, ){12}viseme_U, mouthSmile\); left out 53 named like this rig's targets or not moving/);
  const n0 = (await api(() => window.blendface.names())).length;
  await s.page.click('#personalise-go');
  const done = await (await s.page.waitForFunction(() => { const m = window.blendface.message(); return /^Personalised|^Personalise[: ]/.test(m) && m; }, null, { timeout: 120_000 })).jsonValue();
  assert.match(done, /^Personalised the targets from 16 examples in/);
  const note = await s.page.locator('#personalise-note').textContent();
  const fits = [...note.matchAll(/(\w+): the rig's error (\d+)% → (\d+)%/g)].map((m) => ({ name: m[1], before: Number(m[2]), after: Number(m[3]) }));
  assert.equal(fits.length, 16, note);
  // every example is reproduced at least as well as before, most clearly better
  assert.ok(fits.every((f) => f.after <= f.before), note);
  const mean = (k) => fits.reduce((t, f) => t + f[k], 0) / fits.length;
  console.log(`examples from the artist's file: the rig's error ${mean('before').toFixed(1)}% → ${mean('after').toFixed(1)}% on average over ${fits.length} (${fits.map((f) => `${f.name} ${f.before}→${f.after}`).join(', ')})`);
  assert.ok(mean('after') < 0.8 * mean('before'), `mean error ${mean('before')}% → ${mean('after')}%`);
  // the examples stay, with the weights found; one undo each takes the rig back to the rigged file
  const ex = await api(() => window.blendface.rig().targets.find((t) => t.name === 'viseme_aa').example);
  assert.ok(ex.jawOpen > 0.1, `viseme_aa found at ${JSON.stringify(ex)}`);
  assert.equal((await api(() => window.blendface.names())).length, n0);
  await s.page.keyboard.press('Control+z');
  await s.page.keyboard.press('Control+z');
  assert.equal((await api(() => window.blendface.names())).length, 52);
});

test('against the artist\'s own targets the transfer beats the naive copy and the do-nothing rig; lids close, the jaw opens, smiles rise, personalisation helps', async () => {
  const page = await s.context.newPage();
  try {
    await page.goto(new URL('bench.html?suite=none', s.page.url()).href);
    await page.waitForFunction(() => window.benchResults || window.benchError, null, { timeout: 120_000 });
    const bare = readFileSync(await bareHead()).toString('base64'), artist = readFileSync(RPM).toString('base64');
    const r = await page.evaluate(([b, a]) => window.runAutoRig(b, a, false), [bare, artist]);
    const j = r.judge, p = r.personalise;
    assert.ok(j.targets.length >= 50, `${j.targets.length} targets judged`);
    // do nothing scores 1 on every target
    assert.ok(j.transferMedian < 0.85, `transfer error median ${j.transferMedian}`);
    assert.ok(j.transferMedian <= j.naiveMedian, `transfer ${j.transferMedian} vs naive ${j.naiveMedian}`);
    assert.ok(j.blinkGapFrac <= 0.1, `lid gap at eyeBlink = 1: ${j.blinkGapFrac} of open`);
    assert.equal(j.lidInsideEye, 0);
    // the issue's band (seen 0.89; 0.47 with the 16° jaw)
    assert.ok(j.jawRatio >= 0.6 && j.jawRatio <= 1.6, `jaw opening ${j.jawRatio}× the artist's`);
    // jawOpen + mouthClose: the lips meet again (seen −0.04 of the opening, a slight press; −0.19
    // without the ties across the slit, −0.10 with them but mouthClose transferred alone)
    assert.ok(Math.abs(j.lipsLeftOpen) <= 0.1, `at jawOpen = mouthClose = 1, ${j.lipsLeftOpen} of the opening is left`);
    assert.ok(j.smileLift.every((x) => x > 0.01), `smile lifts ${j.smileLift}`);
    assert.ok(j.backMoveFrac < 1e-3, `the back of the head moves ${j.backMoveFrac} of the size`);
    assert.ok(j.fitRmsFrac < 0.005, `fit ${j.fitRmsFrac}`);
    assert.ok(p.mirrored && p.paired > 0.95, `the avatar's head is symmetric: ${p.paired} of its vertices paired`);
    // seen 0.61 of the transferred error (0.73 without the examples' mirror images, 0.75 with neither addition)
    assert.ok(p.personalisedMedian < 0.7 * p.transferMedian, `personalised ${p.personalisedMedian} vs transferred ${p.transferMedian}`);
    assert.ok(p.heldOutPersonalised < p.heldOutTransfer, `held-out poses: personalised ${p.heldOutPersonalised} vs transferred ${p.heldOutTransfer}`);
    // the same poses as example targets in the rig editor, on the rigged file as a studio rig (seen 0.59)
    const e = r.editorRoute;
    assert.ok(e.mirrored && e.personalisedMedian < 0.7 * e.transferMedian, `editor route: personalised ${e.personalisedMedian} vs transferred ${e.transferMedian}`);
    assert.ok(Math.abs(e.transferMedian - j.transferMedian) < 0.01, `the editor route's transferred error ${e.transferMedian} is the judge's ${j.transferMedian}`);
  } finally {
    await page.close();
  }
});

test('a head with shapes of its own keeps them, and can personalise its targets from them', async () => {
  await s.page.click('#auto-rig');
  await s.page.setInputFiles('#autorig-file', await bareHead(RPM, /^viseme_/));
  await s.page.waitForFunction(() => !document.getElementById('autorig-go').disabled, null, { timeout: 120_000 });
  const row = await api(() => ({ hidden: document.querySelector('label[for="autorig-personalise"]').hidden, text: document.querySelector('label[for="autorig-personalise"]').textContent, checked: document.getElementById('autorig-personalise').checked }));
  assert.equal(row.hidden, false);
  assert.match(row.text, /15 shapes/);
  // visemes are not target names: their weights would be guessed, so it is offered, not on by default
  assert.equal(row.checked, false);
  await s.page.check('#autorig-personalise');
  await s.page.click('#autorig-go');
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'rpm-visemes-rigged.glb' && document.querySelector('[data-target="viseme_aa"] input'), null, { timeout: 120_000 });
  const r = await api(() => {
    const rig = window.blendface.autoRig.last, names = window.blendface.names();
    const differs = rig.personalised.deltas.some((d, k) => d.some((v, i) => Math.abs(v - rig.deltas[k][i]) > 1e-4 * rig.report.size));
    return { names, differs, weights: Object.fromEntries(rig.personalised.weights.map((w, i) => [rig.personalised.examples[i], Object.keys(w).length])), status: document.getElementById('autorig-status').textContent };
  });
  assert.equal(r.names.filter((n) => n.startsWith('viseme_')).length, 15, 'the file\'s visemes are kept');
  assert.equal(r.names.length, 52 + 15);
  assert.ok(r.differs, 'personalisation changed the targets');
  // the visemes' weights are found, not given: their mirror images would add nothing
  assert.match(r.status, /personalised from 15 shapes\./);
  // viseme_sil is the rest face (no weights); every other viseme is explained by some targets
  assert.equal(r.weights.viseme_sil, 0);
  assert.ok(Object.entries(r.weights).every(([n, k]) => n === 'viseme_sil' || k >= 1), `targets explaining each viseme: ${JSON.stringify(r.weights)}`);
  const saved = await bytesOf('saved');
  const v = await validateGltf(saved, 'saved.glb');
  assert.equal(v.errors, 0, v.messages.join('\n'));
});

test('a head that is Z-up and in centimetres is found and rigged the same way', async () => {
  await s.page.click('#auto-rig');
  await s.page.setInputFiles('#autorig-file', await bareHead(RPM, null, { zUp: true, scale: 100 }));
  await s.page.waitForFunction(() => !document.getElementById('autorig-go').disabled || document.getElementById('autorig-status').dataset.kind === 'error', null, { timeout: 120_000 });
  const found = await status();
  assert.notEqual(found.kind, 'error', found.text);
  assert.ok(Number(/(\d+) of 468 landmarks/.exec(found.text)?.[1]) >= 420, found.text);
  await s.page.click('#autorig-go');
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'rpm-turned-rigged.glb' && document.querySelector('[data-target="jawOpen"] input'), null, { timeout: 120_000 });
  const r = await api(() => {
    const rig = window.blendface.autoRig.last;
    const k = rig.template.shapes.findIndex((t) => t.target === 'jawOpen' && t.knot === 1), d = rig.deltas[k];
    // the chin goes down the file's up axis (+Z here) and not sideways
    let down = 0, most = 0;
    for (let i = 0; i < d.length; i += 3) { const m = Math.hypot(d[i], d[i + 1], d[i + 2]); if (m > most) { most = m; down = -d[i + 2] / m; } }
    return { size: rig.report.size, fit: rig.report.fitRms / rig.report.size, jaw: most / rig.report.size, down };
  });
  // the avatar's face is about 0.25 m across; here in centimetres
  assert.ok(r.size > 15 && r.size < 40, `face size ${r.size}`);
  assert.ok(r.fit < 0.005, `fit ${r.fit}`);
  assert.ok(r.jaw > 0.05, `jawOpen moves the chin ${r.jaw} of the size`);
  assert.ok(r.down > 0.5, `the chin's motion points ${r.down} down the file's up axis`);
});

test('a head in two primitives, with a hole and a non-manifold edge, is rigged on both: the seam moves as one, the file stays valid', async () => {
  await s.page.click('#auto-rig');
  await s.page.setInputFiles('#autorig-file', await bareHead(RPM, null, { rough: true }));
  await s.page.waitForFunction(() => !document.getElementById('autorig-go').disabled || document.getElementById('autorig-status').dataset.kind === 'error', null, { timeout: 120_000 });
  const found = await status();
  assert.notEqual(found.kind, 'error', found.text);
  await s.page.click('#autorig-go');
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'rpm-rough-rigged.glb' && document.querySelector('[data-target="jawOpen"] input'), null, { timeout: 120_000 });
  const r = await api(() => {
    const rig = window.blendface.autoRig.last, head = rig.head, P = head.positions;
    const k = rig.template.shapes.findIndex((t) => t.target === 'jawOpen' && t.knot === 1), d = rig.deltas[k];
    // each primitive's share of the jaw's motion, and the seam: vertices of one primitive that sit
    // on a vertex of the other move alike
    const counts = head.primitives.map((p) => p.mesh.geometry.attributes.position.count);
    const moved = counts.map((c, j) => { const o = counts.slice(0, j).reduce((a, b) => a + b, 0); let m = 0; for (let i = o; i < o + c; i++) m = Math.max(m, Math.hypot(d[i * 3], d[i * 3 + 1], d[i * 3 + 2])); return m / rig.report.size; });
    const key = (i) => [0, 1, 2].map((a) => Math.round(P[i * 3 + a] * 1e5)).join(',');
    const first = new Map();
    for (let i = 0; i < counts[0]; i++) first.set(key(i), i);
    let twins = 0, worst = 0;
    for (let i = counts[0]; i < counts[0] + counts[1]; i++) {
      const j = first.get(key(i));
      if (j === undefined) continue;
      twins++;
      worst = Math.max(worst, Math.hypot(d[i * 3] - d[j * 3], d[i * 3 + 1] - d[j * 3 + 1], d[i * 3 + 2] - d[j * 3 + 2]) / rig.report.size);
    }
    return { primitives: counts.length, moved, twins, worst, fit: rig.report.fitRms / rig.report.size };
  });
  assert.equal(r.primitives, 2);
  assert.ok(r.moved.every((m) => m > 0.05), `jawOpen moves each primitive ${r.moved} of the size`);
  assert.ok(r.twins > 10, `${r.twins} seam vertices`);
  assert.ok(r.worst < 1e-4, `the seam opens by ${r.worst} of the size`);
  assert.ok(r.fit < 0.005, `fit ${r.fit}`);
  const v = await validateGltf(await bytesOf('rigged'), 'rpm-rough-rigged.glb');
  assert.equal(v.errors, 0, v.messages.join('\n'));
  assert.deepEqual(s.errors, []);
});
