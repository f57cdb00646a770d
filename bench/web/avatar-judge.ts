/**
 * The out-of-rig tracking judge (issue 17 §1): the Ready Player Me avatar — its own textures, its
 * artist's ARKit targets, glasses and beanie — rendered at the weights of real Live Link Face takes
 * (so targets move together as real faces move them), its head turned by the head bone (±30° yaw,
 * ±15° pitch, some roll and a sideways drift), under two lighting setups, into the tracker, which
 * knows neither the rig nor the focal length. The truth is the curves' weights. Nothing the tracker
 * ships is learnt from this avatar or these curves.
 *
 * @example
 * const r = await avatarJudge(glbBytes, [{ take: rom, light: 'studio' }, { take: talk, light: 'window' }]);
 * r.uncalibrated.maeMean; r.zero.maeMean; r.calibrated.headDeg;
 */
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { cleanWithDatabase, motionDatabase } from '../../web/record/clean-with-database';
import { createTake, mapColumns, sampleTake, type Take } from '../../web/record/take';
import { benchTracker } from './bench-tracker';
import { GUIDED_EXPRESSIONS, type Tracker, type TrackerOptions } from '../../web/track/tracker';
import { QUALITY_TARGETS } from './closed-loop';
import { faceLandmarker } from './mediapipe-landmarker';
import { correlation } from '../../tests/support/stats.mjs';

export type Lighting = 'studio' | 'window';

export interface AvatarScore {
  /** Per target: MAE, slope of the reading on the truth, Pearson r (targets with motion). */
  perTarget: Record<string, { mae: number; slope: number; r: number }>;
  /** Mean MAE over the 51 judged targets (all but tongueOut), and over the eight headline ones. */
  maeMean: number;
  headlineMean: number;
  /** Rest-relative head angle error (degrees, mean). */
  headDeg: number;
  /** On the neutral frames (every true weight 0): the largest mean reading of any target. */
  neutralMax: number;
  neutralWorst: string;
  /** The same on the first, still neutral frames (where the automatic neutral is made), for the uncalibrated pass. */
  leadNeutralMax?: number;
  leadNeutralWorst?: string;
  frames: number;
}

export interface AvatarJudge {
  /**
   * What the MAE can be brought to at all on these frames, over the same 51 targets: `bestConstant`,
   * each target read as its true curve's median on every frame (an oracle that sees nothing but
   * knows the takes); `affine`, each tracker's readings through the affine map per target that fits
   * the truth best on these very frames (an oracle calibration: a bound on what any per-target
   * calibration of the same readings could reach).
   */
  bounds: { bestConstant: number; affine: { calibrated: number; mediapipe: number } };
  /** MediaPipe's Face Landmarker on the same frames, as shipped, and with its reading of the first neutral frames subtracted. */
  mediapipe: AvatarScore;
  mediapipeNeutral: AvatarScore;
  /** The blendshape network as Blendface runs it (its scores alone, uncalibrated; all zero when the tracker does not run it), and the median r of its scores with MediaPipe's. */
  network: AvatarScore;
  networkVsMediapipe: number;
  uncalibrated: AvatarScore;
  /**
   * The neutral-only trackers: each tracker's uncalibrated reading of the still neutral face (its
   * mean over the first 20 frames) held on every scored frame. Blendface after *Calibrate neutral*
   * and MediaPipe with its neutral subtracted would hold 0 there: the all-zero tracker.
   */
  neutralOnly: AvatarScore;
  mediapipeNeutralOnly: AvatarScore;
  /** After *Calibrate neutral* on the first still, neutral frames. */
  calibrated: AvatarScore;
  /**
   * After *Calibrate neutral* and then *Calibrate expressions*, the avatar performing each guided
   * step (its targets at 1, held for a second) before the takes; null when not run.
   */
  personal: AvatarScore | null;
  /** What each guided step learnt on the avatar (targets), and what it refused as too weak. */
  steps: { label: string; learnt: string[]; weak: string[]; measured: Record<string, { shape: number; score: number }> }[];
  /**
   * With `headTrace`: per frame the true turn (radians, Euler YXZ), whether it is a neutral frame
   * (held: one of the moving ones), the rest-relative rotations read on the scored frames
   * (quaternions x y z w; null: none) and the calibrated pass's observations (see toObservations).
   */
  headTrace?: { yaw: number; pitch: number; roll: number; shift: number; neutral: boolean; held: boolean; ours: number[] | null; mediapipe: number[] | null; observations: number[] | null }[];
  /** With `readings`: per scored frame (row-major over `names`) the truth and the readings, and the true head turn (radians) and take. */
  readings?: { names: string[]; truth: number[]; calibrated: number[]; uncalibrated: number[]; mediapipe: number[]; yaw: number[]; pitch: number[]; take: number[] };
  /** The focal length the tracker was told (null: it assumed its default). */
  focalPx?: number | null;
  zero: AvatarScore;
  /**
   * Chai et al.'s *Clean with database* on the calibrated readings: each take's readings cleaned
   * against the other takes' true curves (never its own), scored on the same frames as `calibrated`.
   */
  cleaned: AvatarScore;
  /** The baseline for `cleaned`: the same readings averaged over the same window (±0.2 s, 5 taps), no database. */
  smoothed: AvatarScore;
  /** Frames whose face was found, of those rendered. */
  trackedFraction: number;
  snapshots: string[];
}

