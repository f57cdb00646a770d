/**
 * Puts the pose's head rotation (and, if asked, translation) on the rig's head (see
 * `find-head.ts`), on top of its rest pose: the head turns by q in the rig root's frame about its
 * pivot, and everything under it (eyes, teeth, hair, glasses) turns with it. An optional neck share
 * turns the neck bone part of the way first. The same local transforms drive the view and the
 * exported rotation/translation channels.
 *
 * @example
 * const head = new HeadRig(root, findHead(root, meshes), { neckShare: 0.3 });
 * head.apply([0, Math.sin(0.1), 0, Math.cos(0.1)], [0, 0, 0]);  // 11.5° yaw
 * root.updateMatrixWorld(true);
 */
import * as THREE from 'three';
import type { HeadInfo } from './find-head';

export interface HeadOptions {
  /** Fraction of the rotation the neck bone takes (default 0; only when the head is a bone with a parent bone). */
  neckShare?: number;
  /** Apply the pose's translation too (default false: trackers' translation is noisy and bodies stay put). */
  translate?: boolean;
}

/** A node's local transform for one head pose. */
export interface NodeTransform {
  node: THREE.Object3D;
  position: THREE.Vector3;
  quaternion: THREE.Quaternion;
  scale: THREE.Vector3;
}

interface Rest {
  node: THREE.Object3D;
  local: THREE.Matrix4;
  /** The parent's matrix in root space at rest. */
  parentRoot: THREE.Matrix4;
  position: THREE.Vector3;
  quaternion: THREE.Quaternion;
  scale: THREE.Vector3;
}

const I = new THREE.Quaternion();

export class HeadRig {
  readonly options: Required<HeadOptions>;
  private heads: Rest[];
  private neck: Rest | null;
  private neckPivot: THREE.Vector3;

  constructor(readonly root: THREE.Object3D, readonly info: HeadInfo, options: HeadOptions = {}) {
    this.options = { neckShare: 0, translate: false, ...options };
    root.updateMatrixWorld(true);
    const rootInv = new THREE.Matrix4().copy(root.matrixWorld).invert();
    const rest = (node: THREE.Object3D): Rest => ({
      node,
      local: node.matrix.clone(),
      parentRoot: node.parent ? new THREE.Matrix4().multiplyMatrices(rootInv, node.parent.matrixWorld) : new THREE.Matrix4(),
      position: node.position.clone(), quaternion: node.quaternion.clone(), scale: node.scale.clone(),
    });
    this.heads = info.nodes.map(rest);
    this.neck = info.neck ? rest(info.neck) : null;
    this.neckPivot = info.neck ? new THREE.Vector3().setFromMatrixPosition(new THREE.Matrix4().multiplyMatrices(rootInv, info.neck.matrixWorld)) : new THREE.Vector3();
  }

  /** The nodes whose local transforms `transforms` returns (neck first, when it takes a share). */
  get nodes(): THREE.Object3D[] {
    return [...(this.neck && this.options.neckShare > 0 ? [this.neck.node] : []), ...this.heads.map((h) => h.node)];
  }

  /** The local transforms of `nodes` for head rotation `q` (x y z w, root frame) and translation `t`. */
  transforms(q: ArrayLike<number>, t: ArrayLike<number>): NodeTransform[] {
    const qq = new THREE.Quaternion(q[0], q[1], q[2], q[3]).normalize();
    const tt = this.options.translate ? new THREE.Vector3(t[0], t[1], t[2]) : new THREE.Vector3();
    const out: NodeTransform[] = [];
    // H_n: the neck's share about the neck's origin
    let Hn = new THREE.Matrix4();
    let qHead = qq;
    const share = this.neck ? Math.min(1, Math.max(0, this.options.neckShare)) : 0;
    if (this.neck && share > 0) {
      const qn = new THREE.Quaternion().slerpQuaternions(I, qq, share);
      Hn = about(this.neckPivot, qn, new THREE.Vector3());
      out.push(local(this.neck, Hn, new THREE.Matrix4()));
      qHead = qq.clone().multiply(qn.clone().invert());
    }
    for (const h of this.heads) {
      // the head's pivot after the neck moved it, then the rest of the rotation about it
      const pivot = this.info.pivot.clone().applyMatrix4(Hn);
      const H = about(pivot, qHead, tt).multiply(Hn);
      // the head's parent moved with the neck when the neck is above it
      const parentMoved = this.neck && share > 0 && isAncestor(this.neck.node, h.node) ? Hn : new THREE.Matrix4();
      out.push(local(h, H, parentMoved));
    }
    return out;
  }

