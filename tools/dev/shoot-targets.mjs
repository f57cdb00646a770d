// Contact sheet of every target at weight 1 (or a given weight): node tools/dev/shoot-targets.mjs URL out.png [weight] [filter]
import { chromium } from 'playwright-core';
import { mkdtempSync, writeFileSync } from 'node:fs';
const [url, out, weight = '1', filter = ''] = process.argv.slice(2);
const ctx = await chromium.launchPersistentContext(mkdtempSync('/tmp/pw-'), { executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1100, height: 900 } });
const page = ctx.pages()[0] ?? await ctx.newPage();
page.on('pageerror', (e) => console.log('[pageerror]', e.message));
await page.goto(url);
await page.waitForFunction(() => window.blendface && window.blendface.ready);
await page.evaluate(() => window.blendface.ready);
const data = await page.evaluate(async ({ weight, filter }) => {
  const b = window.blendface;
  const names = b.names().filter((n) => !filter || new RegExp(filter, 'i').test(n));
  const cols = Math.min(8, names.length), rows = Math.ceil(names.length / cols);
  const src = document.getElementById('canvas');
  const cw = 300, ch = 318;
  const sheet = document.createElement('canvas');
  sheet.width = cols * cw; sheet.height = rows * ch;
  const g = sheet.getContext('2d');
  g.fillStyle = '#111'; g.fillRect(0, 0, sheet.width, sheet.height);
  for (let k = 0; k < names.length; k++) {
    b.setAll(new Array(b.names().length).fill(0));
    b.set(names[k], Number(weight));
    b.renderNow();
    // crop the middle of the view (the face)
    const zoom = Number(new URLSearchParams(location.search).get('zoom') ?? 1);
    const s = src.height * 0.8 / zoom, cx = src.width / 2 + Number(new URLSearchParams(location.search).get('dx') ?? 0) * src.height, cy = src.height / 2 + Number(new URLSearchParams(location.search).get('dy') ?? 0) * src.height;
    g.drawImage(src, cx - s / 2, cy - s / 2, s, s, (k % cols) * cw, Math.floor(k / cols) * ch, cw, cw);
    g.fillStyle = '#fff'; g.font = '14px sans-serif';
    g.fillText(names[k], (k % cols) * cw + 6, Math.floor(k / cols) * ch + ch - 4);
  }
  return sheet.toDataURL('image/png');
}, { weight, filter });
writeFileSync(out, Buffer.from(data.split(',')[1], 'base64'));
await ctx.close();
