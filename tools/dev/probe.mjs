// Diagnostics for the closed loop: what the fit reads for each target alone, plus a rendered frame.
import { chromium } from 'playwright-core';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
const ctx = await chromium.launchPersistentContext(mkdtempSync('/tmp/pw-'), { executablePath: '/usr/bin/chromium', headless: true });
const page = ctx.pages()[0];
page.on('pageerror', (e) => console.log('[pageerror]', e.message));
await page.goto('http://localhost:4173/bench.html?suite=none');
await page.waitForFunction(() => window.runQuality);
const url = 'data:image/png;base64,' + readFileSync(process.env.PHOTO ?? '../shared/data/images/astronaut.png').toString('base64');
await page.evaluate(([u]) => window.runProbe(u), [url]);
console.log(JSON.stringify(await page.evaluate(() => window.probe), null, 1));
const src = await page.evaluate(() => document.getElementById('probe-frame').src);
writeFileSync('/tmp/probe.png', Buffer.from(src.split(',')[1], 'base64'));
await ctx.close();
