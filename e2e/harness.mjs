// Shared Playwright setup for the specs: Debian's Chromium, headless, one persistent context per
// spec file, a log of every request so specs can assert nothing leaves our origin.
import { chromium } from 'playwright-core';
import validator from 'gltf-validator';
import { mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export { ROOT, DATA } from '../tests/support/fixtures.mjs';
export { correlation } from '../tests/support/stats.mjs';
export const URL_ = process.env.BLENDFACE_URL ?? 'http://127.0.0.1:5173/';

/**
 * The Khronos glTF-Validator on a GLB or .gltf (bytes or JSON text): error and warning counts and
 * the errors' and warnings' messages.
 */
export async function validateGltf(data, uri) {
  const bytes = typeof data === 'string' ? new TextEncoder().encode(data) : new Uint8Array(data);
  const r = await validator.validateBytes(bytes, { uri, maxIssues: 20 });
  return { errors: r.issues.numErrors, warnings: r.issues.numWarnings, messages: r.issues.messages.filter((m) => m.severity <= 1).map((m) => `${m.code} ${m.pointer}: ${m.message}`) };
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

/** A mouse stroke on the view from vertex `vertex`'s screen position, `steps` moves to (dx, dy) pixels away; returns where it started. */
export async function strokeFromVertex(page, vertex, dx, dy, steps = 10) {
  const p = await page.evaluate((i) => window.blendface.vertexScreen(i), vertex);
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  for (let k = 1; k <= steps; k++) await page.mouse.move(p.x + (dx * k) / steps, p.y + (dy * k) / steps);
  await page.mouse.up();
  return p;
}
