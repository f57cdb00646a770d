/**
 * Webcam puppeteering, main-thread side: camera frames (camera.ts) → the landmark worker
 * (landmark-client.ts) → observations (observations.ts) → the Wasm fit of head pose and the 52
 * ARKit weights (tracking-fit.ts) → the pose of whatever rig is loaded (targets matched by ARKit
 * name in any spelling; head rotation through head-filter.ts). Calibrations: calibration.ts.
 * Frames are dropped while the worker is busy, so the latency stays one frame. Reports fps and
 * latency (camera frame → weights).
 *
 * @example
 * const tracker = new Tracker(pose, basis, procrustes);
 * await tracker.start(); tracker.calibrate(); tracker.paused = true;
 */
import type { FaceFit, FaceFitBasis } from '../core';
import type { Pose } from '../state/pose';
import { mapColumns } from '../record/take';
import { FIT_LANDMARKS } from './face-basis';
import { IRIS_TWINS, landmarkTwins } from './mirror-reading';
import { closeCamera, eachVideoFrame, openCamera } from './camera';
import { DEFAULT_LANDMARK_MODEL, LandmarkClient, type LandmarkModel, type LandmarkResult } from './landmark-client';
import { DEFAULT_FIELD_OF_VIEW_DEG, focalPxFromFieldOfView, toObservations } from './observations';
import { HeadFilter } from './head-filter';
import { Calibration, type ExpressionLearning, type ExpressionResult } from './calibration';
import { trackingFit, type TrackingFit, type TrackingFitOptions } from './tracking-fit';
import type { Roi } from './roi';

export { CameraError } from './camera';
export { GUIDED_EXPRESSIONS, MIN_CALIBRATION_FRAMES, MIN_SCORE_RISE, MIN_SHAPE_GAIN, type ExpressionLearning, type ExpressionResult, type GuidedExpression } from './calibration';
export { TRACK_L1 } from './tracking-fit';

export interface TrackFrame {
  found: boolean;
  presence: number;
  landmarks: Float32Array | null;
  width: number;
  height: number;
  fps: number;
  latencyMs: number;
  /** The worker's time on the frame (detection or tracking, crop, the networks), its landmark and blendshape networks' shares, and the fit's on the main thread (ms). */
  stepMs: number;
  inferMs: number;
  scoresMs: number;
  fitMs: number;
  /** Whether a neutral calibration is in use (pressed, or made automatically: `autoNeutral`). */
  calibrated: boolean;
  /** The neutral in use was made automatically from the first relaxed frames (no *Calibrate neutral* yet). */
  autoNeutral: boolean;
  /** How many targets follow the face's own captured shapes, gains or score scales (Calibrate expressions). */
  personal: number;
  /** A calibration (neutral or an expression) is recording. */
  capturing: boolean;
}

export interface TrackerOptions extends TrackingFitOptions {
  /**
   * Reading the crop mirrored too (see mirror-reading.ts): 'alternate' (default: every other frame
   * mirrored, each averaged with the last; no extra network time), 'both' (both readings every
   * frame: twice the network time) or 'off'. One-off images (`landmarksOf`) are read both ways
   * unless 'off' (or asked for direct).
   */
  mirrorPass?: 'off' | 'both' | 'alternate';
  /**
   * The blendshape network's scores as evidence in the fit: each target is pulled towards its score
   * with this strength relative to its landmarks' (default BLENDSHAPE_EVIDENCE with a 478-point
   * model; 0: the network does not run; the 468-point mesh model cannot feed it).
   */
  blendshapeEvidence?: number;
  /**
   * Make a provisional neutral from the first relaxed frames, as the blendshape network reads them
   * (default true when it runs; calibration.ts). *Calibrate neutral* replaces it.
   */
  autoNeutral?: boolean;
  /** The expression steps rescale the blendshape scores to this face's own reading (default true). */
  personalScores?: boolean;
  /** The blendshape network's gaze scores (eyeLook*) are evidence too (default true); false: gaze from the irises alone. */
  gazeEvidence?: boolean;
}

/** How strongly the blendshape network's scores count in the fit by default, relative to the landmarks (docs/tracking.md). */
export const BLENDSHAPE_EVIDENCE = 4;