export interface AvatarJudgeOptions {
  /** Every n-th frame of each take (default 3), at most `maxFrames` per take (default 300). */
  step?: number;
  maxFrames?: number;
  size?: [number, number];
  /** Frames whose render to keep as PNG data URLs (for looking at). */
  snapshots?: number[];
  /** The tracker's options (an ablation: a layer off), default the studio's. */
  tracker?: TrackerOptions;
  /** Run MediaPipe beside it (default true; off for ablations, whose baseline is the full tracker). */
  peer?: boolean;
  /** Run the pass with the guided expression calibration too (default true). */
  expressions?: boolean;
  /** The tracker's options for the pass with the expression steps (default `tracker`). */
  personalTracker?: TrackerOptions;
  /** How the guided steps but the jaw's learn from the landmarks (default: as the studio asks, GUIDED_EXPRESSIONS). */
  stepLearning?: import('../../web/track/tracker').ExpressionLearning;
  /** Tell the tracker the camera's true focal length, or this one in pixels (a diagnostic; the judge's figures are read without it). */
  knownFocal?: boolean | number;
  /** Keep each scored frame's true head turn and both trackers' rest-relative rotations (`headTrace`; a diagnostic). */
  headTrace?: boolean;
  /** Keep the scored frames' true weights and both trackers' readings (`readings`; a diagnostic). */
  readings?: boolean;
}

const deg = Math.PI / 180;

