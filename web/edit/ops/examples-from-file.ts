/**
 * Examples from a file: expressions of the rig's own meshes made elsewhere (a sculpt, a scan
 * registered to the rig, a pose exported from another tool) added as example targets for
 * personalisation (ops/personalise-from-examples.ts). A file mesh counts when it has the same
 * vertex count as one of the rig's meshes (same name first), or as a run of them one after another
 * (a glTF mesh's primitives, as tools that merge them write it), and its vertices are in the same
 * order: its own positions, when they differ from the rig's neutral, are one example named after
 * the file; each of its morph targets is one more, named after it. Morph targets named like one of
 * the rig's targets (or their in-betweens) are left out (*Transfer from rig* copies those).
 * Weights are not known ({}): personalise finds them, or type them in. OBJ files are read by their
 * `v` lines, in order.
 *
 * @example
 * const r = examplesFromScene(model, readTargets(model), gltf.scene, 'smile.glb');
 * r.added; // ['smile', 'frown']
 */
import type * as THREE from 'three';
import { parseShapeName, type RigModel } from '../../rig/rig-model';
import { EditError, uniqueName, type EditTarget } from '../rig-targets';
import { positionsOf } from '../write-targets';
import { ownTargets } from '../../rigging/head-mesh';

export interface FileExamples { targets: EditTarget[]; added: string[]; skipped: string[] }

/** A file's mesh as the examples read it: its name, bind-pose positions, and relative morph targets by name. */
interface FileMesh { name: string; positions: ArrayLike<number>; morphs: [string, ArrayLike<number>][] }

/** Examples from the meshes of a loaded glTF/GLB scene (see the file comment). */
export function examplesFromScene(model: RigModel, targets: EditTarget[], scene: THREE.Object3D, label: string): FileExamples {
  const meshes: FileMesh[] = [];
  scene.traverse((o) => {
    const m = o as THREE.Mesh;
    if (m.isMesh) meshes.push({ name: m.name, positions: positionsOf(m.geometry), morphs: [...ownTargets(m)] });
  });
  return examplesFrom(model, targets, meshes, label);
}

/** Examples from an OBJ file's vertices (`v x y z` lines, in order): one example, the file's shape. */
export function examplesFromObj(model: RigModel, targets: EditTarget[], text: string, label: string): FileExamples {
  const p: number[] = [];
  for (const line of text.split('\n')) {
    if (!line.startsWith('v ')) continue;
    const [x, y, z] = line.slice(2).trim().split(/\s+/).map(Number);
    if (![x, y, z].every(Number.isFinite)) throw new EditError(`"${label}" has a vertex that is not three numbers: "${line.trim().slice(0, 60)}"`);
    p.push(x, y, z);
  }
  if (!p.length) throw new EditError(`"${label}" has no vertices (v lines)`);
  return examplesFrom(model, targets, [{ name: '', positions: p, morphs: [] }], label);
}

function examplesFrom(model: RigModel, targets: EditTarget[], meshes: FileMesh[], label: string): FileExamples {
  const nv = model.core.vertexCount, neutral = model.neutral;
  const taken = new Set<number>();
  // each file mesh onto the rig mesh with its vertex count (the same name first)
  const pairs = meshes.flatMap((f) => {
    const count = f.positions.length / 3;
    const fits = model.bindings.map((b, i) => [b, i] as const).filter(([b, i]) => !taken.has(i) && b.mesh.geometry.attributes.position.count === count);
    const hit = fits.find(([b]) => b.mesh.name === f.name) ?? fits[0];
    if (hit) { taken.add(hit[1]); return [{ f, offset: hit[0].offset }]; }
    const run = meshRun(model, count, taken);
    if (!run) return [];
    run.forEach((i) => taken.add(i));
    return [{ f, offset: model.bindings[run[0]].offset }];
  });
  if (!pairs.length) {
    const counts = meshes.map((m) => m.positions.length / 3).join(', ');
    const rig = model.bindings.map((b) => b.mesh.geometry.attributes.position.count).join(', ');
    throw new EditError(`no mesh of "${label}" has the vertices of one of this rig's meshes (it has ${counts}; the rig ${rig}): examples must be the rig's own meshes, vertex for vertex`);
  }
  const shapes = new Map<string, Float32Array>();
  const at = (name: string) => { let d = shapes.get(name); if (!d) shapes.set(name, (d = new Float32Array(nv * 3))); return d; };
  const base = label.replace(/\.(glb|gltf|obj)$/i, '');
  const rigNames = new Set(targets.map((t) => t.name));
  const skipped = new Set<string>();
  for (const { f, offset } of pairs) {
    const n = f.positions.length;
    // the mesh's own shape (beyond a float's rounding of the neutral)
    let moved = false;
    for (let i = 0; i < n; i++) if (Math.abs(f.positions[i] - neutral[offset * 3 + i]) > 1e-6 * (1 + Math.abs(neutral[offset * 3 + i]))) { moved = true; break; }
    if (moved) { const d = at(base); for (let i = 0; i < n; i++) d[offset * 3 + i] = f.positions[i] - neutral[offset * 3 + i]; }
    for (const [name, m] of f.morphs) {
      if (rigNames.has(parseShapeName(name)[0])) { skipped.add(name); continue; }
      const d = at(name);
      for (let i = 0; i < n; i++) d[offset * 3 + i] = m[i];
    }
  }
  const out = [...targets], added: string[] = [];
  for (const [name, delta] of shapes) {
    if (!delta.some((x) => x !== 0)) { skipped.add(name); continue; }
    const n = uniqueName(out, name.trim().slice(0, 100) || 'example');
    out.push({ name: n, lo: 0, hi: 1, example: {}, shapes: [{ knot: 1, delta }] });
    added.push(n);
  }
  if (!added.length) throw new EditError(`"${label}" has no shape that differs from this rig's${skipped.size ? ` (left out: ${[...skipped].slice(0, 5).join(', ')}, named like this rig's targets or still)` : ''}`);
  return { targets: out, added, skipped: [...skipped] };
}

/** Consecutive rig meshes (indices, none taken) whose vertices add up to `count`, or null. */
function meshRun(model: RigModel, count: number, taken: Set<number>): number[] | null {
  const b = model.bindings;
  for (let i = 0; i < b.length; i++) {
    let sum = 0;
    for (let j = i; j < b.length && !taken.has(j); j++) {
      sum += b[j].mesh.geometry.attributes.position.count;
      if (sum === count && j > i) return Array.from({ length: j - i + 1 }, (_, k) => i + k);
      if (sum > count) break;
    }
  }
  return null;
}
