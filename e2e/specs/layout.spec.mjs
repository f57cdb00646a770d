// The studio's layout from 800×600 to 1920×1080 with the built-in face and the full-body avatar: no
// sideways scroll, the panels inside the window, the face clear of the camera panel; and the small
// things: Redo after a load, the slider panel's scroll, messages as sentences that clear, drag
// misses in the rig's own units.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { openStudio } from '../harness.mjs';
import { RPM } from '../fixtures/characters.mjs';

const opened = [];
after(async () => { for (const s of opened) await s.close(); });

async function open(s, path) {
  await s.page.setInputFiles('#rig-file', path);
  await s.page.waitForFunction((n) => window.blendface.rig()?.label === n, path.split('/').pop(), { timeout: 30_000 });
}

/** The face's box on screen (page pixels), from the rig's face box corners. */
const faceRect = (s) => s.page.evaluate(() => {
  const b = window.blendface, f = b.framing().face;
  const xs = [], ys = [];
  for (const x of [f[0], f[3]]) for (const y of [f[1], f[4]]) for (const z of [f[2], f[5]]) { const p = b.rootToScreen([x, y, z]); xs.push(p.x); ys.push(p.y); }
  return { left: Math.min(...xs), right: Math.max(...xs), top: Math.min(...ys), bottom: Math.max(...ys) };
});

for (const [w, h] of [[800, 600], [1280, 800], [1920, 1080]]) {
  test(`${w}×${h}: no sideways scroll, panels inside the window, the face clear of the camera panel`, async () => {
    const s = await openStudio({ viewport: { width: w, height: h } });
    opened.push(s);
    for (const rig of [null, RPM]) {
      if (rig) await open(s, rig);
      const m = await s.page.evaluate(() => {
        const r = (id) => document.getElementById(id).getBoundingClientRect().toJSON();
        const gui = document.querySelector('#panel .lil-gui').getBoundingClientRect();
        return { sw: document.scrollingElement.scrollWidth, cw: document.scrollingElement.clientWidth, sh: document.scrollingElement.scrollHeight, ch: document.scrollingElement.clientHeight, panel: r('panel'), camera: r('camera-panel'), view: r('view'), gui: gui.toJSON(), dock: r('dock') };
      });
      const what = `${w}×${h} ${rig ? 'avatar' : 'built-in face'}`;
      assert.ok(m.sw <= m.cw && m.sh <= m.ch, `${what}: page scrolls (${m.sw}×${m.sh} in ${m.cw}×${m.ch})`);
      assert.ok(m.panel.right <= w + 0.5 && m.panel.left >= m.view.right - 0.5, `${what}: target panel cut off`);
      assert.ok(m.gui.right <= m.panel.right + 0.5 && m.gui.width >= m.panel.width - 20, `${what}: sliders ${m.gui.width} px in a ${m.panel.width} px panel`);
      assert.ok(m.dock.right <= m.panel.left + 0.5, `${what}: dock under the panel`);
      const face = await faceRect(s);
      assert.ok(face.right <= m.camera.left || face.top >= m.camera.bottom, `${what}: the camera panel covers the face (${JSON.stringify(face)} vs ${JSON.stringify(m.camera)})`);
      assert.ok(face.left >= m.view.left && face.bottom <= m.view.bottom + 1, `${what}: the face is cut by the view`);
    }
    assert.deepEqual(s.errors, []);
  });
}

test('Redo follows the history across loads; the slider panel starts at the top for a new rig', async () => {
  const s = await openStudio();
  opened.push(s);
  await s.page.locator('[data-target="jawOpen"] input').fill('0.6');
  await s.page.locator('[data-target="jawOpen"] input').press('Enter');
  await s.page.click('#undo');
  assert.equal(await s.page.locator('#redo').isDisabled(), false);
  await s.page.evaluate(() => { document.getElementById('panel').scrollTop = 900; });
  await open(s, RPM);
  assert.equal(await s.page.locator('#redo').isDisabled(), true);
  assert.equal(await s.page.locator('#undo').isDisabled(), true);
  assert.equal(await s.page.evaluate(() => document.getElementById('panel').scrollTop), 0);
});

test('messages are sentences, and clear on the next action once read', async () => {
  const s = await openStudio();
  opened.push(s);
  await s.page.setInputFiles('#rig-file', { name: 'broken.glb', mimeType: 'model/gltf-binary', buffer: Buffer.from('glTF\u0002\u0000\u0000\u0000\u00ff\u00ff\u0000\u0000') });
  await s.page.waitForFunction(() => window.blendface.message() !== '');
  const text = await s.page.evaluate(() => window.blendface.message());
  assert.match(text, /[.!?]$/, text);
  assert.doesNotMatch(text, /[a-z]"\s+"|\w\s{2,}\w|\.\./, text);
  await s.page.waitForTimeout(1600);
  await s.page.locator('#canvas').click({ position: { x: 5, y: 5 } });
  assert.equal(await s.page.evaluate(() => window.blendface.message()), '');
});

test('a drag reports its miss in the rig\'s own units', async () => {
  const s = await openStudio();
  opened.push(s);
  const at = await s.page.evaluate(() => window.blendface.vertexScreen(14));
  await s.page.mouse.click(at.x, at.y);
  await s.page.mouse.move(at.x, at.y);
  await s.page.mouse.down();
  await s.page.mouse.move(at.x, at.y + 6);
  await s.page.mouse.up();
  assert.match(await s.page.locator('#status').textContent(), /dragged pin is [\d.]+ rig units from the pointer/);
});
