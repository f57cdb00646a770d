// Dev helper: the README's studio screenshot (docs/images/studio.jpg, saved as /tmp/studio-new.png): the built-in face posed by typing into five sliders, against `vite preview` on :4173.
import { chromium } from 'playwright-core';
import { mkdtempSync } from 'node:fs';
const ctx = await chromium.launchPersistentContext(mkdtempSync('/tmp/pw-'), { executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 800 } });
const page = ctx.pages()[0];
await page.goto('http://localhost:4173/');
await page.waitForFunction(() => window.blendface && window.blendface.ready);
await page.evaluate(() => window.blendface.ready);
for (const [t, v] of [['browInnerUp', '0.6'], ['eyeSquintLeft', '0.3'], ['jawOpen', '0.25'], ['mouthSmileLeft', '0.4'], ['mouthSmileRight', '0.4']]) {
  const f = page.locator(`[data-target="${t}"] input`).last();
  await f.fill(v); await f.press('Enter');
}
await page.evaluate(() => { document.activeElement?.blur(); let e = document.querySelector('[data-target]'); while (e && e !== document.body) { if (e.scrollHeight > e.clientHeight + 4) e.scrollTop = 0; e = e.parentElement; } });
await page.waitForTimeout(400);
await page.screenshot({ path: '/tmp/studio-new.png' });
await ctx.close();
