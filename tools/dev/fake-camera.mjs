// Dev helper: the studio in headless Chromium with a fake camera playing a .y4m file (make one with
// ffmpeg), ready for its tracker. Used by camera-shot.mjs and guided-shot.mjs.
import { chromium } from 'playwright-core';
import { mkdtempSync } from 'node:fs';

/**
 * Opens the studio at `url` (default $URL or the preview on 4173) with `video` as the camera; resolves
 * with the context (close it when done) and its page, once the tracker is ready.
 *
 * @example
 * const { ctx, page } = await studioWithFakeCamera();
 * await page.click('#camera-start');
 */
export async function studioWithFakeCamera({ video = '/tmp/face.y4m', url = process.env.URL ?? 'http://localhost:4173/' } = {}) {
  const ctx = await chromium.launchPersistentContext(mkdtempSync('/tmp/pw-'), { executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 800 },
    args: ['--use-fake-ui-for-media-stream', '--use-fake-device-for-media-stream', `--use-file-for-fake-video-capture=${video}`] });
  const page = ctx.pages()[0];
  page.on('pageerror', (e) => console.log('[pageerror]', e.message));
  await page.goto(url);
  await page.waitForFunction(() => window.blendface && window.blendface.ready, null, { timeout: 20000 });
  await page.evaluate(() => window.blendface.ready);
  await page.evaluate(() => window.blendface.trackerReady());
  return { ctx, page };
}
