/**
 * Tracker benchmarks on decoded frames of a real clip (rendered onto a canvas by the runner):
 * landmark inference alone, a whole tracker step (track/detect, crop, infer, map back), the Wasm
 * fit, and throughput in frames per second with nothing waiting on a camera.
 */
import { loadGltfUrl } from '../io/load-gltf';
import { Pose } from '../state/pose';
import { Tracker } from '../track/tracker';
import { faceBasisFromGltf } from '../track/face-basis';
import { median, type Line } from './timing';
import type { FaceFitBasis } from '../core';

let rig: Promise<[FaceFitBasis, { id: number; weight: number }[]]> | null = null;
/** The tracking basis and rigid basis, loaded once for all runs. */
function trackingRig() {
  const base = `${import.meta.env.BASE_URL}generated/`;
  rig ??= Promise.all([
    loadGltfUrl(`${base}canonical-face.glb`).then(({ gltf }) => faceBasisFromGltf(gltf)),
    fetch(`${base}procrustes-basis.json`).then((r) => r.json()),
  ]);
  return rig;
}

/** `model`: the landmark network (default the attention model, as the studio runs it). */
export async function trackBench(frames: ImageBitmap[], threads?: number, model: 'attention' | 'mesh' = 'attention'): Promise<Line[]> {
  const [basis, procrustes] = await trackingRig();
  const pose = new Pose();
  const tracker = new Tracker(pose, basis, procrustes, { model });
  pose.reset(tracker.basis.names.map((name) => ({ name, lo: 0, hi: 1 })));
  tracker.remap();
  const used = await tracker.warmUp(threads);
  // warm-up pass, then timed passes
  for (const f of frames.slice(0, 10)) await tracker.trackImage(f);
  const step: number[] = [], fit: number[] = [];
  let found = 0;
  const t0 = performance.now();
  for (const f of frames) {
    const r = await tracker.trackImage(f);
    step.push(r.stepMs);
    fit.push(r.fitMs);
    if (r.found) found++;
  }
  const wall = performance.now() - t0;
  // its worker would go on competing for the cores with whatever runs next
  tracker.dispose();
  return [
    ['track.landmarks_ms', median(tracker.lastInferTimes), 'ms'],
    ['track.step_ms', median(step), 'ms'],
    ['track.fit_ms', median(fit), 'ms'],
    ['track.fps', (frames.length * 1000) / wall, 'frames/s (whole loop incl. fit, one frame in flight)'],
    ['track.found_fraction', found / frames.length, 'of frames'],
    ['track.threads', used, 'ort threads'],
  ];
}
