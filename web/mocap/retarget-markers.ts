/**
 * A marker take onto a rig (survey Eq 4.2/4.3, the direct method): the head's motion taken out of
 * the markers (`stabiliseMarkers`), the reference frame placed on the rig (`correspondMarkers`),
 * then every frame's marker *displacements* from the reference frame, mapped into rig space by the
 * alignment's scale and rotation, added to the markers' rest points on the rig; the core solves the
 * weights at those points frame by frame (L2, L1, temporal, bounds; missing markers left out). The
 * head's motion becomes the take's head rotation and translation.
 *
 * @example
 * const r = retargetMarkers(take, rig.core, surface);
 * createTake(take.name, rig.names, r.times, r.rows, { rotation: r.rotation });
 */
import * as THREE from 'three';
import { stabiliseMarkers, FaceFit, type CoreRig } from '../core';
import type { MarkerTake } from './marker-take';
import { actorBlendshapeSteps, type ActorBlendshapeOptions, type ActorBlendshapes } from './actor-blendshapes';
import { runSteps, within, type Steps } from '../math/steps';
import { applySim, correspondMarkers, type Correspondence, type MarkerSurface } from './correspond';
import { bindingOf, type Placement } from './marker-placement';

/** Labels of markers on the skull: forehead, nose bridge, temples, ears, head bands. */
export const SKULL = /fore ?head|nose ?top|nose ?bridge|bridge|temple|ear(?!th)|head ?band|^head/i;

export interface RetargetOptions {
  /** The user's pick of head markers (one flag per marker), instead of the skull markers or the least moving ones. */
  headMarkers?: Uint8Array;
  /** Markers the user placed by hand (label → surface point): they sit there, the others where the automatic correspondence puts them. */
  placed?: Placement;
  /** The frame taken as the actor's neutral (default 0). */
  reference?: number;
  /**
   * 'joint' (default: head pose and weights fitted together on the raw markers), 'direct' (the
   * markers stabilised first, then the weights frame by frame, through in-betweens) or 'ribera'
   * (joint, on the actor's own blendshapes: `actorBasis`, or learnt from this take as a range of
   * motion, actor-blendshapes.ts).
   */
  method?: 'direct' | 'joint' | 'ribera';
  /** The actor's blendshapes at the markers (K × 3M, from an earlier `RetargetResult.actor`), for 'ribera'. */
  actorBasis?: Float32Array;
  /** How the actor's blendshapes are learnt (method 'ribera' without `actorBasis`). */
  ribera?: ActorBlendshapeOptions;
  /** Head markers (the least moving ones, default 6). */
  keepHead?: number;
  /** λₜ, λ₂, λ₁ of the solve (in the rig-size units of the drag; defaults 1e-3 each). */
  temporal?: number;
  l2?: number;
  l1?: number;
  /** Targets whose largest marker displacement is below this share of the largest target's are held at 0 (default 0.05). */
  minResponse?: number;
}

export interface RetargetResult {
  times: Float64Array;
  /** frames × targets. */
  weights: Float32Array;
  /** Per frame the head rotation (x y z w) and translation (rig units). */
  rotation: Float32Array;
  translation: Float32Array;
  correspondence: Correspondence;
  /** Where the automatic correspondence put each marker (before `placed`). */
  autoPoints: Correspondence['points'];
  /** Per target, whether the markers see it (the others were held at 0). */
  seen: boolean[];
  /** The markers' rig-space targets per frame (frames × markers × 3), for drawing and measuring. */
  targets: Float32Array;
  /** Markers used for the head fit. */
  headMarkers: string[];
  /** Method 'ribera': the actor's blendshapes used (and how they were learnt, when from this take). */
  actor?: { basis: Float32Array; learnt?: ActorBlendshapes };
  ms: { stabilise: number; correspond: number; solve: number };
}

/**
 * A frame's marker motion from the take's first frame (x y z per marker), from a result's rig-space
 * `targets` (frames × M × 3): the source vectors of the cross-map and the pairs.
 *
 * @example
 * const source = markerMotion(r.targets, take.labels.length, f);
 */
export function markerMotion(targets: Float32Array, M: number, f: number): Float64Array {
  return Float64Array.from({ length: M * 3 }, (_, i) => targets[f * M * 3 + i] - targets[i]);
}

/**
 * The markers' rest points on the rig and each target's marker displacement at full weight
 * (target-major, 3 per marker), the basis the solves fit, and per target its largest displacement.
 */
