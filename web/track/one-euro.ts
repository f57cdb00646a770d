/**
 * The One-Euro filter (Casiez et al. 2012): smooths jitter when the signal is slow and follows
 * fast motion without lag, by adapting its cut-off to the signal's speed. Vector-valued.
 *
 * @example
 * const f = new OneEuro(4, { minCutoff: 1, beta: 0.5 });
 * f.filter(values, timeSeconds); // in place
 */
export interface OneEuroOptions {
  /** Cut-off (Hz) at rest: lower = smoother (default 1.5). */
  minCutoff?: number;
  /** How fast the cut-off rises with speed: higher = less lag (default 0.3). */
  beta?: number;
  /** Cut-off for the speed estimate (default 1). */
  dCutoff?: number;
}

export class OneEuro {
  private x: Float64Array;
  private dx: Float64Array;
  private t = -1;
  private readonly minCutoff: number;
  private readonly beta: number;
  private readonly dCutoff: number;
  constructor(readonly n: number, o: OneEuroOptions = {}) {
    this.x = new Float64Array(n);
    this.dx = new Float64Array(n);
    this.minCutoff = o.minCutoff ?? 1.5;
    this.beta = o.beta ?? 0.3;
    this.dCutoff = o.dCutoff ?? 1;
  }
  reset() { this.t = -1; }
  private static alpha(cutoff: number, dt: number) { const tau = 1 / (2 * Math.PI * cutoff); return 1 / (1 + tau / dt); }
  /** Filters `v` (length n) observed at time `t` seconds, in place. */
  filter(v: Float32Array | number[], t: number) {
    if (this.t < 0 || t <= this.t) {
      for (let i = 0; i < this.n; i++) { this.x[i] = v[i]; this.dx[i] = 0; }
      this.t = t;
      return v;
    }
    const dt = t - this.t;
    this.t = t;
    const ad = OneEuro.alpha(this.dCutoff, dt);
    for (let i = 0; i < this.n; i++) {
      const d = (v[i] - this.x[i]) / dt;
      this.dx[i] += ad * (d - this.dx[i]);
      const a = OneEuro.alpha(this.minCutoff + this.beta * Math.abs(this.dx[i]), dt);
      this.x[i] += a * (v[i] - this.x[i]);
      v[i] = this.x[i];
    }
    return v;
  }
}
