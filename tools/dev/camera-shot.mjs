// Dev helper: the studio with the fake camera playing /tmp/face.y4m (make it with ffmpeg), screenshots of both landmark models.
import { studioWithFakeCamera } from './fake-camera.mjs';
const { ctx, page } = await studioWithFakeCamera();
await page.click('#camera-start');
await page.waitForTimeout(4000);
await page.screenshot({ path: '/tmp/cam1.png' });
await page.locator('#camera-panel').screenshot({ path: '/tmp/campanel1.png' });
await page.selectOption('#camera-model', 'mesh');
await page.waitForTimeout(4000);
console.log(await page.locator('#camera-readout').textContent(), await page.evaluate(() => window.blendface.message()));
await page.screenshot({ path: '/tmp/cam2.png' });
await page.locator('#camera-panel').screenshot({ path: '/tmp/campanel.png' });
await ctx.close();
