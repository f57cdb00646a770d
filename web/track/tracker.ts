/**
 * Webcam puppeteering, main-thread side: camera frames → the landmark worker → the Wasm fit (head
 * pose + 52 ARKit weights) → the pose of whatever rig is loaded (targets matched by ARKit name in
 * any spelling; head rotation onto the head). Frames are dropped while the worker is busy, so the
 * latency stays one frame. Reports fps and latency (camera frame → weights).
 *
 * @example
 * const tracker = new Tracker(pose, basis, procrustes);
 * await tracker.start(); tracker.calibrate(); tracker.paused = true;
 */
import { Matrix4, Quaternion } from 'three';
import { FaceFit, type FaceFitBasis } from '../core';
import type { Pose } from '../state/pose';
import { mapColumns } from '../record/take';
import { FIT_LANDMARKS, IRIS_CENTRES, landmarkWeights, withoutGaze } from './face-basis';
import { IRIS_TWINS, landmarkTwins } from './mirror-reading';
import { ERROR_MODES, withErrorModes, type ErrorModes } from './error-modes';
import { NETWORK_RESPONSE, RESPONSE_COLUMNS, withNetworkResponse, withResponseColumns } from './network-response';
import { OneEuro } from './one-euro';
import { personalShapes, scaledShapes } from './personal-shape';
import type { Roi } from './roi';

export interface TrackFrame {
  found: boolean;
  presence: number;
  landmarks: Float32Array | null;
  width: number;
  height: number;
  fps: number;
  latencyMs: number;
  stepMs: number;
  fitMs: number;
  /** Whether a neutral calibration is in use. */
  calibrated: boolean;
  /** How many targets follow the face's own captured shapes or gains (Calibrate expressions). */
  personal: number;
  /** A calibration (neutral or an expression) is recording. */
  capturing: boolean;
}

export class CameraError extends Error {}

/**
 * The least share of the tracking shape's motion a captured expression must show to be used (a
 * rendered blink or jaw opening shows 0.9–1.1 of it, the shapes being the network's response; the
 * webcam clip's face, which never closes its eyes for long, far less while asked to).
 */
export const MIN_SHAPE_GAIN = 0.25;

/** The fewest frames a neutral calibration with a time limit records (`Tracker.calibrate`). */
export const MIN_CALIBRATION_FRAMES = 8;

/**
 * How a guided expression is learnt: 'shape', the face's own captured motion replaces the rig's
 * shape (the blinks, the jaw: the network reports them in a shape of its own); 'gain', the rig's
 * shape is kept and scaled by how strongly the face showed it (for expressions the network reads
 * in the rig's direction but not at the strength the tracking shapes expect; a captured smile
 * shape also fired on other mouth motion, reading 0.33 with no smile).
 */
export type ExpressionLearning = 'shape' | 'gain';

/**
 * The guided expression calibration (`Tracker.calibrateExpression`, one step each): what the studio
 * asks for, which targets learn from it, and how. The jaw learns the face's own captured shape
 * (less what the error modes took of it: with that part in, the capture made the jaw worse,
 * 0.054 → 0.058): on the closed loop (seeds 3, 7, 11) its error falls from 0.054 to 0.048, the
 * mean from 0.1173 to 0.1166. The eyes are no longer asked for: with the mirrored reading (mirror-reading.ts) the blinks
 * come back whole on both eyes, and a captured closed-eyes shape made them worse (0.094 / 0.103 →
 * 0.103 / 0.136; mean 0.140). The smile and the brows are not asked for: with the network's
 * response (network-response.ts) the strength they measured is already in the tracking shapes,
 * and learning it from one held expression made the mean worse (0.147 → 0.155). Pucker and cheek
 * puff are not asked for either: scaling up the little the network shows of them made them worse.
 */
export const GUIDED_EXPRESSIONS: readonly { label: string; prompt: string; targets: string[]; learn: ExpressionLearning }[] = [
  { label: 'mouth open', prompt: 'Open your mouth as wide as you comfortably can, and hold it…', targets: ['jawOpen'], learn: 'shape' },
];

