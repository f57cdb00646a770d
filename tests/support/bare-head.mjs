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

let made = null;

/**
 * A copy of `file` (default the avatar) without morph targets, weights animations or target names.
 *
 * @example
 * const path = await bareHead(); // …/rpm-bare.glb
 */
export async function bareHead(file = RPM) {
  if (made) return made;
  const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
  const doc = await io.read(file);
  for (const mesh of doc.getRoot().listMeshes()) {
    for (const prim of mesh.listPrimitives()) for (const t of prim.listTargets()) { prim.removeTarget(t); t.dispose(); }
    mesh.setWeights([]);
    const { targetNames, ...rest } = mesh.getExtras();
    mesh.setExtras(rest);
  }
  for (const a of doc.getRoot().listAnimations()) a.dispose();
  const out = join(mkdtempSync(join(tmpdir(), 'blendface-bare-')), 'rpm-bare.glb');
  writeFileSync(out, await io.writeBinary(doc));
  made = out;
  return out;
}
