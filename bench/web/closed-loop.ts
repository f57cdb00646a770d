/**
 * The closed-loop quality harness for webcam tracking: render the canonical face at known weights
 * and head poses, textured with a real photo (the photo's own landmarks, found by the tracker,
 * become the face's UVs), feed the frames to the tracker as a camera would (30 fps worth of
 * smooth motion), and compare what comes back with what went in.
 *
 * @example
 * const r = await runClosedLoop(photoUrl, { frames: 240 });
 * r.mae.jawOpen; r.maeMean; r.headDeg;
 */
import * as THREE from 'three';
import { loadGltfUrl } from '../../web/io/load-gltf';
import { GUIDED_EXPRESSIONS } from '../../web/track/tracker';
import type { LandmarkModel } from '../../web/track/landmark-client';
import { benchTracker } from './bench-tracker';
import { faceLandmarker } from './mediapipe-landmarker';
import { FaceRender, type FaceRenderOptions } from './face-render';
import * as L from '../../web/rig/default-face/landmarks';
import { seededRandom } from '../../tests/support/random.mjs';
import { mean } from '../../tests/support/stats.mjs';

/** Gaze targets, measured with `gaze: true` (the rig's own eyeballs, turning). */
export const GAZE_TARGETS = ['eyeLookInLeft', 'eyeLookOutLeft', 'eyeLookUpLeft', 'eyeLookDownLeft', 'eyeLookInRight', 'eyeLookOutRight', 'eyeLookUpRight', 'eyeLookDownRight'] as const;

/** Targets MediaPipe's own blendshape head barely reads (cheekPuff ≈ 0, eyeWide and noseSneer ≤ 0.05): measured with `targets`. */
export const FAULT_TARGETS = ['eyeWideLeft', 'eyeWideRight', 'noseSneerLeft', 'noseSneerRight', 'cheekPuff'] as const;

export const QUALITY_TARGETS = ['jawOpen', 'eyeBlinkLeft', 'eyeBlinkRight', 'mouthSmileLeft', 'mouthSmileRight', 'browInnerUp', 'mouthPucker', 'cheekPuff'] as const;

export interface ClosedLoopOptions {
  /** Frames after calibration (default 240: 8 s at 30 fps). */
  frames?: number;
  /** Largest head yaw (default 30°), pitch and roll (default 10°). */
  yawDeg?: number;
  pitchRollDeg?: number;
  seed?: number;
  size?: [number, number];
  /** Frames the last pose is held still at the end, to measure jitter (default 30). */
  jitterFrames?: number;
  /** Diagnostics: render these expressions (held still) and return them with the network's landmarks (red) over the true ones (green). */
  snapshots?: { weights: Record<string, number>; yaw?: number }[];
  /** How many of the fitted weights a snapshot lists (default 6). */
  snapshotTop?: number;
  /** Render settings to try (diagnostics; defaults: FaceRender's). */
  render?: FaceRenderOptions;
  /** The landmark network (default the tracker's: attention). */
  model?: LandmarkModel;
  /** Fit terms to try (defaults: the tracker's own). */
  fit?: { l2?: number; l1?: number; temporal?: number; contourWeight?: number; depthWeight?: number; poseDepth?: number; networkResponse?: null; responseColumns?: null; errorModes?: { shapes: number[][]; l2: number[] } | null; model?: LandmarkModel; blendshapeEvidence?: number };
  /**
   * Gaze instead: the rendered face shows the rig's eyeballs, which look around (both eyes
   * together, up to `gazeMax`, default 0.8) while the head turns; errors are of GAZE_TARGETS.
   */
  gaze?: boolean;
  gazeMax?: number;
  /**
   * Training data instead: every target but gaze and tongueOut may move (each key pose switches a
   * target on with probability `activeP`, default 0.12); errors are over all of them.
   */
  allTargets?: boolean;
  activeP?: number;
  /** These targets move instead of QUALITY_TARGETS (each key pose switches one on with probability `activeP`, default 0.5). */
  targets?: string[];
  /** Diagnostics: fit the rendered landmark vertices themselves (projected), not the network's… */
  oracle?: boolean;
  /** Diagnostics: the network's x, y with the true depth ('xy'), the true x, y with the network's depth ('z'), or the network alone ('net'), each frame detected afresh. */
  hybrid?: 'xy' | 'z' | 'net';
  /**
   * After the neutral calibration, the face makes each of these expressions (true: the studio's
   * GUIDED_EXPRESSIONS, each learnt its way; groups given here learn shapes) (the group's targets
   * at 1, facing the camera) as a user would when asked, and the tracker learns them
   * (`Tracker.calibrateExpression`).
   */
  expressions?: string[][] | true;
  /** Diagnostics: each trace frame also carries the landmarks the fit explained (`delta`). */
  deltas?: boolean;
  /** …with this much Gaussian noise on each coordinate (px, default 0). */
  noisePx?: number;
  /** The face blinks (both eyes shut, 5 of the 20 frames) during the neutral calibration (default false). */
  blinkWhileCalibrating?: boolean;
  /** Tell the tracker the camera's focal length (default true; false: `focalPx` or its default guess). */
  knownFocal?: boolean;
  focalPx?: number;
  /** Also run MediaPipe's Face Landmarker on the same frames, scored by the same code (default false). */
  peer?: boolean;
}

