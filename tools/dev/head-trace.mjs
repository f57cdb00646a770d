// The avatar judge's head pose, per axis: for the calibrated pass and MediaPipe, the slope of each
// read angle (yaw, pitch, roll, rest-relative, Euler YXZ) on the true one, the RMS left after that
// slope, and the mean angle error binned by the true yaw.
// Needs the bench page served (npx vite preview --config bench/web/vite.config.ts --port 4173).
// node tools/dev/head-trace.mjs   (TRACKER='{…}': the tracker's options; KNOWN_FOCAL=1: the tracker is told the camera's focal length; FOV=50: a 50° horizontal field of view of the 640-pixel frame; TRACE_OUT=file: the trace as JSON)
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import * as THREE from 'three';
process.env.BLENDFACE_URL ??= 'http://127.0.0.1:4173/';
const { openStudio, DATA } = await import('../../e2e/harness.mjs');
const s = await openStudio({ query: 'bench.html?suite=none', page: 'bench' });
try {
  const glb = readFileSync(join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb')).toString('base64');
  const rom = readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), talk = readFileSync(join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv'), 'utf8');
  const o = { headTrace: true, expressions: false, knownFocal: process.env.FOV ? 320 / Math.tan((Number(process.env.FOV) / 2) * Math.PI / 180) : !!process.env.KNOWN_FOCAL, tracker: process.env.TRACKER ? JSON.parse(process.env.TRACKER) : undefined };
  const r = await s.page.evaluate(([g, a, b, opt]) => window.runAvatar(g, a, b, opt), [glb, rom, talk, o]);
  const deg = 180 / Math.PI;
  for (const who of ['ours', 'mediapipe']) {
    const rows = r.headTrace.filter((x) => !x.neutral && x[who]);
    const truth = rows.map((x) => [x.yaw, x.pitch, x.roll]);
    const read = rows.map((x) => { const e = new THREE.Euler().setFromQuaternion(new THREE.Quaternion().fromArray(x[who]), 'YXZ'); return [e.y, e.x, e.z]; });
    const err = rows.map((x) => new THREE.Quaternion().fromArray(x[who]).angleTo(new THREE.Quaternion().setFromEuler(new THREE.Euler(x.pitch, x.yaw, x.roll, 'YXZ'))) * deg);
    const line = ['yaw', 'pitch', 'roll'].map((axis, a) => {
      const t = truth.map((v) => v[a]), y = read.map((v) => v[a]);
      const mt = t.reduce((p, q) => p + q, 0) / t.length, my = y.reduce((p, q) => p + q, 0) / y.length;
      let sxy = 0, sxx = 0;
      t.forEach((v, i) => { sxy += (v - mt) * (y[i] - my); sxx += (v - mt) ** 2; });
      const k = sxy / sxx, res = Math.sqrt(t.reduce((p, v, i) => p + (y[i] - my - k * (v - mt)) ** 2, 0) / t.length);
      const mae = t.reduce((p, v, i) => p + Math.abs(y[i] - v), 0) / t.length;
      return `${axis} slope ${k.toFixed(3)} offset ${((my - k * mt) * deg).toFixed(2)}° rms-after ${(res * deg).toFixed(2)}° mae ${(mae * deg).toFixed(2)}°`;
    });
    console.log(`${who.padEnd(10)} angle ${(err.reduce((p, q) => p + q, 0) / err.length).toFixed(2)}° | ${line.join(' | ')}`);
    const bins = [0, 10, 20, 31];
    console.log(`  by |yaw|: ${bins.slice(1).map((hi, b) => { const e = err.filter((_, i) => Math.abs(truth[i][0]) * deg >= bins[b] && Math.abs(truth[i][0]) * deg < hi); return `${bins[b]}–${hi}° ${(e.reduce((p, q) => p + q, 0) / e.length).toFixed(2)}° (${e.length})`; }).join(', ')}`);
  }
  if (process.env.TRACE_OUT) (await import('node:fs')).writeFileSync(process.env.TRACE_OUT, JSON.stringify(r.headTrace));
} finally {
  await s.close();
}