/**
 * The tracker's sparsity penalty on expression targets: 300× FaceFit's default. The network's
 * landmarks move with more than one target's shape, and a light penalty lets many targets share
 * each motion. Measured on the webcam clip: with the light one, a widening of the eyes read as
 * blinks, and the blinks followed the lids' closing at r = 0.17 / 0.13 (left / right); with 0.3,
 * r = 0.57 / 0.64, and the clip's two real blinks read as before (0.97 / 0.76 and 0.65 / 0.49).
 * On the closed loop, the weights on targets not in play fall from 5.7 to 4.0 and the weight
 * error from 0.175 to 0.170.
 */
export const TRACK_L1 = 0.3;

export interface TrackerOptions {
  /** The landmark network: 'attention' (default: refined lips and eyes, irises for gaze) or the plain 468-point 'mesh'. */
  model?: 'attention' | 'mesh';
  /** Fit terms (defaults: FaceFit's, but `l1`) and the weight of the expressive contours (default 10). */
  l2?: number;
  /**
   * Sparsity of the expression targets (default TRACK_L1). Gaze (eyeLook*), read from the irises,
   * keeps FaceFit's light default.
   */
  l1?: number;
  temporal?: number;
  contourWeight?: number;
  /** Weight of the depth rows relative to x, y (default ¼: the network's z is noisy), along the camera's view axis. */
  depthWeight?: number;
  /**
   * How much the head pose trusts the network's depth (see FaceFitOptions.poseDepth; default ¼:
   * the network under-reads depth, and with it the head's turn: on the closed loop the head error
   * falls from 3.1° to 2.4° at an unchanged weight error).
   */
  poseDepth?: number;
  /**
   * Gains per landmark for how much of its motion the landmark network reports (see
   * network-response.ts; default the ones learnt for `model`; null: the rig's shapes as they are).
   */
  networkResponse?: ArrayLike<number> | null;
  /**
   * Whole tracking shapes for the targets the network reports in a shape of its own (see
   * network-response.ts; default the ones learnt for `model`, none when `networkResponse` is null;
   * null: none).
   */
  responseColumns?: Readonly<Record<string, ArrayLike<number>>> | null;
  /**
   * The network's usual errors, fitted beside the targets so they are not read as expressions (see
   * error-modes.ts; default the ones learnt for `model`, none when `networkResponse` is null;
   * null: none).
   */
  errorModes?: ErrorModes | null;
  /**
   * Reading the crop mirrored too (see mirror-reading.ts): 'alternate' (default: every other frame
   * mirrored, each averaged with the last; no extra network time), 'both' (both readings every
   * frame: twice the network time, no better on the closed loop) or 'off'. One-off images
   * (`landmarksOf`) are read both ways unless 'off' (or asked for direct).
   */
  mirrorPass?: 'off' | 'both' | 'alternate';
}

interface WorkerResult { type: string; id: number; found: boolean; presence: number; landmarks: Float32Array | null; width: number; height: number; time: number; timings: { stepMs: number; inferMs?: number }; message?: string }

export class Tracker {
  paused = false;
  onFrame: (f: TrackFrame) => void = () => {};
  readonly video = document.createElement('video');
  private worker: Worker | null = null;
  private fit: FaceFit;
  /** Called with each frame's observations (3 per landmark) before they are fitted: benchmarks record them. */
  onObservation: ((obs: Float32Array) => void) | null = null;
  /** The Wasm fit this tracker runs (benchmarks replay recorded observations through it). */
  get faceFit(): FaceFit { return this.fit; }
  private busy = false;
  private stream: MediaStream | null = null;
  private nextId = 0;
  private times: number[] = [];
  /** The neutral calibration recording: up to `frames` frames or `durationMs` of frame time from the first (`startMs`), `seen` so far. */
  private calibration: { frames: number; durationMs: number; startMs: number; seen: number; done: (r: { frames: number; recorded: number }) => void } | null = null;
  private rest: Float32Array | null = null;
  private capture: { ks: number[]; learn: ExpressionLearning; until: number; durationMs: number; frames: Float32Array[]; done: (r: { frames: number; learnt: string[]; weak: string[] }) => void } | null = null;
  /** Per personal target (fitted with the face's own captured shape, or the rig's scaled to it): the capture's share of the rig's own motion (projection; 1 = as much). */
  readonly shapeGains = new Map<string, number>();
  private cols: Int32Array = new Int32Array(0);
  private out = new Float32Array(0);
  private obs = new Float32Array(FIT_LANDMARKS * 3);
  /** Head rotation smoothing without lag (weights are smoothed by the solver's temporal term). */
  private headFilter = new OneEuro(4, { minCutoff: 3, beta: 30 });
  private q = [0, 0, 0, 1];
  private m4 = new Matrix4();
  private quat = new Quaternion();
  private running = false;
  private pending = new Map<number, (d: unknown) => void>();
  private frameTime = 0;
  /** Camera focal length in pixels (default: from a 60° horizontal field of view). */
  focalPx: number | null = null;
  ready: Promise<number> | null = null;
  /** Counters for readouts and tests. */
  stats = { startedAt: 0, firstFaceAt: 0, firstFaceFrame: -1, frames: 0, found: 0 };
  /** The last 200 landmark-network inference times (ms), for benchmarks. */
  lastInferTimes: number[] = [];

