/**
 * Image landmarks → the fit's observations: x right, y up, z towards the camera, in pixels, with
 * the camera's perspective undone.
 *
 * The network reports where each point projects plus its relative depth z; a point z further away
 * than the face's centre projects (f + z)/f times closer to the principal point than it would at the
 * centre's depth, so scaling its offset from the principal point by (f + z)/f gives the
 * scaled-orthographic view the rigid fit assumes (exact for a pinhole camera of focal length f px).
 *
 * @example
 * toObservations(landmarks, 640, 480, focalPxFromFieldOfView(640), obs); // obs: FIT_LANDMARKS × 3
 */
import { FIT_LANDMARKS, IRIS_CENTRES } from './face-basis';

/** The horizontal field of view (degrees) assumed when the camera's is not known: a laptop webcam's. */
export const DEFAULT_FIELD_OF_VIEW_DEG = 60;
/** The narrowest and widest horizontal fields of view a user may give (degrees). */
export const FIELD_OF_VIEW_RANGE: readonly [number, number] = [20, 120];

/** Whether `deg` is a field of view the tracker takes (a number within FIELD_OF_VIEW_RANGE). */
export const isFieldOfView = (deg: number): boolean => Number.isFinite(deg) && deg >= FIELD_OF_VIEW_RANGE[0] && deg <= FIELD_OF_VIEW_RANGE[1];

/**
 * The focal length (px) of a camera `width` pixels wide with a horizontal field of view of
 * `fovDeg` degrees (default DEFAULT_FIELD_OF_VIEW_DEG).
 *
 * @example
 * focalPxFromFieldOfView(1280, 70); // 914 px
 */
export function focalPxFromFieldOfView(width: number, fovDeg = DEFAULT_FIELD_OF_VIEW_DEG): number {
  return width / 2 / Math.tan((fovDeg * Math.PI) / 360);
}

/**
 * Writes the observations of `lm` (468 landmarks, or the attention model's 478 with irises, image
 * pixels of a `width`×`height` image) into `out` (FIT_LANDMARKS × 3: the mesh, then the iris
 * centres, zero without irises) with perspective undone for a camera of focal length `f` px
 * (focalPxFromFieldOfView), and returns it.
 */
export function toObservations(lm: Float32Array, width: number, height: number, f: number, out: Float32Array): Float32Array {
  const cx = width / 2, cy = height / 2;
  const irises = lm.length >= 478 * 3;
  for (let i = 0; i < FIT_LANDMARKS; i++) {
    const j = i < 468 ? i : irises ? IRIS_CENTRES[i - 468] : -1;
    if (j < 0) { out.fill(0, i * 3, i * 3 + 3); continue; }
    const z = lm[j * 3 + 2], k = (f + z) / f;
    out[i * 3] = cx + (lm[j * 3] - cx) * k;
    out[i * 3 + 1] = -(cy + (lm[j * 3 + 1] - cy) * k);
    out[i * 3 + 2] = -z;
  }
  return out;
}
