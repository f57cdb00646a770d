/**
 * Small geometry helpers for sculpting targets on a triangle mesh: adjacency, normals, mirror
 * twins, soft falloffs and harmonic (Laplace) interpolation of displacements — the way a rigger
 * paints weights and moves handles with soft selection.
 */
export type Vec3 = [number, number, number];

export interface FaceMesh {
  positions: Float32Array; // x y z per vertex
  indices: Uint32Array;
}

export const vcount = (m: FaceMesh) => m.positions.length / 3;
export const vget = (p: ArrayLike<number>, i: number): Vec3 => [p[i * 3], p[i * 3 + 1], p[i * 3 + 2]];
export const add = (a: Vec3, b: Vec3): Vec3 => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const scale = (a: Vec3, s: number): Vec3 => [a[0] * s, a[1] * s, a[2] * s];
export const len = (a: Vec3) => Math.hypot(a[0], a[1], a[2]);
export const lerp3 = (a: Vec3, b: Vec3, t: number): Vec3 => [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t];
export const centroid = (p: ArrayLike<number>, ids: number[]): Vec3 => {
  const c: Vec3 = [0, 0, 0];
  for (const i of ids) for (let a = 0; a < 3; a++) c[a] += p[i * 3 + a] / ids.length;
  return c;
};

/** 1 at d = 0 falling smoothly to 0 at d = 1 (C¹ at both ends). */
export const falloff = (d: number) => (d >= 1 ? 0 : d <= 0 ? 1 : (1 - d * d) * (1 - d * d));
export const smoothstep = (a: number, b: number, x: number) => {
  const t = Math.min(1, Math.max(0, (x - a) / (b - a)));
  return t * t * (3 - 2 * t);
};

/** Vertex neighbour lists from the triangle list. */
export function adjacency(m: FaceMesh): number[][] {
  const n = vcount(m);
  const sets = Array.from({ length: n }, () => new Set<number>());
  const I = m.indices;
  for (let t = 0; t < I.length; t += 3) {
    const [a, b, c] = [I[t], I[t + 1], I[t + 2]];
    sets[a].add(b).add(c);
    sets[b].add(a).add(c);
    sets[c].add(a).add(b);
  }
  return sets.map((s) => [...s]);
}

/** Area-weighted vertex normals. */
export function vertexNormals(positions: ArrayLike<number>, indices: Uint32Array): Float32Array {
  const n = new Float32Array(positions.length);
  for (let t = 0; t < indices.length; t += 3) {
    const [a, b, c] = [indices[t], indices[t + 1], indices[t + 2]];
    const pa = vget(positions, a), e1 = sub(vget(positions, b), pa), e2 = sub(vget(positions, c), pa);
    const f: Vec3 = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    for (const v of [a, b, c]) for (let k = 0; k < 3; k++) n[v * 3 + k] += f[k];
  }
  for (let i = 0; i < n.length; i += 3) {
    const l = Math.hypot(n[i], n[i + 1], n[i + 2]) || 1;
    n[i] /= l; n[i + 1] /= l; n[i + 2] /= l;
  }
  return n;
}

/** For each vertex, the index of its mirror image across x = 0 (itself on the midline). */
export function mirrorTwins(positions: ArrayLike<number>, tol = 1e-4): Int32Array {
  const n = positions.length / 3;
  const twin = new Int32Array(n).fill(-1);
  const key = (x: number, y: number, z: number) => `${Math.round(x / tol)},${Math.round(y / tol)},${Math.round(z / tol)}`;
  const map = new Map<string, number>();
  for (let i = 0; i < n; i++) map.set(key(positions[i * 3], positions[i * 3 + 1], positions[i * 3 + 2]), i);
  for (let i = 0; i < n; i++) {
    const j = map.get(key(-positions[i * 3], positions[i * 3 + 1], positions[i * 3 + 2]));
    if (j === undefined) throw new Error(`vertex ${i} has no mirror twin`);
    twin[i] = j;
  }
  return twin;
}

/** The exact mirror of a delta field: the Right target made from the Left one. */
export function mirrorDelta(delta: Float32Array, twin: Int32Array): Float32Array {
  const out = new Float32Array(delta.length);
  for (let i = 0; i < twin.length; i++) {
    const j = twin[i];
    out[i * 3] = -delta[j * 3];
    out[i * 3 + 1] = delta[j * 3 + 1];
    out[i * 3 + 2] = delta[j * 3 + 2];
  }
  return out;
}

/**
 * Harmonic interpolation on the mesh graph: values are fixed where `fixed` has an entry and every
 * other vertex becomes the average of its neighbours (Gauss–Seidel to convergence). Works per
 * component, for scalar weight fields (dim 1) and displacement fields (dim 3) alike.
 */
export function harmonic(adj: number[][], fixed: Map<number, number[]>, dim: number, iterations = 800): Float32Array {
  const n = adj.length;
  const f = new Float32Array(n * dim);
  const isFixed = new Uint8Array(n);
  for (const [i, v] of fixed) {
    isFixed[i] = 1;
    for (let k = 0; k < dim; k++) f[i * dim + k] = v[k];
  }
  for (let it = 0; it < iterations; it++) {
    let change = 0;
    for (let i = 0; i < n; i++) {
      if (isFixed[i] || adj[i].length === 0) continue;
      for (let k = 0; k < dim; k++) {
        let s = 0;
        for (const j of adj[i]) s += f[j * dim + k];
        const v = s / adj[i].length;
        change = Math.max(change, Math.abs(v - f[i * dim + k]));
        f[i * dim + k] = v;
      }
    }
    if (change < 1e-7) break;
  }
  return f;
}

/** Even-odd point-in-polygon test in the xy plane. */
export function insideXY(x: number, y: number, poly: Vec3[]): boolean {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i], [xj, yj] = poly[j];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

/** Distance in the xy plane from a point to a closed polygon's edges. */
export function distanceXY(x: number, y: number, poly: Vec3[]): number {
  let best = Infinity;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [ax, ay] = poly[j], [bx, by] = poly[i];
    const dx = bx - ax, dy = by - ay;
    const t = Math.max(0, Math.min(1, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy || 1)));
    best = Math.min(best, Math.hypot(x - ax - t * dx, y - ay - t * dy));
  }
  return best;
}

/** Rotates p about the axis through `origin` along unit `axis` by `angle` radians (Rodrigues). */
export function rotateAbout(p: Vec3, origin: Vec3, axis: Vec3, angle: number): Vec3 {
  const v = sub(p, origin);
  const c = Math.cos(angle), s = Math.sin(angle);
  const d = axis[0] * v[0] + axis[1] * v[1] + axis[2] * v[2];
  const cr: Vec3 = [axis[1] * v[2] - axis[2] * v[1], axis[2] * v[0] - axis[0] * v[2], axis[0] * v[1] - axis[1] * v[0]];
  return add(origin, [v[0] * c + cr[0] * s + axis[0] * d * (1 - c), v[1] * c + cr[1] * s + axis[1] * d * (1 - c), v[2] * c + cr[2] * s + axis[2] * d * (1 - c)]);
}