export function markerBasis(core: CoreRig, vertices: Uint32Array, bary: Float32Array): { rest: Float32Array; basis: Float32Array; response: number[] } {
  const n = core.targetCount, M = vertices.length / 3;
  core.weights.fill(0);
  core.updateCoefficients();
  const rest = core.points(vertices, bary).slice();
  const basis = new Float32Array(n * M * 3);
  const response: number[] = [];
  for (let k = 0; k < n; k++) {
    core.weights.fill(0);
    core.weights[k] = 1;
    core.updateCoefficients();
    const p = core.points(vertices, bary);
    let most = 0;
    for (let m = 0; m < M; m++) {
      for (let a = 0; a < 3; a++) basis[k * M * 3 + m * 3 + a] = p[m * 3 + a] - rest[m * 3 + a];
      most = Math.max(most, Math.hypot(basis[k * M * 3 + m * 3], basis[k * M * 3 + m * 3 + 1], basis[k * M * 3 + m * 3 + 2]));
    }
    response.push(most);
  }
  core.weights.fill(0);
  core.updateCoefficients();
  return { rest, basis, response };
}

/**
 * Head pose and weights fitted together per frame on the raw markers (the landmark fitter: the
 * head by Procrustes of the rig's marker points at the current expression, alternating with the
 * bounded weight solve), the markers' rest points on the rig as its neutral and each target's
 * marker displacement at full weight as its basis; the take's reference frame calibrates the
 * actor's own neutral.
 */
function* jointFit(take: MarkerTake, model: { rest: Float32Array; basis: Float32Array }, seen: boolean[], skull: Uint8Array, o: RetargetOptions): Steps<Float32Array> {
  const M = take.labels.length, F = take.frames, n = seen.length;
  const neutral = model.rest, basis = model.basis.slice();
  seen.forEach((x, k) => { if (!x) basis.fill(0, k * M * 3, (k + 1) * M * 3); });
  const lo = new Float32Array(n), hi = Float32Array.from(seen, (x) => (x ? 1 : 0));
  const rows = new Float32Array(M * 3).fill(1);
  const poseIds = Uint32Array.from({ length: M }, (_, m) => m);
  const poseW = Float32Array.from(take.labels, (_, m) => (skull[m] ? 1 : 0.25));
  const fit = new FaceFit({ neutral, basis, names: Array.from({ length: n }, (_, k) => `t${k}`), lo, hi }, { landmarkWeights: rows, poseIds, poseWeights: poseW, l2: o.l2 ?? 3e-2, l1: o.l1 ?? 1e-2, temporal: o.temporal ?? 2, poseDepth: 1 });
  const filled = fillGaps(take);
  const out = new Float32Array(F * n);
  try {
    const ref = Math.min(o.reference ?? 0, F - 1);
    fit.calibrate(filled.subarray(ref * M * 3, (ref + 1) * M * 3));
    fit.finishCalibration();
    for (let f = 0; f < F; f++) {
      if (f % 64 === 63) yield f / F;
      fit.fit(filled.subarray(f * M * 3, (f + 1) * M * 3));
      out.set(fit.weights, f * n);
    }
  } finally {
    fit.dispose();
  }
  return out;
}

/** The take's positions with each gap filled by linear interpolation in time (held at the ends). */
export function fillGaps(take: MarkerTake): Float32Array {
  const M = take.labels.length, F = take.frames, out = take.xyz.slice();
  for (let m = 0; m < M; m++) {
    let last = -1;
    for (let f = 0; f <= F; f++) {
      if (f < F && !take.valid[f * M + m]) continue;
      // frames last+1 … f−1 are missing
      for (let g = last + 1; g < f; g++) {
        const a = last >= 0 ? last : f, b = f < F ? f : last;
        if (a < 0 || b < 0 || a >= F || b >= F) continue;
        const u = a === b ? 0 : (g - a) / (b - a);
        for (let k = 0; k < 3; k++) out[(g * M + m) * 3 + k] = (1 - u) * take.xyz[(a * M + m) * 3 + k] + u * take.xyz[(b * M + m) * 3 + k];
      }
      last = f;
    }
  }
  return out;
}

export function retargetMarkers(take: MarkerTake, core: CoreRig, surface: MarkerSurface, o: RetargetOptions = {}): RetargetResult {
  return runSteps(retargetSteps(take, core, surface, o));
}

/**
 * `retargetMarkers` as steps that yield its progress, for a progress bar.
 *
 * @example
 * const r = await runStepsAsync(retargetSteps(take, rig.core, rig.surface, { method: 'ribera' }), (p) => (bar.value = p));
 */
