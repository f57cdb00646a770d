// quick screenshot helper: node /tmp/shot.mjs URL out.png [js-to-eval]
import { chromium } from 'playwright-core';
import { mkdtempSync } from 'node:fs';
const [url, out, js] = process.argv.slice(2);
const ctx = await chromium.launchPersistentContext(mkdtempSync('/tmp/pw-'), { executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 800 } });
const page = ctx.pages()[0] ?? await ctx.newPage();
page.on('console', (m) => console.log('[console]', m.text()));
page.on('pageerror', (e) => console.log('[pageerror]', e.message));
await page.goto(url);
await page.waitForFunction(() => window.blendface && window.blendface.ready, null, { timeout: 20000 });
await page.evaluate(() => window.blendface.ready);
if (js) console.log(JSON.stringify(await page.evaluate(js)));
await page.waitForTimeout(300);
await page.screenshot({ path: out });
await ctx.close();
