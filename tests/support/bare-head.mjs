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
 * scales it, both on a new root node.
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
  if (pose.zUp || pose.scale) {
    const root = doc.createNode('turned');
    if (pose.zUp) root.setRotation([Math.SQRT1_2, 0, 0, Math.SQRT1_2]); // +90° about X: +Y becomes +Z
    if (pose.scale) root.setScale([pose.scale, pose.scale, pose.scale]);
    for (const scene of doc.getRoot().listScenes()) {
      for (const child of scene.listChildren()) { scene.removeChild(child); root.addChild(child); }
      scene.addChild(root);
    }
  }
  const name = keep ? 'rpm-visemes' : pose.zUp || pose.scale ? 'rpm-turned' : 'rpm-bare';
  const out = join(mkdtempSync(join(tmpdir(), 'blendface-bare-')), `${name}.glb`);
  writeFileSync(out, await io.writeBinary(doc));
  made.set(key, out);
  return out;
}
