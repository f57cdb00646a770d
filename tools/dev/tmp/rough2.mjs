import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
const doc = await new NodeIO().registerExtensions(ALL_EXTENSIONS).read('/work/shared/data/rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb');
const head = doc.getRoot().listMeshes().find((m) => /head/i.test(m.getName()));
const pos = head.listPrimitives()[0].getAttribute('POSITION');
let lo = [1e9, 1e9, 1e9], hi = [-1e9, -1e9, -1e9];
for (let i = 0; i < pos.getCount(); i++) pos.getElement(i, []).forEach((v, k) => { lo[k] = Math.min(lo[k], v); hi[k] = Math.max(hi[k], v); });
console.log(lo, hi);
