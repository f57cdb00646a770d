/**
 * The core's marker stabilisation (`wasm-core/src/retarget/stabilise.rs`): the head's rigid motion
 * per frame, fitted on the markers that move least, and the markers with it taken out.
 *
 * @example
 * const s = stabiliseMarkers(take, { keep: 6 });
 * s.xyz;     // frame-major, in the reference frame's head pose
 * s.poses;   // per frame R (9, row-major) and t (3)
 */
import { StabilisedMarkers, similarity_fit } from './pkg/blendface_core.js';
import { guard } from './memory';

export interface Stabilised {
  xyz: Float32Array;
  poses: Float32Array;
  spread: Float64Array;
  weights: Float64Array;
}

export interface StabiliseOptions {
  /** The frame whose head pose the others are mapped into (default 0). */
  reference?: number;
  /** How many of the least-moving markers carry the head fit (default 6). */
  keep?: number;
  /** The user's own pick of head markers (one flag per marker; 3 or more override `keep`). */
  pick?: Uint8Array;
}

export function stabiliseMarkers(take: { xyz: Float32Array; valid: Uint8Array; labels: string[]; frames: number }, o: StabiliseOptions = {}): Stabilised {
  const raw = guard(() => new StabilisedMarkers(take.xyz, take.valid, take.labels.length, take.frames, o.reference ?? 0, o.keep ?? 6, o.pick ?? new Uint8Array(0)));
  try {
    return { xyz: raw.xyz(), poses: raw.poses(), spread: raw.spread(), weights: raw.weights() };
  } finally {
    raw.free();
  }
}

/** A similarity map x ↦ s R x + t (R row-major). */
export interface SimilarityMap { s: number; r: number[]; t: number[] }

/**
 * The similarity (scale, rotation, translation) taking points `a` onto `b` in the least-squares
 * sense (the core's weighted Umeyama fit; a proper rotation), x y z per point, optional weights.
 *
 * @example
 * const m = similarityFit(markers, landmarks);  // m.s, m.r (row-major 3×3), m.t
 */
export function similarityFit(a: ArrayLike<number>, b: ArrayLike<number>, w?: ArrayLike<number>): SimilarityMap {
  const n = a.length / 3;
  const out = guard(() => similarity_fit(Float32Array.from(a), Float32Array.from(b), w ? Float32Array.from(w) : new Float32Array(n).fill(1)));
  return { s: out[0], r: Array.from(out.subarray(1, 10)), t: Array.from(out.subarray(10, 13)) };
}
