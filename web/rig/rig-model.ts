/**
 * The loaded rig as the studio sees it: every three.js mesh with morph targets under a root, the
 * targets grouped by name across meshes and primitives (in-betweens `name@knot` folded into their
 * target), and the same data in the Wasm core: bind-pose vertices and deltas, skinned by the
 * meshes' bones (or their nodes), so the core's positions are the drawn ones in the root's space
 * and pins and solves see one face. The head node (see `find-head.ts`) takes the head pose.
 *
 * @example
 * const model = RigModel.fromObject(gltf.scene, 'face.glb');
 * model.names;                 // one per target (slider)
 * model.apply(weights);        // → every mesh's morphTargetInfluences, via the core's coefficients
 */
import * as THREE from 'three';
import { CoreRig, type CoreTarget } from '../core';
import { groupShapes } from './inbetweens';
import { findHead } from './find-head';
import { HeadRig, type HeadOptions } from './head-pose';
import { emptyShapes } from './empty-targets';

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
  /** The region group the user assigned (`extras.blendface.groups`), overriding the name's ARKit region. */
  group?: string;
  /** A combination (corrective) target: the targets whose weights' product drives it (`extras.blendface.combinations`). */
  drivers?: string[];
  /** An example expression for personalisation: the approximate weights of the targets it shows (`extras.blendface.examples`; empty: not known). */
  example?: Record<string, number>;
}

export { parseShapeName } from './inbetweens';

/** How a rig is built (head options, and how it is drawn). */
export interface RigModelOptions extends HeadOptions {
  /** Draw from the core's morphed positions instead of GPU morph targets (default false). */
  morphOnCpu?: boolean;
}

export class RigModel {
  /** Targets whose deltas are all zero (they move nothing), by name. */
  readonly empty: Set<string>;
  /** Every morph mesh's bind-pose vertices, concatenated in binding order (x y z per core vertex). */
  neutral = new Float32Array(0);
  /** The node(s) that carry the head pose (see `find-head.ts`). */
  readonly head: HeadRig;
  private bones: { mesh: THREE.Mesh; first: number }[] = [];
  /** 1 for each core vertex that some target moves, and how many there are. */
  private moving = new Uint8Array(0);
  private movingCount = 0;
  private boneCount = 0;

  private constructor(
    readonly root: THREE.Object3D,
    readonly label: string,
    readonly targets: RigTargetInfo[],
    readonly bindings: MorphBinding[],
    readonly core: CoreRig,
    empty: Set<string>,
    head: HeadRig,
  ) {
    this.empty = empty;
    this.head = head;
  }

  get names() { return this.targets.map((t) => t.name); }
  get meshes() { return this.bindings.map((b) => b.mesh); }
  /** Whether any morph mesh is skinned. */
  get skinned() { return this.bindings.some((b) => (b.mesh as THREE.SkinnedMesh).isSkinnedMesh); }

