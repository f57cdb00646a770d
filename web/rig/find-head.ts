/**
 * Finds the node that carries a rig's head pose, for any kind of file:
 * 1. skinned face: the bone the face mesh's vertices are weighted to most (any bone names);
 *    its parent bone is the neck;
 * 2. separate meshes (face, eyes, teeth as nodes of their own): their lowest common ancestor,
 *    turning about the face's bounding-box centre;
 * 3. one mesh: its own node, turning about its bounding-box centre.
 * The face mesh is the morph mesh with the most vertices.
 *
 * @example
 * const head = findHead(gltf.scene, morphMeshes);
 * head.kind;          // 'bone' on a Ready Player Me avatar (the "Head" bone)
 * head.nodes[0].name; // 'Head'
 */
import * as THREE from 'three';

export interface HeadInfo {
  /** How the head was found. */
  kind: 'bone' | 'ancestor' | 'mesh';
  /** The nodes that turn with the head (one, except for sibling meshes with no common node). */
  nodes: THREE.Object3D[];
  /** The head bone's parent bone, when the head is a bone (takes an optional neck share). */
  neck: THREE.Object3D | null;
  /** The centre of rotation in the root's space at rest. */
  pivot: THREE.Vector3;
}

/** The head of the rig under `root` whose morph meshes are `meshes` (root's matrices up to date). */
export function findHead(root: THREE.Object3D, meshes: THREE.Mesh[]): HeadInfo {
  if (!meshes.length) throw new Error('findHead: no meshes');
  root.updateMatrixWorld(true);
  const face = meshes.reduce((a, b) => (b.geometry.attributes.position.count > a.geometry.attributes.position.count ? b : a));
  const rootInv = new THREE.Matrix4().copy(root.matrixWorld).invert();
  const inRoot = (o: THREE.Object3D) => new THREE.Vector3().setFromMatrixPosition(o.matrixWorld).applyMatrix4(rootInv);

  const skinned = face as THREE.SkinnedMesh;
  if (skinned.isSkinnedMesh && skinned.skeleton && skinned.geometry.attributes.skinIndex) {
    const bone = heaviestBone(skinned);
    if (bone) {
      const parent = bone.parent as THREE.Bone | null;
      return { kind: 'bone', nodes: [bone], neck: parent && (parent as THREE.Bone).isBone ? parent : null, pivot: inRoot(bone) };
    }
  }
  const pivot = boxCentre(meshes, rootInv);
  // one node holding every morph mesh (a multi-primitive glTF mesh is a Group of its primitives)
  const lca = commonAncestor(meshes, root);
  const kind = meshes.length === 1 ? 'mesh' : 'ancestor';
  if (lca && lca !== root) return { kind, nodes: [lca], neck: null, pivot };
  // meshes straight under the root with no common node: each top-level node turns by the same rotation about the same pivot
  const top = (m: THREE.Object3D) => { let o = m; while (o.parent && o.parent !== root) o = o.parent; return o; };
  return { kind, nodes: [...new Set(meshes.map(top))], neck: null, pivot };
}

/** The bone with the largest summed skin weight over the mesh's vertices. */
export function heaviestBone(mesh: THREE.SkinnedMesh): THREE.Bone | null {
  const idx = mesh.geometry.attributes.skinIndex, wt = mesh.geometry.attributes.skinWeight;
  const bones = mesh.skeleton.bones;
  const sum = new Float64Array(bones.length);
  for (let i = 0; i < idx.count; i++) {
    for (let k = 0; k < idx.itemSize; k++) {
      const j = idx.getComponent(i, k), w = wt.getComponent(i, k);
      if (w > 0 && j < bones.length) sum[j] += w;
    }
  }
  let best = -1;
  for (let j = 0; j < sum.length; j++) if (sum[j] > 0 && (best < 0 || sum[j] > sum[best])) best = j;
  return best >= 0 ? bones[best] : null;
}

/** The deepest node that is an ancestor of (or is) every one of `nodes`, stopping at `root`. */
export function commonAncestor(nodes: THREE.Object3D[], root: THREE.Object3D): THREE.Object3D | null {
  const chain = (n: THREE.Object3D) => { const c: THREE.Object3D[] = []; let p: THREE.Object3D | null = n; while (p) { c.unshift(p); if (p === root) break; p = p.parent; } return c; };
  const chains = nodes.map(chain);
  let common: THREE.Object3D | null = null;
  for (let d = 0; chains.every((c) => c[d] && c[d] === chains[0][d]); d++) common = chains[0][d];
  return common;
}

function boxCentre(meshes: THREE.Mesh[], rootInv: THREE.Matrix4): THREE.Vector3 {
  const box = new THREE.Box3();
  const v = new THREE.Vector3();
  for (const m of meshes) {
    const pos = m.geometry.attributes.position;
    const toRoot = new THREE.Matrix4().multiplyMatrices(rootInv, m.matrixWorld);
    for (let i = 0; i < pos.count; i++) box.expandByPoint(v.fromBufferAttribute(pos, i).applyMatrix4(toRoot));
  }
  return box.getCenter(new THREE.Vector3());
}
