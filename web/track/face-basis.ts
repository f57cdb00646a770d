/**
 * The tracking model: the built-in canonical face's 468 landmark vertices plus its two pupil
 * centres (landmarks 468 and 469: the eye around mesh landmark 33, then the eye around 263, as the
 * attention model reports its irises), and the linear delta of each of its 52 ARKit targets there
 * (the full-weight shape; jawOpen's arc enters linearised; eyeLook* move the pupils only), read
 * from the built-in rig's GLB. Weighted landmarks: lips, eyes, brows and pupils
 * count 10× the rest; depth rows ¼ (the network's z is noisy), pupil depth not at all.
 */
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type * as THREE from 'three';
import type { FaceFitBasis } from '../core';
import { parseShapeName } from '../rig/rig-model';
import * as L from '../rig/default-face/landmarks';

/** Landmarks of the fit: 468 mesh points + 2 pupils. */
export const FIT_LANDMARKS = 470;
/** Where the attention model's iris centres are in its 478 landmarks (eye around 33, eye around 263). */
export const IRIS_CENTRES = [468, 473];
const GAZE = /^eyeLook/;
/** Targets the landmarks cannot see (no tongue landmarks): held at 0 by the fit. */
export const UNTRACKED = /^tongueOut/;

/** The basis with the gaze targets held at 0 too, for landmarks without irises (the plain mesh model). */
export function withoutGaze(b: FaceFitBasis): FaceFitBasis {
  return { ...b, hi: Float32Array.from(b.names, (n, k) => (GAZE.test(n) ? 0 : b.hi[k])) };
}

interface Source { mesh: THREE.Mesh; ids: number[] }

/** The centroid of `ids` in `mesh`, at rest (`morph` < 0) or displaced by morph target `morph`. */
function centroid({ mesh, ids }: Source, morph = -1): [number, number, number] {
  const attr = morph < 0 ? mesh.geometry.attributes.position : mesh.geometry.morphAttributes.position![morph];
  const c: [number, number, number] = [0, 0, 0];
  for (const i of ids) { c[0] += attr.getX(i); c[1] += attr.getY(i); c[2] += attr.getZ(i); }
  return [c[0] / ids.length, c[1] / ids.length, c[2] / ids.length];
}

export function faceBasisFromGltf(gltf: GLTF, options: { iris?: boolean } = {}): FaceFitBasis {
  let skin: THREE.Mesh | null = null, parts: THREE.Mesh | null = null;
  gltf.scene.traverse((o) => {
    const m = o as THREE.Mesh;
    if (!m.isMesh || !m.morphTargetDictionary) return;
    if (!skin && m.geometry.attributes.position.count >= 468) skin = m;
    else if (!parts && m.geometry.attributes.color) parts = m;
  });
  if (!skin) throw new Error('the tracking rig has no face mesh');
  const mesh = skin as THREE.Mesh;
  const pos = mesh.geometry.attributes.position;
  // the pupils: the parts primitive's near-black vertices, split by side; the first pupil is the one
  // on mesh landmark 33's side
  const pupils: Source[] = [];
  if (parts) {
    const p = parts as THREE.Mesh, col = p.geometry.attributes.color, pp = p.geometry.attributes.position;
    const side33 = Math.sign(pos.getX(33));
    const a: number[] = [], b: number[] = [];
    for (let i = 0; i < col.count; i++) if (col.getX(i) < 0.1 && col.getY(i) < 0.1 && col.getZ(i) < 0.1) (Math.sign(pp.getX(i)) === side33 ? a : b).push(i);
    if (a.length && b.length) pupils.push({ mesh: p, ids: a }, { mesh: p, ids: b });
  }
  const n = FIT_LANDMARKS;
  const neutral = new Float32Array(n * 3);
  for (let i = 0; i < 468; i++) neutral.set([pos.getX(i), pos.getY(i), pos.getZ(i)], i * 3);
  pupils.forEach((s, e) => neutral.set(centroid(s), (468 + e) * 3));
  const dict = mesh.morphTargetDictionary!;
  const names = Object.keys(dict).filter((nm) => parseShapeName(nm)[1] === 1);
  const basis = new Float32Array(names.length * n * 3);
  names.forEach((nm, k) => {
    const attr = mesh.geometry.morphAttributes.position![dict[nm]];
    // gaze is read from the pupils alone: the lids follow the gaze a little in the rig, but on the
    // network's lids that would be taken for blinks
    if (!GAZE.test(nm)) for (let i = 0; i < 468; i++) basis.set([attr.getX(i), attr.getY(i), attr.getZ(i)], (k * n + i) * 3);
    pupils.forEach((s, e) => {
      const j = s.mesh.morphTargetDictionary![nm];
      if (j !== undefined) basis.set(centroid(s, j), (k * n + 468 + e) * 3);
    });
  });
  const lo = new Float32Array(names.length);
  const hi = Float32Array.from(names, (nm) => (UNTRACKED.test(nm) ? 0 : 1));
  const b = { neutral, basis, names, lo, hi };
  return options.iris === false || pupils.length < 2 ? withoutGaze(b) : b;
}

/**
 * Weight of each row of the fit (3 per landmark, `FIT_LANDMARKS`): the expressive contours (lips,
 * eyes, brows) and the pupils `contour`× (default 10) the rest, depth rows `depth`× (default ¼),
 * pupil depth 0 (the network gives an iris no depth of its own); pupils 0 without irises.
 */
export function landmarkWeights(contour = 10, o: { iris?: boolean; depth?: number } = {}): Float32Array {
  const lw = new Float32Array(FIT_LANDMARKS).fill(1);
  for (const i of ([...L.LIPS_OUTER_UPPER, ...L.LIPS_OUTER_LOWER, ...L.LIPS_INNER_UPPER, ...L.LIPS_INNER_LOWER, ...L.LEFT_EYE_UPPER, ...L.LEFT_EYE_LOWER, ...L.RIGHT_EYE_UPPER, ...L.RIGHT_EYE_LOWER, ...L.LEFT_BROW_UPPER, ...L.LEFT_BROW_LOWER, 70, 63, 105, 66, 107, 46, 53, 52, 65, 55])) lw[i] = contour;
  lw[468] = lw[469] = o.iris === false ? 0 : contour;
  const depth = o.depth ?? 0.25;
  const w = new Float32Array(FIT_LANDMARKS * 3);
  for (let i = 0; i < FIT_LANDMARKS; i++) w.set([lw[i], lw[i], i >= 468 ? 0 : lw[i] * depth], i * 3);
  return w;
}
