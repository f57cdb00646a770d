/**
 * The marker retargeting judge with truth (issue 20 §4a, "same face"): markers sampled on the
 * built-in rig at the 41 AnimFace marker places (the real Jaw take's reference frame placed on the
 * face by the same correspondence the studio uses), driven by a real Live Link Face take's ARKit
 * curves, with rigid head motion and 0.5 mm of noise; the studio's pipeline retargets them and the
 * weights are compared with the truth. The do-nothing baseline (every weight 0) is scored beside it.
 * Runs in Node (the core from its wasm bytes) and in the browser alike.
 */
import { correspondMarkers } from '../../web/mocap/correspond';
import { type CanonicalRig } from '../../web/mocap/marker-rig';
export { canonicalRig } from '../../web/mocap/marker-rig';
import { markerTake, type MarkerTake } from '../../web/mocap/marker-take';
import { retargetMarkers } from '../../web/mocap/retarget-markers';
import { stabiliseMarkers } from '../../web/core';
import { mapColumns, type Take } from '../../web/record/take';
import { seededRandom } from '../../tests/support/random.mjs';

export interface JudgeResult {
  mae: Record<string, number>;
  maeMean: number;
  zeroMean: number;
  /** The same over the targets the markers see (each moves some marker by 5% of the most any target does). */
  maeSeen: number;
  zeroSeen: number;
  seen: number;
  frames: number;
  solveMs: number;
  frameMs: number;
  markerResidual: number;
  headMarkers: string[];
  /** RMS marker misfit (mm) of the solved weights, and of the true weights (the targets as the pipeline made them). */
  fitMm: number;
  truthFitMm: number;
}

/**
 * Runs the same-face judge: `animface` gives the marker places (its reference frame), `curves` the
 * truth (an ARKit take), `frames` how many of its frames.
 */
export interface JudgeOptions {
  /** Frames of the curves' take to judge (default 600). */
  frames?: number;
  /** Rigid head motion on (default true). */
  headMotion?: boolean;
  /** Marker noise, mm per coordinate (default 0.5). */
  noiseMm?: number;
  /** The retargeting method (default the studio's, 'joint'). */
  method?: 'joint' | 'direct';
  seed?: number;
}

export function sameFaceJudge(rig: CanonicalRig, animface: MarkerTake, curves: Take, o: JudgeOptions = {}): JudgeResult {
  const frames = o.frames ?? 600, seed = o.seed ?? 20;
  const HEAD = o.headMotion === false ? 0 : 1, NOISE = (o.noiseMm ?? 0.5) / 0.5;
  const M = animface.labels.length;
  const st = stabiliseMarkers(animface, { keep: 6 });
  const corr = correspondMarkers(animface.labels, st.xyz.subarray(0, M * 3), animface.valid.subarray(0, M), rig.surface);
  // frame 0 is the actor's neutral (the take's reference frame, as a capture starts); the
  // performance follows it and only it is scored
  const F = Math.min(frames, curves.times.length) + 1;
  const n = rig.names.length;
  const cols = mapColumns(curves.names, rig.names);
  const truth = new Float32Array(F * n);
  for (let f = 1; f < F; f++) for (let k = 0; k < n; k++) truth[f * n + k] = cols[k] >= 0 ? curves.weights[(f - 1) * curves.names.length + cols[k]] : 0;
  // the rig at the truth, sampled at the marker places, moved rigidly, with noise
  const rnd = seededRandom(seed);
  const gauss = () => Math.sqrt(-2 * Math.log(Math.max(1e-12, rnd()))) * Math.cos(2 * Math.PI * rnd());
  const mm = corr.toRig.s; // rig units per marker millimetre
  const xyz = new Float32Array(F * M * 3);
  const core = rig.core;
  for (let f = 0; f < F; f++) {
    core.weights.set(truth.subarray(f * n, (f + 1) * n));
    core.evaluate();
    const P = core.positions;
    const yaw = HEAD * 0.15 * Math.sin(f / 50), pitch = HEAD * 0.08 * Math.sin(f / 37 + 1), tx = HEAD * 2 * mm * Math.sin(f / 61);
    const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
    corr.points.forEach(({ vertices: v, bary: b }, m) => {
      const p = [0, 1, 2].map((k) => b[0] * P[v[0] * 3 + k] + b[1] * P[v[1] * 3 + k] + b[2] * P[v[2] * 3 + k]);
      // yaw about y, then pitch about x, then a sideways drift
      const x1 = cy * p[0] + sy * p[2], z1 = -sy * p[0] + cy * p[2];
      const y2 = cp * p[1] - sp * z1, z2 = sp * p[1] + cp * z1;
      const q = [x1 + tx, y2, z2];
      for (let k = 0; k < 3; k++) xyz[(f * M + m) * 3 + k] = q[k] + NOISE * 0.5 * mm * gauss();
    });
  }
  const take = markerTake('judge', animface.labels, 60, 'rig', xyz);
  core.weights.fill(0);
  core.updateCoefficients();
  const t0 = performance.now();
  const r = retargetMarkers(take, core, rig.surface, { method: o.method ?? 'joint' });
  const solveMs = performance.now() - t0;
  // how well the solved weights put the markers where they are (mm), at the truth and at the solve
  const vertices = Uint32Array.from(r.correspondence.points.flatMap((p) => p.vertices));
  const bary = Float32Array.from(r.correspondence.points.flatMap((p) => p.bary));
  const fitAt = (w: Float32Array) => {
    let sq = 0, c = 0;
    for (let f = 1; f < F; f += 10) {
      core.weights.set(w.subarray(f * n, (f + 1) * n));
      core.updateCoefficients();
      const p = core.points(vertices, bary);
      for (let m = 0; m < M; m++) { for (let k = 0; k < 3; k++) sq += (p[m * 3 + k] - r.targets[(f * M + m) * 3 + k]) ** 2; c++; }
    }
    return Math.sqrt(sq / c) / mm;
  };
  const fitMm = fitAt(r.weights), truthFitMm = fitAt(truth);
  const mae: Record<string, number> = {};
  let sum = 0, zero = 0, sumSeen = 0, zeroSeen = 0, nSeen = 0;
  rig.names.forEach((name, k) => {
    let e = 0, z = 0;
    for (let f = 1; f < F; f++) { e += Math.abs(r.weights[f * n + k] - truth[f * n + k]); z += Math.abs(truth[f * n + k]); }
    mae[name] = e / (F - 1);
    sum += e / (F - 1);
    zero += z / (F - 1);
    if (r.seen[k]) { sumSeen += e / (F - 1); zeroSeen += z / (F - 1); nSeen++; }
  });
  return { mae, maeMean: sum / n, zeroMean: zero / n, maeSeen: sumSeen / nSeen, zeroSeen: zeroSeen / nSeen, seen: nSeen, frames: F - 1, solveMs, frameMs: r.ms.solve / F, headMarkers: r.headMarkers, markerResidual: r.correspondence.residual / mm, fitMm, truthFitMm };
}
