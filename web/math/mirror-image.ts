/**
 * The vertex nearest the mirror image (−x, y, z) of vertex `v` among the first `count` of
 * `positions` (brute force: for a few vertices, or small meshes), and its squared distance.
 *
 * @example
 * const { index } = nearestMirrorImage(neutral, 33); // the landmark across from 33
 */
export function nearestMirrorImage(positions: ArrayLike<number>, v: number, count = positions.length / 3): { index: number; d2: number } {
  const x = -positions[v * 3], y = positions[v * 3 + 1], z = positions[v * 3 + 2];
  let index = -1, d2 = Infinity;
  for (let u = 0; u < count; u++) {
    const d = (positions[u * 3] - x) ** 2 + (positions[u * 3 + 1] - y) ** 2 + (positions[u * 3 + 2] - z) ** 2;
    if (d < d2) { d2 = d; index = u; }
  }
  return { index, d2 };
}
