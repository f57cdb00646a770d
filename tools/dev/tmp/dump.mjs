import { NodeIO } from '@gltf-transform/core';
import fs from 'node:fs';
const doc = await new NodeIO().read('public/generated/canonical-face.glb');
const p = doc.getRoot().listMeshes()[0].listPrimitives()[0];
fs.writeFileSync('/tmp/tmpl.json', JSON.stringify({ pos: Array.from(p.getAttribute('POSITION').getArray()), tri: Array.from(p.getIndices().getArray()) }));
