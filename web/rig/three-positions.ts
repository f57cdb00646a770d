/**
 * The morph meshes of a rig as three.js itself evaluates them on the CPU (`Mesh.getVertexPosition`:
 * morph targets, then skinning for a SkinnedMesh), in the rig root's space and the core's vertex
 * order: the reference the core's evaluation is checked against.
 *
 * @example
 * const ref = threePositions(model);
 * maxAbsDiff(ref, model.core.evaluated()); // ~1e-7 on the Ready Player Me avatar
 */
import * as THREE from 'three';
import type { RigModel } from './rig-model';

export function threePositions(model: RigModel, out = new Float32Array(model.core.vertexCount * 3)): Float32Array {
  const rootInv = new THREE.Matrix4().copy(model.root.matrixWorld).invert();
  const v = new THREE.Vector3();
  for (const b of model.bindings) {
    const toRoot = new THREE.Matrix4().multiplyMatrices(rootInv, b.mesh.matrixWorld);
    for (let i = 0; i < b.mesh.geometry.attributes.position.count; i++) {
      b.mesh.getVertexPosition(i, v).applyMatrix4(toRoot);
      v.toArray(out, (b.offset + i) * 3);
    }
  }
  return out;
}

/** The largest |a_i − b_i|. */
export function maxAbsDiff(a: ArrayLike<number>, b: ArrayLike<number>): number {
  let worst = 0;
  for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]));
  return worst;
}
