/**
 * Development figures on a real clip (no ground truth): after calibrating on its first 30 frames,
 * each target's range over the rest (5th–95th percentile), the mean summed weight, and for
 * antagonist pairs the mean of the smaller of the two (both on at once is what a face cannot do),
 * and how closely each blink follows its eye's lid gap as the network sees it (correlation with
 * the gap's closing: a blink that rises while the eyes widen is a false one).
 *
 * @example
 * const r = await clipWeights(frames, { poseDepth: 0.5 }); r.range.eyeBlinkLeft; r.coactive['eyeWideLeft/eyeSquintLeft']; r.blinkFollows.left;
 */
import type { TrackerOptions } from '../../web/track/tracker';
import { benchTracker } from './bench-tracker';
import { lidGaps } from '../../web/track/lid-gap';
import { correlation, mean } from '../../tests/support/stats.mjs';

const PAIRS = [['eyeWideLeft', 'eyeSquintLeft'], ['eyeWideRight', 'eyeSquintRight'], ['eyeWideLeft', 'eyeBlinkLeft'], ['mouthRollLower', 'mouthShrugLower'], ['mouthRollUpper', 'mouthShrugUpper'], ['mouthLeft', 'mouthRight'], ['mouthSmileLeft', 'mouthFrownLeft'], ['browDownLeft', 'browInnerUp'], ['mouthPucker', 'mouthStretchLeft'], ['jawLeft', 'jawRight']];

export async function clipWeights(frames: ImageBitmap[], fit: TrackerOptions = {}) {
  const { tracker } = await benchTracker(fit);
  const done = tracker.calibrate(30);
  let t = 0;
  const rows: Record<string, number>[] = [];
  /** Each eye's opening as the network sees it (lid gap over eye width), per kept frame. */
  const open: { left: number; right: number }[] = [];
  for (const [i, f] of frames.entries()) {
    const r = await tracker.trackImage(f, (t += 1000 / 30));
    if (i === 30) await done;
    if (i >= 30 && r.found && r.landmarks) {
      rows.push(tracker.weightsByName());
      open.push(lidGaps(r.landmarks));
    }
  }
  tracker.dispose();
  const pct = (v: number[], p: number) => { const s = [...v].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(p * s.length))]; };
  const range = Object.fromEntries(tracker.basis.names.map((n) => { const v = rows.map((r) => r[n]); return [n, pct(v, 0.95) - pct(v, 0.05)]; }));
  const coactive = Object.fromEntries(PAIRS.map(([a, b]) => [`${a}/${b}`, mean(rows.map((r) => Math.min(r[a], r[b])))]));
  // how closely each blink follows its eye's closing (correlation with minus the lid gap)
  const blinkFollows = { left: correlation(rows.map((r) => r.eyeBlinkLeft), open.map((o) => -o.left)), right: correlation(rows.map((r) => r.eyeBlinkRight), open.map((o) => -o.right)) };
  return { frames: rows.length, range, coactive, blinkFollows, summed: mean(rows.map((r) => Object.values(r).reduce((s, x) => s + x, 0))), mean: Object.fromEntries(tracker.basis.names.map((n) => [n, mean(rows.map((r) => r[n]))])) };
}
