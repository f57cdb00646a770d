/**
 * Learns how the landmark network responds to each target on the user's own face. The built-in
 * face is skinned with a calibration frame (the user's relaxed face and its landmarks), rendered
 * at each tracked target in turn from a few head angles, and run through the network; what the
 * network reports (brought into the rig's frame by the neutral view's rigid fit) becomes that
 * target's column of the fit's basis. The network sees some shapes smaller than the geometry
 * moves them, or as another shape (a pucker as a lip roll); fitting what it actually reports
 * undoes that. Needs only the calibration frame: nothing about the user's later frames.
 *
 * @example
 * await tracker.calibrate(30);                   // a relaxed face, facing the camera
 * const n = await learnResponse(tracker, frame, frameLandmarks);
 * tracker.resetResponse();                       // back to the geometric basis
 */
import type { Tracker } from './tracker';
import { FaceRender, type FaceRenderOptions } from './face-render';

export interface LearnResponseOptions {
  /** Head yaws to look from (degrees; default −20, 0, 20). */
  yawsDeg?: number[];
  /** Weight each target is shown at (default 1). */
  weight?: number;
  /** The render: a square frame with the face large, lit mostly from the front (see defaults below). */
  render?: FaceRenderOptions;
  /** Progress callback (0–1). */
  onProgress?: (done: number) => void;
}

/**
 * Renders and fits the responses; returns how many targets got one (0 when no face was found in
 * the renders: the fit then keeps its geometric basis).
 */
export async function learnResponse(tracker: Tracker, photo: TexImageSource, landmarks: Float32Array, photoWidth: number, photoHeight: number, o: LearnResponseOptions = {}): Promise<number> {
  const yaws = o.yawsDeg ?? [-20, 0, 20], weight = o.weight ?? 1;
  const face = await FaceRender.load(photo, landmarks, photoWidth, photoHeight, { size: [480, 480], fovDeg: 30, distance: 0.45, ambient: 1.8, key: 0.9, keyDir: [0, 0.3, 1], ...o.render });
  try {
    const names = face.names, basis = tracker.basis;
    const targets = basis.names.map((n, k) => ({ k, i: names.indexOf(n) })).filter(({ k, i }) => i >= 0 && basis.hi[k] > basis.lo[k]);
    const w = new Float32Array(names.length);
    let steps = 0;
    const total = yaws.length * (targets.length + 1);
    for (const yaw of yaws) {
      w.fill(0);
      const first = await tracker.landmarksOf(face.render(w, (yaw * Math.PI) / 180));
      if (!first.found) continue;
      // the neutral as the targets will see it: through the same crop
      const neutral = await tracker.landmarksOf(face.canvas, first.roi);
      if (!neutral.found) continue;
      for (const { k, i } of targets) {
        w.fill(0);
        w[i] = weight;
        const shape = await tracker.landmarksOf(face.render(w, (yaw * Math.PI) / 180), first.roi);
        if (shape.found) tracker.addResponse(neutral.landmarks!, shape.landmarks!, face.width, face.height, face.focalPx, k, weight);
        o.onProgress?.(++steps / total);
      }
    }
    return tracker.finishResponse();
  } finally {
    face.dispose();
  }
}
