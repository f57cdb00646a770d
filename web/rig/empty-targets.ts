/**
 * Morph targets that move nothing: every delta zero on every mesh that has them (some exporters
 * ship the 52 ARKit names with most of them empty). Works on three.js meshes, relative
 * (`morphTargetsRelative`, as GLTFLoader makes them) or absolute morph attributes.
 *
 * @example
 * emptyShapes([mesh]);   // Set { 'jawOpen', 'mouthRollLower', … } on a VRoid face
 */
import type * as THREE from 'three';
import { meshShapeNames } from './rig-model';

/** The shape names (morph target names) that no vertex of any of `meshes` moves in. */
export function emptyShapes(meshes: THREE.Mesh[]): Set<string> {
  const moves = new Map<string, boolean>();
  for (const m of meshes) {
    const g = m.geometry;
    const targets = g.morphAttributes.position ?? [];
    const pos = g.attributes.position;
    meshShapeNames(m).forEach((name, j) => {
      if (moves.get(name)) return;
      const a = targets[j];
      let any = false;
      for (let i = 0; a && i < a.count && !any; i++) {
        const x = a.getX(i) - (g.morphTargetsRelative ? 0 : pos.getX(i));
        const y = a.getY(i) - (g.morphTargetsRelative ? 0 : pos.getY(i));
        const z = a.getZ(i) - (g.morphTargetsRelative ? 0 : pos.getZ(i));
        any = x !== 0 || y !== 0 || z !== 0;
      }
      moves.set(name, any);
    });
  }
  return new Set([...moves].filter(([, m]) => !m).map(([n]) => n));
}
