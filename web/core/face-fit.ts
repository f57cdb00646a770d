import { FaceFitCore } from './pkg/blendface_core.js';
import { HeapView, guard } from './memory';

export interface FaceFitBasis {
  /** 3 floats per landmark vertex. */
  neutral: Float32Array;
  /** For each target, 3 floats per landmark (its linear delta). */
  basis: Float32Array;
  names: string[];
  lo: Float32Array;
  hi: Float32Array;
}

export interface FaceFitOptions {
  /** Per-landmark weights (default 1). */
  landmarkWeights?: Float32Array;
  /** Rigid basis for head pose (landmark ids and weights). */
  poseIds: Uint32Array;
  poseWeights: Float32Array;
  /** Regularisation (survey §4.3.1): L2 (default 2e-3), L1 (1e-3), temporal (0.05). */
  l2?: number;
  l1?: number;
  temporal?: number;
  /** How much the head pose trusts the observed depth, 0–1 (default 1; below 1 the fitted face's own depth fills in). */
  poseDepth?: number;
}

/**
 * Head pose + weights from tracked landmarks, in the Wasm core (Procrustes + the shared solver).
 *
 * @example
 * const fit = new FaceFit(basis, { poseIds, poseWeights });
 * fit.fit(landmarks); fit.weights; fit.rotation; // row-major 3×3
 */
export class FaceFit {
  /** The defaults of `l2` and `l1`. */
  static readonly DEFAULT_L2 = 2e-3;
  static readonly DEFAULT_L1 = 1e-3;
  private raw: FaceFitCore;
  private out: HeapView<Float32Array>;
  readonly n: number;
  constructor(b: FaceFitBasis, o: FaceFitOptions) {
    const nl = b.neutral.length / 3;
    this.n = b.names.length;
    this.raw = new FaceFitCore(b.neutral, b.basis, this.n, o.landmarkWeights ?? new Float32Array(nl).fill(1), o.poseIds, o.poseWeights, b.lo, b.hi, o.l2 ?? FaceFit.DEFAULT_L2, o.l1 ?? FaceFit.DEFAULT_L1, o.temporal ?? 0.05, o.poseDepth ?? 1);
    const raw = this.raw;
    this.out = new HeapView(Float32Array, () => raw.out_ptr(), () => raw.out_len());
  }
  /** Fits a frame: 3 floats per landmark, y up, z towards the camera, any scale. Returns status bits. */
  fit(obs: Float32Array): number { return guard(() => this.raw.fit(obs)); }
  get weights(): Float32Array { return this.out.get().subarray(0, this.n); }
  get scale(): number { return this.out.get()[this.n]; }
  get rotation(): Float32Array { return this.out.get().subarray(this.n + 1, this.n + 10); }
  get translation(): Float32Array { return this.out.get().subarray(this.n + 10, this.n + 13); }
  /** The last frame's landmarks in the rig's frame less the neutral: what the weights explain (diagnostics; a copy). */
  delta(): Float32Array { return this.raw.delta(); }
  /** Replaces target `k`'s landmark shape (3 per landmark, rig frame, at weight 1) with a personal one; `null`: the rig's own again. */
  setTargetShape(k: number, shape: Float32Array | null) { if (shape) this.raw.set_target_shape(k, shape); else this.raw.reset_target_shape(k); }
  /** Forgets the last head pose (the face was lost): the next fit starts afresh. */
  resetPose() { this.raw.reset_pose(); }
  /** Per-target sparsity penalties (one per target), replacing the uniform `l1`. */
  setL1(l1: Float32Array) { this.raw.set_l1(l1); }
  /** Per-target L2 penalties (one per target), replacing the uniform `l2` (a negative entry leaves that target's as it was). */
  setL2(l2: Float32Array) { this.raw.set_l2(l2); }
  /**
   * Evidence about the weights from outside the landmarks (e.g. a blendshape network's scores), for
   * the next fits: target k is pulled towards `values[k]` with `strengths[k]` times the landmarks' own
   * weight on it (0: no evidence). Keeps until set again.
   */
  setEvidence(values: Float32Array, strengths: Float32Array) { this.raw.set_evidence(values, strengths); }
  /** Records a frame of the relaxed face for the personal neutral (frames with NaNs are skipped). */
  calibrate(obs: Float32Array) { this.raw.calibrate(obs); }
  /** Makes the recorded frames the personal neutral: the half nearest the median face averaged (all of them up to three). Returns how many. */
  finishCalibration(): number { return this.raw.finish_calibration(); }
  /** Back to the rig's own neutral. */
  resetCalibration() { this.raw.reset_calibration(); }
  dispose() { this.raw.free(); }
}
