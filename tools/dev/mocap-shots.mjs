// The Mocap panel's screenshots and the real takes' contact sheet for the README and docs/mocap.md:
// node tools/dev/mocap-shots.mjs (BLENDFACE_URL set to a running studio). The sheet: each AnimFace
// take at its rest frame and its three most moved frames, the take's markers (cyan) over the
// built-in face posed by the solve, and where the rig puts each marker (orange).
import { execFileSync } from 'node:child_process';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { openStudio, DATA } from '../../e2e/harness.mjs';

const s = await openStudio({ viewport: { width: 1280, height: 860 } });
const { page } = s;
const tmp = mkdtempSync(join(tmpdir(), 'mocap-shots-'));
await page.evaluate(() => { document.getElementById('rig-panel').open = false; document.querySelector('.camera-toggle')?.click(); });
const tiles = [];
for (const name of ['Jaw', 'Cheeks', 'Eyebrows']) {
  const n0 = await page.evaluate(() => window.blendface.settled());
  await page.setInputFiles('#csv-file', join(DATA, `mocap/markers/animface_${name}.c3d`));
  await page.waitForFunction((n) => window.blendface.settled() > n, n0, { timeout: 120000 });
  const take = (await page.evaluate(() => window.blendface.takes())).at(-1);
  await page.click(`[data-take-id="${take.id}"]`);
  // each frame's marker motion from the rest frame; the three most moved, at least a second apart
  const motion = await page.evaluate((frames) => {
    const rest = window.blendface.takeMarkers(0), out = [];
    for (let f = 0; f < frames; f += 6) {
      const m = window.blendface.takeMarkers(f);
      let t = 0;
      for (const l of Object.keys(rest)) if (rest[l] && m[l]) t += Math.hypot(m[l][0] - rest[l][0], m[l][1] - rest[l][1], m[l][2] - rest[l][2]);
      out.push([f, t]);
    }
    return out;
  }, take.frames);
  const picks = [0];
  for (const [f] of motion.sort((a, b) => b[1] - a[1])) if (picks.length < 4 && picks.every((p) => Math.abs(p - f) > 60)) picks.push(f);
  picks.sort((a, b) => a - b);
  for (const f of picks) {
    await page.locator('#scrub').fill(String(f / 60));
    await page.locator('#scrub').dispatchEvent('input');
    await page.evaluate(() => { document.getElementById('message').style.visibility = 'hidden'; });
    await page.waitForTimeout(150);
    const path = join(tmp, `${name}-${f}.png`);
    await page.screenshot({ path, clip: { x: 150, y: 50, width: 360, height: 420 } });
    tiles.push({ path, label: `${name} ${(f / 60).toFixed(1)} s` });
  }
}
// 4 × 3, each tile labelled
const args = ['-loglevel', 'error', '-y'];
for (const t of tiles) args.push('-i', t.path);
const labelled = tiles.map((t, i) => `[${i}:v]drawtext=text='${t.label}':x=8:y=8:fontsize=18:fontcolor=white[t${i}]`).join(';');
const stack = `${tiles.map((_, i) => `[t${i}]`).join('')}xstack=inputs=${tiles.length}:layout=${tiles.map((_, i) => `${(i % 4) === 0 ? '0' : Array.from({ length: i % 4 }, () => 'w0').join('+')}_${Math.floor(i / 4) === 0 ? '0' : Array.from({ length: Math.floor(i / 4) }, () => 'h0').join('+')}`).join('|')},scale=iw/1.25:-1`;
execFileSync('ffmpeg', [...args, '-filter_complex', `${labelled};${stack}`, '-q:v', '4', 'docs/images/mocap-sheet.jpg']);
console.log('errors', s.errors);
await s.close();
