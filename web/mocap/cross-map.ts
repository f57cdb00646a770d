/**
 * Cross-mapping by example (Deng et al. 2006, survey Eq 4.4/4.5): from reference pairs (a source
 * frame — marker motion, or another rig's weights — and the target rig's weights posed to match
 * it), a Gaussian RBF regression per target weight maps any source frame to target weights.
 * Marker frames are first reduced by PCA (their first few components); weight frames can be used
 * as they are. The ridge λ of Eq 4.5 and the Gaussians' width are chosen by leave-one-out over a
 * grid, and the leave-one-out error is reported.
 *
 * @example
 * const map = fitCrossMap(pairs.map((p) => p.source), pairs.map((p) => p.weights), { components: 4 });
 * map.lambda, map.looError;                 // what was chosen and how well it generalises
 * const w = map.apply(frameMotion);         // the target rig's weights for a new frame
 */
import { pca } from '../core';
import { solveDense } from '../math/solve-dense';

export interface CrossMapOptions {
  /** Principal components the sources are reduced to (default 4, Deng et al.'s); 0 uses the sources as they are. */
  components?: number;
  /** The ridge λ values tried (default 1e-6 … 10, a decade apart); the leave-one-out best is kept. */
  lambdas?: number[];
  /** Gaussian widths tried, as multiples of the mean distance between nearest examples (default 0.5, 1, 2, 4, 8). */
  widths?: number[];
  /** Output weights are clamped to [lo, hi] (default 0 and 1; null leaves them). */
  clamp?: [number, number] | null;
}

export interface CrossMap {
  /** Target weights for a source frame (the same kind and length as the examples'). */
  apply(source: ArrayLike<number>): Float64Array;
  lambda: number;
  /** RMS leave-one-out error of the weights at the chosen λ and width (weight units), and per pair tried. */
  looError: number;
  looByLambda: { lambda: number; width: number; error: number }[];
  /** The chosen Gaussian width σ (in the reduced space). */
  sigma: number;
  components: number;
}

/** Reduction of source frames: PCA about zero (frames are motions from a neutral), or none. */
function reducer(sources: ArrayLike<number>[], k: number): { reduce: (x: ArrayLike<number>) => Float64Array; dims: number } {
  const len = sources[0].length;
  if (!k) return { reduce: (x) => Float64Array.from(x), dims: len };
  // (the core's PCA takes x y z triples: a weight vector is padded with zeros to a multiple of 3)
  const padded = Math.ceil(len / 3) * 3;
  const r = pca(sources.map((s) => { const v = new Float32Array(padded); v.set(Array.from(s)); return v; }), Math.min(k, sources.length));
  const comps = r.components;
  return {
    dims: comps.length,
    reduce: (x) => {
      const out = new Float64Array(comps.length);
      comps.forEach((c, j) => { let t = 0; for (let i = 0; i < len; i++) t += c[i] * x[i]; out[j] = t; });
      return out;
    },
  };
}

const dist2 = (a: Float64Array, b: Float64Array) => { let t = 0; for (let i = 0; i < a.length; i++) t += (a[i] - b[i]) ** 2; return t; };

/**
 * Fits the map from `sources` (N frames) to `weights` (N rows of the target rig's weights).
 * Needs at least 3 pairs.
 */
