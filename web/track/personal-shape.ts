/**
 * Personal expression shapes from captured frames: what `Tracker.calibrateExpression` learns while
 * the face holds an expression. Keeps the third of the frames that moved most along the rig's own
 * shapes for the expression's targets (so the timing of the face need not be exact), averages
 * them, and shares each landmark's motion among the targets in proportion to how much each moves
 * that landmark in the rig (a symmetric blink gives the left eye to eyeBlinkLeft); where they
 * barely move it, each target keeps its own tracking shape. Each shape's
 * gain is its projection on the rig's own: 1 = as much motion as the rig's target at weight 1.
 *
 * @example
 * const { shapes, gains, frames } = personalShapes(deltas, basis.basis, rows, [kLeft, kRight]);
 * if (gains[0] >= MIN_SHAPE_GAIN) fit.setTargetShape(kLeft, shapes[0]);
 */
export function personalShapes(deltas: Float32Array[], basis: Float32Array, rows: number, targets: number[]): { shapes: Float32Array[]; gains: number[]; frames: number } {
  const col = (k: number) => basis.subarray(k * rows, (k + 1) * rows);
  const score = (d: Float32Array) => targets.reduce((s, k) => { const b = col(k); let t = 0; for (let r = 0; r < rows; r++) t += b[r] * d[r]; return s + t; }, 0);
  const kept = deltas.map((d) => [score(d), d] as const).sort((x, y) => y[0] - x[0]).slice(0, Math.max(1, Math.ceil(deltas.length / 3))).map(([, d]) => d);
  const mean = new Float64Array(rows);
  for (const d of kept) for (let r = 0; r < rows; r++) mean[r] += d[r] / kept.length;
  const n = rows / 3;
  const energy = (k: number, i: number) => { const b = col(k); return b[i * 3] ** 2 + b[i * 3 + 1] ** 2 + b[i * 3 + 2] ** 2; };
  const total = new Float64Array(n);
  for (let i = 0; i < n; i++) for (const k of targets) total[i] += energy(k, i);
  // landmarks the rig barely moves for these targets get (nearly) none of the captured motion
  const floor = 0.01 * Math.max(0, ...total);
  const shapes = targets.map((k) => {
    const s = new Float32Array(rows);
    for (let i = 0; i < n; i++) {
      // the capture where the targets move this landmark, the target's own tracking shape where
      // they barely do (its learnt motion there is steadier than a few captured frames)
      const den = total[i] + floor || 1, share = energy(k, i) / den, own = floor / den;
      const b = col(k);
      for (let a = 0; a < 3; a++) s[i * 3 + a] = mean[i * 3 + a] * share + b[i * 3 + a] * own;
    }
    return s;
  });
  const gains = targets.map((k, j) => {
    const b = col(k), s = shapes[j];
    let num = 0, den = 0;
    for (let r = 0; r < rows; r++) { num += s[r] * b[r]; den += b[r] * b[r]; }
    return den > 0 ? num / den : 0;
  });
  return { shapes, gains, frames: kept.length };
}

/**
 * The rig's own shapes for `targets`, scaled by the gains a capture measured (see
 * `personalShapes`): for expressions the network reads weakly but in the rig's direction (a
 * smile, raised brows), the face's captured motion is noisier than the rig's shape, so only how
 * strongly this face shows the expression is learnt.
 *
 * @example
 * const { gains } = personalShapes(deltas, basis.basis, rows, [kL, kR]);
 * const [l, r] = scaledShapes(basis.basis, rows, [kL, kR], gains);
 */
export function scaledShapes(basis: Float32Array, rows: number, targets: number[], gains: number[]): Float32Array[] {
  return targets.map((k, j) => Float32Array.from(basis.subarray(k * rows, (k + 1) * rows), (x) => x * gains[j]));
}
