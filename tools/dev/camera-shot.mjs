// Dev helper: the studio with the fake camera playing /tmp/face.y4m (make it with ffmpeg), screenshots of both landmark models.
import { chromium } from 'playwright-core';
import { mkdtempSync } from 'node:fs';
const ctx = await chromium.launchPersistentContext(mkdtempSync('/tmp/pw-'), { executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 800 },
  args: ['--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream', '--use-file-for-fake-video-capture=/tmp/face.y4m'] });
const page = ctx.pages()[0];
page.on('pageerror', (e) => console.log('[pageerror]', e.message));
await page.goto(process.env.URL ?? 'http://localhost:4173/');
await page.waitForFunction(() => window.blendface && window.blendface.ready, null, { timeout: 20000 });
await page.evaluate(() => window.blendface.ready);
await page.evaluate(() => window.blendface.trackerReady());
await page.click('#camera-start');
await page.waitForTimeout(4000);
await page.screenshot({ path: '/tmp/cam1.png' });
await page.locator('#camera-panel').screenshot({ path: '/tmp/campanel1.png' });
await page.selectOption('#camera-model', 'mesh');
await page.waitForTimeout(4000);
console.log(await page.locator('#camera-readout').textContent(), await page.evaluate(() => window.blendface.message()));
await page.screenshot({ path: '/tmp/cam2.png' });
await page.locator('#camera-panel').screenshot({ path: '/tmp/campanel.png' });
await ctx.close();
