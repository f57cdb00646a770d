/**
 * Puts an edited target list into the scene, the way GLTFLoader would have loaded it: each morph
 * mesh gets a new geometry (sharing every attribute it does not change) whose relative morph
 * attributes are the targets' shapes (`name`, in-betweens `name@knot`), morph normals where the
 * mesh had them, `morphTargetDictionary`, fresh `morphTargetInfluences` and `userData.blendface`
 * (ranges, groups, combination drivers, personalisation examples). Unchanged shapes keep their attributes as they are. A
 * shape goes on every primitive of a glTF mesh that has it or that it moves; the rig is then built
 * again from the scene (`RigModel.fromObject`).
 *
 * `snapshotRig` / `restoreRig` capture and put back what a write changes (for undo: geometries are
 * never modified in place, so a snapshot is a handful of references).
 *
 * @example
 * const before = snapshotRig(model);
 * writeTargets(model, renameTarget(readTargets(model), 'a', 'b'), groupOf);
 * restoreRig(before);            // undo
 */
import * as THREE from 'three';
import type { RigModel } from '../rig/rig-model';
import { shapeName } from '../rig/inbetweens';
import { vertexNormals } from '../rig/default-face/mesh-tools';
import type { EditTarget } from './rig-targets';

export interface RigSnapshot {
  meshes: { mesh: THREE.Mesh; geometry: THREE.BufferGeometry; dictionary: Record<string, number>; blendface: unknown }[];
}

export function snapshotRig(model: RigModel): RigSnapshot {
  return { meshes: model.bindings.map((b) => ({ mesh: b.mesh, geometry: b.mesh.geometry, dictionary: { ...(b.mesh.morphTargetDictionary ?? {}) }, blendface: b.mesh.userData.blendface })) };
}

/** Puts a snapshot's geometries, names and extras back (then build the rig again from the scene). */
export function restoreRig(snap: RigSnapshot) {
  for (const e of snap.meshes) {
    const old = e.mesh.geometry;
    e.mesh.geometry = e.geometry;
    e.mesh.morphTargetDictionary = { ...e.dictionary };
    e.mesh.morphTargetInfluences = new Array(e.geometry.morphAttributes.position?.length ?? 0).fill(0);
    e.mesh.userData.blendface = e.blendface;
    if (old !== e.geometry) old.dispose();
  }
}

/** A geometry sharing `g`'s attributes, index and groups, with its own morph attribute lists. */
export function shallowGeometry(g: THREE.BufferGeometry): THREE.BufferGeometry {
  const out = new THREE.BufferGeometry();
  for (const [name, attr] of Object.entries(g.attributes)) out.setAttribute(name, attr);
  if (g.index) out.setIndex(g.index);
  for (const gr of g.groups) out.addGroup(gr.start, gr.count, gr.materialIndex);
  out.morphTargetsRelative = true;
  out.name = g.name;
  out.userData = g.userData;
  out.boundingBox = g.boundingBox?.clone() ?? null;
  out.boundingSphere = g.boundingSphere?.clone() ?? null;
  return out;
}

/** A mesh's triangles (its index, or 0..n−1 for a non-indexed mesh). */
export function triangles(g: THREE.BufferGeometry): Uint32Array {
  if (g.index) return Uint32Array.from(g.index.array as ArrayLike<number>);
  return Uint32Array.from({ length: g.attributes.position.count - (g.attributes.position.count % 3) }, (_, i) => i);
}

/** The neutral positions of a geometry as a flat array. */
export function positionsOf(g: THREE.BufferGeometry): Float32Array {
  const p = g.attributes.position, out = new Float32Array(p.count * 3);
  for (let i = 0; i < p.count; i++) { out[i * 3] = p.getX(i); out[i * 3 + 1] = p.getY(i); out[i * 3 + 2] = p.getZ(i); }
  return out;
}

/** Morph normal delta of one shape on a mesh: normals of (neutral + delta) less the neutral's. */
export function normalDelta(base: Float32Array, delta: Float32Array, tris: Uint32Array, n0: Float32Array): Float32Array {
  const moved = new Float32Array(base.length);
  for (let k = 0; k < base.length; k++) moved[k] = base[k] + delta[k];
  const n1 = vertexNormals(moved, tris);
  for (let k = 0; k < n1.length; k++) n1[k] -= n0[k];
  return n1;
}

