// Screenshots of the rig editor for the README: node tools/dev/editor-shots.mjs (BLENDFACE_URL set to a running studio)
import { openStudio, strokeFromVertex } from '../../e2e/harness.mjs';
const s = await openStudio({ viewport: { width: 1280, height: 860 } });
const { page } = s;
const shot = async (name) => { await page.screenshot({ path: `docs/images/${name}`, type: 'jpeg', quality: 78 }); if (process.env.SHOT_PNG) await page.screenshot({ path: `${process.env.SHOT_PNG}/${name.replace(/jpg$/, 'png')}` }); };
await page.evaluate(() => { document.getElementById('edit-panel').open = true; document.getElementById('rig-panel').open = false; document.querySelector('.camera-toggle')?.click(); });
const setWeights = (w) => page.evaluate((w) => { const b = window.blendface; b.setAll(b.names().map((n) => w[n] ?? 0)); }, w);
// 1. sculpting: the brush cursor mid-stroke, the cheek pulled on jawOpen with X-symmetry
await page.selectOption('#edit-list', 'jawOpen');
await setWeights({ jawOpen: 0.8 });
await page.selectOption('#sculpt-brush', 'grab');
await page.locator('#sculpt-radius').fill('70');
await page.setChecked('#sculpt-on', true);
const p = await page.evaluate(() => window.blendface.vertexScreen(425));
await page.mouse.move(p.x, p.y);
await page.mouse.down();
for (let k = 1; k <= 12; k++) await page.mouse.move(p.x + 4 * k, p.y - 1 * k);
await page.waitForTimeout(200);
await shot('editor-sculpt.jpg');
await page.mouse.up();
await page.setChecked('#sculpt-on', false);
// 2. split preview
const width = await page.evaluate(() => { const n = window.blendface.neutral(); let lo = Infinity, hi = -Infinity; for (let i = 0; i < n.length; i += 3) { lo = Math.min(lo, n[i]); hi = Math.max(hi, n[i]); } return (hi - lo) * 0.25; });
await page.locator('#edit-split-width').fill(width.toFixed(2));
await page.setChecked('#edit-split-preview', true);
await page.waitForTimeout(200);
await shot('editor-split.jpg');
await page.setChecked('#edit-split-preview', false);
// 3. PCA chart
await page.locator('#pca-k').fill('12');
await page.click('#pca-analyse');
await page.evaluate(() => document.getElementById('pca-chart').scrollIntoView({ block: 'center' }));
await page.waitForTimeout(200);
await shot('editor-pca.jpg');
// 4. personalise from a sculpted example: the smile posed, made a target, sculpted, then Personalise
await page.evaluate(() => { document.getElementById('pca-chart').hidden = true; });
await setWeights({ mouthSmileLeft: 0.7, mouthSmileRight: 0.7, jawOpen: 0.2 });
await page.setChecked('#edit-zero', true);
await page.click('#edit-from-mix');
await page.locator('#sculpt-radius').fill('45');
await page.setChecked('#sculpt-on', true);
await strokeFromVertex(page, 291, 14, -16);
await page.setChecked('#sculpt-on', false);
await page.click('#personalise-go');
await page.waitForFunction(() => /^Personalised/.test(window.blendface.message()), null, { timeout: 60_000 });
await setWeights({ mouthSmileLeft: 0.7, mouthSmileRight: 0.7, jawOpen: 0.2 });
await page.selectOption('#edit-list', 'mix');
await page.evaluate(() => document.getElementById('personalise-note').scrollIntoView({ block: 'center' }));
await page.waitForTimeout(200);
await shot('editor-personalise.jpg');
console.log('errors', s.errors, await page.evaluate(() => window.blendface.message()));
await s.close();
