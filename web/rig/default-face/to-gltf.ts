/**
 * Writes the sculpted default face as a glTF document (glTF-Transform): one mesh "Face" with two
 * primitives (skin; eyes + mouth parts, each vertex's part in `_PART`) sharing the same morph targets, NORMAL deltas included,
 * `mesh.extras.targetNames` naming each morph target. In-between shapes are extra morph targets
 * named `<target>@<knot>` (e.g. `jawOpen@0.5`); Blendface's loader folds them back into their
 * target, other tools show them as ordinary targets.
 *
 * @example
 * const doc = defaultFaceDocument(sculptDefaultFace(canon));
 * const glb = await new NodeIO().writeBinary(doc);
 */
import { Document } from '@gltf-transform/core';
import { vertexNormals } from './mesh-tools';
import type { DefaultFace } from './sculpt';

import { shapeName } from '../inbetweens';
export { shapeName };

function normalDelta(base: Float32Array, delta: Float32Array, indices: Uint32Array, n0: Float32Array) {
  const moved = new Float32Array(base.length);
  for (let k = 0; k < base.length; k++) moved[k] = base[k] + delta[k];
  const n1 = vertexNormals(moved, indices);
  const d = new Float32Array(base.length);
  for (let k = 0; k < base.length; k++) d[k] = n1[k] - n0[k];
  return d;
}

export function defaultFaceDocument(face: DefaultFace): Document {
  const doc = new Document();
  doc.getRoot().getAsset().generator = 'Blendface default-face builder';
  const buffer = doc.createBuffer();
  const acc = (type: 'VEC3' | 'VEC2' | 'SCALAR', array: Float32Array | Uint32Array | Uint16Array) =>
    doc.createAccessor().setType(type).setArray(array).setBuffer(buffer);
  // morph deltas touch a region of the face: written as sparse accessors (a fraction of the bytes)
  const delta = (array: Float32Array) => acc('VEC3', array).setSparse(true);

  const skin = doc.createMaterial('Skin').setBaseColorFactor([0.72, 0.42, 0.31, 1]).setRoughnessFactor(0.62).setMetallicFactor(0);
  const inner = doc.createMaterial('Eyes and mouth').setBaseColorFactor([1, 1, 1, 1]).setRoughnessFactor(0.35).setMetallicFactor(0).setDoubleSided(true);

  const fn0 = vertexNormals(face.face.positions, face.face.indices);
  const pn0 = vertexNormals(face.parts.positions, face.parts.indices);
  const skinPrim = doc.createPrimitive()
    .setAttribute('POSITION', acc('VEC3', face.face.positions))
    .setAttribute('NORMAL', acc('VEC3', fn0))
    .setAttribute('TEXCOORD_0', acc('VEC2', face.face.uvs))
    .setAttribute('COLOR_0', acc('VEC3', face.face.colors))
    .setIndices(acc('SCALAR', Uint16Array.from(face.face.indices)))
    .setMaterial(skin);
  const partsPrim = doc.createPrimitive()
    .setAttribute('POSITION', acc('VEC3', face.parts.positions))
    .setAttribute('NORMAL', acc('VEC3', pn0))
    .setAttribute('COLOR_0', acc('VEC3', face.parts.colors))
    // which inner part each vertex belongs to (Part in parts.ts): auto-rig reads the eyes' and teeth's motion from it
    .setAttribute('_PART', acc('SCALAR', Float32Array.from(face.parts.part)))
    .setIndices(acc('SCALAR', Uint16Array.from(face.parts.indices)))
    .setMaterial(inner);

  const names: string[] = [];
  const inbetweens: Record<string, number[]> = {};
  for (const t of face.targets) {
    const knots = t.shapes.map((s) => s.knot);
    if (knots.length > 1) inbetweens[t.name] = knots;
    for (const s of t.shapes) {
      const name = shapeName(t.name, s.knot);
      names.push(name);
      skinPrim.addTarget(doc.createPrimitiveTarget(name)
        .setAttribute('POSITION', delta(s.face))
        .setAttribute('NORMAL', delta(normalDelta(face.face.positions, s.face, face.face.indices, fn0))));
      partsPrim.addTarget(doc.createPrimitiveTarget(name)
        .setAttribute('POSITION', delta(s.parts))
        .setAttribute('NORMAL', delta(normalDelta(face.parts.positions, s.parts, face.parts.indices, pn0))));
    }
  }
  const mesh = doc.createMesh('Face').addPrimitive(skinPrim).addPrimitive(partsPrim)
    .setWeights(new Array(names.length).fill(0))
    .setExtras({ targetNames: names, blendface: { inbetweens, units: 'cm', hinge: face.hinge, eyes: face.eyes } });
  // metres, as glTF expects: the face is modelled in centimetres
  const node = doc.createNode('Head').setMesh(mesh).setScale([0.01, 0.01, 0.01]);
  doc.createScene('Blendface default face').addChild(node);
  return doc;
}
