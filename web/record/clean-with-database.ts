/**
 * *Clean with database* (Chai et al. 2003, survey §4.3.2): a noisy weight curve is cleaned against
 * a motion database of real performances. For each frame, the window of weights around it (a few
 * taps over ±`windowS` seconds) is compared with every window of the database (both reduced by
 * PCA); the K nearest database windows, weighted by a Gaussian of their distance, fit a local
 * linear map from window to the frame at its centre, and that map gives the cleaned frame. A
 * frame is so explained by what real faces did around such windows, not by the noise.
 *
 * @example
 * const db = motionDatabase([takeA, takeB], take.names);
 * const clean = cleanWithDatabase(take, db, { k: 24 });
 * clean.weights; // frames × names, in [0, 1]
 */
import { pca } from '../core';
import { solveDense } from '../math/solve-dense';
import { mapColumns, sampleTake, type Take } from './take';

export interface CleanOptions {
  /** Nearest database windows per frame (default 24). */
  k?: number;
  /** Half-width of the window, seconds (default 0.2). */
  windowS?: number;
  /** Taps across the window (default 5: −w, −w/2, 0, w/2, w). */
  taps?: number;
  /** Principal components the windows are compared in (default 16). */
  components?: number;
  /** Ridge on the local map's slopes, relative to the neighbours' spread (default 0.1). */
  ridge?: number;
}

export interface MotionDatabase {
  names: string[];
  /** N × D window features, N × n centre frames. */
  windows: Float32Array;
  centres: Float32Array;
  frames: number;
  /** Which of `names` some database take has (the others are left as they are). */
  covered: boolean[];
  options: Required<CleanOptions>;
}

const DEFAULTS: Required<CleanOptions> = { k: 24, windowS: 0.2, taps: 5, components: 16, ridge: 0.1 };

/** The weights of `take` read onto the database's names (`cols`, −1: 0) at time `t` (`sampleTake`: linear, held at the ends). */
function sampleAt(take: Take, cols: Int32Array, t: number, out: Float32Array, o: number, scratch: Float32Array): void {
  sampleTake(take, t, scratch);
  cols.forEach((c, k) => { out[o + k] = c < 0 ? 0 : scratch[c]; });
}

function windowOf(take: Take, cols: Int32Array, f: number, o: Required<CleanOptions>, out: Float32Array, at: number, scratch: Float32Array): void {
  const n = cols.length;
  for (let s = 0; s < o.taps; s++) {
    const off = o.taps > 1 ? -o.windowS + (2 * o.windowS * s) / (o.taps - 1) : 0;
    sampleAt(take, cols, take.times[f] + off, out, at + s * n, scratch);
  }
}

/**
 * A motion database from real takes (their weights read by name onto `names`).
 *
 * @example
 * const db = motionDatabase(loadedTakes.filter((t) => t !== judged), rig.names);
 */
export function motionDatabase(takes: Take[], names: string[], options: CleanOptions = {}): MotionDatabase {
  const o = { ...DEFAULTS, ...options };
  const n = names.length, D = n * o.taps;
  const total = takes.reduce((s, t) => s + t.times.length, 0);
  const windows = new Float32Array(total * D), centres = new Float32Array(total * n);
  const covered = names.map(() => false);
  let r = 0;
  for (const take of takes) {
    const cols = mapColumns(take.names, names), scratch = new Float32Array(take.names.length);
    cols.forEach((c, k) => { if (c >= 0) covered[k] = true; });
    for (let f = 0; f < take.times.length; f++, r++) {
      windowOf(take, cols, f, o, windows, r * D, scratch);
      sampleAt(take, cols, take.times[f], centres, r * n, scratch);
    }
  }
  return { names: [...names], windows, centres, frames: total, covered, options: o };
}

