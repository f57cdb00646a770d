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
import { markerBasis, markerMotion, retargetMarkers } from '../../web/mocap/retarget-markers';
import { fitCrossMap } from '../../web/mocap/cross-map';
import type { ActorBlendshapeOptions } from '../../web/mocap/actor-blendshapes';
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

/**
 * A face other than the rig's (issue 20 §4b): the rig warped smoothly — the mouth wider, the chin
 * longer — with some targets moving more or less than the rig's (a larger jaw motion, brows that
 * rise unevenly), so the actor's marker motion for a weight is not the character's.
 */
export interface ActorFace {
  /** The mouth region widened by this share at its centre (default 0.25). */
  mouthWiden: number;
  /** Everything below the mouth stretched down by this share (default 0.2). */
  jawLonger: number;
  /** Amplitude of the jaw and mouthClose targets (default 1.3). */
  jawMotion: number;
  /** Amplitudes of the left and right brow targets (default 1.25 and 0.8). */
  browLeft: number;
  browRight: number;
}

export const OTHER_ACTOR: ActorFace = { mouthWiden: 0.25, jawLonger: 0.2, jawMotion: 1.3, browLeft: 1.25, browRight: 0.8 };

interface Synthesised { take: MarkerTake; truth: Float32Array; F: number; n: number; M: number; mm: number }

/** The judged take: the rig (or the actor's face) at the curves' weights, at the markers, moved rigidly, with noise; frame 0 the neutral. */
function synthesise(rig: CanonicalRig, animface: MarkerTake, curves: Take, o: JudgeOptions, actor: ActorFace | null): Synthesised {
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
  const rnd = seededRandom(seed);
  const gauss = () => Math.sqrt(-2 * Math.log(Math.max(1e-12, rnd()))) * Math.cos(2 * Math.PI * rnd());
  const mm = corr.toRig.s; // rig units per marker millimetre
  const xyz = new Float32Array(F * M * 3);
  const core = rig.core;
  const point = (P: ArrayLike<number>, m: number) => { const { vertices: v, bary: b } = corr.points[m]; return [0, 1, 2].map((k) => b[0] * P[v[0] * 3 + k] + b[1] * P[v[1] * 3 + k] + b[2] * P[v[2] * 3 + k]); };
  // the actor: each target's marker motion (linear) at its own amplitude, then the warp
  let actorAt: ((w: Float32Array) => number[][]) | null = null;
  if (actor) {
    const vertices = Uint32Array.from(corr.points.flatMap((p) => p.vertices));
    const bary = Float32Array.from(corr.points.flatMap((p) => p.bary));
    const model = markerBasis(core, vertices, bary);
    const amp = rig.names.map((name) => (/^jaw|^mouthClose/.test(name) ? actor.jawMotion : /^brow.*Left$/.test(name) ? actor.browLeft : /^brow.*Right$/.test(name) ? actor.browRight : 1));
    const N = rig.neutral, at = (i: number) => [N[i * 3], N[i * 3 + 1], N[i * 3 + 2]];
    const mouth = [0, 1, 2].map((k) => (at(13)[k] + at(14)[k]) / 2);
    const halfWidth = Math.hypot(...[0, 1, 2].map((k) => at(61)[k] - at(291)[k])) / 2;
    const warp = (p: number[]) => {
      const dx = p[0] - mouth[0], dy = p[1] - mouth[1];
      const g = Math.exp(-(dx * dx + dy * dy) / (2 * (1.5 * halfWidth) ** 2));
      return [mouth[0] + dx * (1 + actor.mouthWiden * g), dy < 0 ? mouth[1] + dy * (1 + actor.jawLonger) : p[1], p[2]];
    };
    actorAt = (w) => Array.from({ length: M }, (_, m) => {
      const p = Array.from(model.rest.subarray(m * 3, m * 3 + 3));
      for (let k = 0; k < n; k++) if (w[k]) for (let a = 0; a < 3; a++) p[a] += amp[k] * w[k] * model.basis[k * M * 3 + m * 3 + a];
      return warp(p);
    });
  }
  for (let f = 0; f < F; f++) {
    const wf = truth.subarray(f * n, (f + 1) * n);
    let pts: number[][];
    if (actorAt) pts = actorAt(wf);
    else {
      core.weights.set(wf);
      core.evaluate();
      pts = Array.from({ length: M }, (_, m) => point(core.positions, m));
    }
    const yaw = HEAD * 0.15 * Math.sin(f / 50), pitch = HEAD * 0.08 * Math.sin(f / 37 + 1), tx = HEAD * 2 * mm * Math.sin(f / 61);
    const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
    pts.forEach((p, m) => {
      // yaw about y, then pitch about x, then a sideways drift
      const x1 = cy * p[0] + sy * p[2], z1 = -sy * p[0] + cy * p[2];
      const y2 = cp * p[1] - sp * z1, z2 = sp * p[1] + cp * z1;
      const q = [x1 + tx, y2, z2];
      for (let k = 0; k < 3; k++) xyz[(f * M + m) * 3 + k] = q[k] + NOISE * 0.5 * mm * gauss();
    });
  }
  return { take: markerTake('judge', animface.labels, 60, 'rig', xyz), truth, F, n, M, mm };
}