/** The avatar, a camera on its face and the two lights. */
async function stage(glb: Uint8Array, size: [number, number]) {
  const gltf = await new GLTFLoader().parseAsync(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer, '');
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x30343c);
  scene.add(gltf.scene);
  gltf.scene.updateMatrixWorld(true);
  const morphs: THREE.Mesh[] = [];
  gltf.scene.traverse((o) => { const m = o as THREE.Mesh; if (m.isMesh && m.morphTargetDictionary) morphs.push(m); });
  const headMesh = morphs.find((m) => /head$/i.test(m.name)) ?? morphs.find((m) => /head/i.test(m.name) && !/wear/i.test(m.name)) ?? morphs[0];
  // the head as drawn (skinned, neck to crown), the camera on it: it fills 85% of the frame's height (the face about 45%, as a laptop webcam sees it)
  const box = new THREE.Box3().setFromObject(headMesh, true);
  const centre = box.getCenter(new THREE.Vector3()), extent = box.getSize(new THREE.Vector3());
  const camera = new THREE.PerspectiveCamera(30, size[0] / size[1], 0.05, 10);
  const distance = extent.y / 0.85 / (2 * Math.tan(15 * deg));
  camera.position.set(centre.x, centre.y, centre.z + distance);
  camera.lookAt(centre);
  const directional = (colour: number, intensity: number, x: number, y: number, z: number) => {
    const l = new THREE.DirectionalLight(colour, intensity);
    l.position.set(centre.x + x, centre.y + y, centre.z + z);
    l.target.position.copy(centre);
    scene.add(l.target);
    return l;
  };
  const lights = {
    studio: [new THREE.HemisphereLight(0xffffff, 0x555555, 1.6), directional(0xffffff, 1.6, 0.3, 0.6, 1)],
    window: [new THREE.AmbientLight(0xffffff, 0.45), directional(0xffe2c0, 3.0, 1, 0.3, 0.4)],
  } satisfies Record<Lighting, THREE.Light[]>;
  for (const l of Object.values(lights).flat()) scene.add(l);
  const bone = gltf.scene.getObjectByName('Head') ?? null;
  const bind = bone?.quaternion.clone() ?? new THREE.Quaternion();
  const root = gltf.scene.position.clone();
  const canvas = document.createElement('canvas');
  canvas.width = size[0]; canvas.height = size[1];
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  const qParent = new THREE.Quaternion(), qDelta = new THREE.Quaternion();
  return {
    canvas,
    /** The camera's focal length in pixels. */
    focalPx: size[1] / 2 / Math.tan(15 * deg),
    names: [...new Set(morphs.flatMap((m) => Object.keys(m.morphTargetDictionary!)))],
    dispose: () => renderer.dispose(),
    render(weights: Record<string, number>, yaw: number, pitch: number, roll: number, shift: number, light: Lighting) {
      for (const m of morphs) for (const [name, i] of Object.entries(m.morphTargetDictionary!)) m.morphTargetInfluences![i] = weights[name] ?? 0;
      for (const [k, ls] of Object.entries(lights)) for (const l of ls) l.visible = k === light;
      qDelta.setFromEuler(new THREE.Euler(pitch, yaw, roll, 'YXZ'));
      if (bone) {
        // the turn in world axes, expressed in the bone's parent frame
        bone.parent!.getWorldQuaternion(qParent);
        bone.quaternion.copy(qParent.clone().invert().multiply(qDelta).multiply(qParent).multiply(bind));
      }
      gltf.scene.position.set(root.x + shift * extent.x, root.y, root.z);
      gltf.scene.updateMatrixWorld(true);
      renderer.render(scene, camera);
      return qDelta.clone();
    },
  };
}

/** Scores readings (frames × names) against the truth (same layout). */
/** The median over targets of the Pearson r between two readings of the same frames (targets where both vary). */
function medianAgreement(names: string[], a: Float32Array, b: Float32Array): number {
  const n = names.length, F = a.length / n, rs: number[] = [];
  for (let k = 0; k < n; k++) {
    const x = Array.from({ length: F }, (_, f) => a[f * n + k]), y = Array.from({ length: F }, (_, f) => b[f * n + k]);
    const sd = (v: number[]) => { const m = v.reduce((s, q) => s + q, 0) / v.length; return Math.sqrt(v.reduce((s, q) => s + (q - m) ** 2, 0) / v.length); };
    if (sd(x) > 1e-3 && sd(y) > 1e-3) rs.push(correlation(x, y));
  }
  rs.sort((p, q) => p - q);
  return rs.length ? rs[rs.length >> 1] : NaN;
}

/** Mean over the judged targets (all but tongueOut) of `f(k)`. */
const judgedMean = (names: string[], f: (k: number) => number) => {
  const ks = names.flatMap((n, k) => (n === 'tongueOut' ? [] : [k]));
  return ks.reduce((s, k) => s + f(k), 0) / ks.length;
};

/** The MAE of reading every target as its true curve's median (frames × names, row-major). */
function bestConstantMae(names: string[], truth: Float32Array): number {
  const n = names.length, F = truth.length / n;
  return judgedMean(names, (k) => {
    const y = Float32Array.from({ length: F }, (_, f) => truth[f * n + k]).sort();
    const m = y[F >> 1];
    return y.reduce((s, v) => s + Math.abs(v - m), 0) / F;
  });
}

