/**
 * Skinned-rig benchmark (issue: characters): the avatar's face meshes morphed and skinned per frame
 * by the Wasm core (`CoreRig.evaluate` after new bone matrices) against three.js's CPU path for the
 * same vertices (`Mesh.getVertexPosition`: morph targets, then `SkinnedMesh.applyBoneTransform`),
 * both at the same weights and pose, single-threaded on the main thread, checked to agree.
 */
import * as THREE from 'three';
import { loadGltfFiles } from '../../web/io/load-gltf';
import { RigModel } from '../../web/rig/rig-model';
import { maxAbsDiff, threePositions } from '../../web/rig/three-positions';
import { timeMedian, type Line } from './timing';
import { seededRandom } from '../../tests/support/random.mjs';

export async function rigBench(glb: Uint8Array, name: string): Promise<Line[]> {
  const { gltf } = await loadGltfFiles([new File([glb as BlobPart], name)]);
  const model = RigModel.fromObject(gltf.scene, name);
  try {
    const rnd = seededRandom(7);
    const w = model.names.map(() => rnd() * 0.6);
    model.apply(w);
    const turn = (k: number) => { const a = 0.2 * Math.sin(k); model.head.apply([0, Math.sin(a / 2), 0, Math.cos(a / 2)], [0, 0, 0]); model.root.updateMatrixWorld(true); };
    let k = 0;
    // the core: new bone matrices, then morph + skin of every face vertex
    const core = timeMedian(() => { turn(k++); model.syncSkeleton(); model.core.evaluate(); }, 20);
    // three.js: the same vertices, morph + skin on the CPU, per vertex
    const v = new THREE.Vector3();
    const out = new Float32Array(model.core.vertexCount * 3);
    const three = timeMedian(() => {
      turn(k++);
      for (const b of model.bindings) {
        const n = b.mesh.geometry.attributes.position.count;
        for (let i = 0; i < n; i++) { b.mesh.getVertexPosition(i, v); const o = (b.offset + i) * 3; out[o] = v.x; out[o + 1] = v.y; out[o + 2] = v.z; }
      }
    }, 5);
    // both sides agree
    turn(1); model.syncSkeleton(); model.core.evaluate();
    const worst = maxAbsDiff(threePositions(model), model.core.positions);
    if (!(worst < 1e-4)) throw new Error(`skinned evaluation disagrees with three.js by ${worst}`);
    return [
      ['rig.skinned_eval_ms', core, `ms (${model.core.vertexCount} face vertices, ${model.names.length} targets, ${model.skinBones} bones; Wasm morph + skin)`],
      ['rig.skinned_eval_three_ms', three, 'ms (the same through three.js getVertexPosition + applyBoneTransform)'],
      ['rig.skinned_eval_vs_three', core / three, 'x (lower is faster; same vertices, weights and pose, main thread)'],
    ];
  } finally {
    model.dispose();
  }
}
