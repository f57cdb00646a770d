/**
 * The landmark network's errors that no expression explains, as a handful of shapes ("error
 * modes"), learnt from rendered faces at known weights: what the network reports less what the
 * tracking shapes (network-response.ts) say it should, over thousands of frames of faces other
 * than the one the closed loop is judged on, and the main directions of that misfit (weighted
 * principal components). The tracker fits them beside the targets, unbounded and with an L2
 * weight from how far the network strays along each (a Gaussian prior: the fit's least squares
 * become generalised least squares with the network's error covariance), so a motion that looks
 * like one of the network's usual errors is not read as an expression. The eyes and the cheeks
 * (wherever the blinks or cheekPuff move the face) are left out of the modes: there the blinks'
 * and the puff's only evidence would be taken from them.
 *
 * @example
 * const fitBasis = withErrorModes(tracker.basis, ERROR_MODES.attention); // what the fit solves
 */
import type { FaceFitBasis } from '../core';
import type { LandmarkModel } from './landmark-client';
import learnt from './error-modes.json';
import { base64ToBytes } from '../io/base64';

export interface ErrorModes {
  /** Each mode's shape, 3 per landmark of the tracking basis (the rows' weighted norm is 1). */
  shapes: ArrayLike<number>[];
  /** Each mode's L2 weight in the fit (the strength × the landmark noise's variance over the mode's). */
  l2: ArrayLike<number>;
}

/** The stored form: per mode its largest magnitude and its shape as int8 (base64), and its L2 weight. */
export interface StoredErrorModes { rows: number; scale: number[]; l2: number[]; shapes: string }

/**
 * The modes back from their stored form (bench/web/learn/error-modes.ts writes it); undefined: null.
 *
 * @example
 * const modes = decodeErrorModes(JSON.parse(text).attention);
 */
export function decodeErrorModes(s: StoredErrorModes | undefined): ErrorModes | null {
  if (!s) return null;
  const q = new Int8Array(base64ToBytes(s.shapes).buffer);
  const shapes = s.scale.map((m, k) => Float32Array.from(q.subarray(k * s.rows, (k + 1) * s.rows), (v) => (v / 127) * m));
  return { shapes, l2: Float32Array.from(s.l2) };
}

/** The learnt error modes per landmark network (`bench/web/learn/`, run by `tools/models/learn-network-response.mjs`). */
export const ERROR_MODES: Partial<Record<LandmarkModel, ErrorModes | null>> = {
  attention: decodeErrorModes((learnt as { attention?: StoredErrorModes }).attention),
  v2: decodeErrorModes((learnt as { v2?: StoredErrorModes }).v2),
  mesh: decodeErrorModes((learnt as { mesh?: StoredErrorModes }).mesh),
};

/** Name prefix of the error modes' columns in the fit's basis (never a rig target's name). */
export const ERROR_MODE_PREFIX = '~error ';

/**
 * `basis` with the error modes appended as unbounded columns named `~error 0`, `~error 1`, … (the
 * targets keep their indices). A copy; `basis` is not changed. The fit's L2 weights for them are
 * `modes.l2`, and their L1 must be 0.
 */
export function withErrorModes(basis: FaceFitBasis, modes: ErrorModes): FaceFitBasis {
  const rows = basis.neutral.length, n = basis.names.length, k = modes.shapes.length;
  const out = new Float32Array(rows * (n + k));
  out.set(basis.basis.subarray(0, rows * n));
  modes.shapes.forEach((m, j) => { for (let r = 0; r < Math.min(rows, m.length); r++) out[(n + j) * rows + r] = m[r]; });
  return {
    ...basis,
    basis: out,
    names: [...basis.names, ...modes.shapes.map((_, j) => `${ERROR_MODE_PREFIX}${j}`)],
    lo: Float32Array.from([...basis.lo, ...new Array(k).fill(-Infinity)]),
    hi: Float32Array.from([...basis.hi, ...new Array(k).fill(Infinity)]),
  };
}
