/**
 * The real-footage judge (issue 17 §1): the shared webcam clip's decoded frames through Blendface's
 * tracker (after *Calibrate neutral* on the first second, as a user starts) and through MediaPipe's
 * Face Landmarker, on the same frames and times. There is no truth, so it reports what a viewer
 * sees: jitter on still stretches (runs of at least `stillFrames` frames whose picture barely
 * changes — the median grey-level change over 9 frames in the quietest quarter — found from the
 * pixels, not from either tracker: each weight's standard deviation over a
 * run, averaged over targets and runs) and agreement with MediaPipe (Pearson r per target over the
 * clip, for targets both move).
 *
 * @example
 * const r = await clipJudge(frames, 25);
 * r.jitter; r.peerJitter; r.agreement.jawOpen;
 */
import { benchTracker } from './bench-tracker';
import type { TrackerOptions } from '../../web/track/tracker';
import { faceLandmarker } from './mediapipe-landmarker';
import { QUALITY_TARGETS } from './closed-loop';
import { correlation, mean } from '../../tests/support/stats.mjs';

const variance = (v: number[]) => { const m = mean(v); return mean(v.map((x) => (x - m) ** 2)); };

export interface ClipJudge {
  /** Mean per-target standard deviation over the still runs: Blendface, MediaPipe. */
  jitter: number;
  peerJitter: number;
  /** Still runs found and the frames in them. */
  runs: number;
  stillFrames: number;
  /** Pearson r of Blendface's reading on MediaPipe's, per target (targets whose readings both vary), and its mean. */
  agreement: Record<string, number>;
  agreementMean: number;
  /** The same over the eight headline targets. */
  agreementHeadline: number;
  frames: number;
}

/** Mean absolute grey-level change between consecutive frames, each drawn at 80 × 60. */
function pictureChange(frames: ImageBitmap[]): number[] {
  const c = new OffscreenCanvas(80, 60), g = c.getContext('2d', { willReadFrequently: true })!;
  let prev: Float32Array | null = null;
  const out: number[] = [];
  for (const f of frames) {
    g.drawImage(f, 0, 0, 80, 60);
    const d = g.getImageData(0, 0, 80, 60).data, grey = new Float32Array(80 * 60);
    for (let i = 0; i < grey.length; i++) grey[i] = (d[i * 4] + d[i * 4 + 1] + d[i * 4 + 2]) / 3;
    let s = 0;
    if (prev) for (let i = 0; i < grey.length; i++) s += Math.abs(grey[i] - prev[i]);
    out.push(prev ? s / grey.length : Infinity);
    prev = grey;
  }
  return out;
}

export async function clipJudge(frames: ImageBitmap[], fps: number, o: { stillFrames?: number; stillQuantile?: number; tracker?: TrackerOptions } = {}): Promise<ClipJudge> {
  const times = frames.map((_, i) => (i * 1000) / fps);
  const calFrames = Math.round(fps);
  // Blendface, calibrated on the first second
  const { tracker } = await benchTracker(o.tracker);
  const ours: Record<string, number>[] = [];
  const done = tracker.calibrate(calFrames);
  try {
    for (const [i, f] of frames.entries()) {
      await tracker.trackImage(f, times[i]);
      if (i === calFrames) await done;
      ours.push(tracker.weightsByName());
    }
  } finally { tracker.dispose(); }
  // MediaPipe, as shipped, on the same frames and times
  const peer = await faceLandmarker();
  const theirs: Record<string, number>[] = [];
  try {
    for (const [i, f] of frames.entries()) theirs.push(peer.track(f, times[i]).weights);
  } finally { peer.close(); }
  // still runs, from the pictures: changes below the given quantile, at least `stillFrames` long,
  // after the calibration second
  // (the median over 9 frames: the clip's compression puts a spike of change every 6–8 frames)
  const raw = pictureChange(frames);
  const change = raw.map((_, i) => { const w = raw.slice(Math.max(1, i - 4), i + 5).filter(Number.isFinite).sort((a, b) => a - b); return i > 0 && w.length ? w[w.length >> 1] : Infinity; });
  const sorted = change.filter(Number.isFinite).sort((a, b) => a - b);
  const limit = sorted[Math.floor((o.stillQuantile ?? 0.25) * (sorted.length - 1))];
  const minRun = o.stillFrames ?? 10;
  const runs: [number, number][] = [];
  let start = -1;
  for (let i = calFrames + 1; i <= frames.length; i++) {
    const still = i < frames.length && change[i] <= limit;
    if (still && start < 0) start = i;
    if (!still && start >= 0) { if (i - start >= minRun) runs.push([start, i]); start = -1; }
  }
  const names = Object.keys(ours[0] ?? {}).filter((n) => n !== 'tongueOut');
  const jitterOf = (rows: Record<string, number>[]) => {
    let total = 0, count = 0;
    for (const [a, b] of runs) for (const n of names) {
      const v = rows.slice(a, b).map((r) => r[n] ?? 0), m = v.reduce((x, y) => x + y, 0) / v.length;
      total += Math.sqrt(v.reduce((x, y) => x + (y - m) ** 2, 0) / v.length); count++;
    }
    return count ? total / count : NaN;
  };
  const agreement: Record<string, number> = {};
  for (const n of names) {
    const x = ours.slice(calFrames).map((r) => r[n] ?? 0), y = theirs.slice(calFrames).map((r) => r[n] ?? 0);
    if (variance(x) > 1e-8 / x.length && variance(y) > 1e-8 / y.length) agreement[n] = correlation(x, y);
  }
  const rs = Object.values(agreement), head = QUALITY_TARGETS.map((t) => agreement[t]).filter((v) => v !== undefined);
  return {
    jitter: jitterOf(ours), peerJitter: jitterOf(theirs), runs: runs.length, stillFrames: runs.reduce((s, [a, b]) => s + b - a, 0),
    agreement, agreementMean: rs.reduce((a, b) => a + b, 0) / rs.length, agreementHeadline: head.reduce((a, b) => a + b, 0) / head.length, frames: frames.length,
  };
}
