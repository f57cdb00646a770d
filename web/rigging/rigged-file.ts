/**
 * The auto-rigged head as a GLB: for a glTF/GLB the file itself rewritten with the new morph
 * targets (glTF-Transform, everything else kept: skins, materials, textures, other meshes); for an
 * OBJ or PLY the scene exported by three.js's GLTFExporter.
 *
 * @example
 * const bytes = await riggedGlb(loaded.source, loaded.scene, riggedMeshes(rig), primitiveOf);
 * await openFiles([new File([bytes], 'head-rigged.glb')]);
 */
import * as THREE from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { makeIO, oneBuffer, readRigDocument } from '../io/export-gltf';
import { writeEditedTargets, type PrimitiveOf } from '../io/save-rig';
import type { RigSource } from '../io/load-gltf';

export async function riggedGlb(source: RigSource | null, scene: THREE.Object3D, meshes: THREE.Mesh[], primitiveOf?: PrimitiveOf): Promise<Uint8Array> {
  if (source && primitiveOf) {
    const io = await makeIO();
    const doc = oneBuffer(await readRigDocument(source, io));
    writeEditedTargets(doc, meshes, primitiveOf);
    doc.getRoot().getAsset().generator = 'Blendface auto-rig';
    return io.writeBinary(doc);
  }
  const out = await new GLTFExporter().parseAsync(scene, { binary: true });
  return new Uint8Array(out as ArrayBuffer);
}