export interface ClosedLoopResult {
  /** The targets that moved (the order of each trace frame's truth and got). */
  targets: string[];
  mae: Record<string, number>;
  maeMean: number;
  /** Per measured target: the slope of the fitted weight on the true one over all frames (1: it reports the whole motion; 0: none of it). */
  slope: Record<string, number>;
  headDeg: number;
  tracked: number;
  frames: number;
  /** Mean distance (px) of the network's landmarks from the rendered landmark vertices, by region. */
  landmarkPx: Record<string, number>;
  /** Per frame: true and fitted weights of the measured targets, and every fitted weight in the basis order (diagnostics). */
  trace: { truth: number[]; got: number[]; scores: number[]; all: number[]; delta?: Float32Array; yaw: number; headErr: number[]; pose: number[] }[];
  /** With `deltas`, each snapshot also carries what the fit explained (`delta`), the network's landmarks (`lm`) and the true ones (`truth`). */
  snapshots?: { got: Record<string, number>; png: string; delta?: Float32Array; lm?: Float32Array; truth?: Float32Array }[];
  /** With `expressions: true`: the targets whose step was refused (moved too little). */
  weak: string[];
  /** With `deltas`: the tracking basis (per target 3 per landmark), its row weights and names. */
  rig?: { basis: Float32Array; rowWeights: Float32Array; names: string[] };
  /** Mean error of frames with |yaw| ≤ 15° and > 15°. */
  maeFrontal: number;
  maeSide: number;
  /**
   * Do-nothing baselines on the same frames: `zero`, every weight 0 and the head facing the camera
   * (the mean |true weight| and the mean true head angle); `neutral`, the tracker's own reading of
   * the neutral face (right after its neutral calibration) held on every frame.
   */
  zero: { mae: Record<string, number>; maeMean: number; headDeg: number };
  neutral: { mae: Record<string, number>; maeMean: number };
  /** With `peer`: MediaPipe's Face Landmarker on the frames the tracker found, as shipped and with its reading of the calibration frames subtracted. */
  peer?: { mae: Record<string, number>; maeMean: number; neutralMaeMean: number };
  /** Mean over frames of the summed weights of all targets the frames do not use (false activations). */
  spurious: number;
  /** Held still for a second (after settling): mean standard deviation of the weights, largest head wobble (°). */
  jitter: number;
  jitterHeadDeg: number;
}

const deg = Math.PI / 180;

