// The Ready Player Me avatar with every morph target taken away (what the auto-rig tests start
// from, the artist's targets kept aside as the truth): written once per process to a temp folder.
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { DATA } from './fixtures.mjs';

/** The shared avatar (never modified). */
export const RPM = join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb');

const made = new Map();

/**
 * A copy of `file` (default the avatar) without morph targets, weights animations or target names;
 * targets whose names match `keep` stay (e.g. /^viseme_/: a head with a few expressions of its own).
 *
 * @example
 * const path = await bareHead(); // …/rpm-bare.glb
 * const withVisemes = await bareHead(RPM, /^viseme_/); // …/rpm-visemes.glb
 * const zUpCm = await bareHead(RPM, null, { zUp: true, scale: 100 }); // Z up, in centimetres
 *
 * `pose.zUp` turns the whole scene so +Z is up (as Blender and many scans have it), `pose.scale`
 * scales it, both on a new root node. `pose.rough` cuts the head mesh into two primitives (its
 * left and right halves, each with its own vertices and material: the seam runs down the middle of
 * the face), opens a hole in the back of the head and adds a fin (a third triangle on one edge:
 * non-manifold), as scans and game heads come.
 */
export async function bareHead(file = RPM, keep = null, pose = {}) {
  const key = `${file}|${keep ?? ''}|${JSON.stringify(pose)}`;
  if (made.has(key)) return made.get(key);
  const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
  const doc = await io.read(file);
  for (const mesh of doc.getRoot().listMeshes()) {
    const { targetNames = [], ...rest } = mesh.getExtras();
    const kept = targetNames.map((n) => !!keep && keep.test(n));
    for (const prim of mesh.listPrimitives()) prim.listTargets().forEach((t, i) => { if (!kept[i]) { prim.removeTarget(t); t.dispose(); } });
    const names = targetNames.filter((_, i) => kept[i]);
    mesh.setWeights(names.map(() => 0));
    mesh.setExtras(names.length ? { ...rest, targetNames: names } : rest);
  }
  for (const a of doc.getRoot().listAnimations()) a.dispose();
  if (pose.rough) roughen(doc);
  if (pose.zUp || pose.scale) {
    const root = doc.createNode('turned');
    if (pose.zUp) root.setRotation([Math.SQRT1_2, 0, 0, Math.SQRT1_2]); // +90° about X: +Y becomes +Z
    if (pose.scale) root.setScale([pose.scale, pose.scale, pose.scale]);
    for (const scene of doc.getRoot().listScenes()) {
      for (const child of scene.listChildren()) { scene.removeChild(child); root.addChild(child); }
      scene.addChild(root);
    }
  }
  const name = keep ? 'rpm-visemes' : pose.rough ? 'rpm-rough' : pose.zUp || pose.scale ? 'rpm-turned' : 'rpm-bare';
  const out = join(mkdtempSync(join(tmpdir(), 'blendface-bare-')), `${name}.glb`);
  writeFileSync(out, await io.writeBinary(doc));
  made.set(key, out);
  return out;
}

/** The head mesh in two primitives, with a hole and a non-manifold fin (see `bareHead`). */
function roughen(doc) {
  const head = doc.getRoot().listMeshes().find((m) => /head/i.test(m.getName()));
  if (!head) throw new Error('no head mesh in the file');
  const prim = head.listPrimitives()[0];
  const pos = prim.getAttribute('POSITION'), idx = prim.getIndices().getArray();
  const P = (i) => pos.getElement(i, []);
  let lo = Infinity, hi = -Infinity, back = Infinity, front = -Infinity;
  for (let i = 0; i < pos.getCount(); i++) { const [, y, z] = P(i); lo = Math.min(lo, y); hi = Math.max(hi, y); back = Math.min(back, z); front = Math.max(front, z); }
  // left and right of the middle; a hole: triangles at the very back, upper half, dropped
  const cut = lo + 0.5 * (hi - lo);
  const halves = [[], []];
  for (let t = 0; t < idx.length; t += 3) {
    const c = [0, 1, 2].map((k) => (P(idx[t])[k] + P(idx[t + 1])[k] + P(idx[t + 2])[k]) / 3);
    if (c[2] < back + 0.15 * (front - back) && Math.abs(c[0]) < 0.15 * (front - back) && c[1] > cut) continue;
    halves[c[0] < 0 ? 1 : 0].push(idx[t], idx[t + 1], idx[t + 2]);
  }
  const semantics = prim.listSemantics();
  const material = prim.getMaterial();
  const made = halves.map((tris, h) => {
    const map = new Map(), order = [];
    for (const v of tris) if (!map.has(v)) { map.set(v, order.length); order.push(v); }
    // the second half gets a fin: a new vertex off its first edge, a third triangle on that edge
    const fin = h === 1 ? [tris[0], tris[1]] : null;
    const extra = fin ? 1 : 0;
    const out = doc.createPrimitive().setMode(prim.getMode());
    for (const sem of semantics) {
      const a = prim.getAttribute(sem), size = a.getElementSize();
      const Arr = a.getArray().constructor, arr = new Arr((order.length + extra) * size);
      order.forEach((v, i) => arr.set(a.getElement(v, []), i * size));
      if (fin) {
        const e = a.getElement(fin[0], []);
        if (sem === 'POSITION') e[2] -= 0.01;
        arr.set(e, order.length * size);
      }
      out.setAttribute(sem, doc.createAccessor().setType(a.getType()).setArray(arr).setNormalized(a.getNormalized()).setBuffer(a.getBuffer()));
    }
    const ix = tris.map((v) => map.get(v));
    if (fin) ix.push(map.get(fin[0]), map.get(fin[1]), order.length);
    out.setIndices(doc.createAccessor().setType('SCALAR').setArray(Uint32Array.from(ix)).setBuffer(prim.getIndices().getBuffer()));
    out.setMaterial(h === 0 ? material : material?.clone().setName('right half') ?? null);
    return out;
  });
  head.removePrimitive(prim);
  prim.dispose();
  for (const p of made) head.addPrimitive(p);
}