  /** Sets the head (and neck) nodes for head pose `q`, `t`; call `root.updateMatrixWorld` after. */
  apply(q: ArrayLike<number>, t: ArrayLike<number>) {
    for (const x of this.transforms(q, t)) {
      x.node.position.copy(x.position);
      x.node.quaternion.copy(x.quaternion);
      x.node.scale.copy(x.scale);
    }
  }

  /**
   * The per-frame local transforms of `nodes` over a take's head pose, for export: rotations
   * always, translations where the node's position leaves its rest (a pivot away from the node's
   * origin, a neck share above it, or translation on). `indexOf` gives a node's glTF index.
   */
  tracks(take: { times: ArrayLike<number>; rotation: ArrayLike<number>; translation: ArrayLike<number> }, indexOf: (o: THREE.Object3D) => number | undefined): { node: number; rotation: Float32Array; translation?: Float32Array }[] {
    const F = take.times.length;
    const nodes = this.nodes;
    const rot = nodes.map(() => new Float32Array(F * 4)), pos = nodes.map(() => new Float32Array(F * 3));
    const moved = nodes.map(() => false);
    const restAt = nodes.map((n) => (n === this.neck?.node ? this.neck.position : this.heads.find((h) => h.node === n)!.position));
    const q = [0, 0, 0, 1], t = [0, 0, 0];
    for (let f = 0; f < F; f++) {
      for (let a = 0; a < 4; a++) q[a] = take.rotation[f * 4 + a];
      for (let a = 0; a < 3; a++) t[a] = take.translation[f * 3 + a];
      this.transforms(q, t).forEach((x, i) => {
        x.quaternion.toArray(rot[i], f * 4);
        x.position.toArray(pos[i], f * 3);
        if (x.position.distanceTo(restAt[i]) > 1e-7) moved[i] = true;
      });
    }
    return nodes.map((n, i) => {
      const node = indexOf(n);
      if (node === undefined) throw new Error(`the head node "${n.name}" has no glTF node`);
      return { node, rotation: rot[i], ...(moved[i] ? { translation: pos[i] } : {}) };
    });
  }

  /** Puts every node it moves back to its rest transform. */
  reset() {
    for (const r of [...this.heads, ...(this.neck ? [this.neck] : [])]) {
      r.node.position.copy(r.position);
      r.node.quaternion.copy(r.quaternion);
      r.node.scale.copy(r.scale);
    }
  }

  /** The head rotation (root frame) that makes the head node's local rotation `local` (inverse of `transforms` without a neck share). */
  rotationFromLocal(local: THREE.Quaternion): THREE.Quaternion {
    const h = this.heads[0];
    const pq = new THREE.Quaternion().setFromRotationMatrix(h.parentRoot);
    const now = pq.clone().multiply(local);
    const rest = pq.clone().multiply(h.quaternion);
    return now.multiply(rest.invert());
  }
}

/** x ↦ c + Q(x − c) + t as a matrix. */
function about(c: THREE.Vector3, q: THREE.Quaternion, t: THREE.Vector3): THREE.Matrix4 {
  const m = new THREE.Matrix4().makeTranslation(c.x + t.x, c.y + t.y, c.z + t.z);
  m.multiply(new THREE.Matrix4().makeRotationFromQuaternion(q));
  return m.multiply(new THREE.Matrix4().makeTranslation(-c.x, -c.y, -c.z));
}

/** The local transform that puts `r`'s node at H · (its rest root matrix), its parent moved by `parentH`. */
function local(r: Rest, H: THREE.Matrix4, parentH: THREE.Matrix4): NodeTransform {
  const world = new THREE.Matrix4().multiplyMatrices(r.parentRoot, r.local).premultiply(H);
  const parentNow = new THREE.Matrix4().multiplyMatrices(parentH, r.parentRoot);
  const m = parentNow.invert().multiply(world);
  const out: NodeTransform = { node: r.node, position: new THREE.Vector3(), quaternion: new THREE.Quaternion(), scale: new THREE.Vector3() };
  m.decompose(out.position, out.quaternion, out.scale);
  // keep the rest scale exactly (decomposition rounds it)
  out.scale.copy(r.scale);
  return out;
}

function isAncestor(a: THREE.Object3D, b: THREE.Object3D): boolean {
  for (let p = b.parent; p; p = p.parent) if (p === a) return true;
  return false;
}
