/**
 * Puts an auto-rig's shapes on the file's own meshes as three.js morph targets (relative deltas in
 * each mesh's bind space, morph normals on the head, `morphTargetDictionary` by shape name with
 * in-betweens as `name@knot`), so the scene loads as an ordinary rig and *Save rig* writes them.
 * The meshes' own targets under other names (a scan's expressions, visemes) are kept after them.
 *
 * @example
 * applyShapes(rig);                     // the transferred targets
 * applyShapes(rig, personalised);       // or other head displacements, one per template shape
 */
import * as THREE from 'three';
import { bindDeltas, headMesh, ownTargets, type HeadMesh } from './head-mesh';
import type { AutoRig } from './auto-rig';
import { normalDelta, positionsOf, triangles } from '../edit/write-targets';
import { vertexNormals } from '../rig/default-face/mesh-tools';

/** The new shapes, then the mesh's own ones under other names (kept as they were). */
function setTargets(mesh: THREE.Mesh, names: string[], deltas: Float32Array[], withNormals: boolean) {
  const g = mesh.geometry;
  const own = [...ownTargets(mesh)].filter(([n]) => !names.includes(n));
  const allNames = [...names, ...own.map(([n]) => n)], all = [...deltas, ...own.map(([, d]) => d)];
  g.morphAttributes.position = all.map((d, i) => { const a = new THREE.BufferAttribute(d, 3); a.name = allNames[i]; return a; });
  if (withNormals) {
    const base = positionsOf(g), tris = triangles(g), n0 = vertexNormals(base, tris);
    g.morphAttributes.normal = all.map((d, i) => { const a = new THREE.BufferAttribute(normalDelta(base, d, tris, n0), 3); a.name = allNames[i]; return a; });
  } else delete g.morphAttributes.normal;
  g.morphTargetsRelative = true;
  mesh.updateMorphTargets();
  mesh.morphTargetInfluences = new Array(allNames.length).fill(0);
}

/** Writes the shapes (default: the rig's transferred ones) onto the head and its eyes and teeth. */
export function applyShapes(rig: AutoRig, headDeltas: Float32Array[] = rig.deltas) {
  const names = rig.template.shapes.map((s) => s.name);
  const inbetweens: Record<string, number[]> = {};
  for (const t of rig.template.targets) if (t.knots.length > 1) inbetweens[t.name] = t.knots;
  const perShape = headDeltas.map((d) => bindDeltas(rig.head, d));
  rig.head.primitives.forEach((p, i) => {
    setTargets(p.mesh, names, perShape.map((s) => s[i]), !!p.mesh.geometry.attributes.normal);
    p.mesh.userData.blendface = { inbetweens, autoRig: true };
  });
  for (const part of rig.parts) {
    const own: HeadMesh = headMesh(part.mesh.parent ?? part.mesh, [part.mesh]);
    setTargets(part.mesh, names, part.deltas.map((d) => bindDeltas(own, d)[0]), false);
    part.mesh.userData.blendface = { inbetweens, autoRig: true };
  }
}

/** The meshes `applyShapes` wrote targets on. */
export function riggedMeshes(rig: AutoRig): THREE.Mesh[] {
  return [...rig.head.primitives.map((p) => p.mesh), ...rig.parts.map((p) => p.mesh)];
}
