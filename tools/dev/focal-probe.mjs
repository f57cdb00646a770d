// Could the tracker choose the focal length itself? For each candidate field of view, the raw
// landmarks of a head-trace run (TRACE_OUT=… node tools/dev/head-trace.mjs) are undone with it,
// and the mean rigid (similarity) residual of the rigid points between the rest shape (the still
// neutral frames) and each scored frame is printed (the trace run with the default focal length).
// The judge's camera is 39.3° horizontal.
// npx vite-node tools/dev/focal-probe.mjs [trace.json]   (vite-node, for the core's similarity fit)
import { readFileSync } from 'node:fs';
import { initCore, similarityFit } from '../../web/core/index.ts';
await initCore(readFileSync(new URL('../../web/core/pkg/blendface_core_bg.wasm', import.meta.url)));
const trace = JSON.parse(readFileSync(process.argv[2] ?? '/tmp/trace.json', 'utf8'));
const rigid = JSON.parse(readFileSync(new URL('../../public/generated/procrustes-basis.json', import.meta.url), 'utf8'));
const W = 640, H = 480, cx = W / 2, cy = H / 2, f0 = W / 2 / Math.tan(Math.PI / 6);
const ids = rigid.map((p) => p.id), wts = rigid.map((p) => p.weight);
const raw = trace.map((t) => t.observations && t.observations.length ? t.observations : null);
// back to image pixels (u right, v down) and z (away from the camera)
const unproject = (o) => {
  const out = new Float64Array(o.length);
  for (let i = 0; i < o.length; i += 3) { const z = -o[i + 2], k = (f0 + z) / f0; out[i] = cx + (o[i] - cx) / k; out[i + 1] = cy + (-o[i + 1] - cy) / k; out[i + 2] = z; }
  return out;
};
const undo = (p, f) => ids.map((id) => { const u = p[id * 3], v = p[id * 3 + 1], z = p[id * 3 + 2], k = (f + z) / f; return [cx + (u - cx) * k, -(cy + (v - cy) * k), -z]; });
// the weighted RMS left after the core's similarity fit of the rest points onto the frame's
function similarityResidual(a, b, w) {
  const m = similarityFit(a.flat(), b.flat(), w);
  const sw = w.reduce((x, y) => x + y, 0);
  let e = 0;
  a.forEach((p, i) => {
    for (let r = 0; r < 3; r++) e += w[i] * (m.s * (m.r[r * 3] * p[0] + m.r[r * 3 + 1] * p[1] + m.r[r * 3 + 2] * p[2]) + m.t[r] - b[i][r]) ** 2;
  });
  return Math.sqrt(e / sw);
}
const still = trace.map((t, i) => (t.neutral && !t.held && raw[i] ? i : -1)).filter((i) => i >= 0).slice(0, 20);
const scored = trace.map((t, i) => (!t.neutral && raw[i] ? i : -1)).filter((i) => i >= 0);
const rawP = raw.map((o) => (o ? unproject(o) : null));
console.log(`${still.length} rest frames, ${scored.length} scored`);
{
  const line = [];
  for (const fov of [30, 35, 39.3, 45, 50, 60, 75, 90]) {
    const f = W / 2 / Math.tan(fov / 2 * Math.PI / 180);
    // the rest shape: the mean of the still frames' undone rigid points
    const rest = ids.map((_, j) => [0, 1, 2].map((c) => still.reduce((s, i) => s + undo(rawP[i], f)[j][c], 0) / still.length));
    const e = scored.reduce((s, i) => s + similarityResidual(rest, undo(rawP[i], f), wts), 0) / scored.length;
    line.push(`${fov}°: ${e.toFixed(3)}`);
  }
  console.log(`rigid residual (px): ${line.join("  ")}`);
}
