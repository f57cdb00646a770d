import { bareHead, RPM } from '../../../tests/support/bare-head.mjs';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
const f = await bareHead(RPM, null, { rough: true });
const doc = await new NodeIO().registerExtensions(ALL_EXTENSIONS).read(f);
for (const m of doc.getRoot().listMeshes()) console.log(m.getName(), m.listPrimitives().map((p) => `${p.getAttribute('POSITION').getCount()}v/${p.getIndices().getCount() / 3}t`).join(' '));
console.log(f);