/** The MAE of `got` after each target's least-squares affine map onto the truth, clamped to [0, 1]. */
function oracleAffineMae(names: string[], truth: Float32Array, got: Float32Array): number {
  const n = names.length, F = truth.length / n;
  return judgedMean(names, (k) => {
    let sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (let f = 0; f < F; f++) { const x = got[f * n + k], y = truth[f * n + k]; sx += x; sy += y; sxx += x * x; sxy += x * y; }
    const d = F * sxx - sx * sx, a = d > 1e-12 ? (F * sxy - sx * sy) / d : 0, b = (sy - a * sx) / F;
    let e = 0;
    for (let f = 0; f < F; f++) e += Math.abs(Math.min(1, Math.max(0, a * got[f * n + k] + b)) - truth[f * n + k]);
    return e / F;
  });
}

function score(names: string[], truth: Float32Array, got: Float32Array, headErr: number[], neutral: boolean[]): AvatarScore {
  const n = names.length, F = truth.length / n;
  const perTarget: AvatarScore['perTarget'] = {};
  let sum = 0, count = 0, head = 0, hc = 0;
  names.forEach((name, k) => {
    if (name === 'tongueOut') return;
    let e = 0, sx = 0, sy = 0;
    for (let f = 0; f < F; f++) { const x = truth[f * n + k], y = got[f * n + k]; e += Math.abs(y - x); sx += x; sy += y; }
    const mx = sx / F, my = sy / F;
    let sxx = 0, sxy = 0, syy = 0;
    for (let f = 0; f < F; f++) { const x = truth[f * n + k] - mx, y = got[f * n + k] - my; sxx += x * x; sxy += x * y; syy += y * y; }
    perTarget[name] = { mae: e / F, slope: sxx > 0 ? sxy / sxx : NaN, r: sxx > 0 && syy > 0 ? sxy / Math.sqrt(sxx * syy) : NaN };
    sum += e / F; count++;
  });
  for (const h of headErr) { head += h; hc++; }
  let neutralMax = 0, neutralWorst = '';
  const nf = neutral.filter(Boolean).length;
  names.forEach((name, k) => {
    if (name === 'tongueOut' || !nf) return;
    let s = 0;
    for (let f = 0; f < F; f++) if (neutral[f]) s += got[f * n + k];
    if (s / nf > neutralMax) { neutralMax = s / nf; neutralWorst = name; }
  });
  const headline = QUALITY_TARGETS.map((t) => perTarget[t]?.mae ?? NaN);
  return { perTarget, maeMean: sum / count, headlineMean: headline.reduce((a, b) => a + b, 0) / headline.length, headDeg: head / Math.max(1, hc), neutralMax, neutralWorst, frames: F };
}

/**
 * Runs the judge: `takes` are the curves (each with its lighting), rendered in turn after 30 still,
 * neutral frames (the calibrated pass calibrates on their first 20); before each take but the first,
 * 30 more neutral frames with the head moving, under that take's light: the uncalibrated neutral
 * figure is read on those (a neutral face the tracker has not just seen still).
 */
