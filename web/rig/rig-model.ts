/**
 * The loaded rig as the studio sees it: every three.js mesh with morph targets under a root, the
 * targets grouped by name across meshes and primitives (in-betweens `name@knot` folded into their
 * target), and the same data in the Wasm core (positions in the root's space, so pins and solves
 * see one face).
 *
 * @example
 * const model = RigModel.fromObject(gltf.scene, 'face.glb');
 * model.names;                 // one per target (slider)
 * model.apply(weights);        // → every mesh's morphTargetInfluences, via the core's coefficients
 */
import * as THREE from 'three';
import { CoreRig, type CoreTarget } from '../core';
import { groupShapes } from './inbetweens';

export interface MorphBinding {
  mesh: THREE.Mesh;
  /** First vertex of this mesh in the core's concatenated vertex list. */
  offset: number;
  /** For each core shape, this mesh's morph influence index (or -1 if the mesh lacks that shape). */
  influence: Int32Array;
}

export interface RigTargetInfo {
  name: string;
  knots: number[];
  lo: number;
  hi: number;
}

export { parseShapeName } from './inbetweens';

export class RigModel {
  private constructor(
    readonly root: THREE.Object3D,
    readonly label: string,
    readonly targets: RigTargetInfo[],
    readonly bindings: MorphBinding[],
    readonly core: CoreRig,
  ) {}

  get names() { return this.targets.map((t) => t.name); }
  get meshes() { return this.bindings.map((b) => b.mesh); }

  /** Finds the morph meshes under `root` and builds the core rig. Throws when there are none. */
  static fromObject(root: THREE.Object3D, label: string): RigModel {
    root.updateMatrixWorld(true);
    const meshes: THREE.Mesh[] = [];
    root.traverse((o) => {
      const m = o as THREE.Mesh;
      if (m.isMesh && m.geometry?.morphAttributes?.position?.length) meshes.push(m);
    });
    if (!meshes.length) throw new Error('this file has no morph targets (blendshapes), so there is nothing to pose');

    // shape names in first-seen order, grouped into targets
    const namesOf = new Map(meshes.map((m) => [m, meshShapeNames(m)]));
    const shapeNames: string[] = [];
    const seen = new Set<string>();
    for (const names of namesOf.values()) {
      for (const n of names) if (!seen.has(n)) { seen.add(n); shapeNames.push(n); }
    }
    const ranges = rangesFrom(meshes);
    const groups = groupShapes(shapeNames);
    const targets: RigTargetInfo[] = groups.map((g) => ({ name: g.name, knots: g.knots, lo: ranges[g.name]?.[0] ?? 0, hi: ranges[g.name]?.[1] ?? 1 }));
    const shapeOrder = groups.flatMap((g) => g.shapeIdx.map((i) => shapeNames[i]));
    const shapeIndex = new Map(shapeOrder.map((s, i) => [s, i]));

    // concatenate meshes into the core, in root space
    const rootInv = new THREE.Matrix4().copy(root.matrixWorld).invert();
    let total = 0;
    const bindings: MorphBinding[] = meshes.map((mesh) => {
      const b: MorphBinding = { mesh, offset: total, influence: new Int32Array(shapeOrder.length).fill(-1) };
      total += mesh.geometry.attributes.position.count;
      namesOf.get(mesh)!.forEach((n, i) => { b.influence[shapeIndex.get(n)!] = i; });
      return b;
    });
    const neutral = new Float32Array(total * 3);
    const deltas = shapeOrder.map(() => new Float32Array(total * 3));
    const v = new THREE.Vector3(), base = new THREE.Vector3();
    for (const b of bindings) {
      const g = b.mesh.geometry;
      const toRoot = new THREE.Matrix4().multiplyMatrices(rootInv, b.mesh.matrixWorld);
      const lin = new THREE.Matrix3().setFromMatrix4(toRoot);
      const pos = g.attributes.position;
      for (let i = 0; i < pos.count; i++) {
        v.fromBufferAttribute(pos, i).applyMatrix4(toRoot);
        neutral.set([v.x, v.y, v.z], (b.offset + i) * 3);
      }
      const relative = g.morphTargetsRelative;
      deltas.forEach((d, s) => {
        const j = b.influence[s];
        if (j < 0) return;
        const attr = g.morphAttributes.position![j];
        for (let i = 0; i < attr.count; i++) {
          v.fromBufferAttribute(attr, i);
          if (!relative) v.sub(base.fromBufferAttribute(pos, i));
          v.applyMatrix3(lin);
          d.set([v.x, v.y, v.z], (b.offset + i) * 3);
        }
      });
    }
    let k = 0;
    const coreTargets: CoreTarget[] = targets.map((t) => ({
      name: t.name, lo: t.lo, hi: t.hi,
      shapes: t.knots.map((knot) => ({ knot, delta: deltas[k++] })),
    }));
    const core = CoreRig.create(neutral, coreTargets);
    return new RigModel(root, label, targets, bindings, core);
  }

  /** The weights the file starts at (glTF `mesh.weights`), read back from the meshes' influences. */
  initialWeights(): number[] {
    let s = 0;
    return this.targets.map((t) => {
      const last = s + t.knots.length - 1;
      s += t.knots.length;
      for (const b of this.bindings) {
        const i = b.influence[last];
        if (i >= 0) return (b.mesh.morphTargetInfluences?.[i] ?? 0) * t.knots[t.knots.length - 1];
      }
      return 0;
    });
  }

  /** Sets the weights (one per target) and pushes the core's coefficients into every mesh. */
  apply(weights: ArrayLike<number>) {
    const w = this.core.weights;
    for (let i = 0; i < w.length; i++) w[i] = weights[i];
    this.core.updateCoefficients();
    const c = this.core.coefficients;
    for (const b of this.bindings) {
      const inf = b.mesh.morphTargetInfluences!;
      for (let s = 0; s < c.length; s++) if (b.influence[s] >= 0) inf[b.influence[s]] = c[s];
    }
  }

  dispose() {
    this.core.dispose();
  }
}

/** A mesh's morph target names in influence order (three.js's morphTargetDictionary). */
export function meshShapeNames(mesh: THREE.Mesh): string[] {
  const count = mesh.geometry.morphAttributes.position!.length;
  const names = new Array<string>(count);
  const dict = mesh.morphTargetDictionary ?? {};
  for (const [name, i] of Object.entries(dict)) names[i] = name;
  for (let i = 0; i < count; i++) if (names[i] === undefined || /^\d+$/.test(names[i])) names[i] = `target ${i}`;
  return names;
}

/** Per-target weight ranges declared in `extras.blendface.ranges` (name → [lo, hi]). */
function rangesFrom(meshes: THREE.Mesh[]): Record<string, [number, number]> {
  for (const m of meshes) {
    const r = (m.userData?.blendface as { ranges?: Record<string, [number, number]> } | undefined)?.ranges;
    if (r) return r;
  }
  return {};
}
