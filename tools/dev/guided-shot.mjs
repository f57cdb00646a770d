// Dev helper: the studio with the fake camera playing /tmp/face.y4m (make it with ffmpeg): Calibrate
// neutral, then Calibrate expressions, screenshots of the camera panel during the second step and of
// the message at the end (each step left to run its 3.5 s on the clip).
import { studioWithFakeCamera } from './fake-camera.mjs';
const { ctx, page } = await studioWithFakeCamera();
setInterval(async () => console.log('message:', await page.evaluate(() => window.blendface?.message?.()).catch(() => '')), 5000).unref();
await page.click('#camera-start');
await page.waitForTimeout(3000);
await page.click('#camera-calibrate');
await page.waitForFunction(() => /Neutral calibrated/.test(window.blendface.message()), null, { timeout: 30000 });
await page.click('#camera-expressions');
await page.waitForFunction(() => /^Step 2 of 7/.test(window.blendface.message()), null, { timeout: 30000 });
await page.waitForTimeout(800);
await page.screenshot({ path: '/tmp/guided-step.png' });
await page.waitForFunction(() => /calibrated:|Too little/.test(window.blendface.message()), null, { timeout: 60000 });
await page.waitForTimeout(500);
console.log(await page.evaluate(() => window.blendface.message()));
await page.screenshot({ path: '/tmp/guided-done.png' });
await ctx.close();