export async function avatarJudge(glb: Uint8Array, takes: { take: Take; light: Lighting }[], o: AvatarJudgeOptions = {}): Promise<AvatarJudge> {
  const size = o.size ?? [640, 480], step = o.step ?? 3, most = o.maxFrames ?? 300;
  const st = await stage(glb, size);
  // the frames: 30 neutral and still, then each take's, with the head moving
  const frames: { w: Record<string, number>; yaw: number; pitch: number; roll: number; shift: number; light: Lighting; t: number; neutral: boolean; held?: boolean; take: number; s: number }[] = [];
  let t = 0;
  const motion = (s: number) => ({ yaw: 30 * deg * Math.sin(s / 2.3), pitch: 15 * deg * Math.sin(s / 1.7 + 1), roll: 6 * deg * Math.sin(s / 3.1 + 2), shift: 0.15 * Math.sin(s / 2.9) });
  for (let f = 0; f < 30; f++) frames.push({ w: {}, yaw: 0, pitch: 0, roll: 0, shift: 0, light: 'studio', t: (t += 1000 / 30), neutral: true, take: -1, s: 0 });
  for (const [ti, { take, light }] of takes.entries()) {
    if (ti > 0) for (let f = 0; f < 30; f++) frames.push({ w: {}, ...motion(f / 10), light, t: (t += 1000 / 30), neutral: true, held: true, take: -1, s: 0 });
    const cols = mapColumns(take.names, st.names);
    const m = take.names.length;
    let used = 0;
    for (let f = 0; f < take.times.length && used < most; f += step, used++) {
      const w: Record<string, number> = {};
      st.names.forEach((name, k) => { if (cols[k] >= 0) w[name] = take.weights[f * m + cols[k]]; });
      const s = take.times[f];
      frames.push({ w, ...motion(s), light, t: (t += (1000 * step) / 30), neutral: false, take: ti, s });
    }
  }
  const names = st.names.filter((nm) => /^[a-z]+[A-Z]/.test(nm) && !/^viseme/.test(nm));
  const truth = new Float32Array(frames.length * names.length);
  frames.forEach((fr, f) => names.forEach((nm, k) => { truth[f * names.length + k] = fr.w[nm] ?? 0; }));
  const snapshots: string[] = [];
  const steps: AvatarJudge['steps'] = [];
  // the guided expression calibration, performed by the avatar facing the camera: each step's
  // targets ramped to 1 over four frames, held until the step is learnt, then four relaxed frames;
  // returns the frame time it took
  const perform = async (tracker: Tracker, t0: number) => {
    let t = t0;
    const show = async (w: Record<string, number>, s: number) => { const m = motion(s); st.render(w, 0.15 * m.yaw, 0.15 * m.pitch, 0, 0, 'studio'); await tracker.trackImage(st.canvas, (t += 1000 / 30)); };
    for (const step of GUIDED_EXPRESSIONS) {
      const at = (a: number) => Object.fromEntries(step.targets.map((n) => [n, a]));
      for (let i = 1; i <= 4; i++) await show(at(i / 4), t / 1000);
      let settled = false;
      const learnt = tracker.calibrateExpression(step.targets, 1000, o.stepLearning && step.learn !== 'shape' ? o.stepLearning : step.learn).then((r) => { settled = true; return r; });
      for (let i = 0; i < 90 && !settled; i++) await show(at(1), t / 1000);
      tracker.skipExpression();
      const r = await learnt;
      steps.push({ label: step.label, learnt: r.learnt, weak: r.weak, measured: r.measured ?? {} });
      for (let i = 0; i < 4; i++) await show({}, t / 1000);
    }
    return t - t0;
  };
  const pass = async (calibrate: boolean, personal = false, options = o.tracker) => {
    const { tracker, pose } = await benchTracker(options);
    tracker.focalPx = typeof o.knownFocal === 'number' ? o.knownFocal : o.knownFocal ? st.focalPx : null;
    const got = new Float32Array(truth.length);
    // the blendshape network's own scores, when the tracker runs it
    const scores = new Float32Array(truth.length);
    const headErr: number[] = [];
    const rel: (number[] | null)[] = frames.map(() => null);
    // with `headTrace`, each frame's observations as the fit gets them (perspective undone with the focal length assumed)
    const obs: (number[] | null)[] = frames.map(() => null);
    let last: Float32Array | null = null;
    if (o.headTrace) tracker.onObservation = (x) => { last = x; };
    let found = 0, rest: THREE.Quaternion | null = null;
    const done = calibrate ? tracker.calibrate(20) : null;
    // frame time the expression steps took (after the still neutral frames)
    let dt = 0;
    for (let f = 0; f < frames.length; f++) {
      const fr = frames[f];
      if (personal && f > 0 && frames[f - 1].neutral && !frames[f - 1].held && !(fr.neutral && !fr.held)) dt += await perform(tracker, frames[f - 1].t + dt);
      const qTrue = st.render(fr.w, fr.yaw, fr.pitch, fr.roll, fr.shift, fr.light);
      if (!calibrate && o.snapshots?.includes(f)) snapshots.push(st.canvas.toDataURL('image/png'));
      const r = await tracker.trackImage(st.canvas, fr.t + dt);
      if (calibrate && f === 20) await done;
      if (!r.found) continue;
      if (last) { obs[f] = Array.from(last as Float32Array); last = null; }
      found++;
      const w = tracker.weightsByName();
      const sc = tracker.scores;
      names.forEach((nm, k) => { got[f * names.length + k] = w[nm] ?? 0; scores[f * names.length + k] = sc[nm] ?? 0; });
      const q = new THREE.Quaternion().fromArray(pose.rotation);
      if (!rest && f >= 20) rest = q.clone();
      if (rest && !fr.neutral) { const qr = q.clone().multiply(rest.clone().invert()); headErr.push(qr.angleTo(qTrue) / deg); rel[f] = qr.toArray(); }
    }
    return { got, scores, headErr, found, rel, obs, focalPx: tracker.focalPx };
  };
  /** Per target, the mean of a pass's readings over the first 20 frames (still and neutral). */
  const stillReading = (got: Float32Array) => names.map((_, k) => { let s = 0; for (let f = 0; f < 20; f++) s += got[f * names.length + k]; return s / 20; });
  // the peer: MediaPipe's Face Landmarker on the same frames, scored by the same code
  const peerPass = async () => {
    const peer = await faceLandmarker();
    const got = new Float32Array(truth.length);
    const headErr: number[] = [];
    const rel: (number[] | null)[] = frames.map(() => null);
    let rest: THREE.Quaternion | null = null;
    try {
      for (let f = 0; f < frames.length; f++) {
        const fr = frames[f];
        const qTrue = st.render(fr.w, fr.yaw, fr.pitch, fr.roll, fr.shift, fr.light);
        const r = peer.track(st.canvas, fr.t);
        if (!r.found) continue;
        names.forEach((nm, k) => { got[f * names.length + k] = r.weights[nm] ?? 0; });
        const q = new THREE.Quaternion().fromArray(r.rotation);
        if (!rest && f >= 20) rest = q.clone();
        if (rest && !fr.neutral) { const qr = q.clone().multiply(rest.clone().invert()); headErr.push(qr.angleTo(qTrue) / deg); rel[f] = qr.toArray(); }
      }
    } finally {
      peer.close();
    }
    // its neutral reading (the first 20 still frames) subtracted, as a user would calibrate it
    const base = stillReading(got);
    const neutralSub = Float32Array.from(got, (v, i) => Math.max(0, v - base[i % names.length]));
    return { got, neutralSub, headErr, rel };
  };
  try {
    const raw = await pass(false);
    const cal = await pass(true);
    const own = o.expressions === false ? null : await pass(true, true, o.personalTracker);
    const mp = o.peer === false ? { got: new Float32Array(truth.length), neutralSub: new Float32Array(truth.length), headErr: [] as number[], rel: frames.map(() => null) } : await peerPass();
    // the neutral figures: on the moving neutral frames between the takes (on the still ones first, if there is one take)
    const neutral = frames.some((fr) => fr.held) ? frames.map((fr) => !!fr.held) : frames.map((fr) => fr.neutral);
    const still = frames.map((fr) => fr.neutral && !fr.held);
    // the calibrated pass is scored after its calibration frames; the others on every frame
    const scored = frames.map((fr) => !fr.neutral);
    const pick = (x: Float32Array) => Float32Array.from(frames.flatMap((_, f) => (scored[f] ? Array.from(x.subarray(f * names.length, (f + 1) * names.length)) : [])));
    const tScored = pick(truth);
    const scoredFrames = frames.filter((_, f) => scored[f]);
    const zeroHead = scoredFrames.map((fr) => new THREE.Quaternion().setFromEuler(new THREE.Euler(fr.pitch, fr.yaw, fr.roll, 'YXZ')).angleTo(new THREE.Quaternion()) / deg);
    const uncal = score(names, tScored, pick(raw.got), raw.headErr, []);
    // a reading of the first 20 still neutral frames, held on every scored frame
    const held = (got: Float32Array) => { const base = stillReading(got); return Float32Array.from(tScored, (_, i) => base[i % names.length]); };
    // each take's calibrated readings, as a take at the curves' own times, cleaned against the others
    const cleaned = Float32Array.from(cal.got), smoothed = Float32Array.from(cal.got);
    takes.forEach((_, ti) => {
      const idx = frames.flatMap((fr, f) => (fr.take === ti ? [f] : []));
      const others = takes.filter((_, j) => j !== ti).map((x) => x.take);
      if (!idx.length || !others.length) return;
      const rows = idx.map((f) => cal.got.subarray(f * names.length, (f + 1) * names.length));
      const read = createTake('read', names, idx.map((f) => frames[f].s), rows);
      const c = cleanWithDatabase(read, motionDatabase(others, names)).weights;
      idx.forEach((f, i) => cleaned.set(c.subarray(i * names.length, (i + 1) * names.length), f * names.length));
      const tap = new Float32Array(names.length);
      idx.forEach((f, i) => {
        const acc = new Float32Array(names.length);
        for (let q = -2; q <= 2; q++) { sampleTake(read, read.times[i] + 0.1 * q, tap); for (let k = 0; k < names.length; k++) acc[k] += tap[k] / 5; }
        smoothed.set(acc, f * names.length);
      });
    });
    // the largest mean reading on the neutral frames, of readings over every frame
    const neutralOf = (got: Float32Array) => { const { neutralMax, neutralWorst } = score(names, truth, got, [], neutral); return { neutralMax, neutralWorst }; };
    Object.assign(uncal, neutralOf(raw.got));
    const lead = score(names, truth, raw.got, [], still);
    uncal.leadNeutralMax = lead.neutralMax;
    uncal.leadNeutralWorst = lead.neutralWorst;
    return {
      bounds: { bestConstant: bestConstantMae(names, tScored), affine: { calibrated: oracleAffineMae(names, tScored, pick(cal.got)), mediapipe: oracleAffineMae(names, tScored, pick(mp.neutralSub)) } },
      mediapipe: score(names, tScored, pick(mp.got), mp.headErr, []),
      // the blendshape network as Blendface runs it (ONNX, its own crops), uncalibrated, and how its
      // scores follow MediaPipe's on the same frames (median r over the targets either moves)
      network: { ...score(names, tScored, pick(raw.scores), raw.headErr, []), ...neutralOf(raw.scores) },
      networkVsMediapipe: o.peer === false ? NaN : medianAgreement(names, pick(raw.scores), pick(mp.got)),
      // MediaPipe's own readings of the neutral frames (as shipped, and its neutral subtracted): the peer's neutral max beside ours
      mediapipeNeutral: { ...score(names, tScored, pick(mp.neutralSub), mp.headErr, []), ...neutralOf(mp.neutralSub) },
      uncalibrated: uncal,
      neutralOnly: score(names, tScored, held(raw.got), zeroHead, []),
      mediapipeNeutralOnly: score(names, tScored, held(mp.got), zeroHead, []),
      calibrated: score(names, tScored, pick(cal.got), cal.headErr, []),
      personal: own ? score(names, tScored, pick(own.got), own.headErr, []) : null,
      steps,
      zero: score(names, tScored, new Float32Array(tScored.length), zeroHead, []),
      cleaned: score(names, tScored, pick(cleaned), cal.headErr, []),
      smoothed: score(names, tScored, pick(smoothed), cal.headErr, []),
      trackedFraction: raw.found / frames.length,
      snapshots,
      readings: o.readings ? { names, truth: Array.from(tScored), calibrated: Array.from(pick(cal.got)), uncalibrated: Array.from(pick(raw.got)), mediapipe: Array.from(pick(mp.neutralSub)), yaw: scoredFrames.map((fr) => fr.yaw), pitch: scoredFrames.map((fr) => fr.pitch), take: scoredFrames.map((fr) => fr.take) } : undefined,
      headTrace: o.headTrace ? frames.map((fr, f) => ({ yaw: fr.yaw, pitch: fr.pitch, roll: fr.roll, shift: fr.shift, neutral: fr.neutral, held: !!fr.held, ours: cal.rel[f], mediapipe: mp.rel[f], observations: cal.obs[f] })) : undefined,
      focalPx: cal.focalPx,
    };
  } finally {
    st.dispose();
  }
}

