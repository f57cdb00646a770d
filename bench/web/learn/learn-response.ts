/**
 * Learns the landmark network's response (web/track/network-response.ts) on the closed-loop harness: each
 * photo's face rendered at known weights (every target but gaze and tongueOut, a few at a time,
 * head turning ±30°), tracked with the rig's own shapes, and the seen motion regressed on the true
 * motion landmark by landmark (the gains), and on every target's weight at once for the targets
 * learnt whole (the columns); what the resulting tracking shapes leave unexplained gives the
 * network's error modes (web/track/error-modes.ts).
 *
 * @example
 * const gains = await learnResponse([clipFrameUrl], { model: 'attention', frames: 600 });
 */
import { runClosedLoop } from '../closed-loop';
import { replacedColumns, scaledRows } from '../../../web/track/network-response';
import type { ErrorModes } from '../../../web/track/error-modes';
import { responseColumns, responseGains, type ResponseGainOptions } from './network-response';
import { errorModes } from './error-modes';

export interface LearnResponseOptions extends ResponseGainOptions {
  /** Targets to learn whole shapes for (`responseColumns`; default ['jawOpen']) and the prior's strength (default 0.15). */
  columns?: string[];
  columnStrength?: number;
  /**
   * The learnt shapes keep the scaled rig shape wherever these targets move the face (over a tenth
   * of their largest motion; default ['cheekPuff']): the rendered cheeks stretch as the rig's do
   * and a real face's do not, and a jaw shape learnt there made the webcam clip's talking face
   * puff its cheeks (mean 0.10 → 0.25) at no gain on the renders.
   */
  keepUnder?: string[];
  /** The landmark network (default attention). */
  model?: import('../../../web/track/landmark-client').LandmarkModel;
  /**
   * Error modes (./error-modes.ts): how many (default 40), the prior's strength (default 200), and the
   * targets whose landmarks they leave out (wherever these move the face over a tenth of their
   * largest motion; default the blinks and cheekPuff).
   */
  errorModes?: number;
  errorModeStrength?: number;
  errorModesSkipUnder?: string[];
  /** Frames per photo (default 600) and the first photo's motion seed (default 1; the next photos count on). */
  frames?: number;
  seed?: number;
}

export async function learnResponse(photoUrls: string[], o: LearnResponseOptions = {}): Promise<{ gains: Float32Array; columns: Record<string, Float32Array>; errorModes: ErrorModes; frames: number }> {
  const deltas: Float32Array[] = [], truths: number[][] = [];
  let rig: { basis: Float32Array; rows: number; names: string[]; targets: number[]; rowWeights: Float32Array } | null = null;
  for (const [p, url] of photoUrls.entries()) {
    const r = await runClosedLoop(url, { allTargets: true, frames: o.frames ?? 600, seed: (o.seed ?? 1) + p, deltas: true, jitterFrames: 0, model: o.model, fit: { networkResponse: null } });
    rig ??= { basis: r.rig!.basis, rows: r.rig!.basis.length / r.rig!.names.length, names: r.rig!.names, targets: r.targets.map((n) => r.rig!.names.indexOf(n)), rowWeights: r.rig!.rowWeights };
    for (const t of r.trace) { deltas.push(t.delta!); truths.push(t.truth); }
  }
  if (!rig) throw new Error('learnResponse: no photos');
  const gains = responseGains(deltas, truths, rig.basis, rig.targets, o);
  // the whole shapes are learnt around the rig's shapes as the gains scale them
  const { basis, rows, names } = rig;
  // the landmarks where any of `targets` moves the face over a tenth of its largest motion
  const movedBy = (targets: string[]) => {
    const out: number[] = [];
    for (const n of targets) {
      const k = names.indexOf(n);
      if (k < 0) continue;
      const mag = Array.from({ length: rows / 3 }, (_, i) => Math.hypot(basis[k * rows + i * 3], basis[k * rows + i * 3 + 1], basis[k * rows + i * 3 + 2]));
      const top = Math.max(...mag);
      mag.forEach((m, i) => { if (m > 0.1 * top) out.push(i); });
    }
    return out;
  };
  // every row, the pupils' too: the irises lift with the upper face as the mouth opens
  const prior = scaledRows(basis, rows, gains);
  const columns = responseColumns(deltas, truths, prior, rig.targets, o.columns ?? ['jawOpen'], names, { strength: o.columnStrength, landmarks: rows / 3, keep: movedBy(o.keepUnder ?? ['cheekPuff']) });
  // what the tracking shapes (the prior with the learnt columns in) at the true weights leave
  // unexplained: the error modes
  const tracking = replacedColumns(prior, rows, names, columns);
  const residuals = deltas.map((d, f) => {
    const r = Float32Array.from(d);
    rig!.targets.forEach((k, j) => { const w = truths[f][j]; if (w) for (let i = 0; i < rows; i++) r[i] -= w * tracking[k * rows + i]; });
    return r;
  });
  const modes = errorModes(residuals, rig.rowWeights, { count: o.errorModes, strength: o.errorModeStrength, skip: movedBy(o.errorModesSkipUnder ?? ['eyeBlinkLeft', 'eyeBlinkRight', 'cheekPuff']) });
  return { gains, columns, errorModes: modes, frames: deltas.length };
}