  readonly model: 'attention' | 'mesh';
  /** With the mirrored reading: each landmark's mirror twin (the mesh's, then the irises' with the attention model). */
  private readonly twins: Int32Array | null;
  private readonly mirror: 'off' | 'both' | 'alternate';
  /** The fit's weight of each row (3 per landmark of FIT_LANDMARKS). */
  readonly rowWeights: Float32Array;
  /** The network's error modes fitted beside the targets (error-modes.ts), if any. */
  private readonly modes: ErrorModes | null;

  constructor(private pose: Pose, readonly basis: FaceFitBasis, procrustes: { id: number; weight: number }[], options: TrackerOptions = {}) {
    this.model = options.model ?? 'attention';
    this.mirror = options.mirrorPass ?? 'alternate';
    const iris = this.model === 'attention';
    this.twins = this.mirror === 'off' ? null : Int32Array.from([...landmarkTwins(basis.neutral.subarray(0, 468 * 3)), ...(iris ? IRIS_TWINS : [])]);
    if (!iris) basis = withoutGaze(basis);
    const response = options.networkResponse === undefined ? NETWORK_RESPONSE[this.model] : options.networkResponse;
    if (response) basis = withNetworkResponse(basis, response);
    const columns = options.responseColumns === undefined ? (response ? RESPONSE_COLUMNS[this.model] : null) : options.responseColumns;
    if (columns) basis = withResponseColumns(basis, columns);
    this.basis = basis;
    this.rowWeights = landmarkWeights(options.contourWeight, { iris, depth: options.depthWeight });
    const l1 = options.l1 ?? TRACK_L1;
    // the fit solves for the targets (their indices kept) and then the error modes, if any
    const modes = options.errorModes === undefined ? (response ? ERROR_MODES[this.model] : null) : options.errorModes;
    this.modes = modes?.shapes.length ? modes : null;
    const fitBasis = this.modes ? withErrorModes(basis, this.modes) : basis;
    this.fit = new FaceFit(fitBasis, {
      ...options,
      poseDepth: options.poseDepth ?? 0.25,
      landmarkWeights: this.rowWeights,
      poseIds: Uint32Array.from(procrustes.map((p) => p.id)),
      poseWeights: Float32Array.from(procrustes.map((p) => p.weight)),
    });
    // every target's L1 (this replaces FaceFit's uniform one); gaze keeps the light default: the
    // irises are a clean signal of their own
    this.fit.setL1(Float32Array.from(fitBasis.names, (n, k) => (k >= basis.names.length ? 0 : /^eyeLook/.test(n) ? FaceFit.DEFAULT_L1 : l1)));
    // the modes' own L2 weights (a negative entry leaves a target's as the options set it)
    const m = this.modes;
    if (m) this.fit.setL2(Float32Array.from(fitBasis.names, (_, k) => (k < basis.names.length ? -1 : m.l2[k - basis.names.length])));
    this.video.muted = true;
    this.video.playsInline = true;
    this.remap();
  }

  /** Re-matches the tracked names to the loaded rig's targets. */
  remap() {
    this.cols = mapColumns(this.basis.names, this.pose.names, this.pose.standIns);
    const only = this.pose.cameraOnly;
    this.pose.names.forEach((n, i) => { if (this.pose.undriven.has(n) || (only && !only.has(n))) this.cols[i] = -1; });
    this.out = new Float32Array(this.pose.names.length);
  }

