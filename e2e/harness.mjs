// Shared Playwright setup for the specs: Debian's Chromium, headless, one persistent context per
// spec file, a log of every request so specs can assert nothing leaves our origin.
import { chromium } from 'playwright-core';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export { ROOT, DATA } from '../tests/support/fixtures.mjs';
export { correlation } from '../tests/support/stats.mjs';
export const URL_ = process.env.BLENDFACE_URL ?? 'http://127.0.0.1:5173/';

export async function openStudio({ args = [], viewport = { width: 1280, height: 800 }, query = '', page: which = 'studio' } = {}) {
  const context = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), 'blendface-e2e-')), {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    viewport,
    args: ['--no-sandbox', ...args],
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const requests = [];
  const errors = [];
  page.on('request', (r) => requests.push(r.url()));
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(URL_ + query);
  if (which === 'bench') await page.waitForFunction(() => window.runQuality);
  else {
    await page.waitForFunction(() => window.blendface?.ready);
    await page.evaluate(() => window.blendface.ready);
  }
  const origin = new URL(URL_).origin;
  return {
    context, page, requests, errors,
    offOrigin: () => requests.filter((u) => !u.startsWith(origin) && !u.startsWith('blob:') && !u.startsWith('data:')),
    close: () => context.close(),
  };
}