export class Tracker {
  paused = false;
  onFrame: (f: TrackFrame) => void = () => {};
  readonly video = document.createElement('video');
  /** Called with each frame's observations (3 per landmark) before they are fitted: benchmarks record them. */
  onObservation: ((obs: Float32Array) => void) | null = null;
  /** Camera focal length in pixels (default null: from `fieldOfViewDeg` and the frame's width). */
  focalPx: number | null = null;
  /**
   * The camera's horizontal field of view in degrees, used when `focalPx` is null (default 60, a
   * laptop webcam's). Perspective is undone with it, so a turned head reads truer when it is right.
   * Changing it makes the automatic neutral again (a pressed *Calibrate neutral* is kept).
   */
  get fieldOfViewDeg(): number { return this.fov; }
  set fieldOfViewDeg(deg: number) {
    if (deg === this.fov) return;
    this.fov = deg;
    this.cal.restartAutomatic();
  }
  private fov = DEFAULT_FIELD_OF_VIEW_DEG;
  /** Whether *Calibrate neutral* made the neutral in use (not the automatic one). */
  get neutralCalibrated(): boolean { return this.cal.calibrated && !this.cal.automatic; }
  /** Counters for readouts and tests. */
  stats = { startedAt: 0, firstFaceAt: 0, firstFaceFrame: -1, frames: 0, found: 0 };
  /** The last 200 landmark-network inference times (ms), for benchmarks. */
  lastInferTimes: number[] = [];
  readonly model: LandmarkModel;
  /** The tracking basis: the targets' shapes as the network reports them. */
  readonly basis: FaceFitBasis;
  /** The fit's weight of each row (3 per landmark of FIT_LANDMARKS). */
  readonly rowWeights: Float32Array;

  private readonly t: TrackingFit;
  private readonly client: LandmarkClient;
  private readonly head = new HeadFilter();
  private readonly cal: Calibration;
  private busy = false;
  private running = false;
  private stream: MediaStream | null = null;
  private times: number[] = [];
  private cols: Int32Array = new Int32Array(0);
  private out = new Float32Array(0);
  private obs = new Float32Array(FIT_LANDMARKS * 3);
  private readonly evidence: number;
  /** Per basis target: the evidence's strength when its score is read (0 for gaze when `gazeEvidence` is off). */
  private readonly evidenceStrength: Float32Array;
  /** Per target of the basis: its index in the blendshape network's labels (−1: none), made once the labels are known. */
  private scoreIndex: Int32Array | null = null;
  private evidenceValues = new Float32Array(0);
  private evidenceStrengths = new Float32Array(0);

  constructor(private pose: Pose, basis: FaceFitBasis, procrustes: { id: number; weight: number }[], options: TrackerOptions = {}) {
    this.model = options.model ?? DEFAULT_LANDMARK_MODEL;
    options = { ...options, model: this.model };
    const mirror = options.mirrorPass ?? 'alternate';
    const twins = mirror === 'off' ? null : Int32Array.from([...landmarkTwins(basis.neutral.subarray(0, 468 * 3)), ...(this.model !== 'mesh' ? IRIS_TWINS : [])]);
    this.evidence = this.model === 'mesh' ? 0 : options.blendshapeEvidence ?? BLENDSHAPE_EVIDENCE;
    const gaze = options.gazeEvidence !== false;
    this.t = trackingFit(basis, procrustes, options);
    this.basis = this.t.basis;
    this.evidenceStrength = Float32Array.from(this.basis.names, (n) => (gaze || !n.startsWith('eyeLook') ? this.evidence : 0));
    this.rowWeights = this.t.rowWeights;
    this.cal = new Calibration(this.t, this.head, this.evidence > 0 ? () => this.client.labels : null, options.autoNeutral !== false, options.personalScores !== false);
    this.client = new LandmarkClient({ model: this.model, twins, mirror, blendshapes: this.evidence > 0 });
    this.client.onLive = (d) => this.result(d); // the live loop's frames (an error frame counts as no face)
    this.remap();
  }

