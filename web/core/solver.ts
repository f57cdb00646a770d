import { SolverCore } from './pkg/blendface_core.js';
import { HeapView, guard } from './memory';

/** Status bits returned by every solve (0 = clean and exact). */
export const SolveStatus = {
  OPTIMAL: 0,
  RANK_DEFICIENT: 1,
  NONFINITE_INPUT: 2,
  BAD_BOUNDS: 4,
  MAX_ITERATIONS: 8,
  BAD_PARAMETERS: 16,
} as const;

/**
 * The shared bounded, regularized least-squares solver (Wasm):
 * min ‖Aw − b‖² + Σλ2 w² + Σλ1 |w| + λt‖w − w_prev‖² + α‖w − w0‖², lo ≤ w ≤ hi.
 *
 * @example
 * const s = new CoreSolver(52);
 * s.setMatrix(rows, A); s.setRhs(b); s.solve(); s.weights; // warm-starts from the last solution
 */
export class CoreSolver {
  private raw: SolverCore;
  private w: HeapView<Float32Array>;
  private info: HeapView<Float64Array>;
  constructor(readonly n: number) {
    const raw = (this.raw = new SolverCore(n));
    this.w = new HeapView(Float32Array, () => raw.w_ptr(), () => n);
    this.info = new HeapView(Float64Array, () => raw.info_ptr(), () => 3);
  }
  setMatrix(rows: number, a: Float64Array) { this.raw.set_matrix(rows, a); }
  setRhs(b: Float64Array) { this.raw.set_rhs(b); }
  setBounds(lo: Float64Array, hi: Float64Array) { this.raw.set_bounds(lo, hi); }
  setRegularization(l2: Float64Array, l1: Float64Array) { this.raw.set_regularization(l2, l1); }
  setTemporal(lambda: number) { this.raw.set_temporal(lambda); }
  setAnchor(alpha: number, w0: Float64Array) { this.raw.set_anchor(alpha, w0); }
  /** Solves warm-started from `weights`; returns the status bits. */
  solve(): number { return guard(() => this.raw.solve()); }
  get weights(): Float32Array { return this.w.get(); }
  /** [objective, iterations, status] of the last solve. */
  get lastSolve(): Float64Array { return this.info.get(); }
  dispose() { this.raw.free(); }
}
