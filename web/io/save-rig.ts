/**
 * *Save rig*: the loaded file rewritten with the edited targets (glTF-Transform), everything else
 * it had kept (skins, materials, textures, animations, other meshes). Each edited glTF mesh gets
 * its primitives' morph targets from the scene (relative POSITION deltas as sparse accessors,
 * NORMAL deltas where the primitive has normals), `mesh.weights` zeroed to the new count,
 * `extras.targetNames` (in-betweens as `name@knot`) and `extras.blendface` (ranges, groups, and
 * combination targets' drivers). Existing `weights` animations are remapped to the new target
 * order by name (a target that is gone drops out; a new one is held at 0).
 *
 * @example
 * const bytes = await saveRig(source, model, primitiveOf, { format: 'glb' });
 */
import { Format, type Document, type Mesh, type PlatformIO } from '@gltf-transform/core';
import type * as THREE from 'three';
import type { RigModel } from '../rig/rig-model';
import { makeIO, oneBuffer, readRigDocument } from './export-gltf';
import { bytesToBase64 } from './base64';
import type { RigSource } from './load-gltf';

/** Where a three.js mesh came from in the glTF: mesh and primitive indices (GLTFLoader's associations). */
export type PrimitiveOf = (mesh: THREE.Mesh) => { mesh: number; primitive: number } | undefined;

export interface SaveOptions {
  /** 'glb' (default) or 'gltf' (one self-contained .gltf with embedded buffers and images). */
  format?: 'glb' | 'gltf';
  io?: PlatformIO;
}

export class SaveError extends Error {}

/** A mesh's morph target names in influence order (three.js's morphTargetDictionary inverted). */
const namesOf = (m: THREE.Mesh) => {
  const out: string[] = [];
  for (const [n, i] of Object.entries(m.morphTargetDictionary ?? {})) out[i] = n;
  return out;
};

/** Writes the morph targets of the three.js `meshes` (a rig's, as edited) into the glTF document `doc` (their own file). */
export function writeEditedTargets(doc: Document, meshes3: THREE.Mesh[], primitiveOf: PrimitiveOf) {
  const root = doc.getRoot();
  const meshes = root.listMeshes();
  const buffer = root.listBuffers()[0] ?? doc.createBuffer();
  const byMesh = new Map<Mesh, { prim: number; mesh: THREE.Mesh }[]>();
  for (const mesh of meshes3) {
    const at = primitiveOf(mesh);
    const m = at && meshes[at.mesh];
    if (!m || !m.listPrimitives()[at.primitive]) throw new SaveError(`the mesh "${mesh.name || 'unnamed'}" is not in the rig's file`);
    if (!byMesh.has(m)) byMesh.set(m, []);
    byMesh.get(m)!.push({ prim: at.primitive, mesh });
  }
  for (const [gm, parts] of byMesh) {
    const oldNames = (gm.getExtras() as { targetNames?: string[] }).targetNames ?? Array.from({ length: gm.listPrimitives()[0]?.listTargets().length ?? 0 }, (_, i) => `target ${i}`);
    // one target list for the mesh: its primitives' names in order, first seen first
    const names: string[] = [];
    for (const p of parts) for (const n of namesOf(p.mesh)) if (!names.includes(n)) names.push(n);
    const prims = gm.listPrimitives();
    prims.forEach((prim, pi) => {
      const part = parts.find((p) => p.prim === pi);
      for (const t of prim.listTargets()) {
        prim.removeTarget(t);
        const accs = t.listAttributes();
        t.dispose();
        for (const a of accs) if (a.listParents().every((p) => p === root)) a.dispose();
      }
      const count = prim.getAttribute('POSITION')?.getCount() ?? 0;
      const hasNormal = !!prim.getAttribute('NORMAL');
      const g = part?.mesh.geometry;
      const dict = part?.mesh.morphTargetDictionary ?? {};
      for (const name of names) {
        const j = dict[name];
        const pa = j !== undefined ? g!.morphAttributes.position?.[j] : undefined;
        const na = j !== undefined ? g!.morphAttributes.normal?.[j] : undefined;
        const pos = new Float32Array(count * 3), nrm = new Float32Array(count * 3);
        if (pa) for (let i = 0; i < Math.min(count, pa.count); i++) { pos[i * 3] = pa.getX(i); pos[i * 3 + 1] = pa.getY(i); pos[i * 3 + 2] = pa.getZ(i); }
        if (na) for (let i = 0; i < Math.min(count, na.count); i++) { nrm[i * 3] = na.getX(i); nrm[i * 3 + 1] = na.getY(i); nrm[i * 3 + 2] = na.getZ(i); }
        const target = doc.createPrimitiveTarget(name);
        target.setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(pos).setBuffer(buffer).setSparse(true));
        if (hasNormal && na) target.setAttribute('NORMAL', doc.createAccessor().setType('VEC3').setArray(nrm).setBuffer(buffer).setSparse(true));
        prim.addTarget(target);
      }
    });
    // every primitive of a mesh has the same targets: a primitive whose normals had no morph normals gets none for all
    const extras = { ...(gm.getExtras() as Record<string, unknown>), targetNames: names, blendface: parts[0].mesh.userData.blendface ?? {} };
    gm.setExtras(extras);
    gm.setWeights(new Array(names.length).fill(0));
    remapWeightAnimations(doc, gm, oldNames, names);
  }
}