export function fitCrossMap(sources: ArrayLike<number>[], weights: ArrayLike<number>[], o: CrossMapOptions = {}): CrossMap {
  const n = sources.length;
  if (n < 3 || weights.length !== n) throw new Error(`cross-mapping needs at least 3 matching pairs (got ${n} sources, ${weights.length} weight rows)`);
  const j = weights[0].length;
  const { reduce, dims } = reducer(sources, o.components ?? 4);
  const centres = sources.map(reduce);
  // widths are multiples of the mean distance from a centre to its nearest other
  let spacing = 0;
  for (let a = 0; a < n; a++) {
    let best = Infinity;
    for (let b = 0; b < n; b++) if (a !== b) best = Math.min(best, dist2(centres[a], centres[b]));
    spacing += Math.sqrt(best) / n;
  }
  if (!(spacing > 0)) throw new Error('the reference frames are all alike: pick frames that differ');
  const Y = new Float64Array(n * j);
  weights.forEach((w, r) => { for (let c = 0; c < j; c++) Y[r * j + c] = w[c]; });
  const lambdas = o.lambdas ?? [1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1, 10];
  const tried: { lambda: number; width: number; sigma: number; W: Float64Array; error: number }[] = [];
  for (const width of o.widths ?? [0.5, 1, 2, 4, 8]) {
    const sigma = width * spacing;
    const P = new Float64Array(n * n);
    for (let a = 0; a < n; a++) for (let b = 0; b < n; b++) P[a * n + b] = Math.exp(-dist2(centres[a], centres[b]) / (2 * sigma * sigma));
    // Eq 4.5's minimiser for every weight at once: (PᵀP + λI) W = Pᵀ Y; the hat matrix H = P (PᵀP + λI)⁻¹ Pᵀ
    const PtP = new Float64Array(n * n);
    for (let a = 0; a < n; a++) for (let b = 0; b < n; b++) { let t = 0; for (let r = 0; r < n; r++) t += P[r * n + a] * P[r * n + b]; PtP[a * n + b] = t; }
    // [W | M] = (PᵀP + λI)⁻¹ [PᵀY | Pᵀ]: the weights and, for the hat matrix, (PᵀP + λI)⁻¹ Pᵀ
    const rhs = new Float64Array(n * (j + n));
    for (let a = 0; a < n; a++) {
      for (let c = 0; c < j; c++) { let t = 0; for (let r = 0; r < n; r++) t += P[r * n + a] * Y[r * j + c]; rhs[a * (j + n) + c] = t; }
      for (let c = 0; c < n; c++) rhs[a * (j + n) + j + c] = P[c * n + a];
    }
    for (const lambda of lambdas) {
      const A = PtP.slice(), B = rhs.slice();
      for (let a = 0; a < n; a++) A[a * n + a] += lambda;
      if (!solveDense(A, B, n, j + n)) continue;
      // leave-one-out residuals of a linear smoother: (y − ŷ) / (1 − H_ii)
      let err = 0;
      for (let r = 0; r < n; r++) {
        let h = 0;
        for (let a = 0; a < n; a++) h += P[r * n + a] * B[a * (j + n) + j + r];
        for (let c = 0; c < j; c++) {
          let yh = 0;
          for (let a = 0; a < n; a++) yh += P[r * n + a] * B[a * (j + n) + c];
          err += ((Y[r * j + c] - yh) / Math.max(1e-9, 1 - h)) ** 2;
        }
      }
      const error = Math.sqrt(err / (n * j));
      if (Number.isFinite(error)) tried.push({ lambda, width, sigma, W: B, error });
    }
  }
  if (!tried.length) throw new Error('the reference pairs give a singular system');
  const best = tried.reduce((x, y) => (y.error < x.error ? y : x));
  const W = best.W, sigma = best.sigma, clamp = o.clamp === undefined ? ([0, 1] as [number, number]) : o.clamp;
  const phi = (x: Float64Array, c: Float64Array) => Math.exp(-dist2(x, c) / (2 * sigma * sigma));
  return {
    lambda: best.lambda,
    looError: best.error,
    looByLambda: tried.map((t) => ({ lambda: t.lambda, width: t.width, error: t.error })),
    sigma,
    components: dims,
    apply(source) {
      const x = reduce(source), out = new Float64Array(j);
      for (let a = 0; a < n; a++) {
        const f = phi(x, centres[a]);
        if (!f) continue;
        for (let c = 0; c < j; c++) out[c] += f * W[a * (j + n) + c];
      }
      if (clamp) for (let c = 0; c < j; c++) out[c] = Math.min(clamp[1], Math.max(clamp[0], out[c]));
      return out;
    },
  };
}
