// Shared by the dev helpers (and the network-response learner): the bench lab page in headless
// Chromium (by default of `vite preview --config bench/web/vite.config.ts` on :4173), and the
// closed loop's photo as a data URL (PHOTO overrides it; fixtures: tests/support/fixtures.mjs).
//   const { page, close } = await openBenchPage('runTrack'); … await close();
import { chromium } from 'playwright-core';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { photoDataUrl } from '../../tests/support/fixtures.mjs';

/** Opens the bench page (served at `base`) and waits until `ready` (a function it publishes on window) is there. */
export async function openBenchPage(ready, { onConsole, base = 'http://localhost:4173/', args = [] } = {}) {
  const ctx = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), 'pw-')), { executablePath: '/usr/bin/chromium', headless: true, args });
  const page = ctx.pages()[0];
  page.on('pageerror', (e) => console.log('[pageerror]', e.message));
  if (onConsole) page.on('console', onConsole);
  await page.goto(`${base}bench.html?suite=none`);
  await page.waitForFunction((name) => window[name], ready);
  return { page, close: () => ctx.close() };
}

/** The photo the closed loop is textured with (`PHOTO`, else the judged astronaut), as a PNG data URL. */
export const photoUrl = (file = process.env.PHOTO) => photoDataUrl(file ?? undefined);