export function sameFaceJudge(rig: CanonicalRig, animface: MarkerTake, curves: Take, o: JudgeOptions = {}): JudgeResult {
  const { take, truth, F, n, M, mm } = synthesise(rig, animface, curves, o, null);
  const core = rig.core;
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

export interface ActorJudgeResult {
  /** Mean MAE over every target on the scored frames: the direct solve, Ribera's actor blendshapes (learnt from the take), Deng's cross-map, doing nothing. */
  direct: number;
  ribera: number;
  /** Seconds to learn the actor's blendshapes, and the take's marker rebuild RMS (mm) with the character's shapes and with the actor's. */
  riberaFitS: number;
  rebuildMm: { character: number; actor: number };
  deng: number;
  /** Deng's map on the raw marker motion (no PCA), the ablation. */
  dengRaw: number;
  zero: number;
  /** The cross-map's leave-one-out RMS weight error over the pairs (what the user is shown), and its λ. */
  looError: number;
  lambda: number;
  pairs: number;
  /** Frames scored: every frame but the pairs' (and three either side) when the pairs are from this take. */
  scored: number;
  perTarget: Record<string, { direct: number; ribera: number; deng: number }>;
}

/**
 * The other-actor judge (issue 20 §4b): the take is the actor's face (`actor`, not the rig's) at the
 * curves' weights; the direct solve fits the character's own targets to it, and Deng et al.'s
 * cross-map learns from `pairs` reference frames (picked spread over the take's marker motion by
 * farthest-point sampling, as a user picks the extremes from the timeline, each paired with its
 * true weights, as if posed by hand) and maps every other frame. With `pairsFrom` the pairs come
 * from another take of the same actor instead, and every frame of this one is scored.
 */
export function otherActorJudge(rig: CanonicalRig, animface: MarkerTake, curves: Take, o: JudgeOptions & { actor?: ActorFace; pairs?: number; pairsFrom?: Take; ribera?: ActorBlendshapeOptions } = {}): ActorJudgeResult {
  const actor = o.actor ?? OTHER_ACTOR;
  const { take, truth, F, n, M, mm } = synthesise(rig, animface, curves, o, actor);
  const core = rig.core;
  const solve = (t: MarkerTake, method: 'joint' | 'direct' | 'ribera' = o.method === 'direct' ? 'direct' : 'joint') => { core.weights.fill(0); core.updateCoefficients(); return retargetMarkers(t, core, rig.surface, { method, ribera: o.ribera }); };
  const r = solve(take);
  const t0 = performance.now();
  const rr = solve(take, 'ribera');
  const riberaFitS = (rr.actor?.learnt?.ms ?? performance.now() - t0) / 1000;
  // the source frames: each frame's stabilised marker motion from the neutral, in the rig's frame
  const motionOf = (targets: Float32Array) => (f: number) => markerMotion(targets, M, f);
  const motion = motionOf(r.targets);
  // the pairs: from this take (its other frames scored) or from another take of the same actor
  const other = o.pairsFrom ? synthesise(rig, animface, o.pairsFrom, o, actor) : null;
  const pairMotion = other ? motionOf(solve(other.take).targets) : motion;
  const pairTruth = other ? other.truth : truth, PF = other ? other.F : F;
  const P = Math.min(o.pairs ?? 20, PF - 1);
  const picked: number[] = [];
  const far = new Float64Array(PF).fill(Infinity);
  let next = 1;
  for (let p = 0; p < P; p++) {
    picked.push(next);
    const a = pairMotion(next);
    let best = -1;
    for (let f = 1; f < PF; f++) {
      const b = pairMotion(f);
      let d = 0;
      for (let i = 0; i < a.length; i++) d += (a[i] - b[i]) ** 2;
      far[f] = Math.min(far[f], d);
      if (best < 0 || far[f] > far[best]) best = f;
    }
    next = best;
  }
  const rows = (f: number) => pairTruth.subarray(f * n, (f + 1) * n);
  const map = fitCrossMap(picked.map(pairMotion), picked.map(rows), { components: 4 });
  const raw = fitCrossMap(picked.map(pairMotion), picked.map(rows), { components: 0 });
  const skip = new Set(other ? [] : picked.flatMap((f) => [-3, -2, -1, 0, 1, 2, 3].map((d) => f + d)));
  const perTarget: ActorJudgeResult['perTarget'] = {};
  rig.names.forEach((name) => { perTarget[name] = { direct: 0, ribera: 0, deng: 0 }; });
  let direct = 0, ribera = 0, deng = 0, dengRaw = 0, zero = 0, scored = 0;
  for (let f = 1; f < F; f++) {
    if (skip.has(f)) continue;
    scored++;
    const m = motion(f), wd = map.apply(m), wr = raw.apply(m);
    rig.names.forEach((name, k) => {
      const t = truth[f * n + k];
      const ed = Math.abs(r.weights[f * n + k] - t), eg = Math.abs(wd[k] - t), er = Math.abs(rr.weights[f * n + k] - t);
      direct += ed; ribera += er; deng += eg; dengRaw += Math.abs(wr[k] - t); zero += Math.abs(t);
      perTarget[name].direct += ed; perTarget[name].ribera += er; perTarget[name].deng += eg;
    });
  }
  for (const v of Object.values(perTarget)) { v.direct /= scored; v.ribera /= scored; v.deng /= scored; }
  const per = scored * n;
  const learnt = rr.actor?.learnt;
  const rebuildMm = { character: (learnt?.characterRms ?? NaN) / mm, actor: (learnt?.rms.at(-1) ?? NaN) / mm };
  return { direct: direct / per, ribera: ribera / per, riberaFitS, rebuildMm, deng: deng / per, dengRaw: dengRaw / per, zero: zero / per, looError: map.looError, lambda: map.lambda, pairs: P, scored, perTarget };
}

/**
 * How well a method's solved weights rebuild a real take's markers (issue 20 §4, real data): RMS
 * over every tenth frame of the stabilised markers against the model at the solved weights (the
 * rig's marker basis, or the actor's for 'ribera'), in the take's millimetres.
 */
export function markerRebuildMm(rig: CanonicalRig, take: MarkerTake, method: 'joint' | 'ribera'): number {
  const core = rig.core;
  core.weights.fill(0);
  core.updateCoefficients();
  const r = retargetMarkers(take, core, rig.surface, { method });
  const M = take.labels.length, n = rig.names.length;
  const vertices = Uint32Array.from(r.correspondence.points.flatMap((p) => p.vertices));
  const bary = Float32Array.from(r.correspondence.points.flatMap((p) => p.bary));
  const model = markerBasis(core, vertices, bary);
  const basis = r.actor?.basis ?? model.basis;
  let sq = 0, c = 0;
  for (let f = 0; f < take.frames; f += 10) for (let m = 0; m < M; m++) {
    if (!take.valid[f * M + m]) continue;
    for (let a = 0; a < 3; a++) {
      let p = model.rest[m * 3 + a];
      for (let k = 0; k < n; k++) p += r.weights[f * n + k] * basis[k * M * 3 + m * 3 + a];
      sq += (p - r.targets[(f * M + m) * 3 + a]) ** 2;
    }
    c++;
  }
  return Math.sqrt(sq / Math.max(1, c)) / r.correspondence.toRig.s;
}
