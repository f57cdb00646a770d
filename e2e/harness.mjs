// Shared Playwright setup for the specs: Debian's Chromium, headless, one persistent context per
// spec file, a log of every request so specs can assert nothing leaves our origin.
import { chromium } from 'playwright-core';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
/** Shared third-party test data (read-only): ../shared/data from the project root. */
export const DATA = process.env.BLENDFACE_DATA ?? join(ROOT, '..', 'shared', 'data');
export const URL_ = process.env.BLENDFACE_URL ?? 'http://127.0.0.1:5173/';

/** Pearson correlation of two equally long number arrays. */
export function correlation(x, y) {
  const mean = (v) => v.reduce((a, b) => a + b, 0) / v.length, mx = mean(x), my = mean(y);
  let sxy = 0, sxx = 0, syy = 0;
  x.forEach((v, i) => { sxy += (v - mx) * (y[i] - my); sxx += (v - mx) ** 2; syy += (y[i] - my) ** 2; });
  return sxy / Math.sqrt(sxx * syy);
}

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
