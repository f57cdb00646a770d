/**
 * The project's one small dense linear solve in JavaScript (the large and bounded ones are the Wasm
 * core's): A X = B for a square A and any number of right-hand sides, by Gaussian elimination with
 * partial pivoting.
 *
 * @example
 * // A: m×m, B: m×n, both row-major; on success B holds X
 * if (!solveDense(A, B, m, n)) throw new Error('singular');
 */

/**
 * Solves A X = B in place: `A` is m×m and `B` m×n, row-major; X overwrites `B` and `A` is consumed.
 * Returns false (B then undefined) when a pivot's magnitude is at most `tiny` (default 1e-300).
 */
export function solveDense(A: Float64Array, B: Float64Array, m: number, n: number, tiny = 1e-300): boolean {
  for (let c = 0; c < m; c++) {
    let p = c;
    for (let r = c + 1; r < m; r++) if (Math.abs(A[r * m + c]) > Math.abs(A[p * m + c])) p = r;
    if (!(Math.abs(A[p * m + c]) > tiny)) return false;
    if (p !== c) {
      for (let k = 0; k < m; k++) { const t = A[c * m + k]; A[c * m + k] = A[p * m + k]; A[p * m + k] = t; }
      for (let k = 0; k < n; k++) { const t = B[c * n + k]; B[c * n + k] = B[p * n + k]; B[p * n + k] = t; }
    }
    const d = A[c * m + c];
    for (let r = 0; r < m; r++) {
      if (r === c) continue;
      const f = A[r * m + c] / d;
      if (f === 0) continue;
      for (let k = c; k < m; k++) A[r * m + k] -= f * A[c * m + k];
      for (let k = 0; k < n; k++) B[r * n + k] -= f * B[c * n + k];
    }
  }
  for (let c = 0; c < m; c++) { const d = A[c * m + c]; for (let k = 0; k < n; k++) B[c * n + k] /= d; }
  return true;
}
