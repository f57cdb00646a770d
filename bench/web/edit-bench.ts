/**
 * Rig editor benchmarks (issue 18 §6) on a 10k-vertex mesh (a 100 × 100 grid, symmetric about
 * x = 0): one grab step in the core against the same step in plain TypeScript, the mirror map, a
 * left/right split, PCA of 52 targets (K = 20), and evaluation with 20 combination targets against
 * without.
 */
import { CoreRig, mirrorMap, splitLeftRight, pca } from '../../web/core';
import { timeMedian, type Line } from './timing';
import { seededRandom } from '../../tests/support/random.mjs';

function grid(n: number) {
  const pos = new Float32Array(n * n * 3);
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) {
    const o = (j * n + i) * 3;
    pos[o] = -1 + (2 * i) / (n - 1); pos[o + 1] = -1 + (2 * j) / (n - 1); pos[o + 2] = 0.1 * Math.cos(3 * pos[o]) * Math.cos(2 * pos[o + 1]);
  }
  const tris: number[] = [];
  for (let j = 0; j < n - 1; j++) for (let i = 0; i < n - 1; i++) {
    const a = j * n + i;
    tris.push(a, a + 1, a + n, a + 1, a + n + 1, a + n);
  }
  return { pos, tris: Uint32Array.from(tris) };
}

/**
 * The grab step as plain TypeScript, the same work the core's step does: every held vertex back to
 * its delta at the stroke's start plus its falloff × the inverse drawing map × the move, its
 * morphed position from the other shapes plus c × its delta, and the normals of every vertex in
 * the held vertices' 1-rings from their incident triangles (each triangle's normal once).
 */
class TsGrab {
  held: Uint32Array; f: Float32Array; start: Float32Array; inv: Float32Array; other: Float32Array;
  stamp: Uint32Array; step = 0; dirty: Uint32Array; nDirty = 0; triStamp: Uint32Array; dirtyTris: Uint32Array; face: Float32Array;
  constructor(private nv: number, private tris: Uint32Array, private ringAt: Uint32Array, private ring: Uint32Array, private triAt: Uint32Array, private vtris: Uint32Array,
    delta: Float32Array, morphed: Float32Array, center: number[], radius: number, private c: number) {
    const held: number[] = [], f: number[] = [];
    for (let v = 0; v < nv; v++) {
      const d = Math.hypot(morphed[v * 3] - center[0], morphed[v * 3 + 1] - center[1], morphed[v * 3 + 2] - center[2]);
      if (d < radius) { const q = 1 - (d * d) / (radius * radius); held.push(v); f.push(q * q); }
    }
    this.held = Uint32Array.from(held); this.f = Float32Array.from(f);
    this.start = new Float32Array(held.length * 3);
    held.forEach((v, k) => this.start.set(delta.subarray(v * 3, v * 3 + 3), k * 3));
    this.inv = new Float32Array(held.length * 9);
    for (let k = 0; k < held.length; k++) { this.inv[k * 9] = 1; this.inv[k * 9 + 4] = 1; this.inv[k * 9 + 8] = 1; }
    this.other = new Float32Array(morphed.length);
    for (let i = 0; i < morphed.length; i++) this.other[i] = morphed[i] - c * delta[i];
    this.stamp = new Uint32Array(nv);
    this.dirty = new Uint32Array(nv);
    this.triStamp = new Uint32Array(tris.length / 3);
    this.dirtyTris = new Uint32Array(tris.length / 3);
    this.face = new Float32Array(tris.length);
  }
  grab(delta: Float32Array, morphed: Float32Array, normals: Float32Array, mx: number, my: number, mz: number) {
    const { held, f, start, inv, other, c } = this;
    for (let k = 0; k < held.length; k++) {
      const v = held[k] * 3, s = f[k], m = inv.subarray(k * 9, k * 9 + 9);
      const x = s * mx, y = s * my, z = s * mz;
      delta[v] = start[k * 3] + m[0] * x + m[3] * y + m[6] * z;
      delta[v + 1] = start[k * 3 + 1] + m[1] * x + m[4] * y + m[7] * z;
      delta[v + 2] = start[k * 3 + 2] + m[2] * x + m[5] * y + m[8] * z;
      morphed[v] = other[v] + c * delta[v]; morphed[v + 1] = other[v + 1] + c * delta[v + 1]; morphed[v + 2] = other[v + 2] + c * delta[v + 2];
    }
    this.step++;
    this.nDirty = 0;
    for (let k = 0; k < held.length; k++) {
      const v = held[k];
      const mark = (u: number) => { if (this.stamp[u] !== this.step) { this.stamp[u] = this.step; this.dirty[this.nDirty++] = u; } };
      mark(v);
      for (let r = this.ringAt[v]; r < this.ringAt[v + 1]; r++) mark(this.ring[r]);
    }
    // each dirty triangle's normal once, then each dirty vertex's from its triangles
    const p = morphed, t = this.tris, face = this.face;
    let nt = 0;
    for (let q = 0; q < this.nDirty; q++) {
      const v = this.dirty[q];
      for (let r = this.triAt[v]; r < this.triAt[v + 1]; r++) {
        const f = this.vtris[r];
        if (this.triStamp[f] !== this.step) { this.triStamp[f] = this.step; this.dirtyTris[nt++] = f; }
      }
    }
    for (let q = 0; q < nt; q++) {
      const f = this.dirtyTris[q], o = f * 3, a = t[o] * 3, b = t[o + 1] * 3, cc = t[o + 2] * 3;
      const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
      const wx = p[cc] - p[a], wy = p[cc + 1] - p[a + 1], wz = p[cc + 2] - p[a + 2];
      face[o] = uy * wz - uz * wy; face[o + 1] = uz * wx - ux * wz; face[o + 2] = ux * wy - uy * wx;
    }
    for (let q = 0; q < this.nDirty; q++) {
      const v = this.dirty[q];
      let nx = 0, ny = 0, nz = 0;
      for (let r = this.triAt[v]; r < this.triAt[v + 1]; r++) { const o = this.vtris[r] * 3; nx += face[o]; ny += face[o + 1]; nz += face[o + 2]; }
      const l = Math.hypot(nx, ny, nz) || 1;
      normals[v * 3] = nx / l; normals[v * 3 + 1] = ny / l; normals[v * 3 + 2] = nz / l;
    }
  }
}