  /**
   * Finds the morph meshes under `root` and builds the core rig: each mesh's bind-pose vertices and
   * deltas, skinned by its bones (a mesh without a skin by its node's matrix), so the core's
   * positions are the drawn ones in root space. Throws when there are no morph targets.
   */
  static fromObject(root: THREE.Object3D, label: string, options: RigModelOptions = {}): RigModel {
    root.updateMatrixWorld(true);
    const meshes: THREE.Mesh[] = [];
    root.traverse((o) => {
      const m = o as THREE.Mesh;
      if (m.isMesh && m.geometry?.morphAttributes?.position?.length) meshes.push(m);
    });
    if (!meshes.length) throw new Error('this file has no morph targets (blendshapes), so there is nothing to pose (Auto-rig… gives a head the 52 ARKit targets)');
    for (const m of meshes) {
      const e = m.matrixWorld.elements;
      if (!e.every(Number.isFinite) || Math.abs(m.matrixWorld.determinant()) < 1e-30) throw new Error(`its mesh "${m.name || 'unnamed'}" is scaled to nothing or has a broken transform`);
      if (!m.geometry.attributes.position?.count) throw new Error(`its mesh "${m.name || 'unnamed'}" has no vertices`);
    }

    // shape names in first-seen order, grouped into targets
    const namesOf = new Map(meshes.map((m) => [m, meshShapeNames(m)]));
    const shapeNames: string[] = [];
    const seen = new Set<string>();
    for (const names of namesOf.values()) {
      for (const n of names) if (!seen.has(n)) { seen.add(n); shapeNames.push(n); }
    }
    const ranges = rangesFrom(meshes);
    const extras = editExtrasFrom(meshes);
    const groups = groupShapes(shapeNames);
    const names = new Set(groups.map((g) => g.name));
    const targets: RigTargetInfo[] = groups.map((g) => {
      const t: RigTargetInfo = { name: g.name, knots: g.knots, lo: ranges[g.name]?.[0] ?? 0, hi: ranges[g.name]?.[1] ?? 1 };
      if (extras.groups[g.name]) t.group = extras.groups[g.name];
      const d = extras.combinations[g.name];
      if (d && d.length >= 2 && d.every((n) => names.has(n) && n !== g.name && !extras.combinations[n])) t.drivers = d;
      const ex = extras.examples[g.name];
      if (ex && !t.drivers) t.example = Object.fromEntries(Object.entries(ex).filter(([n]) => names.has(n) && n !== g.name));
      return t;
    });
    const shapeOrder = groups.flatMap((g) => g.shapeIdx.map((i) => shapeNames[i]));
    const shapeIndex = new Map(shapeOrder.map((s, i) => [s, i]));

    // concatenate meshes into the core in their own (bind-pose) space; the skin maps them to root space
    let total = 0;
    const bindings: MorphBinding[] = meshes.map((mesh) => {
      const b: MorphBinding = { mesh, offset: total, influence: new Int32Array(shapeOrder.length).fill(-1) };
      total += mesh.geometry.attributes.position.count;
      namesOf.get(mesh)!.forEach((n, i) => { b.influence[shapeIndex.get(n)!] = i; });
      return b;
    });
    const neutral = new Float32Array(total * 3);
    const deltas = shapeOrder.map(() => new Float32Array(total * 3));
    const moving = new Uint8Array(total);
    for (const b of bindings) {
      const g = b.mesh.geometry;
      const pos = g.attributes.position;
      for (let i = 0; i < pos.count; i++) {
        const o = (b.offset + i) * 3;
        neutral[o] = pos.getX(i); neutral[o + 1] = pos.getY(i); neutral[o + 2] = pos.getZ(i);
      }
      const relative = g.morphTargetsRelative;
      deltas.forEach((d, s) => {
        const j = b.influence[s];
        if (j < 0) return;
        const attr = g.morphAttributes.position![j];
        for (let i = 0; i < attr.count; i++) {
          const o = (b.offset + i) * 3;
          const x = attr.getX(i) - (relative ? 0 : pos.getX(i));
          const y = attr.getY(i) - (relative ? 0 : pos.getY(i));
          const z = attr.getZ(i) - (relative ? 0 : pos.getZ(i));
          d[o] = x; d[o + 1] = y; d[o + 2] = z;
          if (x !== 0 || y !== 0 || z !== 0) moving[b.offset + i] = 1;
        }
      });
    }
    // numbers a file can hold but no rig can be drawn from
    const bad = (a: Float32Array) => { for (let i = 0; i < a.length; i++) if (!(Math.abs(a[i]) <= 1e15)) return true; return false; };
    if (bad(neutral)) throw new Error('its vertex positions hold numbers that are not finite or absurdly large (the file is damaged)');
    deltas.forEach((d, s) => { if (bad(d)) throw new Error(`its target "${shapeOrder[s].slice(0, 60)}" holds numbers that are not finite or absurdly large (the file is damaged)`); });
    // a target is empty when none of its shapes moves any vertex
    const emptyShape = emptyShapes(meshes);
    const empty = new Set(groups.filter((g) => g.shapeIdx.every((i) => emptyShape.has(shapeNames[i]))).map((g) => g.name));
    let k = 0;
    const indexOf = new Map(targets.map((t, i) => [t.name, i]));
    const coreTargets: CoreTarget[] = targets.map((t) => ({ name: t.name, lo: t.lo, hi: t.hi, shapes: t.knots.map((knot) => ({ knot, delta: deltas[k++] })), drivers: t.drivers?.map((n) => indexOf.get(n)!) }));
    const core = CoreRig.create(neutral, coreTargets);
    let head: HeadRig;
    try {
      head = new HeadRig(root, findHead(root, meshes), options);
    } catch (e) {
      core.dispose();
      throw e;
    }
    const model = new RigModel(root, label, targets, bindings, core, empty, head);
    model.neutral = neutral;
    if (options.morphOnCpu) model.drawWithoutMorphTargets();
    model.moving = moving;
    model.movingCount = moving.reduce((a, b) => a + b, 0);
    try {
      model.setUpSkin();
    } catch (e) {
      core.dispose();
      throw new Error(`its skeleton cannot be used (${/not finite/.test((e as Error).message) ? 'a bone has a broken transform' : 'its joints or weights are damaged'})`);
    }
    return model;
  }

