// Screenshot the studio with a rig opened through the file input: node tools/dev/rig-shot.mjs out.png [WxH] [rig paths...] [--js code]
import { openStudio } from '../../e2e/harness.mjs';
const args = process.argv.slice(2);
const out = args.shift();
const [w, h] = (args[0] && /^\d+x\d+$/.test(args[0]) ? args.shift() : '1280x800').split('x').map(Number);
const js = args.includes('--js') ? args.splice(args.indexOf('--js'), 2)[1] : null;
const s = await s_open();
async function s_open() { return openStudio({ viewport: { width: w, height: h } }); }
s.page.on('console', (m) => { if (m.type() === 'error' || m.type() === 'warning') console.log('[console]', m.text()); });
if (args.length) {
  await s.page.setInputFiles('#rig-file', args);
  await s.page.waitForFunction((n) => window.blendface.rig()?.label === n, args[0].split('/').pop(), { timeout: 30000 });
}
if (js) console.log(JSON.stringify(await s.page.evaluate(js)));
await s.page.waitForTimeout(500);
await s.page.screenshot({ path: out, ...(/\.jpe?g$/i.test(out) ? { type: 'jpeg', quality: 72 } : {}) });
console.log('errors:', s.errors, 'message:', await s.page.evaluate(() => window.blendface.message()));
await s.close();
