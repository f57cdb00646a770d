import { NodeIO } from '@gltf-transform/core';
const doc = await new NodeIO().read('public/generated/canonical-face.glb');
for (const m of doc.getRoot().listMeshes()) for (const p of m.listPrimitives()) {
  const pos = p.getAttribute('POSITION'); const n = pos.getCount();
  console.log(m.getName(), n, p.listTargets().length);
  if (n < 468) continue;
  const P = (i) => pos.getElement(i, []);
  const d = (a, b) => Math.hypot(...P(a).map((v, k) => v - P(b)[k]));
  let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < n; i++) P(i).forEach((v, k) => { lo[k] = Math.min(lo[k], v); hi[k] = Math.max(hi[k], v); });
  console.log('size', Math.hypot(...hi.map((v, k) => v - lo[k])));
  for (const [a, b] of [[13, 14], [82, 87], [312, 317], [81, 178], [80, 88], [191, 95], [0, 17], [159, 145], [386, 374]]) console.log(a, b, d(a, b).toFixed(3));
  // adjacency
  const idx = p.getIndices().getArray(); const adj = new Set();
  for (let t = 0; t < idx.length; t += 3) for (let k = 0; k < 3; k++) adj.add(idx[t + k] + ',' + idx[t + (k + 1) % 3]);
  console.log('13-14 edge', adj.has('13,14') || adj.has('14,13'));
}
{
const m = doc.getRoot().listMeshes()[0].listPrimitives()[0];
const idx = m.getIndices().getArray(); const cnt = new Map();
for (let t = 0; t < idx.length; t += 3) for (let k = 0; k < 3; k++) { const a = idx[t + k], b = idx[t + (k + 1) % 3]; const key = Math.min(a, b) + ',' + Math.max(a, b); cnt.set(key, (cnt.get(key) ?? 0) + 1); }
const on = new Set(); for (const [k, c] of cnt) if (c === 1) k.split(',').forEach((v) => on.add(+v));
console.log('boundary verts', on.size, [13, 14, 82, 87, 159, 145].map((v) => on.has(v)));
}
