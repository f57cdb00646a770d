/**
 * In-between coefficients in TypeScript, the same hat functions as `wasm-core/src/rig.rs`: a
 * target's shapes sit at knots (none at 0); at weight w each shape gets a coefficient, piecewise
 * linear with an implicit zero shape at 0, end segments extrapolated. Used where the core is not
 * at hand (export, workers).
 *
 * @example
 * shapeCoefficients([0.5, 1], 0.75, out); // out = [0.5, 0.5]
 */
export function shapeCoefficients(knots: ArrayLike<number>, w: number, out: Float32Array | number[], offset = 0) {
  const n = knots.length;
  for (let j = 0; j < n; j++) out[offset + j] = 0;
  if (!n) return;
  let firstPos = 0;
  while (firstPos < n && knots[firstPos] <= 0) firstPos++;
  const at = (i: number) => (i < firstPos ? i : i === firstPos ? -1 : i - 1); // -1: the zero shape
  const knot = (j: number) => (j < 0 ? 0 : knots[j]);
  let seg = 0;
  while (seg + 1 < n && w > knot(at(seg + 1))) seg++;
  const ja = at(seg), jb = at(seg + 1);
  const a = knot(ja), b = knot(jb);
  const u = (w - a) / (b - a);
  if (ja >= 0) out[offset + ja] += 1 - u;
  if (jb >= 0) out[offset + jb] += u;
}