export async function runClosedLoop(photoUrl: string, opt: ClosedLoopOptions = {}): Promise<ClosedLoopResult> {
  const frames = opt.frames ?? 240, yawMax = (opt.yawDeg ?? 30) * deg, prMax = (opt.pitchRollDeg ?? 10) * deg;
  const [W, H] = opt.size ?? [640, 480];
  const rnd = seededRandom(opt.seed ?? 7);
  const gauss = () => Math.sqrt(-2 * Math.log(rnd() + 1e-12)) * Math.cos(2 * Math.PI * rnd());

  // the tracker, on its own pose
  const base = `${import.meta.env.BASE_URL}generated/`;
  // one copy of the built-in rig: the tracker copies its basis out before the render takes it over
  const { gltf } = await loadGltfUrl(`${base}canonical-face.glb`);
  // the true landmarks (oracle, or the true x, y) are fitted with the rig's own shapes: the network's response is the network's
  const truthXY = opt.oracle || opt.hybrid === 'z';
  const { tracker, pose: trackPose } = await benchTracker({ ...(truthXY ? { networkResponse: null } : {}), ...opt.fit, model: opt.model ?? opt.fit?.model }, gltf);

  // the rendered face: the built-in rig skinned with the photo (its landmarks become the UVs)
  const img = new Image();
  img.src = photoUrl;
  await img.decode();
  // read direct whatever the tracker's options, so the photo maps onto the face the same way in every run
  const found = await tracker.landmarksOf(img, null, true);
  if (!found.found || !found.landmarks) throw new Error('no face found in the photo');
  const face = FaceRender.fromGltf(gltf, img, found.landmarks, img.width, img.height, { size: [W, H], eyes: opt.gaze ? 'rig' : 'photo', ...opt.render });
  const canvas = face.canvas;
  const names = face.names;
  const targets: readonly string[] = opt.gaze ? GAZE_TARGETS : opt.allTargets ? names.filter((n) => !/^eyeLook|^tongueOut$/.test(n)) : opt.targets ?? QUALITY_TARGETS;
  const missing = targets.filter((n) => !names.includes(n));
  if (missing.length) throw new Error(`the built-in face has no target ${missing.join(', ')}`);
  const activeP = opt.activeP ?? (opt.allTargets ? 0.12 : 0.5);
  const measured = new Set(targets);
  const idx = targets.map((n) => names.indexOf(n));
  const w = new Float32Array(names.length);
  const truthLm = new Float32Array(468 * 3);
  // the camera's intrinsics are known here, and its frames come at 30 fps
  tracker.focalPx = opt.knownFocal === false ? opt.focalPx ?? null : face.focalPx;
  let clock = 0;
  const regions: Record<string, readonly number[]> = {
    lips: [...L.LIPS_OUTER_UPPER, ...L.LIPS_OUTER_LOWER, ...L.LIPS_INNER_UPPER, ...L.LIPS_INNER_LOWER],
    eyes: [...L.LEFT_EYE_UPPER, ...L.LEFT_EYE_LOWER, ...L.RIGHT_EYE_UPPER, ...L.RIGHT_EYE_LOWER],
    brows: [...L.LEFT_BROW_UPPER, ...L.LEFT_BROW_LOWER],
    all: Array.from({ length: 468 }, (_, i) => i),
  };
  let snaps: ClosedLoopResult['snapshots'];
  const lmErr: Record<string, number[]> = Object.fromEntries(Object.keys(regions).map((k) => [k, []]));
  const peer = opt.peer ? await faceLandmarker() : null;
  let peerLast: Record<string, number> = {};
  const render = async (weights: Float32Array, yaw: number, pitch: number, roll: number) => {
    face.render(weights, yaw, pitch, roll);
    face.project(truthLm);
    clock += 1000 / 30;
    if (peer) peerLast = peer.track(canvas, clock).weights;
    if (opt.hybrid) {
      const p = await tracker.landmarksOf(canvas);
      if (!p.found || !p.landmarks) return { found: false };
      const m = truthLm.slice();
      for (let i = 0; i < 468; i++) for (let a = 0; a < 3; a++) if ((a < 2) === (opt.hybrid === 'xy')) m[i * 3 + a] = p.landmarks[i * 3 + a];
      tracker.fitLandmarks(opt.hybrid === 'net' ? p.landmarks : m, W, H, clock);
      return { found: true, landmarks: p.landmarks };
    }
    if (opt.oracle) {
      if (opt.noisePx) for (let i = 0; i < truthLm.length; i++) truthLm[i] += opt.noisePx * gauss();
      tracker.fitLandmarks(truthLm, W, H, clock);
      return { found: true };
    }
    const r = await tracker.trackImage(canvas, clock);
    if (r.found && r.landmarks) {
      for (const [k, ids] of Object.entries(regions)) {
        let s = 0;
        for (const i of ids) s += Math.hypot(r.landmarks[i * 3] - truthLm[i * 3], r.landmarks[i * 3 + 1] - truthLm[i * 3 + 1]);
        lmErr[k].push(s / ids.length);
      }
    }
    return r;
  };

  // neutral calibration: a second of the relaxed face, facing the camera
  const done = tracker.calibrate(20);
  const blink = Float32Array.from(names, (n) => (/^eyeBlink/.test(n) ? 1 : 0));
  const peerRest: Record<string, number> = {};
  for (let f = 0; f < 20; f++) {
    await render(opt.blinkWhileCalibrating && f >= 6 && f < 11 ? blink : w, 0, 0, 0);
    for (const [n, v] of Object.entries(peerLast)) peerRest[n] = (peerRest[n] ?? 0) + v / 20;
  }
  await done;
  // the neutral-only baseline: what the tracker reads on the neutral face, right after calibrating
  const atRest = tracker.weightsByName();

  const steps = opt.expressions === true ? GUIDED_EXPRESSIONS : (opt.expressions ?? []).map((targets) => ({ targets, learn: 'shape' as const }));
  // the studio's steps' targets this face showed too little of (refused, as the studio would); a
  // group asked for by name must be learnt
  const weak: string[] = [];
  for (const { targets: group, learn } of steps) {
    w.fill(0);
    for (const n of group) w[names.indexOf(n)] = 1;
    for (let f = 0; f < 5; f++) await render(w, 0, 0, 0);
    const learnt = tracker.calibrateExpression(group, 300, learn);
    for (let f = 0; f < 11; f++) await render(w, 0, 0, 0);
    const got = await learnt;
    if (got.weak.length && opt.expressions !== true) throw new Error(`the rendered expression moved too little for ${got.weak.join(', ')}`);
    weak.push(...got.weak);
    w.fill(0);
    for (let f = 0; f < 5; f++) await render(w, 0, 0, 0);
  }

  if (opt.snapshots) {
    // diagnostics: each requested expression held for a few frames; what the network and the fit saw
    snaps = [];
    let neutralNet: Float32Array | null = null, neutralTrue = truthLm.slice();
    for (const sn of opt.snapshots) {
      w.fill(0);
      for (const [n, x] of Object.entries(sn.weights)) w[names.indexOf(n)] = x;
      let r: { found: boolean; landmarks?: Float32Array | null } = { found: false };
      for (let f = 0; f < 6; f++) r = await render(w, (sn.yaw ?? 0) * deg, 0, 0);
      const got = Object.entries(tracker.weightsByName()).filter(([, x]) => x > 0.05).sort((x, y) => y[1] - x[1]).slice(0, opt.snapshotTop ?? 6);
      const c2 = document.createElement('canvas');
      c2.width = W; c2.height = H;
      const g = c2.getContext('2d')!;
      g.drawImage(canvas, 0, 0);
      const dot = (lm: Float32Array, col: string) => { g.fillStyle = col; for (let i = 0; i < 468; i++) g.fillRect(lm[i * 3] - 1, lm[i * 3 + 1] - 1, 2, 2); };
      dot(truthLm, '#0f0');
      if (r.landmarks) dot(r.landmarks, '#f00');
      g.fillStyle = '#fff'; g.font = '14px sans-serif';
      g.fillText(got.map(([k, x]) => `${k} ${x.toFixed(2)}`).join('  '), 8, H - 10);
      // how much of the true image motion (from the neutral) the network reports: <Δnet, Δtrue> / |Δtrue|²
      if (neutralNet && r.landmarks) {
        let num = 0, den = 0;
        for (let i = 0; i < 468; i++) for (let a = 0; a < 2; a++) {
          const dt = truthLm[i * 3 + a] - neutralTrue[i * 3 + a], dn = r.landmarks[i * 3 + a] - neutralNet[i * 3 + a];
          num += dt * dn; den += dt * dt;
        }
        got.push(['imageGain', num / den]);
      }
      if (!neutralNet && r.landmarks) { neutralNet = r.landmarks.slice(); neutralTrue = truthLm.slice(); }
      snaps.push({ got: Object.fromEntries(got), png: c2.toDataURL(), delta: opt.deltas ? tracker.residualDelta() : undefined, lm: opt.deltas && r.landmarks ? r.landmarks.slice() : undefined, truth: opt.deltas ? truthLm.slice() : undefined });
      w.fill(0);
      for (let f = 0; f < 4; f++) await render(w, 0, 0, 0);
    }
  }

  // smooth random motion: a new target pose every 12 frames, eased in between
  const gazeMax = opt.gazeMax ?? 0.8;
  /** Both eyes look the same way: h > 0 towards the face's left (+x: left eye out, right eye in), v > 0 up. */
  const gazeWeights = (h: number, v: number) => {
    const o: Record<string, number> = { eyeLookOutLeft: Math.max(h, 0), eyeLookInRight: Math.max(h, 0), eyeLookInLeft: Math.max(-h, 0), eyeLookOutRight: Math.max(-h, 0), eyeLookUpLeft: Math.max(v, 0), eyeLookUpRight: Math.max(v, 0), eyeLookDownLeft: Math.max(-v, 0), eyeLookDownRight: Math.max(-v, 0) };
    return GAZE_TARGETS.map((n) => o[n]);
  };
  const keyPose = () => ({
    w: opt.gaze ? gazeWeights((rnd() * 2 - 1) * gazeMax, (rnd() * 2 - 1) * gazeMax) : idx.map(() => (rnd() < 1 - activeP ? 0 : rnd())),
    yaw: (rnd() * 2 - 1) * yawMax, pitch: (rnd() * 2 - 1) * prMax, roll: (rnd() * 2 - 1) * prMax,
  });
  let a = { w: idx.map(() => 0), yaw: 0, pitch: 0, roll: 0 }, b = keyPose();
  const err: number[][] = targets.map(() => []);
  const peerErr: number[][] = targets.map(() => []), peerNeutralErr: number[][] = targets.map(() => []);
  const headErr: number[] = [];
  const spurious: number[] = [];
  const trace: ClosedLoopResult['trace'] = [];
  let tracked = 0;
  const qTrue = new THREE.Quaternion(), qEst = new THREE.Quaternion(), qErr = new THREE.Quaternion();
  for (let f = 0; f < frames; f++) {
    const u = (f % 12) / 12, e = u * u * (3 - 2 * u);
    if (f % 12 === 0 && f > 0) { a = b; b = keyPose(); }
    const lerp = (x: number, y: number) => x + (y - x) * e;
    w.fill(0);
    idx.forEach((i, k) => { w[i] = lerp(a.w[k], b.w[k]); });
    const yaw = lerp(a.yaw, b.yaw), pitch = lerp(a.pitch, b.pitch), roll = lerp(a.roll, b.roll);
    const r = await render(w, yaw, pitch, roll);
    if (!r.found) continue;
    tracked++;
    const got = tracker.weightsByName();
    targets.forEach((n, k) => err[k].push(Math.abs(got[n] - w[idx[k]])));
    if (peer) targets.forEach((n, k) => { peerErr[k].push(Math.abs((peerLast[n] ?? 0) - w[idx[k]])); peerNeutralErr[k].push(Math.abs(Math.max(0, (peerLast[n] ?? 0) - (peerRest[n] ?? 0)) - w[idx[k]])); });
    spurious.push(Object.entries(got).reduce((acc, [n, v]) => acc + (measured.has(n) ? 0 : v), 0));
    qTrue.setFromEuler(new THREE.Euler(pitch, yaw, roll, 'YXZ'));
    qEst.fromArray(trackPose.rotation);
    const angle = qTrue.angleTo(qEst) / deg;
    headErr.push(angle);
    // the head error as a rotation vector (degrees, head frame), for diagnostics
    qErr.copy(qEst).invert().multiply(qTrue);
    const axis = new THREE.Vector3(qErr.x, qErr.y, qErr.z).multiplyScalar(Math.sign(qErr.w) || 1).normalize();
    const sc = tracker.scores;
    trace.push({ truth: idx.map((i) => w[i]), got: targets.map((n) => got[n]), scores: targets.map((n) => sc[n] ?? NaN), all: Array.from(tracker.basis.names, (n) => got[n]), delta: opt.deltas ? tracker.residualDelta() : undefined, yaw: yaw / deg, headErr: axis.multiplyScalar(angle).toArray(), pose: [yaw / deg, pitch / deg, roll / deg] });
  }
  const mae = Object.fromEntries(targets.map((n, k) => [n, mean(err[k])]));
  const baseline = (reading: (k: number) => number) => Object.fromEntries(targets.map((n, k) => [n, mean(trace.map((t) => Math.abs(reading(k) - t.truth[k])))]));
  const zeroMae = baseline(() => 0), neutralMae = baseline((k) => atRest[targets[k]] ?? 0);
  const zeroHead = mean(trace.map((t) => new THREE.Quaternion().setFromEuler(new THREE.Euler(t.pose[1] * deg, t.pose[0] * deg, t.pose[2] * deg, 'YXZ')).angleTo(new THREE.Quaternion()) / deg));
  const slope = Object.fromEntries(targets.map((n, k) => {
    const x = trace.map((t) => t.truth[k]), y = trace.map((t) => t.got[k]), mx = mean(x), my = mean(y);
    const sxx = x.reduce((a, v) => a + (v - mx) ** 2, 0);
    return [n, sxx > 0 ? x.reduce((a, v, i) => a + (v - mx) * (y[i] - my), 0) / sxx : NaN];
  }));
  // away from frontal: the mean error of the frames turned more than 15°, and of the others
  const side = (far: boolean) => mean(trace.filter((t) => Math.abs(t.yaw) > 15 === far).flatMap((t) => t.truth.map((x, k) => Math.abs(t.got[k] - x))));
  // jitter: the last key pose held still for a second; how much do weights and head move?
  const held: number[][] = [], heldHead: number[] = [];
  const qHeld = new THREE.Quaternion();
  for (let f = 0; f < (opt.jitterFrames ?? 30); f++) {
    w.fill(0);
    idx.forEach((i, k) => { w[i] = b.w[k]; });
    const r = await render(w, b.yaw, b.pitch, b.roll);
    if (!r.found) continue;
    const got = tracker.weightsByName();
    held.push(targets.map((n) => got[n]));
    qEst.fromArray(trackPose.rotation);
    if (f === 10) qHeld.copy(qEst);
    if (f > 10) heldHead.push(qHeld.angleTo(qEst) / deg);
  }
  const settled = held.slice(10);
  const sd = (v: number[]) => { const m = mean(v); return Math.sqrt(mean(v.map((x) => (x - m) ** 2))); };
  const jitter = mean(targets.map((_, k) => sd(settled.map((h) => h[k]))));
  face.dispose();
  tracker.dispose();
  peer?.close();
  const peerMae = Object.fromEntries(targets.map((n, k) => [n, mean(peerErr[k])]));
  const rig = opt.deltas ? { basis: tracker.basis.basis, rowWeights: tracker.rowWeights, names: tracker.basis.names } : undefined;
  const landmarkPx = Object.fromEntries(Object.entries(lmErr).map(([k, e]) => [k, mean(e)]));
  return { targets: [...targets], rig, mae, slope, maeMean: mean(Object.values(mae)), headDeg: mean(headErr), tracked, frames, landmarkPx, trace, snapshots: snaps, weak, maeFrontal: side(false), maeSide: side(true), jitter, jitterHeadDeg: Math.max(0, ...heldHead), spurious: mean(spurious),
    zero: { mae: zeroMae, maeMean: mean(Object.values(zeroMae)), headDeg: zeroHead }, neutral: { mae: neutralMae, maeMean: mean(Object.values(neutralMae)) },
    peer: peer ? { mae: peerMae, maeMean: mean(Object.values(peerMae)), neutralMaeMean: mean(targets.map((_, k) => mean(peerNeutralErr[k]))) } : undefined };
}
