/**
 * Tracker benchmarks on decoded frames of a real clip (rendered onto a canvas by the runner):
 * landmark inference alone, a whole tracker step (track/detect, crop, infer, map back), the Wasm
 * fit, and throughput in frames per second with nothing waiting on a camera.
 */
import { loadGltfUrl } from '../io/load-gltf';
import { Pose } from '../state/pose';
import { Tracker } from '../track/tracker';
import { faceBasisFromGltf } from '../track/face-basis';
import type { Line } from './timing';

const median = (a: number[]) => { const s = [...a].sort((x, y) => x - y); return s[s.length >> 1]; };

/** `model`: the landmark network (default the attention model, as the studio runs it). */
export async function trackBench(frames: ImageBitmap[], threads?: number, model: 'attention' | 'mesh' = 'attention'): Promise<Line[]> {
  const base = `${import.meta.env.BASE_URL}generated/`;
  const gltf = (await loadGltfUrl(`${base}canonical-face.glb`)).gltf;
  const procrustes = await (await fetch(`${base}procrustes-basis.json`)).json();
  const pose = new Pose();
  const tracker = new Tracker(pose, faceBasisFromGltf(gltf), procrustes, { model });
  pose.reset(tracker.basis.names.map((name) => ({ name, lo: 0, hi: 1 })));
  tracker.remap();
  const used = await tracker.warmUp(threads);
  // warm-up pass, then timed passes
  for (const f of frames.slice(0, 10)) await tracker.trackImage(f);
  const infer: number[] = [], step: number[] = [], fit: number[] = [];
  let found = 0;
  const t0 = performance.now();
  for (const f of frames) {
    const r = await tracker.trackImage(f);
    step.push(r.stepMs);
    fit.push(r.fitMs);
    infer.push((r as unknown as { inferMs?: number }).inferMs ?? NaN);
    if (r.found) found++;
  }
  const wall = performance.now() - t0;
  return [
    ['track.landmarks_ms', median(tracker.lastInferTimes), 'ms'],
    ['track.step_ms', median(step), 'ms'],
    ['track.fit_ms', median(fit), 'ms'],
    ['track.fps', (frames.length * 1000) / wall, 'frames/s (whole loop incl. fit, one frame in flight)'],
    ['track.found_fraction', found / frames.length, 'of frames'],
    ['track.threads', used, 'ort threads'],
  ];
}
