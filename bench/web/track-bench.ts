/**
 * Tracker benchmarks on decoded frames of a real clip (rendered onto a canvas by the runner):
 * landmark inference alone, a whole tracker step (track/detect, crop, infer, map back), the Wasm
 * fit, and throughput in frames per second with nothing waiting on a camera: streamed (the next
 * frame queued in the worker while one is fitted) and one frame at a time (the live loop).
 */
import { benchTracker } from './bench-tracker';
import { median, timeMedian, type Line } from './timing';

/** `model`: the landmark network (default the attention model, as the studio runs it). */
export async function trackBench(frames: ImageBitmap[], threads?: number, model: 'attention' | 'mesh' = 'attention'): Promise<Line[]> {
  const { tracker } = await benchTracker({ model });
  const used = await tracker.warmUp(threads);
  // warm-up pass, then the timed passes: one frame in flight (as the live camera loop runs,
  // lowest latency), then as a stream (the next frame queued while one is fitted: throughput)
  for (const f of frames.slice(0, 10)) await tracker.trackImage(f);
  const step: number[] = [], fit: number[] = [];
  const observed: Float32Array[] = [];
  tracker.onObservation = (o) => observed.push(o.slice());
  let found = 0;
  const t0 = performance.now();
  for (const f of frames) {
    const r = await tracker.trackImage(f);
    step.push(r.stepMs);
    fit.push(r.fitMs);
    if (r.found) found++;
  }
  const wall = performance.now() - t0;
  tracker.onObservation = null;
  const infer = tracker.lastInferTimes.slice(-frames.length);
  const t1 = performance.now();
  const streamed = await tracker.trackSequence(frames);
  const streamWall = performance.now() - t1;
  const streamFound = streamed.filter((r) => r.found).length;
  // the tracker's own fit (1410 rows × 92 columns with L1, the active set changing) on the clip's
  // recorded observations, replayed in order through a fresh tracker's FaceFit, alone
  const replay = (await benchTracker({ model })).tracker;
  let k = 0;
  const facefit = observed.length ? timeMedian(() => { replay.faceFit.fit(observed[k++ % observed.length]); }, Math.min(50, observed.length), 9) : NaN;
  replay.dispose();
  if (!Number.isFinite(facefit)) throw new Error('solve.facefit_ms: no observations were recorded (no face found in the clip)');
  // its worker would go on competing for the cores with whatever runs next
  tracker.dispose();
  return [
    ['track.landmarks_ms', median(infer), 'ms'],
    ['track.step_ms', median(step), 'ms'],
    ['track.fit_ms', median(fit), 'ms'],
    ['solve.facefit_ms', facefit, `ms (the tracker's own FaceFit on ${observed.length} recorded observations of the clip, replayed in order)`],
    ['track.fps', (frames.length * 1000) / streamWall, 'frames/s (whole loop incl. fit, the next frame queued while one is fitted)'],
    ['track.fps_one_in_flight', (frames.length * 1000) / wall, 'frames/s (one frame at a time, as the live camera loop)'],
    ['track.found_fraction', Math.min(found, streamFound) / frames.length, 'of frames (the lower of the two passes)'],
    ['track.threads', used, 'ort threads'],
  ];
}

/**
 * The same frames through two fresh trackers, one frame at a time and streamed
 * (`Tracker.trackSequence`), on the same frame times: how far apart their results are.
 */
export async function streamCheck(frames: ImageBitmap[]): Promise<{ frames: number; foundOne: number; foundStream: number; maxWeightDiff: number; maxLandmarkDiff: number }> {
  const times = frames.map((_, i) => (i * 1000) / 25);
  const one = (await benchTracker()).tracker, stream = (await benchTracker()).tracker;
  const a = [];
  for (const [i, f] of frames.entries()) { const r = await one.trackImage(f, times[i]); a.push({ r, w: one.weightsByName() }); }
  const b: { w: Record<string, number> }[] = [];
  stream.onFrame = () => b.push({ w: stream.weightsByName() });
  const rs = await stream.trackSequence(frames, times);
  one.dispose();
  stream.dispose();
  let maxWeightDiff = 0, maxLandmarkDiff = 0;
  a.forEach(({ r, w }, i) => {
    for (const n of Object.keys(w)) maxWeightDiff = Math.max(maxWeightDiff, Math.abs(w[n] - b[i].w[n]));
    const la = r.landmarks, lb = rs[i].landmarks;
    if (la && lb) for (let k = 0; k < la.length; k++) maxLandmarkDiff = Math.max(maxLandmarkDiff, Math.abs(la[k] - lb[k]));
    else if (la || lb) maxLandmarkDiff = Infinity;
  });
  return { frames: frames.length, foundOne: a.filter((x) => x.r.found).length, foundStream: rs.filter((x) => x.found).length, maxWeightDiff, maxLandmarkDiff };
}