  /** The Wasm fit this tracker runs (benchmarks replay recorded observations through it). */
  get faceFit(): FaceFit { return this.t.fit; }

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
    return this.client.warmUp(threads);
  }

  /** Opens the camera and starts tracking. Throws CameraError with a user-facing reason. */
  async start() {
    this.stats = { startedAt: performance.now(), firstFaceAt: 0, firstFaceFrame: -1, frames: 0, found: 0 };
    this.stream = await openCamera(this.video);
    await this.warmUp();
    this.running = true;
    eachVideoFrame(this.video, () => this.running, () => {
      if (!this.busy && !this.paused && this.video.readyState >= 2) this.send(this.video).catch(() => { this.busy = false; });
    });
  }

  stop() {
    this.cal.finishCapture();
    this.running = false;
    closeCamera(this.stream);
    this.stream = null;
    this.client.reset();
  }

  get active() { return this.running; }

  /** Stops the camera, ends the worker and frees the fit. */
  dispose() {
    this.stop();
    this.client.terminate();
    this.t.fit.dispose();
  }

  private async send(source: CanvasImageSource) {
    this.busy = true;
    const time = performance.now();
    this.client.send(await createImageBitmap(source), time);
  }

  /**
   * Tracks one frame from any image (tests, benchmarks): resolves when its result is applied.
   * `frameTimeMs` is when the frame was captured (default now): smoothing follows frame time, so a
   * clip fed faster or slower than real time is filtered as it would be live.
   */
  async trackImage(source: ImageBitmapSource, frameTimeMs?: number): Promise<TrackFrame> {
    await this.warmUp();
    return this.applied(await this.client.frame(await createImageBitmap(source), frameTimeMs), frameTimeMs);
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
    const queue: Promise<LandmarkResult | null>[] = [];
    const out: TrackFrame[] = [];
    for (const source of sources) {
      // bitmaps made one after another, so the worker gets the frames in order
      queue.push(this.client.frame(await createImageBitmap(source), frameTimesMs?.[queue.length + out.length]));
      if (queue.length > ahead) out.push(this.applied(await queue.shift()!, frameTimesMs?.[out.length]));
    }
    while (queue.length) out.push(this.applied(await queue.shift()!, frameTimesMs?.[out.length]));
    return out;
  }

  private applied(d: LandmarkResult | null, frameTimeMs?: number): TrackFrame {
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
    const d = await this.client.probe(await createImageBitmap(source), roi ?? null, direct);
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
    return this.cal.neutral(frames, durationMs);
  }

  /**
   * Personal expression shapes: records `durationMs` of tracked frames (frame time) while the face
   * makes the expression made of `targets` (after Calibrate neutral), keeps the third of the frames
   * that moved most the way the rig's targets do (so the timing of the face need not be exact),
   * and from then on fits those targets with the face's own motion instead of the rig's (`learn`
   * 'shape', the default), or with the rig's shapes scaled to how strongly the face showed them
   * ('gain'). The motion is shared among the targets by where each moves the rig. A target whose
   * captured motion is under `MIN_SHAPE_GAIN` of the rig's own keeps the rig's shape and is
   * reported as `weak` unless the blendshape network's score for it rose by `MIN_SCORE_RISE` over
   * its neutral reading: then that reading becomes the score's full scale (the score is divided by
   * it from then on, so this face's full expression reads 1). Resolves with how many frames were
   * averaged.
   */
  calibrateExpression(targets: string[], durationMs = 3000, learn: ExpressionLearning = 'shape'): Promise<ExpressionResult> {
    return this.cal.expression(targets, durationMs, learn);
  }

  /** Ends the expression step being recorded without learning from it (the user skipped it): it resolves with nothing learnt or weak. */
  skipExpression(): void { this.cal.skipCapture(); }

  /** Per personal target: the capture's share of the rig's own motion (projection; 1 = as much). */
  get shapeGains(): ReadonlyMap<string, number> { return this.cal.shapeGains; }

  /** Targets fitted with the face's own captured motion or gain, or whose score is scaled to the face's own reading. */
  get personalTargets(): string[] { return [...this.cal.personal]; }

  /** Per target whose blendshape score a step rescaled: the factor (this face's full reading is 1/factor). */
  get scoreGains(): Record<string, number> {
    return Object.fromEntries(this.basis.names.flatMap((n, k) => (this.cal.scoreGains[k] !== 1 ? [[n, this.cal.scoreGains[k]]] : [])));
  }

  private result(m: LandmarkResult, frameTimeMs = m.time): TrackFrame {
    this.busy = false;
    const now = performance.now();
    this.times.push(now);
    while (this.times.length > 30) this.times.shift();
    const fps = this.times.length > 1 ? ((this.times.length - 1) * 1000) / (now - this.times[0]) : 0;
    let fitMs = 0;
    this.cal.frameStarted(frameTimeMs);
    if (m.type === 'result' && m.found && m.landmarks) fitMs = this.fitLandmarks(m.landmarks, m.width, m.height, frameTimeMs, m.scores ?? null);
    else this.t.fit.resetPose(); // the head may be anywhere when the face comes back
    this.cal.frameEnded(frameTimeMs);
    this.stats.frames++;
    const inferMs = m.timings?.inferMs;
    if (inferMs) { this.lastInferTimes.push(inferMs); if (this.lastInferTimes.length > 200) this.lastInferTimes.shift(); }
    if (m.found) { this.stats.found++; if (!this.stats.firstFaceAt) { this.stats.firstFaceAt = now; this.stats.firstFaceFrame = this.stats.frames - 1; } }
    const frame: TrackFrame = { found: m.found, presence: m.presence, landmarks: m.landmarks, width: m.width, height: m.height, fps, latencyMs: now - m.time, stepMs: m.timings?.stepMs ?? 0, inferMs: inferMs ?? 0, scoresMs: m.timings?.scoresMs ?? 0, fitMs, calibrated: this.cal.calibrated, autoNeutral: this.cal.automatic, personal: this.cal.personal.size, capturing: this.cal.recording };
    this.onFrame(frame);
    return frame;
  }

  /**
   * Fits and applies one frame of landmarks (468, or the attention model's 478 with irises) in
   * image pixels (x right, y down, z away from the camera in x's scale, relative to the face) from
   * a `width`×`height` image (perspective undone with `focalPx` or `fieldOfViewDeg`, observations.ts); returns the fit's ms.
   */
  fitLandmarks(lm: Float32Array, width: number, height: number, frameTimeMs = performance.now(), scores: Float32Array | null = null): number {
    toObservations(lm, width, height, this.focalPx ?? focalPxFromFieldOfView(width, this.fieldOfViewDeg), this.obs);
    this.onObservation?.(this.obs);
    const t0 = performance.now();
    this.cal.beforeFit(this.obs, frameTimeMs, scores);
    if (this.evidence > 0) this.setEvidence(scores);
    const status = this.t.fit.fit(this.obs);
    if (status === 0 || (status & ~1) === 0) {
      this.cal.fitted();
      this.apply(frameTimeMs / 1000);
    }
    return performance.now() - t0;
  }

  /**
   * The blendshape network's scores (or none this frame) as the fit's evidence: less its reading of
   * the calibrated neutral, scaled by what the expression steps measured (at most 1).
   */
  private setEvidence(scores: Float32Array | null) {
    const idx = this.cal.scoreIndex();
    if (!idx) return;
    if (this.evidenceValues.length !== idx.length) {
      this.evidenceValues = new Float32Array(idx.length);
      this.evidenceStrengths = new Float32Array(idx.length);
    }
    const rest = this.cal.scoreNeutral, gain = this.cal.scoreGains;
    for (let k = 0; k < idx.length; k++) {
      const i = idx[k];
      const s = scores && i >= 0 ? Math.min(1, Math.max(0, scores[i] - (rest ? rest[i] : 0)) * gain[k]) : NaN;
      this.evidenceValues[k] = Number.isFinite(s) ? s : 0;
      this.evidenceStrengths[k] = Number.isFinite(s) ? this.evidenceStrength[k] : 0;
    }
    this.t.fit.setEvidence(this.evidenceValues, this.evidenceStrengths);
  }

  /** The fitted weights and head rotation onto the pose (targets the rig lacks or leaves undriven keep theirs). */
  private apply(timeS: number) {
    const w = this.t.fit.weights;
    this.out.set(this.pose.weights);
    for (let i = 0; i < this.cols.length; i++) if (this.cols[i] >= 0) this.out[i] = w[this.cols[i]];
    this.head.apply(this.t.fit.rotation, this.pose.rotation, timeS);
    this.pose.setAll(this.out, 'track');
  }

  /** The last frame's landmarks in the tracking rig's frame less its neutral (diagnostics). */
  residualDelta(): Float32Array { return this.t.fit.delta(); }

  /** The blendshape network's last scores by ARKit name, as the fit took them (empty when it does not run or no face was found). */
  get scores(): Record<string, number> {
    const out: Record<string, number> = {};
    this.evidenceStrengths.forEach((p, k) => { if (p > 0) out[this.basis.names[k]] = this.evidenceValues[k]; });
    return out;
  }

  /** The fitted ARKit weights by name (for tests and readouts). */
  weightsByName(): Record<string, number> {
    const w = this.t.fit.weights;
    return Object.fromEntries(this.basis.names.map((n, k) => [n, w[k]]));
  }
}
