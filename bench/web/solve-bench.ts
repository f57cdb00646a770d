/**
 * Solver benchmarks in the browser (issue: solver): per-drag solves on the built-in rig with 1, 4
 * and 16 pins, and a tracking-sized warm-started solve (52 targets, 936 rows).
 */
import { CoreSolver, type CorePin } from '../../web/core';
import { RigModel } from '../../web/rig/rig-model';
import { loadGltfUrl } from '../../web/io/load-gltf';
import { timeMedian, type Line } from './timing';
import { seededRandom } from '../../tests/support/random.mjs';

export async function solveBench(): Promise<Line[]> {
  const { gltf } = await loadGltfUrl(`${import.meta.env.BASE_URL}generated/canonical-face.glb`);
  const model = RigModel.fromObject(gltf.scene, 'bench');
  const core = model.core;
  core.evaluate();
  const P = core.positions.slice();
  const tri = (i: number): [number, number, number] => [i, i + 1, i + 2];
  const rnd = seededRandom(3);
  const lines: Line[] = [];
  for (const count of [1, 4, 16]) {
    // pins on skin vertices; the first is dragged in the view plane, the rest hold
    const verts = Array.from({ length: count }, () => Math.floor(rnd() * 460));
    let frame = 0;
    const pins = (): CorePin[] => verts.map((v, k) => {
      const p = [P[v * 3], P[v * 3 + 1], P[v * 3 + 2]] as [number, number, number];
      if (k > 0) return { vertices: tri(v), bary: [1, 0, 0], target: p };
      const s = 0.003 * Math.sin(frame++ * 0.1);
      return { vertices: tri(v), bary: [1, 0, 0], target: [p[0] + s, p[1] + s, p[2]], plane: { u: [1, 0, 0], v: [0, 1, 0] } };
    });
    core.weights.fill(0);
    core.beginDrag();
    // a first pass lets the engine finish compiling the core's optimised code, then the measured one
    timeMedian(() => core.drag(pins()), 60, 5);
    lines.push([`solve.drag_${count}pin_ms`, timeMedian(() => core.drag(pins()), 60), 'ms (one call into the core: solve, coefficients, the pins as drawn)']);
  }
  model.dispose();

  // tracking-sized: 936 × 52, A fixed (Gram cached), b changing every frame, warm-started
  const rows = 936, n = 52;
  const A = new Float64Array(rows * n);
  for (let k = 0; k < n; k++) {
    const c = Math.floor(rnd() * rows);
    for (let i = 0; i < rows; i++) { const d = Math.abs(i - c); if (d < 120) A[i * n + k] = (1 - d / 120) * (rnd() - 0.3); }
  }
  const frames = 200;
  const bs = Array.from({ length: frames }, (_, f) => {
    const w = Array.from({ length: n }, (_, k) => 0.5 + 0.6 * Math.sin(f * 0.05 + k));
    const b = new Float64Array(rows);
    for (let i = 0; i < rows; i++) { let s = 0; for (let k = 0; k < n; k++) s += A[i * n + k] * w[k]; b[i] = s + 0.01 * (rnd() - 0.5); }
    return b;
  });
  const s = new CoreSolver(n);
  s.setMatrix(rows, A);
  s.setRegularization(new Float64Array(n).fill(1e-3), new Float64Array(n));
  s.setTemporal(1e-3);
  let f = 0;
  lines.push(['solve.track936_ms', timeMedian(() => { s.setRhs(bs[f++ % frames]); s.solve(); }, 50), 'ms (synthetic 936 × 52, no L1, A fixed: see solve.facefit_ms for the tracker\'s own fit)']);
  s.dispose();
  return lines;
}
