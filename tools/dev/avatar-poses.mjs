// What the trackers read of single poses of the Ready Player Me avatar, facing the camera: per
// target at 1, how much the picture changes, the blendshape network's score, the fitted weight and
// MediaPipe's score, and the renders as PNGs.
// Needs the bench page served (npx vite preview --config bench/web/vite.config.ts --port 4173).
// node tools/dev/avatar-poses.mjs [out-folder] [target…] (the neutral face turned ±30° yaw, ±15° pitch comes last)
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
process.env.BLENDFACE_URL ??= 'http://127.0.0.1:4173/';
const { openStudio, DATA } = await import('../../e2e/harness.mjs');
const [out = '/tmp/avatar-poses', ...names] = process.argv.slice(2);
const targets = names.length ? names : ['browDownLeft', 'browDownRight', 'eyeSquintLeft', 'eyeSquintRight', 'noseSneerLeft', 'noseSneerRight', 'cheekPuff', 'eyeWideLeft', 'eyeWideRight', 'mouthSmileLeft', 'mouthPucker', 'browInnerUp', 'eyeBlinkLeft', 'jawOpen'];
const s = await openStudio({ query: 'bench.html?suite=none', page: 'bench' });
try {
  const glb = readFileSync(join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb')).toString('base64');
  // each target at 1, facing the camera; then the neutral face turned (yaw, pitch)
  const turns = [[-30, 0], [30, 0], [0, -15], [0, 15]];
  const poses = [{}, ...targets.map((n) => ({ weights: { [n]: 1 } })), ...turns.map(([yawDeg, pitchDeg]) => ({ yawDeg, pitchDeg }))];
  // TRACKER='{"gazeEvidence":false}': the tracker's options
  const r = await s.page.evaluate(([g, p, t]) => window.runAvatarPoses(g, p, t), [glb, poses, JSON.parse(process.env.TRACKER ?? '{}')]);
  mkdirSync(out, { recursive: true });
  r.forEach((x, i) => {
    const name = i === 0 ? 'neutral' : i <= targets.length ? targets[i - 1] : `turned ${turns[i - 1 - targets.length].join('/')}`;
    writeFileSync(join(out, `${name.replace(/[ /]/g, '_')}.png`), Buffer.from(x.png.slice(x.png.indexOf(',') + 1), 'base64'));
    const top = (o) => Object.entries(o).filter(([, v]) => v > 0.1).sort((a, b) => b[1] - a[1]).slice(0, 5).map(([n, v]) => `${n} ${v.toFixed(2)}`).join(', ');
    const v = (o) => (i && i <= targets.length ? (o[name] ?? 0).toFixed(2) : '-   ');
    if (i > targets.length) console.log(`  MediaPipe: ${top(x.mediapipe)}`);
    console.log(`${name.padEnd(16)} pixels ${x.change.toFixed(2).padStart(5)} | score ${v(x.scores)} weight ${v(x.weights)} MediaPipe ${v(x.mediapipe)} | scores: ${top(x.scores)} | weights: ${top(x.weights)}`);
  });
} finally {
  await s.close();
}