export function* retargetSteps(take: MarkerTake, core: CoreRig, surface: MarkerSurface, o: RetargetOptions = {}): Steps<RetargetResult> {
  const M = take.labels.length, F = take.frames, ref = Math.min(o.reference ?? 0, F - 1);
  const t0 = performance.now();
  // the head rides on the markers a marker set puts on the skull (forehead, nose bridge, temples),
  // when it has three; else on the ones that move least in this take
  const pick = o.headMarkers ?? Uint8Array.from(take.labels, (l) => (SKULL.test(l) ? 1 : 0));
  const st = stabiliseMarkers(take, { reference: ref, keep: o.keepHead ?? 6, pick: pick.reduce((a, b) => a + b, 0) >= 3 ? pick : undefined });
  const t1 = performance.now();
  const corr = correspondMarkers(take.labels, st.xyz.subarray(ref * M * 3, (ref + 1) * M * 3), take.valid.subarray(ref * M, (ref + 1) * M), surface);
  const autoPoints = corr.points;
  if (o.placed) corr.points = corr.points.map((p, m) => o.placed![take.labels[m]] ?? p);
  const t2 = performance.now();
  // the markers' rest points on the rig, and their displacements mapped in by the alignment's s R
  const P = surface.positions;
  const rest = corr.points.map(({ vertices: v, bary: b }) => [0, 1, 2].map((k) => b[0] * P[v[0] * 3 + k] + b[1] * P[v[1] * 3 + k] + b[2] * P[v[2] * 3 + k]));
  const { s, r } = corr.toRig;
  const targets = new Float32Array(F * M * 3);
  const valid = take.valid.slice();
  for (let f = 0; f < F; f++) for (let m = 0; m < M; m++) {
    const i = f * M + m;
    if (!take.valid[i] || !take.valid[ref * M + m]) { valid[i] = 0; targets.set(rest[m], i * 3); continue; }
    const d = [0, 1, 2].map((k) => st.xyz[i * 3 + k] - st.xyz[(ref * M + m) * 3 + k]);
    for (let k = 0; k < 3; k++) targets[i * 3 + k] = rest[m][k] + s * (r[k * 3] * d[0] + r[k * 3 + 1] * d[1] + r[k * 3 + 2] * d[2]);
  }
  const { vertices, bary } = bindingOf(corr.points);
  // targets the markers cannot see (eye rotations, the tongue: they move no marker much) stay at 0
  const model = markerBasis(core, vertices, bary);
  const most = Math.max(...model.response);
  const seen = model.response.map((x) => x >= (o.minResponse ?? 0.05) * most);
  core.setDragFree(seen);
  let weights: Float32Array;
  let actor: RetargetResult['actor'];
  if (o.method === 'ribera') {
    let learnt: ActorBlendshapes | undefined;
    let basis = o.actorBasis;
    if (!basis) {
      const motion = new Float32Array(F * M * 3);
      for (let f = 0; f < F; f++) for (let m = 0; m < M; m++) for (let k = 0; k < 3; k++) motion[(f * M + m) * 3 + k] = targets[(f * M + m) * 3 + k] - rest[m][k];
      learnt = yield* within(actorBlendshapeSteps(motion, F, model.basis, seen, o.ribera), 0.05, 0.7);
      basis = learnt.basis;
    }
    if (basis.length !== model.basis.length) throw new Error(`the actor's blendshapes are for ${basis.length / (M * 3)} targets at ${M} markers; this rig has ${model.basis.length / (M * 3)}`);
    actor = { basis, learnt };
    weights = yield* within(jointFit(take, { rest: model.rest, basis }, seen, pick, o), 0.7, 1);
  } else if ((o.method ?? 'joint') === 'joint') weights = yield* within(jointFit(take, model, seen, pick, o), 0.05, 1);
  else weights = core.retargetMarkers(vertices, bary, targets, valid, F, { temporal: o.temporal ?? 1e-2, l2: o.l2 ?? 1e-2, l1: o.l1 ?? 1e-3 });
  const t3 = performance.now();
  // the head: each frame's rigid map from the reference, expressed in rig space (R' = Ra R Raᵀ)
  const rotation = new Float32Array(F * 4), translation = new Float32Array(F * 3);
  const q = new THREE.Quaternion(), m4 = new THREE.Matrix4();
  const Ra = r;
  for (let f = 0; f < F; f++) {
    const p = st.poses.subarray(f * 12, f * 12 + 12);
    const R = Array.from(p.subarray(0, 9));
    const out = new Array(9).fill(0);
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) { let acc = 0; for (let a = 0; a < 3; a++) for (let b = 0; b < 3; b++) acc += Ra[i * 3 + a] * R[a * 3 + b] * Ra[j * 3 + b]; out[i * 3 + j] = acc; }
    const [a, b, c, d, e, g, h, i, j] = out;
    rotation.set(q.setFromRotationMatrix(m4.set(a, b, c, 0, d, e, g, 0, h, i, j, 0, 0, 0, 0, 1)).toArray(), f * 4);
    const t = applySim({ s, r: Ra, t: [0, 0, 0] }, p, 9);
    translation.set(t, f * 3);
  }
  const times = Float64Array.from({ length: F }, (_, f) => f / take.rate);
  const headMarkers = take.labels.filter((_, m) => st.weights[m] > 0);
  return { times, weights, rotation, translation, correspondence: corr, autoPoints, seen, targets, headMarkers, actor, ms: { stabilise: t1 - t0, correspond: t2 - t1, solve: t3 - t2 } };
}
