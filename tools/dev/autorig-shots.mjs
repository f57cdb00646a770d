// The auto-rig's README screenshots and its contact sheet (every target on the Ready Player Me head
// stripped and auto-rigged, beside the artist's own): BLENDFACE_URL=<running studio> node tools/dev/autorig-shots.mjs [sheet.png]
// Screenshots go to docs/images/autorig-*.jpg, the sheet to the path given (default /tmp/autorig-sheet.png).
import { readFileSync, writeFileSync } from 'node:fs';
import { openStudio } from '../../e2e/harness.mjs';
import { bareHead, RPM } from '../../tests/support/bare-head.mjs';

const sheetPath = process.argv[2] ?? '/tmp/autorig-sheet.png';
const s = await openStudio({ viewport: { width: 1280, height: 860 } });
const { page } = s;
// SHOT_PNG=<folder>: PNG copies too (for viewers that show PNG only)
const shot = async (name) => {
  await page.screenshot({ path: `docs/images/${name}`, type: 'jpeg', quality: 80 });
  if (process.env.SHOT_PNG) await page.screenshot({ path: `${process.env.SHOT_PNG}/${name.replace(/jpg$/, 'png')}` });
};

// 1. the dialog with the landmarks found on the render
await page.click('#auto-rig');
await page.setInputFiles('#autorig-file', await bareHead());
await page.waitForFunction(() => !document.getElementById('autorig-go').disabled, null, { timeout: 120_000 });
await shot('autorig-landmarks.jpg');
// 2. mid-run: the progress bar (the shot is taken on the first progress past a tenth)
const mid = page.waitForFunction(() => { const p = document.getElementById('autorig-progress'); return !p.hidden && p.value > 0.1; }, null, { polling: 'raf' });
await page.click('#autorig-go');
await mid;
await shot('autorig-progress.jpg');
await page.waitForFunction(() => window.blendface.rig()?.label === 'rpm-bare-rigged.glb' && document.querySelector('[data-target="jawOpen"] input'));
await page.waitForTimeout(500);
// 3. the rigged head posed
await page.evaluate(() => { const b = window.blendface; b.setAll(b.names().map((n) => ({ mouthSmileLeft: 0.8, mouthSmileRight: 0.8, eyeBlinkLeft: 0.9, browInnerUp: 0.5, jawOpen: 0.25 })[n] ?? 0)); });
await page.waitForTimeout(300);
await shot('autorig-result.jpg');

// the contact sheet: each target at 1, auto-rigged (left) beside the artist's (right)
const cell = 220;
async function fill(column) {
  // the same camera for both rigs: the studio's framing of the first
  if (!column) { await page.click('#frame'); await page.waitForTimeout(200); }
  await page.evaluate((column) => {
    const v = window.blendface.view;
    if (!column) window.cam = { p: v.camera.position.clone(), t: v.controls.target.clone() };
    else { v.camera.position.copy(window.cam.p); v.controls.target.copy(window.cam.t); v.controls.update(); }
  }, column);
  await page.evaluate(async ([column, cell]) => {
    const b = window.blendface, src = document.getElementById('canvas');
    b.scene().traverse((o) => { if (/glass/i.test(o.name)) o.visible = false; });

    const names = b.names().filter((n) => !/^viseme|^mouthOpen$|^mouthSmile$/.test(n)).sort();
    const cols = 6;
    if (!window.sheet) {
      window.sheet = document.createElement('canvas');
      window.sheet.width = cols * 2 * cell; window.sheet.height = Math.ceil(names.length / cols) * (cell + 18);
      const g = window.sheet.getContext('2d'); g.fillStyle = '#111'; g.fillRect(0, 0, window.sheet.width, window.sheet.height);
    }
    const g = window.sheet.getContext('2d');
    for (const [k, n] of names.entries()) {
      b.setAll(b.names().map((x) => (x === n ? 1 : 0)));
      b.renderNow();
      await new Promise((r) => requestAnimationFrame(r));
      const side = src.height * 0.62, cx = src.width * 0.42, cy = src.height * 0.52;
      const x = (k % cols) * 2 * cell + column * cell, y = Math.floor(k / cols) * (cell + 18);
      g.drawImage(src, cx - side / 2, cy - side / 2, side, side, x, y, cell, cell);
      g.fillStyle = column ? '#9ae6b4' : '#fbd38d'; g.font = '12px sans-serif';
      g.fillText(`${n} ${column ? 'artist' : 'auto'}`, x + 4, y + cell + 13);
    }
  }, [column, cell]);
}
await page.evaluate(() => { document.getElementById('rig-panel').open = false; document.querySelector('.camera-toggle')?.click(); });
await fill(0);
await page.setInputFiles('#rig-file', { name: 'rpm.glb', mimeType: 'model/gltf-binary', buffer: readFileSync(RPM) });
await page.waitForFunction(() => window.blendface.rig()?.label === 'rpm.glb' && document.querySelector('[data-target="jawOpen"] input'));
await page.waitForTimeout(500);
await fill(1);
const png = await page.evaluate(() => window.sheet.toDataURL('image/png'));
writeFileSync(sheetPath, Buffer.from(png.slice(png.indexOf(',') + 1), 'base64'));
console.log(`wrote docs/images/autorig-{landmarks,progress,result}.jpg and ${sheetPath}; page errors: ${s.errors.length}`);
await s.close();
