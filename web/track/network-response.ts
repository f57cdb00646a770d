/**
 * How much of each landmark's true motion the landmark network reports: a gain per landmark for
 * x, y and one for depth, learnt from rendered faces at known weights (the closed-loop harness on
 * faces other than the one it is judged on; `tools/models/learn-network-response.mjs`). The
 * network moves the chin and jaw line about 0.4 as far as the face does, the lips about half as
 * far, the eyes nearly all the way; fitted with the rig's own shapes, the missing chin motion made
 * an opening mouth read as half a jawOpen plus mouthLowerDown and jawForward. The tracker fits
 * with each target's shape as the network would report it: the rig's shape scaled landmark by
 * landmark.
 *
 * @example
 * const fitted = withNetworkResponse(basis, NETWORK_RESPONSE.attention); // the tracker's basis
 * const gains = responseGains(deltas, truths, basis.basis, targets);    // learning it
 */
import type { FaceFitBasis } from '../core';
import learnt from './network-response.json';

/** The learnt gains per landmark network: 3 per landmark of the 468 (x and y share one, then depth). */
export const NETWORK_RESPONSE: Record<'attention' | 'mesh', readonly number[]> = { attention: learnt.attention, mesh: learnt.mesh };

/**
 * `basis` with every target's motion at landmark i scaled by `gains` (3 per landmark; landmarks
 * past the gains, such as the pupils, keep the rig's motion). A copy; `basis` is not changed.
 */
export function withNetworkResponse(basis: FaceFitBasis, gains: ArrayLike<number>): FaceFitBasis {
  const rows = basis.neutral.length;
  const out = basis.basis.slice();
  const n = Math.min(rows, gains.length);
  for (let k = 0; k < basis.names.length; k++) for (let r = 0; r < n; r++) out[k * rows + r] *= gains[r];
  return { ...basis, basis: out };
}

export interface ResponseGainOptions {
  /**
   * Prior weight towards a gain of 1 (default 1), in units of the median landmark's evidence: a
   * landmark that the frames barely moved keeps a gain near 1.
   */
  prior?: number;
  /** Landmarks to learn (default 468: the mesh; the pupils are the irises' own). */
  landmarks?: number;
}

/**
 * Learns the gains from frames where the true weights are known: `deltas[f]` is what the fit saw
 * in frame f (the landmarks in the rig's frame less the neutral, 3 per landmark), `truths[f]` the
 * frame's true weights of `targets` (indices into `basis`, the rig's shapes, 3 per landmark per
 * target). Per landmark, the least-squares gain of the seen motion on the true motion, x and y
 * together and depth on its own, shrunk towards 1 by `prior`.
 *
 * @example
 * const gains = responseGains(trace.map((t) => t.delta), trace.map((t) => t.truth), rig.basis, targets);
 */
export function responseGains(deltas: ArrayLike<number>[], truths: ArrayLike<number>[], basis: Float32Array, targets: number[], o: ResponseGainOptions = {}): Float32Array {
  const n = o.landmarks ?? 468, prior = o.prior ?? 1;
  const rows = deltas.length ? deltas[0].length : n * 3;
  const num = new Float64Array(n * 2), den = new Float64Array(n * 2);
  const p = new Float64Array(n * 3);
  deltas.forEach((d, f) => {
    p.fill(0);
    targets.forEach((k, j) => { const w = truths[f][j]; if (w) for (let r = 0; r < n * 3; r++) p[r] += w * basis[k * rows + r]; });
    for (let i = 0; i < n; i++) for (let a = 0; a < 3; a++) {
      const r = i * 3 + a, g = i * 2 + (a < 2 ? 0 : 1);
      num[g] += d[r] * p[r];
      den[g] += p[r] * p[r];
    }
  });
  const median = (v: number[]) => { const s = v.filter((x) => x > 0).sort((x, y) => x - y); return s.length ? s[s.length >> 1] : 1; };
  const sXY = prior * median(Array.from({ length: n }, (_, i) => den[i * 2])), sZ = prior * median(Array.from({ length: n }, (_, i) => den[i * 2 + 1]));
  const gains = new Float32Array(n * 3);
  for (let i = 0; i < n; i++) {
    const xy = (num[i * 2] + sXY) / (den[i * 2] + sXY), z = (num[i * 2 + 1] + sZ) / (den[i * 2 + 1] + sZ);
    gains.set([xy, xy, z], i * 3);
  }
  return gains;
}
