/**
 * The tracking model: the built-in canonical face's 468 landmark vertices and the linear delta of
 * each of its 52 ARKit targets there (the full-weight shape; jawOpen's arc enters linearised),
 * read from the built-in rig's GLB. Weighted landmarks: lips, eyes and brows count 10× the rest.
 */
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type * as THREE from 'three';
import type { FaceFitBasis } from '../core';
import { parseShapeName } from '../rig/rig-model';
import * as L from '../rig/default-face/landmarks';

/** Targets the 468 landmarks cannot see (no iris, no tongue): held at 0 by the fit. */
export const UNTRACKED = /^(eyeLook|tongueOut)/;

export function faceBasisFromGltf(gltf: GLTF): FaceFitBasis {
  let skin: THREE.Mesh | null = null;
  gltf.scene.traverse((o) => { const m = o as THREE.Mesh; if (!skin && m.isMesh && m.geometry.attributes.position.count >= 468 && m.morphTargetDictionary) skin = m; });
  if (!skin) throw new Error('the tracking rig has no face mesh');
  const mesh = skin as THREE.Mesh;
  const pos = mesh.geometry.attributes.position;
  const neutral = new Float32Array(468 * 3);
  for (let i = 0; i < 468; i++) neutral.set([pos.getX(i), pos.getY(i), pos.getZ(i)], i * 3);
  const dict = mesh.morphTargetDictionary!;
  const names = Object.keys(dict).filter((n) => parseShapeName(n)[1] === 1);
  const basis = new Float32Array(names.length * 468 * 3);
  names.forEach((n, k) => {
    const attr = mesh.geometry.morphAttributes.position![dict[n]];
    for (let i = 0; i < 468; i++) basis.set([attr.getX(i), attr.getY(i), attr.getZ(i)], (k * 468 + i) * 3);
  });
  const lo = new Float32Array(names.length);
  const hi = Float32Array.from(names, (n) => (UNTRACKED.test(n) ? 0 : 1));
  return { neutral, basis, names, lo, hi };
}

/** Per-landmark weights: the expressive contours (lips, eyes, brows) `contour`× (default 10). */
export function landmarkWeights(contour = 10): Float32Array {
  const w = new Float32Array(468).fill(1);
  for (const i of ([...L.LIPS_OUTER_UPPER, ...L.LIPS_OUTER_LOWER, ...L.LIPS_INNER_UPPER, ...L.LIPS_INNER_LOWER, ...L.LEFT_EYE_UPPER, ...L.LEFT_EYE_LOWER, ...L.RIGHT_EYE_UPPER, ...L.RIGHT_EYE_LOWER, ...L.LEFT_BROW_UPPER, ...L.LEFT_BROW_LOWER, 70, 63, 105, 66, 107, 46, 53, 52, 65, 55])) w[i] = contour;
  return w;
}
