// The studio opens on the built-in canonical face with the 52 ARKit targets, sliders move it,
// the Wasm evaluation matches three.js's own morph result, and nothing leaves the origin.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { openStudio } from '../harness.mjs';

const ARKIT = `eyeBlinkLeft eyeLookDownLeft eyeLookInLeft eyeLookOutLeft eyeLookUpLeft eyeSquintLeft eyeWideLeft
eyeBlinkRight eyeLookDownRight eyeLookInRight eyeLookOutRight eyeLookUpRight eyeSquintRight eyeWideRight
jawForward jawLeft jawRight jawOpen mouthClose mouthFunnel mouthPucker mouthLeft mouthRight mouthSmileLeft
mouthSmileRight mouthFrownLeft mouthFrownRight mouthDimpleLeft mouthDimpleRight mouthStretchLeft mouthStretchRight
mouthRollLower mouthRollUpper mouthShrugLower mouthShrugUpper mouthPressLeft mouthPressRight mouthLowerDownLeft
mouthLowerDownRight mouthUpperUpLeft mouthUpperUpRight browDownLeft browDownRight browInnerUp browOuterUpLeft
browOuterUpRight cheekPuff cheekSquintLeft cheekSquintRight noseSneerLeft noseSneerRight tongueOut`.split(/\s+/);

let s;
before(async () => { s = await openStudio(); });
after(async () => { await s.close(); });

test('opens on the canonical face with exactly the 52 ARKit targets', async () => {
  const rig = await s.page.evaluate(() => window.blendface.rig());
  assert.match(rig.label, /Canonical face/);
  assert.deepEqual([...rig.targets.map((t) => t.name)].sort(), [...ARKIT].sort());
  assert.equal(rig.targets.length, 52);
  // 468 tracking vertices come first: the skin primitive keeps MediaPipe's vertex order
  assert.ok(rig.vertices > 468);
  const jaw = rig.targets.find((t) => t.name === 'jawOpen');
  assert.deepEqual(jaw.knots, [0.25, 0.5, 0.75, 1], 'jawOpen is baked with in-betweens');
  // one slider per target, grouped by region
  const sliders = await s.page.locator('[data-target]').count();
  assert.equal(sliders, 52);
  for (const region of ['brows', 'eyes', 'cheeks', 'nose', 'jaw', 'mouth', 'tongue']) {
    assert.equal(await s.page.locator(`[data-region="${region}"]`).count(), 1, region);
  }
});

test('typing a jawOpen value in its slider changes the rendered pixels', async () => {
  const view = s.page.locator('#canvas');
  await s.page.evaluate(() => window.blendface.renderNow());
  const before = await view.screenshot();
  const field = s.page.locator('[data-target="jawOpen"] input');
  await field.fill('0.9');
  await field.press('Enter');
  assert.ok(Math.abs((await s.page.evaluate(() => window.blendface.weights().jawOpen)) - 0.9) < 1e-6);
  await s.page.evaluate(() => window.blendface.renderNow());
  const afterShot = await view.screenshot();
  assert.notDeepEqual(before, afterShot);
  // search filters the sliders; reset all returns to rest
  await s.page.fill('input[type=search]', 'smile');
  assert.equal(await s.page.locator('[data-target]:visible').count(), 2);
  await s.page.fill('input[type=search]', '');
  await s.page.click('button.reset-all');
  assert.equal(await s.page.evaluate(() => window.blendface.weights().jawOpen), 0);
});

test('slider ranges are honoured', async () => {
  const field = s.page.locator('[data-target="browInnerUp"] input');
  await field.fill('7');
  await field.press('Enter');
  assert.equal(await s.page.evaluate(() => window.blendface.weights().browInnerUp), 1);
  await s.page.evaluate(() => window.blendface.set('browInnerUp', 0));
});

test('Wasm CPU evaluation matches three.js computeMorphedAttributes to 1e-5 at random weights', async () => {
  for (let trial = 0; trial < 5; trial++) {
    const diff = await s.page.evaluate((seed) => {
      const b = window.blendface;
      let x = seed * 9301 + 49297;
      const rnd = () => ((x = (x * 9301 + 49297) % 233280) / 233280);
      b.setAll(b.names().map(() => rnd()));
      return b.compareWithThree();
    }, trial + 1);
    assert.ok(diff <= 1e-5, `max |Δ| = ${diff}`);
  }
});

test('no request leaves the origin', async () => {
  assert.deepEqual(s.offOrigin(), []);
  assert.deepEqual(s.errors, []);
});
