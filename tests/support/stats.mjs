/**
 * The statistics the tests and the benchmarks report: median, mean and Pearson correlation.
 *
 * @example
 * median([3, 1, 2]); // 2
 * correlation(truth, tracked); // r in [-1, 1], NaN when either side is constant
 */

/**
 * The median of `a` (upper middle for an even count; `a` is not modified); NaN when empty.
 * @param {ArrayLike<number>} a
 * @returns {number}
 */
export function median(a) {
  if (!a.length) return NaN;
  const s = Array.from(a).sort((x, y) => x - y);
  return s[s.length >> 1];
}

/**
 * The mean of `a`; NaN when empty.
 * @param {ArrayLike<number>} a
 * @returns {number}
 */
export function mean(a) {
  let s = 0;
  for (let i = 0; i < a.length; i++) s += a[i];
  return a.length ? s / a.length : NaN;
}

/**
 * Pearson correlation of two equally long series; NaN when either is constant.
 * @param {ArrayLike<number>} x
 * @param {ArrayLike<number>} y
 * @returns {number}
 */
export function correlation(x, y) {
  const mx = mean(x), my = mean(y);
  let sxy = 0, sxx = 0, syy = 0;
  for (let i = 0; i < x.length; i++) { sxy += (x[i] - mx) * (y[i] - my); sxx += (x[i] - mx) ** 2; syy += (y[i] - my) ** 2; }
  return sxy / Math.sqrt(sxx * syy);
}
