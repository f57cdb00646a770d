/**
 * How open each eye is, as the landmark network sees it: the gap between the middle of the upper
 * and lower lid over the eye's width (about 0.3 open, under 0.1 shut). Independent of the fit, so
 * it can check what the fit makes of the eyes (a blink that rises while the gap widens is a false
 * one).
 *
 * @example
 * const { left, right } = lidGaps(frame.landmarks); // image-pixel landmarks, 3 per point
 */
import * as L from '../rig/default-face/landmarks';

const gap = (lm: ArrayLike<number>, upper: readonly number[], lower: readonly number[]) => {
  const mid = upper.length >> 1, u = upper[mid], d = lower[mid], a = upper[0], b = upper[upper.length - 1];
  return Math.hypot(lm[u * 3] - lm[d * 3], lm[u * 3 + 1] - lm[d * 3 + 1]) / Math.hypot(lm[a * 3] - lm[b * 3], lm[a * 3 + 1] - lm[b * 3 + 1]);
};

/** The subject's left and right eye openings (lid gap / eye width) from 468+ landmarks (x, y, z each). */
export function lidGaps(lm: ArrayLike<number>): { left: number; right: number } {
  return { left: gap(lm, L.LEFT_EYE_UPPER, L.LEFT_EYE_LOWER), right: gap(lm, L.RIGHT_EYE_UPPER, L.RIGHT_EYE_LOWER) };
}