  /** Loaded-rig targets the tracker does not drive. */
  unmatched(): string[] {
    return this.pose.names.filter((_, i) => this.cols[i] < 0);
  }

  /** Starts the worker (models load in the background; call early). Resolves with its thread count. */
  warmUp(threads?: number): Promise<number> {
    if (this.ready) return this.ready;
    this.worker = new Worker(new URL('./landmark-worker.ts', import.meta.url), { type: 'module' });
    let loaded = false;
    this.ready = new Promise((resolve, reject) => {
      this.worker!.onmessage = (e) => {
        const d = e.data;
        if (d.type === 'ready') { loaded = true; resolve(d.threads); }
        else if (d.type === 'error' && !loaded) reject(new Error(d.message));
        else if (this.pending.has(d.id)) { this.pending.get(d.id)!(d.type === 'error' ? null : d); this.pending.delete(d.id); }
        else this.result(d); // the live loop's frames (an error frame counts as no face)
      };
    });
    this.worker.postMessage({ type: 'init', base: new URL(import.meta.env.BASE_URL, location.href).href, threads, model: this.model, twins: this.twins, mirror: this.mirror });
    return this.ready;
  }

  /** Opens the camera and starts tracking. Throws CameraError with a user-facing reason. */
  async start() {
    this.stats = { startedAt: performance.now(), firstFaceAt: 0, firstFaceFrame: -1, frames: 0, found: 0 };
    if (!navigator.mediaDevices?.getUserMedia) throw new CameraError('This browser gives no camera access here (it needs a secure page: https or localhost).');
    try {
      this.stream = await navigator.mediaDevices.getUserMedia({ video: { width: { ideal: 640 }, height: { ideal: 480 } }, audio: false });
    } catch (e) {
      const name = (e as DOMException).name;
      if (name === 'NotAllowedError' || name === 'SecurityError') throw new CameraError('Camera access was denied. Allow the camera for this page (the icon in the address bar) and press Start camera again.');
      if (name === 'NotFoundError' || name === 'OverconstrainedError') throw new CameraError('No camera was found. Plug one in and press Start camera again.');
      if (name === 'NotReadableError') throw new CameraError('The camera is in use by another program.');
      throw new CameraError(`The camera could not be opened (${(e as Error).message}).`);
    }
    this.video.srcObject = this.stream;
    await this.video.play();
    await this.warmUp();
    this.running = true;
    this.loop();
  }

  stop() {
    this.finishCapture();
    this.running = false;
    this.stream?.getTracks().forEach((t) => t.stop());
    this.stream = null;
    this.worker?.postMessage({ type: 'reset' });
  }

  get active() { return this.running; }

  /** Stops the camera, ends the worker and frees the fit. */
  dispose() {
    this.stop();
    this.worker?.terminate();
    this.worker = null;
    this.ready = null;
    this.fit.dispose();
  }

  private loop() {
    if (!this.running) return;
    const v = this.video as HTMLVideoElement & { requestVideoFrameCallback?: (cb: () => void) => void };
    const next = () => this.loop();
    if (!this.busy && !this.paused && v.readyState >= 2) this.send(v).catch(() => { this.busy = false; });
    if (v.requestVideoFrameCallback) v.requestVideoFrameCallback(next); else requestAnimationFrame(next);
  }

  private async send(source: CanvasImageSource) {
    this.busy = true;
    const time = performance.now();
    const bitmap = await createImageBitmap(source);
    this.worker!.postMessage({ type: 'frame', id: this.nextId++, bitmap, time }, [bitmap]);
  }

  /**
   * Tracks one frame from any image (tests, benchmarks): resolves when its result is applied.
   * `frameTimeMs` is when the frame was captured (default now): smoothing follows frame time, so a
   * clip fed faster or slower than real time is filtered as it would be live.
   */
  async trackImage(source: ImageBitmapSource, frameTimeMs?: number): Promise<TrackFrame> {
    await this.warmUp();
    return this.applied(await this.post(await createImageBitmap(source), frameTimeMs), frameTimeMs);
  }

