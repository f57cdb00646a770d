/**
 * How much of each landmark's true motion the landmark network reports: a gain per landmark for
 * x, y and one for depth, learnt from rendered faces at known weights (the closed-loop harness on
 * faces other than the one it is judged on: `bench/web/learn/`, run by `tools/models/learn-network-response.mjs`). The
 * network moves the chin and jaw line about 0.4 as far as the face does, the lips about half as
 * far, the eyes nearly all the way; fitted with the rig's own shapes, the missing chin motion made
 * an opening mouth read as half a jawOpen plus mouthLowerDown and jawForward. The tracker fits
 * with each target's shape as the network would report it: the rig's shape scaled landmark by
 * landmark, and for jawOpen a whole shape learnt the same way, because the
 * network also lifts the upper face as the mouth opens.
 *
 * @example
 * const fitted = withNetworkResponse(basis, NETWORK_RESPONSE.attention); // the tracker's basis
 */
import type { FaceFitBasis } from '../core';
import type { LandmarkModel } from './landmark-client';
import learnt from './network-response.json';

/** The learnt gains per landmark network: 3 per landmark of the 468 (x and y share one, then depth). */
export const NETWORK_RESPONSE: Partial<Record<LandmarkModel, readonly number[]>> = { attention: learnt.attention, v2: (learnt as { v2?: number[] }).v2, mesh: learnt.mesh };

/**
 * Whole tracking shapes learnt per landmark network, for the targets whose motion the network
 * reports in a shape of its own rather than the rig's scaled (`responseColumns`): jawOpen, where
 * the network also lifts the upper face, which the rig's shape read as eyeSquint, eyeWide and
 * brow targets. 3 per landmark of the tracking basis (the 468, then the 2 pupils).
 */
export const RESPONSE_COLUMNS: Partial<Record<LandmarkModel, Readonly<Record<string, readonly number[]>>>> = learnt.columns;

/**
 * `shapes` (per target, `rows` each) with every row r scaled by `gains[r]` (rows past the gains,
 * such as the pupils, as they are). A copy.
 *
 * @example
 * const prior = scaledRows(rig.basis, rows, gains); // the tracking shapes the gains give
 */
export function scaledRows(shapes: Float32Array, rows: number, gains: ArrayLike<number>): Float32Array {
  const out = shapes.slice();
  const n = Math.min(rows, gains.length);
  for (let o = 0; o < out.length; o += rows) for (let r = 0; r < n; r++) out[o + r] *= gains[r];
  return out;
}

/**
 * `basis` with every target's motion at landmark i scaled by `gains` (3 per landmark; landmarks
 * past the gains, such as the pupils, keep the rig's motion). A copy; `basis` is not changed.
 */
export function withNetworkResponse(basis: FaceFitBasis, gains: ArrayLike<number>): FaceFitBasis {
  return { ...basis, basis: scaledRows(basis.basis, basis.neutral.length, gains) };
}

/**
 * `basis` with the named targets' shapes replaced by `columns` (3 per landmark; rows past a
 * column, such as the pupils, keep the basis's). A copy; `basis` is not changed.
 *
 * @example
 * const fitted = withResponseColumns(withNetworkResponse(basis, gains), RESPONSE_COLUMNS.attention);
 */
export function withResponseColumns(basis: FaceFitBasis, columns: Readonly<Record<string, ArrayLike<number>>>): FaceFitBasis {
  return { ...basis, basis: replacedColumns(basis.basis, basis.neutral.length, basis.names, columns) };
}

/**
 * `shapes` (per target of `names`, `rows` each) with the named targets' shapes replaced by
 * `columns` (rows past a column keep the shape's; unknown names are ignored). A copy.
 *
 * @example
 * const tracking = replacedColumns(scaledRows(rig.basis, rows, gains), rows, names, columns);
 */
export function replacedColumns(shapes: Float32Array, rows: number, names: readonly string[], columns: Readonly<Record<string, ArrayLike<number>>>): Float32Array {
  const out = shapes.slice();
  for (const [name, c] of Object.entries(columns)) {
    const k = names.indexOf(name);
    if (k >= 0) for (let r = 0; r < Math.min(rows, c.length); r++) out[k * rows + r] = c[r];
  }
  return out;
}
