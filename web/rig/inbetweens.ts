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

/** Splits a morph target name into its target and knot: `jawOpen@0.5` → [`jawOpen`, 0.5]. */
export function parseShapeName(name: string): [string, number] {
  const m = /^(.*)@(-?\d*\.?\d+)$/.exec(name);
  if (m && Number(m[2]) !== 0) return [m[1], Number(m[2])];
  return [name, 1];
}

/** A target's shapes: their knots ascending and where each shape sits in the list it came from. */
export interface ShapeGroup {
  name: string;
  knots: number[];
  shapeIdx: number[];
}

/**
 * Groups morph target names into targets (in-betweens `name@knot` with their target), in order of
 * first appearance, knots ascending.
 *
 * @example
 * groupShapes(['jawOpen@0.5', 'jawOpen', 'smile']);
 * // [{ name: 'jawOpen', knots: [0.5, 1], shapeIdx: [0, 1] }, { name: 'smile', knots: [1], shapeIdx: [2] }]
 */
export function groupShapes(shapeNames: string[]): ShapeGroup[] {
  const groups = new Map<string, ShapeGroup>();
  shapeNames.forEach((s, i) => {
    const [name, knot] = parseShapeName(s);
    let g = groups.get(name);
    if (!g) groups.set(name, (g = { name, knots: [], shapeIdx: [] }));
    g.knots.push(knot);
    g.shapeIdx.push(i);
  });
  for (const g of groups.values()) {
    const order = g.knots.map((_, i) => i).sort((a, b) => g.knots[a] - g.knots[b]);
    g.knots = order.map((i) => g.knots[i]);
    g.shapeIdx = order.map((i) => g.shapeIdx[i]);
  }
  return [...groups.values()];
}

/** The morph-target name of a shape: the target's name for its knot-1 shape, `name@knot` otherwise. */
export const shapeName = (target: string, knot: number) => (knot === 1 ? target : `${target}@${knot}`);
