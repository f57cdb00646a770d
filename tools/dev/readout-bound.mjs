// How far can the landmark network's output go on the closed loop? Trains a ridge readout (what
// the fit sees: the network's landmarks in the head frame less the neutral, plus the head's angles
// → the quality targets' weights) on renders of the judged face itself (the astronaut photo), and
// scores it on the closed loop's seeds beside the tracker. Trained with every target but gaze and
// tongueOut free to move (as the tracker must assume), it bounds what learning the network's
// response on the judged face could give; with --only-quality the training frames move only the
// judged targets, as the closed loop's do (a prior no tracker has).
// Run against `vite preview --config bench/web/vite.config.ts` on :4173 (vite-node, for the
// project's TypeScript solve): npx vite-node tools/dev/readout-bound.mjs [runs=6] [frames=900] [--only-quality]
// (about 15 minutes with the defaults).
import { openBenchPage, photoUrl } from './bench-page.mjs';
import { solveDense } from '../../web/math/solve-dense.ts';

const args = process.argv.slice(2).filter((a) => !a.startsWith('--'));
const runs = Number(args[0] ?? 6), frames = Number(args[1] ?? 900), onlyQuality = process.argv.includes('--only-quality');
const TEST_SEEDS = (process.env.SEEDS ?? '7,3,5,9,11,13').split(',').map(Number), ALPHA = 10;
const photo = photoUrl();
const { page, close } = await openBenchPage('runClosedLoop', {});
/** One closed-loop run: per frame the features (delta, then yaw/pitch/roll ÷ 30°), the true and the tracker's weights by name. */
async function run(opt) {
  const r = await page.evaluate(([u, o]) => window.runClosedLoop(u, o), [photo, { ...opt, deltas: true, jitterFrames: 0 }]);
  return r.trace.map((t) => {
    const d = new Float32Array(Uint8Array.from(Buffer.from(t.delta, 'base64')).buffer);
    return { x: [...d, ...t.pose.map((a) => a / 30)], truth: Object.fromEntries(r.targets.map((n, k) => [n, t.truth[k]])), got: Object.fromEntries(r.targets.map((n, k) => [n, t.got[k]])) };
  });
}
const t0 = Date.now();
const train = [];
for (let i = 0; i < runs; i++) train.push(...(await run({ seed: 201 + i, frames, ...(onlyQuality ? {} : { allTargets: true }) })));
const test = [];
for (const seed of TEST_SEEDS) test.push({ seed, frames: await run({ seed }) });
await close();
const targets = Object.keys(test[0].frames[0].truth);

// ridge on standardised features: (XᵀX + αI) B = XᵀY
const p = train[0].x.length, n = train.length;
const mean = new Float64Array(p), sd = new Float64Array(p);
for (const f of train) f.x.forEach((v, j) => { mean[j] += v / n; });
for (const f of train) f.x.forEach((v, j) => { sd[j] += (v - mean[j]) ** 2 / n; });
sd.forEach((v, j) => { sd[j] = Math.sqrt(v) + 1e-6; });
const z = (x) => Float64Array.from(x, (v, j) => (v - mean[j]) / sd[j]);
const q = p + 1; // with an intercept (not penalised)
const A = new Float64Array(q * q), Y = targets.map(() => new Float64Array(q));
for (const f of train) {
  const x = [...z(f.x), 1];
  for (let a = 0; a < q; a++) {
    const xa = x[a];
    if (!xa) continue;
    const row = a * q;
    for (let b = a; b < q; b++) A[row + b] += xa * x[b];
    targets.forEach((t, k) => { Y[k][a] += xa * f.truth[t]; });
  }
}
for (let a = 0; a < q; a++) { for (let b = 0; b < a; b++) A[a * q + b] = A[b * q + a]; if (a < p) A[a * q + a] += ALPHA; }
// each target's coefficients: one solve with a right-hand side per target
const T = targets.length, B = new Float64Array(q * T);
Y.forEach((y, k) => { for (let a = 0; a < q; a++) B[a * T + k] = y[a]; });
if (!solveDense(A, B, q, T)) throw new Error('the readout\'s normal equations are singular');
const coef = targets.map((_, k) => Float64Array.from({ length: q }, (_, a) => B[a * T + k]));

const mae = (frames, pick) => targets.map((t, k) => frames.reduce((s, f) => s + Math.abs(pick(f, k) - f.truth[t]), 0) / frames.length);
const avg = (v) => v.reduce((s, x) => s + x, 0) / v.length;
console.log(`trained on ${n} frames of the judged face (${onlyQuality ? 'only the judged targets moving' : 'every target free'}), ${((Date.now() - t0) / 60000).toFixed(1)} min`);
console.log(`targets: ${targets.join(' ')}`);
const means = [];
for (const { seed, frames: fr } of test) {
  const readout = (f, k) => { const x = [...z(f.x), 1]; return Math.min(1, Math.max(0, x.reduce((s, v, j) => s + v * coef[k][j], 0))); };
  const r = mae(fr, readout), tr = mae(fr, (f, k) => f.got[targets[k]]);
  means.push([avg(r), avg(tr)]);
  console.log(`seed ${seed}: readout ${avg(r).toFixed(4)} tracker ${avg(tr).toFixed(4)}  readout per target ${r.map((v) => v.toFixed(3)).join(' ')}`);
}
console.log(`mean over seeds: readout ${avg(means.map((m) => m[0])).toFixed(4)} tracker ${avg(means.map((m) => m[1])).toFixed(4)}`);
