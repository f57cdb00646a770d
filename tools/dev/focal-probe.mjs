// Could the tracker choose the focal length itself? For each candidate field of view, the raw
// landmarks of a head-trace run (TRACE_OUT=… node tools/dev/head-trace.mjs) are undone with it,
// and the mean rigid (similarity) residual of the rigid points between the rest shape (the still
// neutral frames) and each scored frame is printed (the trace run with the default focal length).
// The judge's camera is 39.3° horizontal.
// node tools/dev/focal-probe.mjs [trace.json]
import { readFileSync } from 'node:fs';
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
// Horn: the rotation R maximising Σ w bᵀ R a (centred), via the 4×4 matrix's top eigenvector
function similarityResidual(a, b, w, zw) {
  const sw = w.reduce((x, y) => x + y, 0);
  const ca = [0, 0, 0], cb = [0, 0, 0];
  a.forEach((p, i) => { for (let c = 0; c < 3; c++) { ca[c] += w[i] * p[c] / sw; cb[c] += w[i] * b[i][c] / sw; } });
  const A = a.map((p) => [p[0] - ca[0], p[1] - ca[1], (p[2] - ca[2]) * zw]), B = b.map((p) => [p[0] - cb[0], p[1] - cb[1], (p[2] - cb[2]) * zw]);
  const S = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  A.forEach((p, i) => { for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) S[r][c] += w[i] * p[r] * B[i][c]; });
  const [[xx, xy, xz], [yx, yy, yz], [zx, zy, zz]] = S;
  const N = [[xx + yy + zz, yz - zy, zx - xz, xy - yx], [yz - zy, xx - yy - zz, xy + yx, zx + xz], [zx - xz, xy + yx, -xx + yy - zz, yz + zy], [xy - yx, zx + xz, yz + zy, -xx - yy + zz]];
  const shift = 4 * Math.max(...N.flat().map(Math.abs)) + 1;
  let q = [1, 0.01, 0.01, 0.01];
  for (let it = 0; it < 300; it++) {
    const n = [0, 1, 2, 3].map((r) => N[r].reduce((s, v, c) => s + v * q[c], 0) + shift * q[r]);
    const l = Math.hypot(...n); q = n.map((x) => x / l);
  }
  const [w0, x, y, z] = q;
  const R = [[w0 * w0 + x * x - y * y - z * z, 2 * (x * y - w0 * z), 2 * (x * z + w0 * y)], [2 * (x * y + w0 * z), w0 * w0 - x * x + y * y - z * z, 2 * (y * z - w0 * x)], [2 * (x * z - w0 * y), 2 * (y * z + w0 * x), w0 * w0 - x * x - y * y + z * z]];
  const RA = A.map((p) => [0, 1, 2].map((r) => R[r][0] * p[0] + R[r][1] * p[1] + R[r][2] * p[2]));
  let num = 0, den = 0;
  RA.forEach((p, i) => { num += w[i] * (p[0] * B[i][0] + p[1] * B[i][1] + p[2] * B[i][2]); den += w[i] * (p[0] ** 2 + p[1] ** 2 + p[2] ** 2); });
  const s = num / den;
  let e = 0;
  RA.forEach((p, i) => { e += w[i] * ((s * p[0] - B[i][0]) ** 2 + (s * p[1] - B[i][1]) ** 2 + (s * p[2] - B[i][2]) ** 2); });
  return Math.sqrt(e / sw);
}
const still = trace.map((t, i) => (t.neutral && !t.held && raw[i] ? i : -1)).filter((i) => i >= 0).slice(0, 20);
const scored = trace.map((t, i) => (!t.neutral && raw[i] ? i : -1)).filter((i) => i >= 0);
const rawP = raw.map((o) => (o ? unproject(o) : null));
console.log(`${still.length} rest frames, ${scored.length} scored`);
{
  const zw = 1;
  const line = [];
  for (const fov of [30, 35, 39.3, 45, 50, 60, 75, 90]) {
    const f = W / 2 / Math.tan(fov / 2 * Math.PI / 180);
    // the rest shape: the mean of the still frames' undone rigid points
    const rest = ids.map((_, j) => [0, 1, 2].map((c) => still.reduce((s, i) => s + undo(rawP[i], f)[j][c], 0) / still.length));
    const e = scored.reduce((s, i) => s + similarityResidual(rest, undo(rawP[i], f), wts, zw), 0) / scored.length;
    line.push(`${fov}°: ${e.toFixed(3)}`);
  }
  console.log(`rigid residual (px): ${line.join("  ")}`);
}
