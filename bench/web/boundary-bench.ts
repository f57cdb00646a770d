/**
 * Both trackers timed at the same boundary (issue 17 §4): a decoded camera frame handed over on the
 * main thread → the 52 weights back on the main thread. Blendface: `Tracker.trackImage` (the bitmap
 * to its worker, detection or tracking, crop, the landmark network on `threads` ort threads, the
 * fit on the main thread); MediaPipe: tasks-vision's FaceLandmarker with blendshapes and matrices
 * (VIDEO mode, CPU; its wasm runs on the calling thread), `detectForVideo` on the same bitmap.
 *
 * @example
 * const ours = await blendfaceStep(frames, 1); const theirs = await landmarkerStep(frames);
 * ours.stepMs / theirs.stepMs;
 */
import { benchTracker } from './bench-tracker';
import { faceLandmarker } from './mediapipe-landmarker';
import { median } from './timing';

/**
 * Median main-thread step (ms) over `frames` after 10 warm-up frames, where it goes (the worker's
 * step, its landmark and blendshape networks, the fit; medians each), and frames per second streamed
 * (the next frame queued while one is fitted).
 */
export async function blendfaceStep(frames: ImageBitmap[], threads: number): Promise<{ stepMs: number; workerMs: number; inferMs: number; scoresMs: number; fitMs: number; fps: number; threads: number }> {
  const { tracker } = await benchTracker();
  try {
    const used = await tracker.warmUp(threads);
    for (const f of frames.slice(0, 10)) await tracker.trackImage(f);
    const step: number[] = [], worker: number[] = [], infer: number[] = [], scores: number[] = [], fit: number[] = [];
    for (const f of frames) {
      const t0 = performance.now();
      const r = await tracker.trackImage(f);
      tracker.weightsByName();
      step.push(performance.now() - t0);
      worker.push(r.stepMs); infer.push(r.inferMs); scores.push(r.scoresMs); fit.push(r.fitMs);
    }
    const t1 = performance.now();
    await tracker.trackSequence(frames);
    return { stepMs: median(step), workerMs: median(worker), inferMs: median(infer), scoresMs: median(scores), fitMs: median(fit), fps: (frames.length * 1000) / (performance.now() - t1), threads: used };
  } finally {
    tracker.dispose();
  }
}

/** The same for MediaPipe's Face Landmarker. */
export async function landmarkerStep(frames: ImageBitmap[]): Promise<{ stepMs: number; found: number }> {
  const peer = await faceLandmarker();
  try {
    let t = 0, found = 0;
    for (const f of frames.slice(0, 10)) peer.track(f, (t += 40));
    const step: number[] = [];
    for (const f of frames) {
      const t0 = performance.now();
      const r = peer.track(f, (t += 40));
      step.push(performance.now() - t0);
      if (r.found) found++;
    }
    return { stepMs: median(step), found };
  } finally {
    peer.close();
  }
}
