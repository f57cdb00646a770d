/**
 * Regions of interest for the landmark network, MediaPipe style: a square crop around the face,
 * rotated so the eyes are level, scaled ×1.5 — from a detection (its eye keypoints) or from the
 * previous frame's landmarks (eye corners 33 and 263, the landmarks' bounds).
 *
 * @example
 * const roi = roiFromLandmarks(lm, 1.5);
 * const toImage = cropToImage(roi, 192); // crop pixel → image pixel
 */
export interface Roi {
  cx: number;
  cy: number;
  /** Side of the square crop, image pixels. */
  size: number;
  /** Rotation of the crop (radians, image y down). */
  angle: number;
}

const RIGHT_EYE_OUTER = 33, LEFT_EYE_OUTER = 263;

/** ROI from 468 landmarks (x, y, z image pixels). */
export function roiFromLandmarks(lm: Float32Array, scale = 1.5): Roi {
  const ax = lm[RIGHT_EYE_OUTER * 3], ay = lm[RIGHT_EYE_OUTER * 3 + 1];
  const bx = lm[LEFT_EYE_OUTER * 3], by = lm[LEFT_EYE_OUTER * 3 + 1];
  const angle = Math.atan2(by - ay, bx - ax);
  const c = Math.cos(-angle), s = Math.sin(-angle);
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (let i = 0; i < lm.length / 3; i++) {
    const x = lm[i * 3], y = lm[i * 3 + 1];
    const u = c * x - s * y, v = s * x + c * y;
    x0 = Math.min(x0, u); x1 = Math.max(x1, u); y0 = Math.min(y0, v); y1 = Math.max(y1, v);
  }
  const mu = (x0 + x1) / 2, mv = (y0 + y1) / 2;
  // back to image space
  const cx = Math.cos(angle) * mu - Math.sin(angle) * mv, cy = Math.sin(angle) * mu + Math.cos(angle) * mv;
  return { cx, cy, size: Math.max(x1 - x0, y1 - y0) * scale, angle };
}

/** ROI from a detection box (center, size in image pixels) and its two eye keypoints. */
export function roiFromDetection(box: { cx: number; cy: number; w: number; h: number }, rightEye: [number, number], leftEye: [number, number], scale = 1.5): Roi {
  const angle = Math.atan2(leftEye[1] - rightEye[1], leftEye[0] - rightEye[0]);
  return { cx: box.cx, cy: box.cy, size: Math.max(box.w, box.h) * scale, angle };
}

/** The affine map crop pixel (0..n) → image pixel as [a, b, c, d, e, f]: x' = a x + c y + e, y' = b x + d y + f. */
export function cropToImage(roi: Roi, n: number): [number, number, number, number, number, number] {
  const k = roi.size / n, c = Math.cos(roi.angle) * k, s = Math.sin(roi.angle) * k;
  const h = n / 2;
  return [c, s, -s, c, roi.cx - c * h + s * h, roi.cy - s * h - c * h];
}
