// the studio with the fake camera: calibrate neutral, then screenshots over the clip with the top weights
import { chromium } from 'playwright-core';
import { mkdtempSync } from 'node:fs';
const ctx = await chromium.launchPersistentContext(mkdtempSync('/tmp/pw-'), { executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 800 },
  args: ['--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream', '--use-file-for-fake-video-capture=/tmp/face.y4m'] });
const page = ctx.pages()[0];
await page.goto('http://localhost:4173/');
await page.waitForFunction(() => window.blendface && window.blendface.ready, null, { timeout: 20000 });
await page.evaluate(() => window.blendface.ready);
await page.evaluate(() => window.blendface.trackerReady());
await page.click('#camera-start');
await page.waitForTimeout(1500);
await page.click('#camera-calibrate');
await page.waitForFunction(() => /Neutral calibrated/.test(window.blendface.message()), null, { timeout: 30000 }); console.log(await page.evaluate(() => window.blendface.message()));
for (let k = 0; k < 6; k++) {
  await page.waitForTimeout(1500);
  const w = await page.evaluate(() => window.blendface.trackerWeights());
  console.log(k, Object.entries(w).sort((a, b) => b[1] - a[1]).slice(0, 8).map(([n, x]) => `${n}=${x.toFixed(2)}`).join(' '));
  await page.screenshot({ path: `/tmp/exp/seq${k}.png`, clip: { x: 330, y: 100, width: 600, height: 260 } });
}
await ctx.close();