/** CSR 1-rings and vertex → triangle lists (what the core builds once per rig). */
function adjacency(nv: number, tris: Uint32Array) {
  const sets = Array.from({ length: nv }, () => new Set<number>());
  for (let t = 0; t < tris.length; t += 3) for (const [a, b] of [[tris[t], tris[t + 1]], [tris[t + 1], tris[t + 2]], [tris[t + 2], tris[t]]]) { sets[a].add(b); sets[b].add(a); }
  const ringAt = new Uint32Array(nv + 1), ring: number[] = [];
  sets.forEach((s, v) => { ring.push(...[...s].sort((x, y) => x - y)); ringAt[v + 1] = ring.length; });
  const triAt = new Uint32Array(nv + 1);
  for (const i of tris) triAt[i + 1]++;
  for (let v = 0; v < nv; v++) triAt[v + 1] += triAt[v];
  const fill = triAt.slice(), vtris = new Uint32Array(tris.length);
  tris.forEach((i, k) => { vtris[fill[i]++] = Math.floor(k / 3); });
  return { ringAt, ring: Uint32Array.from(ring), triAt, vtris };
}

export function editBench(): Line[] {
  const out: Line[] = [];
  const rnd = seededRandom(18);
  const { pos, tris } = grid(100);
  const nv = pos.length / 3;
  const twin = mirrorMap(pos, 1e-4).twin;
  // a smooth bump target to sculpt on
  const bump = new Float32Array(nv * 3);
  for (let v = 0; v < nv; v++) bump[v * 3 + 2] = 0.05 * Math.exp(-((pos[v * 3] - 0.4) ** 2 + pos[v * 3 + 1] ** 2) * 8);

  // --- one grab step: radius covering ~5% of the vertices (π r² / 4 = 0.05 of the 2 × 2 grid)
  const radius = Math.sqrt((0.05 * 4) / Math.PI);
  const rig = CoreRig.create(pos, [{ name: 'bump', shapes: [{ knot: 1, delta: bump }] }]);
  rig.sculptSetup(tris, twin);
  rig.weights[0] = 1;
  rig.updateCoefficients();
  const center = [0.4, 0, pos[Math.round(50 * 100 + 70) * 3 + 2]];
  const held = rig.strokeBegin({ shape: 0, brush: 0, center, radius, first: 0, end: nv, strength: 1, symmetric: false });
  let tick = 0;
  const core = timeMedian(() => { rig.strokeGrab(0, 0, 0.01 * (++tick % 7)); }, 200);
  rig.strokeEnd();
  const coreDelta = rig.shapeDelta(0);

  const adj = adjacency(nv, tris);
  const delta = bump.slice(), morphed = new Float32Array(nv * 3), normals = new Float32Array(nv * 3);
  for (let i = 0; i < morphed.length; i++) morphed[i] = pos[i] + bump[i];
  const ts = new TsGrab(nv, tris, adj.ringAt, adj.ring, adj.triAt, adj.vtris, delta, morphed, center, radius, 1);
  tick = 0;
  const js = timeMedian(() => { ts.grab(delta, morphed, normals, 0, 0, 0.01 * (++tick % 7)); }, 200);
  // the two steps agree (same last move)
  let worst = 0;
  for (let i = 0; i < delta.length; i++) worst = Math.max(worst, Math.abs(delta[i] - coreDelta[i]));
  rig.dispose();
  if (ts.held.length !== held || worst > 1e-5) throw new Error(`grab step mismatch: ${held} vs ${ts.held.length} held, delta off by ${worst}`);
  out.push(['edit.brush_step_ms', core, `ms (core: one grab step, ${held} of ${nv} vertices held (${((100 * held) / nv).toFixed(1)}%), delta + morphed + normals of their rings)`]);
  out.push(['edit.brush_step_js_ms', js, 'ms (the same step in plain TypeScript, same data)']);
  out.push(['edit.brush_vs_js', core / js, 'x (core ÷ TypeScript, same step, same thread)']);

  // --- mirror map, split
  out.push(['edit.mirror_map_ms', timeMedian(() => mirrorMap(pos, 1e-4), 5, 9), `ms (${nv} vertices, spatial hash; tolerance 1e-4)`]);
  out.push(['edit.split_ms', timeMedian(() => splitLeftRight(pos, bump, 0.1), 20), `ms (${nv} vertices, left + right halves)`]);

  // --- PCA of 52 dense targets, K = 20
  const targets = Array.from({ length: 52 }, () => Float32Array.from({ length: nv * 3 }, () => rnd() - 0.5));
  out.push(['edit.pca_ms', timeMedian(() => pca(targets, 20), 1, 5), `ms (52 targets × ${nv} vertices, K = 20, with every target's rebuild error)`]);

  // --- evaluation with 20 combination targets (each a local corrective on 5% of the vertices)
  const nt = 52;
  const primaries = targets.map((d, k) => ({ name: `t${k}`, shapes: [{ knot: 1, delta: d }] }));
  const combos = Array.from({ length: 20 }, (_, c) => {
    const idx: number[] = [], xyz: number[] = [];
    const first = Math.floor(rnd() * nv * 0.95);
    for (let v = first; v < first + nv * 0.05; v++) { idx.push(v); xyz.push(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5); }
    return { name: `c${c}`, shapes: [{ knot: 1, delta: Float32Array.from(xyz), indices: Uint32Array.from(idx) }], drivers: [c, (c + 7) % nt] };
  });
  const w = Float32Array.from({ length: nt }, () => 0.2 + 0.8 * rnd());
  const plain = CoreRig.create(pos, primaries);
  plain.weights.set(w);
  const withCombos = CoreRig.create(pos, [...primaries, ...combos]);
  withCombos.weights.set([...w, ...new Array(20).fill(0)]);
  const asPlain = CoreRig.create(pos, [...primaries, ...combos.map(({ drivers: _d, ...t }) => t)]);
  // the same coefficients as plain targets: the products written as their weights
  asPlain.weights.set([...w, ...combos.map((c) => w[c.drivers[0]] * w[c.drivers[1]])]);
  const t0 = timeMedian(() => plain.evaluate(), 20);
  const t1 = timeMedian(() => withCombos.evaluate(), 20);
  const t2 = timeMedian(() => asPlain.evaluate(), 20);
  withCombos.evaluate(); asPlain.evaluate();
  let diff = 0;
  for (let i = 0; i < nv * 3; i++) diff = Math.max(diff, Math.abs(withCombos.positions[i] - asPlain.positions[i]));
  plain.dispose(); withCombos.dispose(); asPlain.dispose();
  if (diff > 1e-4) throw new Error(`combination targets evaluate off their product by ${diff}`);
  out.push(['edit.eval_combo_overhead', t1 / t0, `x (eval, 52 dense targets + 20 combination targets of 5% of the vertices each ÷ the 52 alone; ${t0.toFixed(3)} → ${t1.toFixed(3)} ms)`]);
  out.push(['edit.eval_combo_vs_plain', t1 / t2, 'x (the same 72 shapes with the products as driver-free weights: the cost of the product itself)']);
  return out;
}