  /** One bone table for all meshes: a skinned mesh's joints, or one entry for a plain mesh's node. */
  private setUpSkin() {
    const nv = this.core.vertexCount;
    const joints = new Uint32Array(nv * 4), weights = new Float32Array(nv * 4);
    let next = 0;
    for (const b of this.bindings) {
      const m = b.mesh as THREE.SkinnedMesh;
      const n = m.geometry.attributes.position.count;
      const si = m.geometry.attributes.skinIndex, sw = m.geometry.attributes.skinWeight;
      if (m.isSkinnedMesh && m.skeleton && si && sw) {
        const count = m.skeleton.bones.length;
        for (let i = 0; i < n; i++) {
          const o = (b.offset + i) * 4;
          for (let c = 0; c < 4; c++) {
            const w = c < sw.itemSize ? sw.getComponent(i, c) : 0;
            const j = c < si.itemSize ? si.getComponent(i, c) : 0;
            if (w > 0 && j < count) { joints[o + c] = next + j; weights[o + c] = w; }
          }
        }
        this.bones.push({ mesh: m, first: next });
        next += count;
      } else {
        for (let i = 0; i < n; i++) { joints[(b.offset + i) * 4] = next; weights[(b.offset + i) * 4] = 1; }
        this.bones.push({ mesh: m, first: next });
        next += 1;
      }
    }
    this.boneCount = next;
    this.core.setSkin(joints, weights, next);
    this.syncSkeleton();
  }

  /**
   * Copies the scene's current bone and node matrices into the core (call after the root's
   * matrices were updated, e.g. after the head moved), so pins, drags and evaluation see the mesh
   * as it is drawn.
   */
  syncSkeleton() {
    const rootInv = new THREE.Matrix4().copy(this.root.matrixWorld).invert();
    const out = this.core.bones;
    const m4 = new THREE.Matrix4(), pre = new THREE.Matrix4();
    const write = (slot: number, m: THREE.Matrix4) => {
      const e = m.elements, o = slot * 12;
      out[o] = e[0]; out[o + 1] = e[4]; out[o + 2] = e[8]; out[o + 3] = e[12];
      out[o + 4] = e[1]; out[o + 5] = e[5]; out[o + 6] = e[9]; out[o + 7] = e[13];
      out[o + 8] = e[2]; out[o + 9] = e[6]; out[o + 10] = e[10]; out[o + 11] = e[14];
    };
    for (const { mesh, first } of this.bones) {
      const sm = mesh as THREE.SkinnedMesh;
      pre.multiplyMatrices(rootInv, mesh.matrixWorld);
      if (sm.isSkinnedMesh && sm.skeleton && sm.geometry.attributes.skinIndex) {
        // three.js: bindMatrixInverse · Σ w (bone.matrixWorld · boneInverse) · bindMatrix, then the mesh's matrixWorld
        pre.multiply(sm.bindMatrixInverse);
        const bones = sm.skeleton.bones, inv = sm.skeleton.boneInverses;
        for (let j = 0; j < bones.length; j++) {
          m4.multiplyMatrices(bones[j] ? bones[j].matrixWorld : sm.matrixWorld, inv[j]).premultiply(pre).multiply(sm.bindMatrix);
          write(first + j, m4);
        }
      } else write(first, pre);
    }
    this.core.bonesChanged();
  }

  /** Puts the head pose on the head node(s) and brings the core's skin up to date. */
  setHeadPose(q: ArrayLike<number>, t: ArrayLike<number>) {
    this.head.apply(q, t);
    this.root.updateMatrixWorld(true);
    this.syncSkeleton();
  }

  /**
   * The root-space box of the face as drawn: the vertices the targets move (when there are a few
   * dozen of them), else every vertex of the morph meshes.
   */
  faceBox(out = new THREE.Box3()): THREE.Box3 {
    const p = this.core.evaluated();
    const n = p.length / 3;
    const all = this.movingCount < Math.min(32, n);
    out.makeEmpty();
    const v = new THREE.Vector3();
    for (let i = 0; i < n; i++) if (all || this.moving[i]) out.expandByPoint(v.set(p[i * 3], p[i * 3 + 1], p[i * 3 + 2]));
    return out;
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
    // no call into the core when the coefficients already follow these weights (after a drag)
    this.core.setWeights(weights);
    if (this.cpuMorph) { this.drawMorphed(); return; }
    const c = this.core.coefficients;
    for (const b of this.bindings) {
      const inf = b.mesh.morphTargetInfluences!;
      for (let s = 0; s < c.length; s++) if (b.influence[s] >= 0) inf[b.influence[s]] = c[s];
    }
  }