/**
 * What the trackers read of single poses of the avatar, facing the camera (a diagnostic: which of
 * the artist's targets a network can see at all): after a neutral calibration on 20 relaxed
 * frames, each pose (weights, and the head turned by `yawDeg`, `pitchDeg`) is held for 8 frames; per pose, the render (PNG data URL), how much it changes
 * the picture (mean absolute change of the pixels over the head, 0–255, against the neutral
 * render), the blendshape network's scores and the fitted weights of its last frame, and
 * MediaPipe's scores on the same render (its neutral reading subtracted).
 *
 * @example
 * const [, puff] = await avatarPoses(glbBytes, [{}, { weights: { cheekPuff: 1 } }, { yawDeg: 30 }]);
 * puff.change; puff.scores.cheekPuff; puff.weights.cheekPuff; puff.mediapipe.cheekPuff;
 */
export async function avatarPoses(glb: Uint8Array, poses: { weights?: Record<string, number>; yawDeg?: number; pitchDeg?: number }[], o: { tracker?: TrackerOptions; size?: [number, number] } = {}) {
  const size = o.size ?? [640, 480];
  const st = await stage(glb, size);
  const peer = await faceLandmarker();
  try {
    const { tracker } = await benchTracker(o.tracker);
    tracker.focalPx = null;
    let t = 0;
    const done = tracker.calibrate(20);
    const pixels = () => { const c = document.createElement('canvas'); c.width = size[0]; c.height = size[1]; const g = c.getContext('2d')!; g.drawImage(st.canvas, 0, 0); return g.getImageData(0, 0, size[0], size[1]).data; };
    const mpRest: Record<string, number> = {};
    for (let f = 0; f < 20; f++) {
      st.render({}, 0, 0, 0, 0, 'studio');
      await tracker.trackImage(st.canvas, (t += 1000 / 30));
      for (const [n, v] of Object.entries(peer.track(st.canvas, t).weights)) mpRest[n] = v;
    }
    await done;
    const rest = pixels();
    const out: { png: string; change: number; scores: Record<string, number>; weights: Record<string, number>; mediapipe: Record<string, number> }[] = [];
    for (const { weights: w = {}, yawDeg = 0, pitchDeg = 0 } of poses) {
      let mp: Record<string, number> = {};
      for (let f = 0; f < 8; f++) { st.render(w, yawDeg * deg, pitchDeg * deg, 0, 0, 'studio'); await tracker.trackImage(st.canvas, (t += 1000 / 30)); mp = peer.track(st.canvas, t).weights; }
      const px = pixels();
      // over the middle of the frame (the head fills 85% of its height)
      let sum = 0, count = 0;
      for (let y = Math.round(size[1] * 0.1); y < size[1] * 0.9; y++) for (let x = Math.round(size[0] * 0.3); x < size[0] * 0.7; x++) {
        const i = (y * size[0] + x) * 4;
        sum += (Math.abs(px[i] - rest[i]) + Math.abs(px[i + 1] - rest[i + 1]) + Math.abs(px[i + 2] - rest[i + 2])) / 3;
        count++;
      }
      out.push({ png: st.canvas.toDataURL('image/png'), change: sum / count, scores: { ...tracker.scores }, weights: tracker.weightsByName(), mediapipe: Object.fromEntries(Object.entries(mp).map(([n, v]) => [n, Math.max(0, v - (mpRest[n] ?? 0))])) });
      for (let f = 0; f < 4; f++) { st.render({}, 0, 0, 0, 0, 'studio'); await tracker.trackImage(st.canvas, (t += 1000 / 30)); peer.track(st.canvas, t); }
    }
    return out;
  } finally {
    peer.close();
    st.dispose();
  }
}
