/**
 * Learns the landmark network's response (network-response.ts) on the closed-loop harness: each
 * photo's face rendered at known weights (every target but gaze and tongueOut, a few at a time,
 * head turning ±30°), tracked with the rig's own shapes, and the seen motion regressed on the true
 * motion landmark by landmark.
 *
 * @example
 * const gains = await learnResponse([clipFrameUrl], { model: 'attention', frames: 600 });
 */
import { runClosedLoop } from './closed-loop';
import { responseGains, type ResponseGainOptions } from '../track/network-response';

export interface LearnResponseOptions extends ResponseGainOptions {
  /** The landmark network (default attention). */
  model?: 'attention' | 'mesh';
  /** Frames per photo (default 600) and the first photo's motion seed (default 1; the next photos count on). */
  frames?: number;
  seed?: number;
}

export async function learnResponse(photoUrls: string[], o: LearnResponseOptions = {}): Promise<{ gains: Float32Array; frames: number }> {
  const deltas: Float32Array[] = [], truths: number[][] = [];
  let rig: { basis: Float32Array; targets: number[] } | null = null;
  for (const [p, url] of photoUrls.entries()) {
    const r = await runClosedLoop(url, { allTargets: true, frames: o.frames ?? 600, seed: (o.seed ?? 1) + p, deltas: true, jitterFrames: 0, model: o.model, fit: { networkResponse: null } });
    rig ??= { basis: r.rig!.basis, targets: r.targets.map((n) => r.rig!.names.indexOf(n)) };
    for (const t of r.trace) { deltas.push(t.delta!); truths.push(t.truth); }
  }
  if (!rig) throw new Error('learnResponse: no photos');
  return { gains: responseGains(deltas, truths, rig.basis, rig.targets, o), frames: deltas.length };
}
