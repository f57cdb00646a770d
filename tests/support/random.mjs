/**
 * The one seeded random source of the tests, the benchmarks and the corpus: Park–Miller's minimal
 * standard generator (exact in doubles), so a seed gives the same numbers in Node and in the browser.
 *
 * @example
 * const rnd = seededRandom(7); rnd(); // a number in (0, 1)
 *
 * @param {number} seed a positive integer (0 and negatives are mapped into range)
 * @returns {() => number} numbers in (0, 1)
 */
export function seededRandom(seed) {
  let s = Math.abs(Math.trunc(seed)) % 2147483647 || 1;
  return () => (s = (s * 16807) % 2147483647) / 2147483647;
}