  /** Whether the meshes are drawn from the core's morphed positions instead of GPU morph targets. */
  get morphOnCpu(): boolean { return this.cpuMorph; }
  private cpuMorph = false;
  /** The core's coefficients version the CPU-morphed meshes show. */
  private drawnVersion = -1;

  /**
   * Draws the rig without GPU morph targets (for rigs with more targets on a mesh than the GPU's
   * uniforms allow): the meshes lose their morph attributes and get plain float positions, which
   * `apply` fills with the core's morph (in bind-pose space, so skinning still runs on the GPU),
   * normals recomputed.
   */
  private drawWithoutMorphTargets() {
    this.cpuMorph = true;
    const p = this.core.morphed();
    this.drawnVersion = this.core.coefficientsVersion;
    for (const b of this.bindings) {
      const g = b.mesh.geometry;
      const n = g.attributes.position.count;
      g.morphAttributes = {};
      g.setAttribute('position', new THREE.Float32BufferAttribute(p.slice(b.offset * 3, (b.offset + n) * 3), 3));
      g.deleteAttribute('normal');
      g.computeVertexNormals();
    }
  }

  private drawMorphed() {
    if (this.drawnVersion === this.core.coefficientsVersion) return;
    const p = this.core.morphed();
    this.drawnVersion = this.core.coefficientsVersion;
    for (const b of this.bindings) {
      const g = b.mesh.geometry;
      const attr = g.attributes.position as THREE.BufferAttribute;
      (attr.array as Float32Array).set(p.subarray(b.offset * 3, (b.offset + attr.count) * 3));
      attr.needsUpdate = true;
      g.computeVertexNormals();
      g.computeBoundingSphere();
    }
  }

  /** Number of bone matrices the core skins with. */
  get skinBones() { return this.boneCount; }

  dispose() {
    this.head.reset();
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

/**
 * The editor's per-target extras in `extras.blendface`: region groups (name → group), combination
 * targets (name → driver names) and personalisation examples (name → approximate weights by
 * target name). Entries of the wrong type are left out.
 */
function editExtrasFrom(meshes: THREE.Mesh[]): { groups: Record<string, string>; combinations: Record<string, string[]>; examples: Record<string, Record<string, number>> } {
  const out = { groups: {} as Record<string, string>, combinations: {} as Record<string, string[]>, examples: {} as Record<string, Record<string, number>> };
  for (const m of meshes) {
    const b = m.userData?.blendface as { groups?: unknown; combinations?: unknown; examples?: unknown } | undefined;
    if (!b || typeof b !== 'object') continue;
    if (b.groups && typeof b.groups === 'object') for (const [n, g] of Object.entries(b.groups)) if (typeof g === 'string' && g) out.groups[n] = g.slice(0, 40);
    if (b.combinations && typeof b.combinations === 'object') for (const [n, d] of Object.entries(b.combinations)) if (Array.isArray(d) && d.every((x) => typeof x === 'string')) out.combinations[n] = d as string[];
    if (b.examples && typeof b.examples === 'object') {
      for (const [n, w] of Object.entries(b.examples)) {
        if (!w || typeof w !== 'object' || Array.isArray(w)) continue;
        out.examples[n] = <Record<string, number>>Object.fromEntries(Object.entries(w).filter(([, x]) => typeof x === 'number' && Number.isFinite(x) && Math.abs(x) <= MAX_RANGE));
      }
    }
    return out;
  }
  return out;
}

/** Largest weight magnitude a declared range may reach (beyond it a range is taken as damaged). */
export const MAX_RANGE = 100;

/** Per-target weight ranges declared in `extras.blendface.ranges` (name → [lo, hi]); ranges that are not finite, not ordered or beyond ±MAX_RANGE are left out (the target gets [0, 1]). */
function rangesFrom(meshes: THREE.Mesh[]): Record<string, [number, number]> {
  for (const m of meshes) {
    const r = (m.userData?.blendface as { ranges?: Record<string, unknown> } | undefined)?.ranges;
    if (!r || typeof r !== 'object') continue;
    const out: Record<string, [number, number]> = {};
    for (const [name, v] of Object.entries(r)) {
      if (!Array.isArray(v) || v.length !== 2) continue;
      const [lo, hi] = v as unknown[];
      if (typeof lo === 'number' && typeof hi === 'number' && Number.isFinite(lo) && Number.isFinite(hi) && lo < hi && Math.abs(lo) <= MAX_RANGE && Math.abs(hi) <= MAX_RANGE) out[name] = [lo, hi];
    }
    return out;
  }
  return {};
}