/** The cleaned weights of `take` (frames × take.names); names the database lacks are kept as they are. */
export function cleanWithDatabase(take: Take, db: MotionDatabase, options: CleanOptions = {}): { weights: Float32Array; ms: number } {
  const t0 = performance.now();
  const o = { ...db.options, ...options };
  const n = db.names.length, D = n * o.taps, N = db.frames, F = take.times.length;
  if (N < 2) throw new Error('the motion database needs at least two frames');
  // PCA of the database windows (about zero: weights are motions from the neutral)
  // (the core's PCA takes x y z triples: rows are padded with zeros to a multiple of 3)
  const sample = Math.max(1, Math.ceil(N / 800)), Dp = Math.ceil(D / 3) * 3;
  const rows: Float32Array[] = [];
  for (let i = 0; i < N; i += sample) { const r = new Float32Array(Dp); r.set(db.windows.subarray(i * D, (i + 1) * D)); rows.push(r); }
  const basis = pca(rows, Math.min(o.components, rows.length)).components;
  const d = basis.length;
  const project = (x: ArrayLike<number>, at: number, out: Float64Array) => { for (let c = 0; c < d; c++) { let s = 0; const b = basis[c]; for (let j = 0; j < D; j++) s += b[j] * x[at + j]; out[c] = s; } };
  const Z = new Float64Array(N * d), z = new Float64Array(d);
  for (let i = 0; i < N; i++) { project(db.windows, i * D, z); Z.set(z, i * d); }
  const cols = mapColumns(take.names, db.names), scratch = new Float32Array(take.names.length);
  const back = db.names.map((nm) => take.names.indexOf(nm));
  const x = new Float32Array(D);
  const out = take.weights.slice();
  const K = Math.min(o.k, N);
  const best = new Int32Array(K), dist = new Float64Array(K);
  for (let f = 0; f < F; f++) {
    windowOf(take, cols, f, o, x, 0, scratch);
    project(x, 0, z);
    // the K nearest windows (a sorted insertion over the database)
    let have = 0;
    for (let i = 0; i < N; i++) {
      let s = 0;
      for (let c = 0; c < d; c++) { const v = Z[i * d + c] - z[c]; s += v * v; }
      if (have < K) { let p = have++; while (p > 0 && dist[p - 1] > s) { dist[p] = dist[p - 1]; best[p] = best[p - 1]; p--; } dist[p] = s; best[p] = i; }
      else if (s < dist[K - 1]) { let p = K - 1; while (p > 0 && dist[p - 1] > s) { dist[p] = dist[p - 1]; best[p] = best[p - 1]; p--; } dist[p] = s; best[p] = i; }
    }
    // Gaussian weights, width the median neighbour distance
    const h2 = Math.max(dist[Math.floor(have / 2)], 1e-12);
    const wts = Array.from({ length: have }, (_, j) => Math.exp(-dist[j] / (2 * h2)));
    // local linear map centre = A (z_i − z̄) + b over the neighbours, ridge on A
    const m = d + 1;
    const A = new Float64Array(m * m), B = new Float64Array(m * n);
    let spread = 0;
    for (let j = 0; j < have; j++) for (let c = 0; c < d; c++) spread += wts[j] * (Z[best[j] * d + c] - z[c]) ** 2;
    const sumW = wts.reduce((a, b) => a + b, 0) || 1;
    const lam = o.ridge * (spread / sumW / Math.max(1, d)) * sumW;
    const row = new Float64Array(m);
    for (let j = 0; j < have; j++) {
      for (let c = 0; c < d; c++) row[c] = Z[best[j] * d + c] - z[c];
      row[d] = 1;
      for (let a = 0; a < m; a++) {
        for (let b = 0; b < m; b++) A[a * m + b] += wts[j] * row[a] * row[b];
        for (let k = 0; k < n; k++) B[a * n + k] += wts[j] * row[a] * db.centres[best[j] * n + k];
      }
    }
    for (let c = 0; c < d; c++) A[c * m + c] += lam;
    if (!solveDense(A, B, m, n)) continue;
    // at the query the centred coordinates are 0: the cleaned frame is the intercept
    for (let k = 0; k < n; k++) {
      if (!db.covered[k] || back[k] < 0) continue;
      out[f * take.names.length + back[k]] = Math.min(1, Math.max(0, B[d * n + k]));
    }
  }
  return { weights: out, ms: performance.now() - t0 };
}
