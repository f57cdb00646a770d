/**
 * PCA of the rig (survey §2.2.2): the principal components of its primary targets (each at full
 * weight) about the neutral, the variance each explains, and a rebuild of the rig as K orthonormal
 * components `pc1…pcK`, each an ordinary target whose slider range covers every original target's
 * coordinate on it. The rebuild error of each original target is reported.
 *
 * @example
 * const a = analyseTargets(model, readTargets(model), 20);
 * a.explained[19];          // share of the variance the first 20 components explain
 * const { targets } = rebuildAsComponents(model, readTargets(model), 20);
 */
import type { RigModel } from '../../rig/rig-model';
import { pca } from '../../core';
import { EditError, targetDeltaAt, uniqueName, type EditTarget } from '../rig-targets';

export interface TargetPca {
  /** The targets analysed (primary targets, in rig order). */
  names: string[];
  /** Variance per component, descending, and the cumulative share explained. */
  variance: number[];
  explained: number[];
  /** Per analysed target, the largest vertex error of its rebuild from the kept components (rig units). */
  error: number[];
  components: Float32Array[];
  coords: Float32Array;
}

/** PCA of the primary targets at full weight, keeping `k` components. */
export function analyseTargets(model: RigModel, targets: EditTarget[], k: number): TargetPca {
  const primary = targets.filter((t) => !t.drivers);
  if (!primary.length) throw new EditError('the rig has no targets to analyse');
  const r = pca(primary.map((t) => targetDeltaAt(model, t, 1)), Math.max(1, Math.round(k)));
  const variance = Array.from(r.variance);
  const total = variance.reduce((a, b) => a + b, 0) || 1;
  let acc = 0;
  const explained = variance.map((v) => (acc += v) / total);
  return { names: primary.map((t) => t.name), variance, explained, error: Array.from(r.error), components: r.components, coords: r.coords };
}

/** The rig rebuilt as K components (every target replaced; combination targets dropped with them). */
export function rebuildAsComponents(model: RigModel, targets: EditTarget[], k: number): { targets: EditTarget[]; analysis: TargetPca } {
  const a = analyseTargets(model, targets, k);
  const kept = a.components.length;
  const out: EditTarget[] = [];
  for (let j = 0; j < kept; j++) {
    let lo = 0, hi = 0;
    for (let i = 0; i < a.names.length; i++) { const c = a.coords[i * kept + j]; lo = Math.min(lo, c); hi = Math.max(hi, c); }
    if (hi - lo < 1e-9) hi = lo + 1;
    out.push({ name: uniqueName(out, `pc${j + 1}`), lo, hi, group: 'PCA', shapes: [{ knot: 1, delta: a.components[j] }] });
  }
  return { targets: out, analysis: a };
}