/** Rewrites every `weights` animation of nodes using `mesh` from the old target order to the new, by name. */
function remapWeightAnimations(doc: Document, mesh: Mesh, oldNames: string[], names: string[]) {
  const root = doc.getRoot();
  const from = names.map((n) => oldNames.indexOf(n));
  const done = new Set<unknown>();
  for (const anim of root.listAnimations()) {
    for (const ch of anim.listChannels()) {
      if (ch.getTargetPath() !== 'weights' || ch.getTargetNode()?.getMesh() !== mesh) continue;
      const smp = ch.getSampler();
      const out = smp?.getOutput();
      const input = smp?.getInput();
      if (!smp || !out || !input || done.has(smp)) continue;
      done.add(smp);
      const parts = smp.getInterpolation() === 'CUBICSPLINE' ? 3 : 1;
      const frames = input.getCount();
      const O = oldNames.length, N = names.length;
      const src = out.getArray()!;
      if (src.length !== frames * parts * O) continue;
      const dst = new Float32Array(frames * parts * N);
      for (let f = 0; f < frames * parts; f++) for (let k = 0; k < N; k++) dst[f * N + k] = from[k] >= 0 ? Number(src[f * O + from[k]]) : 0;
      smp.setOutput(doc.createAccessor(out.getName()).setType('SCALAR').setArray(dst).setBuffer(out.getBuffer()));
      if (out.listParents().every((p) => p === root)) out.dispose();
    }
  }
}

/** The rig's file with its edited targets, as GLB bytes or self-contained .gltf text. */
export async function saveRig(source: RigSource, model: RigModel, primitiveOf: PrimitiveOf, options: SaveOptions = {}): Promise<Uint8Array | string> {
  const io = await makeIO(options.io);
  const doc = oneBuffer(await readRigDocument(source, io));
  writeEditedTargets(doc, model.meshes, primitiveOf);
  doc.getRoot().getAsset().generator = 'Blendface';
  if ((options.format ?? 'glb') === 'glb') return io.writeBinary(doc);
  const { json, resources } = await io.writeJSON(doc, { format: Format.GLTF });
  for (const b of json.buffers ?? []) if (b.uri && resources[b.uri]) b.uri = `data:application/octet-stream;base64,${bytesToBase64(resources[b.uri])}`;
  for (const img of json.images ?? []) if (img.uri && resources[img.uri]) img.uri = `data:${img.mimeType ?? 'image/png'};base64,${bytesToBase64(resources[img.uri])}`;
  return JSON.stringify(json);
}
