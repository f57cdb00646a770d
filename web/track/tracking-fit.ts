/**
 * The tracker's Wasm fit, built from a face basis and options: the tracking shapes (the rig's as the
 * landmark network reports them, network-response.ts), the network's error modes as extra
 * columns (error-modes.ts), the row weights, and the per-target L1 and L2.
 *
 * @example
 * const t = trackingFit(basis, procrustes, { model: 'v2' });
 * t.fit.fit(observations); t.withoutErrors(t.fit.delta());
 */
import { FaceFit, type FaceFitBasis } from '../core';
import { DEFAULT_LANDMARK_MODEL, type LandmarkModel } from './landmark-client';
import { landmarkWeights, withoutGaze } from './face-basis';
import { ERROR_MODES, withErrorModes, type ErrorModes } from './error-modes';
import { NETWORK_RESPONSE, RESPONSE_COLUMNS, withNetworkResponse, withResponseColumns } from './network-response';

/**
 * The tracker's sparsity penalty on expression targets: 300× FaceFit's default. The network's
 * landmarks move with more than one target's shape, and a light penalty lets many targets share
 * each motion (docs/tracking.md has the measurements).
 */
export const TRACK_L1 = 0.3;

export interface TrackingFitOptions {
  /** The landmark network: the Face Landmarker's 'v2' (default: 478 points with irises for gaze), MediaPipe's v1 'attention' model (refined lips and eyes, irises) or the plain 468-point 'mesh' (no gaze). */
  model?: LandmarkModel;
  /** Fit terms (defaults: FaceFit's, but `l1`) and the weight of the expressive contours (default 10). */
  l2?: number;
  /** Sparsity of the expression targets (default TRACK_L1). Gaze (eyeLook*), read from the irises, keeps FaceFit's light default. */
  l1?: number;
  temporal?: number;
  contourWeight?: number;
  /** Weight of the depth rows relative to x, y (default ¼: the network's z is noisy), along the camera's view axis. */
  depthWeight?: number;
  /** How much the head pose trusts the network's depth (see FaceFitOptions.poseDepth; default ¼: the network under-reads depth). */
  poseDepth?: number;
  /** Gains per landmark for how much of its motion the network reports (network-response.ts; default the ones learnt for `model`; null: the rig's shapes as they are). */
  networkResponse?: ArrayLike<number> | null;
  /** Whole tracking shapes for targets the network reports in a shape of its own (default the ones learnt for `model`, none when `networkResponse` is null; null: none). */
  responseColumns?: Readonly<Record<string, ArrayLike<number>>> | null;
  /** The network's usual errors, fitted beside the targets (error-modes.ts; default the ones learnt for `model`, none when `networkResponse` is null; null: none). */
  errorModes?: ErrorModes | null;
}

export interface TrackingFit {
  fit: FaceFit;
  /** The tracking basis: the targets' shapes as the network reports them (no error modes). */
  basis: FaceFitBasis;
  /** The fit's weight of each row (3 per landmark of FIT_LANDMARKS). */
  rowWeights: Float32Array;
  /** The error modes fitted after the targets, if any. */
  modes: ErrorModes | null;
  /** `delta` (what the last fit explained) less the part the error modes took: the targets' motion. In place. */
  withoutErrors(delta: Float32Array): Float32Array;
}

/** Builds the tracker's fit for `basis` (the rig's landmark shapes) with `procrustes` as the head pose's rigid points. */
export function trackingFit(basis: FaceFitBasis, procrustes: { id: number; weight: number }[], options: TrackingFitOptions = {}): TrackingFit {
  const model = options.model ?? DEFAULT_LANDMARK_MODEL;
  const iris = model !== 'mesh';
  if (!iris) basis = withoutGaze(basis);
  const response = options.networkResponse === undefined ? NETWORK_RESPONSE[model] ?? null : options.networkResponse;
  if (response) basis = withNetworkResponse(basis, response);
  const columns = options.responseColumns === undefined ? (response ? RESPONSE_COLUMNS[model] ?? null : null) : options.responseColumns;
  if (columns) basis = withResponseColumns(basis, columns);
  const rowWeights = landmarkWeights(options.contourWeight, { iris, depth: options.depthWeight });
  const l1 = options.l1 ?? TRACK_L1;
  // the fit solves for the targets (their indices kept) and then the error modes, if any
  const stored = options.errorModes === undefined ? (response ? ERROR_MODES[model] ?? null : null) : options.errorModes;
  const modes = stored?.shapes.length ? stored : null;
  const fitBasis = modes ? withErrorModes(basis, modes) : basis;
  const n = basis.names.length;
  const fit = new FaceFit(fitBasis, {
    ...options,
    poseDepth: options.poseDepth ?? 0.25,
    landmarkWeights: rowWeights,
    poseIds: Uint32Array.from(procrustes.map((p) => p.id)),
    poseWeights: Float32Array.from(procrustes.map((p) => p.weight)),
  });
  // every target's L1 (this replaces FaceFit's uniform one); gaze keeps the light default: the
  // irises are a clean signal of their own; the modes have none
  fit.setL1(Float32Array.from(fitBasis.names, (name, k) => (k >= n ? 0 : /^eyeLook/.test(name) ? FaceFit.DEFAULT_L1 : l1)));
  // the modes' own L2 weights (a negative entry leaves a target's as the options set it)
  if (modes) fit.setL2(Float32Array.from(fitBasis.names, (_, k) => (k < n ? -1 : modes.l2[k - n])));
  const withoutErrors = (delta: Float32Array): Float32Array => {
    if (!modes) return delta;
    const w = fit.weights;
    modes.shapes.forEach((m, j) => { const z = w[n + j]; if (z) for (let r = 0; r < delta.length; r++) delta[r] -= z * m[r]; });
    return delta;
  };
  return { fit, basis, rowWeights, modes, withoutErrors };
}
