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
import { landmarkWeights } from './face-basis';
import { OneEuro } from './one-euro';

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
}

export class CameraError extends Error {}

export class Tracker {
  paused = false;
  onFrame: (f: TrackFrame) => void = () => {};
  readonly video = document.createElement('video');
  private worker: Worker | null = null;
  private fit: FaceFit;
  private busy = false;
  private stream: MediaStream | null = null;
  private nextId = 0;
  private times: number[] = [];
  private calibrating = 0;
  private calibrated: ((n: number) => void) | null = null;
  private rest: Float32Array | null = null;
  private cols: Int32Array = new Int32Array(0);
  private out = new Float32Array(0);
  private obs = new Float32Array(468 * 3);
  /** Head rotation smoothing without lag (weights are smoothed by the solver's temporal term). */
  private headFilter = new OneEuro(4, { minCutoff: 3, beta: 2 });
  private q = [0, 0, 0, 1];
  private m4 = new Matrix4();
  private quat = new Quaternion();
  private running = false;
  ready: Promise<number> | null = null;
  /** Counters for readouts and tests. */
  stats = { startedAt: 0, firstFaceAt: 0, frames: 0, found: 0 };
  /** The last 200 landmark-network inference times (ms), for benchmarks. */
  lastInferTimes: number[] = [];

  constructor(private pose: Pose, readonly basis: FaceFitBasis, procrustes: { id: number; weight: number }[], fitOptions: { l2?: number; l1?: number; temporal?: number; contourWeight?: number } = {}) {
    this.fit = new FaceFit(basis, {
      ...fitOptions,
      landmarkWeights: landmarkWeights(fitOptions.contourWeight),
      poseIds: Uint32Array.from(procrustes.map((p) => p.id)),
      poseWeights: Float32Array.from(procrustes.map((p) => p.weight)),
    });
    this.video.muted = true;
    this.video.playsInline = true;
    this.remap();
  }

  /** Re-matches the tracked names to the loaded rig's targets. */
  remap() {
    this.cols = mapColumns(this.basis.names, this.pose.names);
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
    this.ready = new Promise((resolve, reject) => {
      this.worker!.onmessage = (e) => {
        if (e.data.type === 'ready') resolve(e.data.threads);
        else if (e.data.type === 'error') reject(new Error(e.data.message));
      };
    });
    this.worker.postMessage({ type: 'init', base: new URL(import.meta.env.BASE_URL, location.href).href, threads });
    return this.ready;
  }

  /** Opens the camera and starts tracking. Throws CameraError with a user-facing reason. */
  async start() {
    this.stats = { startedAt: performance.now(), firstFaceAt: 0, frames: 0, found: 0 };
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
    this.worker!.onmessage = (e) => this.result(e.data);
    this.running = true;
    this.loop();
  }

  stop() {
    this.running = false;
    this.stream?.getTracks().forEach((t) => t.stop());
    this.stream = null;
    this.worker?.postMessage({ type: 'reset' });
  }

  get active() { return this.running; }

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

  /** Tracks one frame from any image (tests, benchmarks): resolves when its result is applied. */
  async trackImage(source: ImageBitmapSource): Promise<TrackFrame> {
    await this.warmUp();
    return new Promise((resolve) => {
      this.worker!.onmessage = (e) => resolve(this.result(e.data));
      const time = performance.now();
      createImageBitmap(source).then((bitmap) => this.worker!.postMessage({ type: 'frame', id: this.nextId++, bitmap, time }, [bitmap]));
    });
  }

  /** Averages the next `frames` tracked frames of a relaxed face into the personal neutral. */
  calibrate(frames = 60): Promise<number> {
    this.calibrating = frames;
    return new Promise((r) => (this.calibrated = r));
  }

  resetWorker() { this.worker?.postMessage({ type: 'reset' }); }

  private result(m: { type: string; found: boolean; presence: number; landmarks: Float32Array | null; width: number; height: number; time: number; timings: { stepMs: number; inferMs?: number }; message?: string }): TrackFrame {
    this.busy = false;
    const now = performance.now();
    this.times.push(now);
    while (this.times.length > 30) this.times.shift();
    const fps = this.times.length > 1 ? ((this.times.length - 1) * 1000) / (now - this.times[0]) : 0;
    let fitMs = 0;
    if (m.type === 'result' && m.found && m.landmarks) {
      const lm = m.landmarks;
      // image (x right, y down, z away) → the rig's frame (x right, y up, z towards the camera)
      for (let i = 0; i < 468; i++) { this.obs[i * 3] = lm[i * 3]; this.obs[i * 3 + 1] = -lm[i * 3 + 1]; this.obs[i * 3 + 2] = -lm[i * 3 + 2]; }
      const t0 = performance.now();
      if (this.calibrating > 0) {
        this.fit.calibrate(this.obs);
        if (--this.calibrating === 0) {
          const n = this.fit.finishCalibration();
          this.fit.fit(this.obs);
          this.rest = this.fit.rotation.slice();
          this.calibrated?.(n);
        }
      }
      const status = this.fit.fit(this.obs);
      fitMs = performance.now() - t0;
      if (status === 0 || (status & ~1) === 0) this.apply();
    }
    this.stats.frames++;
    const inferMs = m.timings?.inferMs;
    if (inferMs) { this.lastInferTimes.push(inferMs); if (this.lastInferTimes.length > 200) this.lastInferTimes.shift(); }
    if (m.found) { this.stats.found++; if (!this.stats.firstFaceAt) this.stats.firstFaceAt = now; }
    const frame: TrackFrame = { found: m.found, presence: m.presence, landmarks: m.landmarks, width: m.width, height: m.height, fps, latencyMs: now - m.time, stepMs: m.timings?.stepMs ?? 0, fitMs };
    this.onFrame(frame);
    return frame;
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
    this.headFilter.filter(this.q, performance.now() / 1000);
    const l = Math.hypot(this.q[0], this.q[1], this.q[2], this.q[3]) || 1;
    for (let a = 0; a < 4; a++) p[a] = this.q[a] / l;
    this.pose.setAll(this.out, 'track');
  }

  /** The fitted ARKit weights by name (for tests and readouts). */
  weightsByName(): Record<string, number> {
    const w = this.fit.weights;
    return Object.fromEntries(this.basis.names.map((n, k) => [n, w[k]]));
  }

}