  /**
   * Tracks a sequence of images as fast as the tracker can (a decoded clip, benchmarks): the next
   * `ahead` frames (default 1) are queued in the worker while one is fitted here, so the worker
   * never waits for the fit. Results come in order, each applied as `trackImage` would;
   * `frameTimesMs[i]` is frame i's capture time (default: when it is sent).
   *
   * @example
   * const frames = await tracker.trackSequence(bitmaps, bitmaps.map((_, i) => (i * 1000) / 30));
   */
  async trackSequence(sources: ImageBitmapSource[], frameTimesMs?: number[], ahead = 1): Promise<TrackFrame[]> {
    await this.warmUp();
    const queue: Promise<WorkerResult | null>[] = [];
    const out: TrackFrame[] = [];
    for (const source of sources) {
      // bitmaps made one after another, so the worker gets the frames in order
      queue.push(this.post(await createImageBitmap(source), frameTimesMs?.[queue.length + out.length]));
      if (queue.length > ahead) out.push(this.applied(await queue.shift()!, frameTimesMs?.[out.length]));
    }
    while (queue.length) out.push(this.applied(await queue.shift()!, frameTimesMs?.[out.length]));
    return out;
  }

  /** Sends one frame to the worker; resolves with its result (null: the worker failed on it). */
  private post(bitmap: ImageBitmap, time = performance.now()): Promise<WorkerResult | null> {
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.pending.set(id, resolve as (d: unknown) => void);
      this.worker!.postMessage({ type: 'frame', id, bitmap, time }, [bitmap]);
    });
  }

  private applied(d: WorkerResult | null, frameTimeMs?: number): TrackFrame {
    if (!d) throw new Error('the tracker could not process the frame');
    return this.result(d, frameTimeMs);
  }

  /**
   * The landmarks of one image on its own (image pixels), without fitting or touching the tracked
   * face: detects the face unless given a ROI (pass the returned `roi` to look at later images the
   * same way). Read both ways round (mirror-reading.ts) unless `mirrorPass` is 'off' or `direct`.
   */
  async landmarksOf(source: ImageBitmapSource, roi?: Roi | null, direct = false): Promise<{ found: boolean; landmarks: Float32Array | null; roi: Roi | null }> {
    await this.warmUp();
    const id = this.nextId++;
    const bitmap = await createImageBitmap(source);
    const d = await new Promise<{ found: boolean; landmarks: Float32Array | null; roi: Roi | null } | null>((resolve) => {
      this.pending.set(id, resolve as (d: unknown) => void);
      this.worker!.postMessage({ type: 'probe', id, bitmap, roi: roi ?? null, direct }, [bitmap]);
    });
    return d ?? { found: false, landmarks: null, roi: null };
  }

  /**
   * Makes the next tracked frames of a relaxed face the personal neutral: `frames` of them
   * (default 60), or fewer if `durationMs` of frame time (default: no limit) passes first, with at
   * least `MIN_CALIBRATION_FRAMES`, so a slow camera is not held for longer. A blink or a word
   * during it is left out (the fit averages the half of the frames nearest the median face).
   * Resolves with how many frames were averaged and how many were recorded.
   *
   * @example
   * const { frames } = await tracker.calibrate(60, 2000); // 2 s at 30 frames/s, or 2 s of a slower camera
   */
  calibrate(frames = 60, durationMs = Infinity): Promise<{ frames: number; recorded: number }> {
    return new Promise((done) => (this.calibration = { frames, durationMs, startMs: -1, seen: 0, done }));
  }

  /**
   * Personal expression shapes: records `durationMs` of tracked frames (frame time) while the face
   * makes the expression made of `targets` (both blinks, for "close your eyes"; after Calibrate
   * neutral), keeps the third of the frames that moved most the way the rig's targets do (so the
   * timing of the face need not be exact), and from then on fits those targets with the face's
   * own motion instead of the rig's (`learn` 'shape', the default), or with the rig's shapes scaled
   * to how strongly the face showed them ('gain'; see ExpressionLearning). The motion is shared
   * among the targets by where each moves the rig (the left blink gets the left eye). A target whose
   * captured motion is under `MIN_SHAPE_GAIN` of the rig's own (the eyes did not close, the mouth
   * stayed shut) keeps the rig's shape and is reported as `weak`. Resolves with how many frames
   * were averaged.
   */
  calibrateExpression(targets: string[], durationMs = 3000, learn: ExpressionLearning = 'shape'): Promise<{ frames: number; learnt: string[]; weak: string[] }> {
    const ks = targets.map((n) => this.basis.names.indexOf(n)).filter((k) => k >= 0);
    if (!ks.length) return Promise.resolve({ frames: 0, learnt: [], weak: [] });
    return new Promise((done) => { this.capture = { ks, learn, until: -1, durationMs, frames: [], done }; });
  }

  /** Targets fitted with the face's own captured motion or gain. */
  get personalTargets(): string[] { return [...this.shapeGains.keys()]; }

  /** Ends the expression capture with the frames it has (none: every target is weak). */
  private finishCapture() {
    const c = this.capture;
    if (!c) return;
    this.capture = null;
    const rows = FIT_LANDMARKS * 3;
    const captured = personalShapes(c.frames, this.basis.basis, rows, c.ks);
    const { gains, frames } = captured;
    const shapes = c.learn === 'gain' ? scaledShapes(this.basis.basis, rows, c.ks, gains) : captured.shapes;
    const learnt: string[] = [], weak: string[] = [];
    c.ks.forEach((k, j) => {
      const name = this.basis.names[k];
      if (!(gains[j] >= MIN_SHAPE_GAIN)) { weak.push(name); return; }
      this.shapeGains.set(name, gains[j]);
      this.fit.setTargetShape(k, shapes[j]);
      learnt.push(name);
    });
    c.done({ frames, learnt, weak });
  }

  private result(m: WorkerResult, frameTimeMs = m.time): TrackFrame {
    this.busy = false;
    const now = performance.now();
    this.times.push(now);
    while (this.times.length > 30) this.times.shift();
    const fps = this.times.length > 1 ? ((this.times.length - 1) * 1000) / (now - this.times[0]) : 0;
    let fitMs = 0;
    // an expression capture's clock starts at the first frame after it was asked for, and runs
    // with or without a face (fitLandmarks records the fitted frames)
    const c = this.capture;
    if (c && c.until < 0) c.until = frameTimeMs + c.durationMs;
    if (m.type === 'result' && m.found && m.landmarks) fitMs = this.fitLandmarks(m.landmarks, m.width, m.height, frameTimeMs);
    else this.fit.resetPose(); // the head may be anywhere when the face comes back
    if (c && frameTimeMs >= c.until) this.finishCapture();
    this.stats.frames++;
    const inferMs = m.timings?.inferMs;
    if (inferMs) { this.lastInferTimes.push(inferMs); if (this.lastInferTimes.length > 200) this.lastInferTimes.shift(); }
    if (m.found) { this.stats.found++; if (!this.stats.firstFaceAt) { this.stats.firstFaceAt = now; this.stats.firstFaceFrame = this.stats.frames - 1; } }
    const frame: TrackFrame = { found: m.found, presence: m.presence, landmarks: m.landmarks, width: m.width, height: m.height, fps, latencyMs: now - m.time, stepMs: m.timings?.stepMs ?? 0, fitMs, calibrated: this.rest !== null, personal: this.shapeGains.size, capturing: this.calibration !== null || this.capture !== null };
    this.onFrame(frame);
    return frame;
  }

  /**
   * Fits and applies one frame of landmarks (468, or the attention model's 478 with irises) in
   * image pixels (x right, y down, z away from the camera in x's scale, relative to the face) from
   * a `width`×`height` image; returns the fit's ms.
   *
   * Perspective: the network reports where each point projects plus its relative depth z; a point
   * z further away than the face's centre projects (f + z)/f times closer to the principal point
   * than it would at the centre's depth, so scaling its offset from the principal point by
   * (f + z)/f gives the scaled-orthographic view the rigid fit assumes (exact for a pinhole
   * camera of focal length f px, `focalPx`, default: a 60° horizontal field of view).
   */
  fitLandmarks(lm: Float32Array, width: number, height: number, frameTimeMs = performance.now()): number {
    this.toObs(lm, width, height, this.focalPx, this.obs);
    this.onObservation?.(this.obs);
    this.frameTime = frameTimeMs / 1000;
    const t0 = performance.now();
    const c = this.calibration;
    if (c) {
      this.fit.calibrate(this.obs);
      if (c.startMs < 0) c.startMs = frameTimeMs;
      c.seen++;
      if (c.seen >= c.frames || (c.seen >= MIN_CALIBRATION_FRAMES && frameTimeMs - c.startMs >= c.durationMs)) {
        this.calibration = null;
        const n = this.fit.finishCalibration();
        this.fit.fit(this.obs);
        this.rest = this.fit.rotation.slice();
        c.done({ frames: n, recorded: c.seen });
      }
    }
    const status = this.fit.fit(this.obs);
    if (status === 0 || (status & ~1) === 0) {
      if (this.capture && this.rest) this.capture.frames.push(this.withoutErrors(this.fit.delta()));
      this.apply();
    }
    return performance.now() - t0;
  }

  /** Image landmarks → the fit's observation frame (x right, y up, z towards the camera), perspective undone. */
  private toObs(lm: Float32Array, width: number, height: number, focalPx: number | null, out: Float32Array) {
    const f = focalPx ?? width / 2 / Math.tan(Math.PI / 6);
    const cx = width / 2, cy = height / 2;
    const irises = lm.length >= 478 * 3;
    for (let i = 0; i < FIT_LANDMARKS; i++) {
      // 0–467 the mesh, then the iris centres (none from the plain model: those rows weigh 0)
      const j = i < 468 ? i : irises ? IRIS_CENTRES[i - 468] : -1;
      if (j < 0) { out.fill(0, i * 3, i * 3 + 3); continue; }
      const z = lm[j * 3 + 2], k = (f + z) / f;
      out[i * 3] = cx + (lm[j * 3] - cx) * k;
      out[i * 3 + 1] = -(cy + (lm[j * 3 + 1] - cy) * k);
      out[i * 3 + 2] = -z;
    }
    return out;
  }

  private apply() {
    const w = this.fit.weights;
    this.out.set(this.pose.weights);
    for (let i = 0; i < this.cols.length; i++) if (this.cols[i] >= 0) this.out[i] = w[this.cols[i]];
    // head rotation relative to the calibrated rest pose (row-major R → quaternion)
    let r = this.fit.rotation;
    if (this.rest) {
      const a = r, b = this.rest, m = new Float32Array(9);
      for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) m[i * 3 + j] = a[i * 3] * b[j * 3] + a[i * 3 + 1] * b[j * 3 + 1] + a[i * 3 + 2] * b[j * 3 + 2];
      r = m;
    }
    this.m4.set(r[0], r[1], r[2], 0, r[3], r[4], r[5], 0, r[6], r[7], r[8], 0, 0, 0, 0, 1);
    this.quat.setFromRotationMatrix(this.m4).toArray(this.q);
    // keep the quaternion on one hemisphere so the filter never averages q with −q
    const p = this.pose.rotation;
    if (p[0] * this.q[0] + p[1] * this.q[1] + p[2] * this.q[2] + p[3] * this.q[3] < 0) for (let a = 0; a < 4; a++) this.q[a] = -this.q[a];
    this.headFilter.filter(this.q, this.frameTime);
    const l = Math.hypot(this.q[0], this.q[1], this.q[2], this.q[3]) || 1;
    for (let a = 0; a < 4; a++) p[a] = this.q[a] / l;
    this.pose.setAll(this.out, 'track');
  }

  /** `delta` (what the last fit explained) less the part the error modes took: the targets' motion. */
  private withoutErrors(delta: Float32Array): Float32Array {
    const modes = this.modes;
    if (!modes) return delta;
    const w = this.fit.weights, n = this.basis.names.length;
    modes.shapes.forEach((m, j) => { const z = w[n + j]; if (z) for (let r = 0; r < delta.length; r++) delta[r] -= z * m[r]; });
    return delta;
  }

  /** The last frame's landmarks in the tracking rig's frame less its neutral (diagnostics). */
  residualDelta(): Float32Array { return this.fit.delta(); }

  /** The fitted ARKit weights by name (for tests and readouts). */
  weightsByName(): Record<string, number> {
    const w = this.fit.weights;
    return Object.fromEntries(this.basis.names.map((n, k) => [n, w[k]]));
  }

}
