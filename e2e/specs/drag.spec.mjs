// Direct manipulation with real mouse moves on the built-in face: pins, drags, mirror, undo.
import { test, before, after, beforeEach } from 'node:test';
import assert from 'node:assert/strict';
import { openStudio } from '../harness.mjs';

const MOUTH_CORNER_LEFT = 291; // subject's left (viewer's right)
const CHIN = 152;
let s;
before(async () => { s = await openStudio(); });
after(async () => { await s.close(); });
beforeEach(async () => {
  await s.page.click('#clear-pins');
  await s.page.click('button.reset-all');
});

const screen = (i) => s.page.evaluate((i) => window.blendface.vertexScreen(i), i);
const weights = () => s.page.evaluate(() => window.blendface.weights());

async function drag(from, dx, dy, steps = 12) {
  await s.page.mouse.move(from.x, from.y);
  await s.page.mouse.down();
  for (let k = 1; k <= steps; k++) await s.page.mouse.move(from.x + (dx * k) / steps, from.y + (dy * k) / steps);
  await s.page.mouse.up();
  return { x: from.x + dx, y: from.y + dy };
}

/** In-plane distance (rig units) between pin k and a page point. */
async function pinMiss(k, to, vertex) {
  return s.page.evaluate(({ k, to, vertex }) => {
    const b = window.blendface;
    const p = b.rootToScreen(b.pinPosition(k));
    return Math.hypot(p.x - to.x, p.y - to.y) * b.unitsPerPixel(vertex);
  }, { k, to, vertex });
}

test('dragging the left mouth corner up and outward smiles on that side only', async () => {
  const c = await screen(MOUTH_CORNER_LEFT);
  const perCm = 0.01 / (await s.page.evaluate((i) => window.blendface.unitsPerPixel(i), MOUTH_CORNER_LEFT));
  const to = await drag(c, 0.35 * perCm, -0.5 * perCm);
  assert.equal(await s.page.evaluate(() => window.blendface.pinCount()), 1);
  const w = await weights();
  assert.ok(w.mouthSmileLeft > 0.2, `mouthSmileLeft ${w.mouthSmileLeft}`);
  assert.ok(w.mouthSmileLeft > 2 * w.mouthSmileRight, `left ${w.mouthSmileLeft} vs right ${w.mouthSmileRight}`);
  for (const [name, v] of Object.entries(w)) {
    if (/^(brow|eye)/.test(name)) assert.ok(v < 0.05, `${name} = ${v}`);
  }
  // the pinned point ends within 1 mm (in the view plane) of where the mouse left it
  const miss = await pinMiss(0, to, MOUTH_CORNER_LEFT);
  assert.ok(miss < 0.001, `miss ${(miss * 1000).toFixed(3)} mm`);
  // the sliders show the solved weights
  const shown = Number(await s.page.locator('[data-target="mouthSmileLeft"] input').inputValue());
  assert.ok(Math.abs(shown - w.mouthSmileLeft) < 1e-3);
});

test('dragging the chin down opens the jaw while another pin holds', async () => {
  // pin the nose tip first: it must stay put
  const nose = await screen(1);
  await drag(nose, 0, 0, 1);
  const nose0 = await s.page.evaluate(() => window.blendface.pinPosition(0));
  // a point on the chin, a little above its lowest (silhouette) vertex
  const [c0, lip] = [await screen(CHIN), await screen(17)];
  const chin = { x: c0.x + (lip.x - c0.x) * 0.3, y: c0.y + (lip.y - c0.y) * 0.3 };
  const perCm = 0.01 / (await s.page.evaluate((i) => window.blendface.unitsPerPixel(i), CHIN));
  await drag(chin, 0, 1.5 * perCm);
  const w = await weights();
  assert.ok(w.jawOpen > 0.3, `jawOpen ${w.jawOpen}`);
  const nose1 = await s.page.evaluate(() => window.blendface.pinPosition(0));
  const moved = Math.hypot(nose1[0] - nose0[0], nose1[1] - nose0[1], nose1[2] - nose0[2]);
  assert.ok(moved < 0.002, `held pin moved ${(moved * 1000).toFixed(2)} mm`);
});

test('undo restores the exact weights from before a drag, redo brings the drag back', async () => {
  await s.page.evaluate(() => window.blendface.set('browInnerUp', 0.3));
  const before = await s.page.evaluate(() => window.blendface.weightArray());
  const c = await screen(MOUTH_CORNER_LEFT);
  await drag(c, 20, -25);
  const dragged = await s.page.evaluate(() => window.blendface.weightArray());
  assert.notDeepEqual(dragged, before);
  await s.page.keyboard.press('Control+z');
  assert.deepEqual(await s.page.evaluate(() => window.blendface.weightArray()), before);
  await s.page.keyboard.press('Control+Shift+z');
  assert.deepEqual(await s.page.evaluate(() => window.blendface.weightArray()), dragged);
});

test('a slider edit is undoable too', async () => {
  const before = await s.page.evaluate(() => window.blendface.weightArray());
  const field = s.page.locator('[data-target="jawOpen"] input');
  await field.fill('0.6');
  await field.press('Enter');
  await s.page.locator('#canvas').click({ position: { x: 5, y: 5 } }); // leave the field (no pin: misses the face)
  await s.page.click('#undo');
  assert.deepEqual(await s.page.evaluate(() => window.blendface.weightArray()), before);
});

test('mirror mode drags the twin pin symmetrically', async () => {
  await s.page.check('#mirror');
  const c = await screen(MOUTH_CORNER_LEFT);
  await drag(c, 25, -25);
  await s.page.uncheck('#mirror');
  assert.equal(await s.page.evaluate(() => window.blendface.pinCount()), 2);
  const w = await weights();
  assert.ok(w.mouthSmileLeft > 0.15 && w.mouthSmileRight > 0.15, `${w.mouthSmileLeft} ${w.mouthSmileRight}`);
  assert.ok(Math.abs(w.mouthSmileLeft - w.mouthSmileRight) < 0.05 * Math.max(w.mouthSmileLeft, w.mouthSmileRight) + 0.01);
});

test('shift-click removes a pin, Clear pins removes all', async () => {
  const c = await screen(MOUTH_CORNER_LEFT);
  await drag(c, 0, 0, 1);
  const n = await screen(1);
  await drag(n, 0, 0, 1);
  assert.equal(await s.page.evaluate(() => window.blendface.pinCount()), 2);
  const p = await s.page.evaluate(() => window.blendface.rootToScreen(window.blendface.pinPosition(1)));
  await s.page.keyboard.down('Shift');
  await s.page.mouse.click(p.x, p.y);
  await s.page.keyboard.up('Shift');
  assert.equal(await s.page.evaluate(() => window.blendface.pinCount()), 1);
  await s.page.click('#clear-pins');
  assert.equal(await s.page.evaluate(() => window.blendface.pinCount()), 0);
});