const nonZero = (a: Float32Array) => { for (let i = 0; i < a.length; i++) if (a[i] !== 0) return true; return false; };

/**
 * Writes `targets` into the scene of `model` (see the module comment). `groupOf` names the glTF
 * mesh a three.js mesh came from (its primitives share one target list).
 */
export function writeTargets(model: RigModel, targets: EditTarget[], groupOf: (mesh: THREE.Mesh) => string) {
  const shapes = targets.flatMap((t) => t.shapes.map((s) => ({ target: t, shape: s, name: shapeName(t.name, s.knot) })));
  const bindings = model.bindings;
  const slice = (d: Float32Array, bi: number) => {
    const b = bindings[bi], n = b.mesh.geometry.attributes.position.count;
    return d.length ? d.subarray(b.offset * 3, (b.offset + n) * 3) : new Float32Array(n * 3);
  };
  const reusable = (bi: number, from?: number) => from !== undefined && bindings[bi].influence[from] >= 0 && bindings[bi].mesh.geometry.morphTargetsRelative;
  // which glTF meshes carry each shape
  const groups = bindings.map((b) => groupOf(b.mesh));
  const largest = bindings.reduce((best, b, i) => (b.mesh.geometry.attributes.position.count > bindings[best].mesh.geometry.attributes.position.count ? i : best), 0);
  const carried = shapes.map(({ shape }) => {
    const set = new Set<string>();
    bindings.forEach((b, bi) => {
      if (shape.delta ? shape.delta.length > 0 && nonZero(slice(shape.delta, bi)) : shape.from !== undefined && b.influence[shape.from] >= 0) set.add(groups[bi]);
    });
    if (!set.size) set.add(groups[largest]);
    return set;
  });
  const ranges: Record<string, [number, number]> = {};
  const regionGroups: Record<string, string> = {};
  const combinations: Record<string, string[]> = {};
  const examples: Record<string, Record<string, number>> = {};
  const present = new Set(targets.map((t) => t.name));
  for (const t of targets) {
    if (t.example && !t.drivers) examples[t.name] = Object.fromEntries(Object.entries(t.example).filter(([n]) => present.has(n) && n !== t.name));
    if (t.lo !== 0 || t.hi !== 1) ranges[t.name] = [t.lo, t.hi];
    if (t.group) regionGroups[t.name] = t.group;
    if (t.drivers) combinations[t.name] = [...t.drivers];
  }
  bindings.forEach((b, bi) => {
    const g = b.mesh.geometry;
    const ng = shallowGeometry(g);
    const withNormals = !!g.morphAttributes.normal?.length && !!g.attributes.normal;
    const pos: THREE.BufferAttribute[] = [], nrm: THREE.BufferAttribute[] = [];
    const dict: Record<string, number> = {};
    let base: Float32Array | null = null, tris: Uint32Array | null = null, n0: Float32Array | null = null;
    shapes.forEach(({ shape, name }, s) => {
      if (!carried[s].has(groups[bi])) return;
      dict[name] = pos.length;
      const src = shape.delta ? undefined : shape.from;
      if (reusable(bi, src)) {
        const j = b.influence[src!];
        pos.push(g.morphAttributes.position![j] as THREE.BufferAttribute);
        if (withNormals) nrm.push(g.morphAttributes.normal![j] as THREE.BufferAttribute);
        return;
      }
      const d = shape.delta ? slice(shape.delta, bi).slice() : src !== undefined ? slice(model.core.shapeDelta(src), bi).slice() : new Float32Array(g.attributes.position.count * 3);
      pos.push(new THREE.Float32BufferAttribute(d, 3));
      if (withNormals) {
        base ??= positionsOf(g);
        tris ??= triangles(g);
        n0 ??= vertexNormals(base, tris);
        nrm.push(new THREE.Float32BufferAttribute(nonZero(d) ? normalDelta(base, d, tris, n0) : new Float32Array(d.length), 3));
      }
    });
    ng.morphAttributes.position = pos;
    if (withNormals) ng.morphAttributes.normal = nrm;
    const old = b.mesh.geometry;
    b.mesh.geometry = ng;
    b.mesh.morphTargetDictionary = dict;
    b.mesh.morphTargetInfluences = new Array(pos.length).fill(0);
    const prev = (b.mesh.userData.blendface ?? {}) as Record<string, unknown>;
    b.mesh.userData.blendface = { ...prev, ranges, groups: regionGroups, combinations, examples };
    old.dispose();
  });
}
