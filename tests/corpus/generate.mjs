// The bad-input corpus: files made at test time from the shared samples and the built-in face, each a
// way real files go wrong (truncated downloads, flipped bytes, lying headers, broken references,
// non-finite numbers, absurd sizes, hostile names) or a way CSV takes do. Used by the e2e corpus
// spec and by `npm run bench` (corpus.cases, corpus.failures). Deterministic: seeded flips.
//
//   import { corpus } from '../../tests/corpus/generate.mjs';
//   for (const c of await corpus()) { c.name; c.input; c.files; }   // input: 'rig' | 'csv'
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { Document, NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { DATA, ROOT } from '../support/fixtures.mjs';
import { seededRandom } from '../support/random.mjs';

const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
const file = (name, buffer) => ({ name, mimeType: 'application/octet-stream', buffer: Buffer.from(buffer) });


/** Splits a GLB into its JSON and BIN chunks. */
function unpackGlb(bytes) {
  const v = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const jsonLen = v.getUint32(12, true);
  const json = JSON.parse(Buffer.from(bytes.subarray(20, 20 + jsonLen)).toString('utf8'));
  const binStart = 20 + jsonLen;
  const bin = binStart + 8 <= bytes.length ? bytes.subarray(binStart + 8, binStart + 8 + v.getUint32(binStart, true)) : new Uint8Array(0);
  return { json, bin: new Uint8Array(bin) };
}

/** Packs JSON and BIN chunks into a GLB (padded as the spec says). */
export function packGlb(json, bin = new Uint8Array(0)) {
  const pad = (b, fill) => { const n = (4 - (b.length % 4)) % 4; return Buffer.concat([Buffer.from(b), Buffer.alloc(n, fill)]); };
  const j = pad(Buffer.from(JSON.stringify(json)), 0x20), b = pad(bin, 0);
  const total = 12 + 8 + j.length + (b.length ? 8 + b.length : 0);
  const head = Buffer.alloc(12);
  head.writeUInt32LE(0x46546c67, 0); head.writeUInt32LE(2, 4); head.writeUInt32LE(total, 8);
  const jh = Buffer.alloc(8); jh.writeUInt32LE(j.length, 0); jh.writeUInt32LE(0x4e4f534a, 4);
  const parts = [head, jh, j];
  if (b.length) { const bh = Buffer.alloc(8); bh.writeUInt32LE(b.length, 0); bh.writeUInt32LE(0x004e4942, 4); parts.push(bh, b); }
  return Buffer.concat(parts);
}

/** A tiny morph rig made from scratch: `targets` targets on a `n`-vertex strip. */
async function tinyRig(targets, n = 3, names = null) {
  const doc = new Document();
  const buf = doc.createBuffer();
  const pos = new Float32Array(n * 3).map((_, i) => (i % 3 === 0 ? i / 3 : i % 3 === 1 ? (i % 2) : 0));
  const prim = doc.createPrimitive().setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(pos).setBuffer(buf));
  for (let t = 0; t < targets; t++) {
    const d = new Float32Array(n * 3);
    d[1] = 0.01 * (t + 1);
    prim.addTarget(doc.createPrimitiveTarget().setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(d).setBuffer(buf)));
  }
  const mesh = doc.createMesh('tiny').addPrimitive(prim).setWeights(new Array(targets).fill(0)).setExtras({ targetNames: names ?? Array.from({ length: targets }, (_, i) => `t${i}`) });
  doc.createScene().addChild(doc.createNode('tiny').setMesh(mesh));
  return io.writeBinary(doc);
}

/** Every rig case: GLB byte-level, glTF JSON-level, .gltf references, numbers, sizes, names. */
async function rigCases() {
  const cases = [];
  const add = (name, files) => cases.push({ name, input: 'rig', files: Array.isArray(files) ? files : [files] });
  const face = readFileSync(join(ROOT, 'public/generated/canonical-face.glb'));
  const cube = await io.writeBinary(await io.read(join(DATA, 'rigs/khronos/AnimatedMorphCube/AnimatedMorphCube.gltf')));
  const stress = await io.writeBinary(await io.read(join(DATA, 'rigs/khronos/MorphStressTest/MorphStressTest.gltf')));
  const rpm = readFileSync(join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb'));
  const bases = [['face', new Uint8Array(face)], ['cube', cube], ['stress', stress]];

  // truncated downloads
  for (const [b, bytes] of bases) for (const f of [0, 0.001, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999]) add(`${b} truncated to ${f}`, file(`${b}-cut.glb`, bytes.subarray(0, Math.floor(bytes.length * f))));
  add('avatar truncated to 0.6', file('rpm-cut.glb', rpm.subarray(0, Math.floor(rpm.length * 0.6))));
  // flipped bytes in the JSON and the BIN chunk
  for (const [b, bytes] of [...bases, ['avatar', new Uint8Array(rpm)]]) {
    const jsonLen = new DataView(bytes.buffer, bytes.byteOffset).getUint32(12, true);
    for (let seed = 1; seed <= (b === 'avatar' ? 4 : 12); seed++) {
      const r = seededRandom(seed * 7919 + b.length);
      const json = Uint8Array.from(bytes);
      for (let k = 0; k < 1 + (seed % 4); k++) json[20 + Math.floor(r() * jsonLen)] ^= 1 << Math.floor(r() * 8);
      add(`${b} JSON byte flips #${seed}`, file(`${b}-jflip.glb`, json));
      const bin = Uint8Array.from(bytes);
      for (let k = 0; k < 4 * seed; k++) bin[28 + jsonLen + Math.floor(r() * (bytes.length - 28 - jsonLen))] ^= 0xff;
      add(`${b} BIN byte flips #${seed}`, file(`${b}-bflip.glb`, bin));
    }
  }
  // lying headers
  const header = (name, fn) => { const b = Buffer.from(face); fn(new DataView(b.buffer, b.byteOffset)); add(name, file('face-header.glb', b)); };
  header('wrong magic', (v) => v.setUint32(0, 0x12345678, true));
  header('version 1', (v) => v.setUint32(4, 1, true));
  header('version 3', (v) => v.setUint32(4, 3, true));
  header('total length larger than the file', (v) => v.setUint32(8, face.length * 2, true));
  header('total length smaller than the file', (v) => v.setUint32(8, 100, true));
  header('JSON chunk longer than the file', (v) => v.setUint32(12, face.length * 4, true));
  header('JSON chunk length 0', (v) => v.setUint32(12, 0, true));
  header('JSON chunk of the wrong type', (v) => v.setUint32(16, 0x004e4942, true));
  header('BIN chunk length past the end', (v) => { const j = v.getUint32(12, true); v.setUint32(20 + j, 0x7fffffff, true); });
  add('empty file', file('empty.glb', new Uint8Array(0)));
  add('11 bytes', file('short.glb', Buffer.from('glTF\u0002\u0000\u0000\u0000\u000b\u0000\u0000')));
  add('a PNG named .glb', file('image.glb', readFileSync(join(DATA, 'images/astronaut.png')).subarray(0, 4096)));
  add('text named .glb', file('text.glb', Buffer.from('this is not a model\n'.repeat(50))));
  add('a ZIP named .glb', file('zip.glb', Buffer.from([0x50, 0x4b, 0x03, 0x04, ...new Array(200).fill(0)])));

  // JSON-level mutations of the face and the cube
  for (const [b, bytes] of [['face', new Uint8Array(face)], ['cube', cube]]) {
    const mut = (name, fn) => {
      const { json, bin } = unpackGlb(bytes);
      const out = fn(json, bin) ?? bin;
      add(`${b}: ${name}`, file(`${b}-mut.glb`, packGlb(json, out)));
    };
    const posAcc = (j) => j.meshes[0].primitives[0].attributes.POSITION;
    const tgtAcc = (j) => j.meshes[0].primitives[0].targets[0].POSITION;
    mut('huge accessor count', (j) => { j.accessors[posAcc(j)].count = 2 ** 31; });
    mut('accessor count 1e9 on a target', (j) => { j.accessors[tgtAcc(j)].count = 1e9; });
    mut('negative count', (j) => { j.accessors[posAcc(j)].count = -5; });
    mut('count 0 (no vertices)', (j) => { for (const p of j.meshes[0].primitives) { j.accessors[p.attributes.POSITION].count = 0; for (const t of p.targets ?? []) if (t.POSITION !== undefined) j.accessors[t.POSITION].count = 0; delete p.indices; } });
    mut('byteOffset past the buffer', (j) => { const a = j.accessors[posAcc(j)]; if (a.bufferView !== undefined) j.bufferViews[a.bufferView].byteOffset = 1e8; });
    mut('accessor byteOffset past its view', (j) => { j.accessors[posAcc(j)].byteOffset = 1e7; });
    mut('bufferView byteLength past the buffer', (j) => { for (const v of j.bufferViews) v.byteLength = v.byteLength * 100 + 1000; });
    mut('bufferView pointing at buffer 7', (j) => { j.bufferViews[0].buffer = 7; });
    mut('buffer byteLength 0', (j) => { j.buffers[0].byteLength = 0; });
    mut('invalid componentType', (j) => { j.accessors[posAcc(j)].componentType = 9999; });
    mut('componentType UNSIGNED_BYTE for positions', (j) => { j.accessors[posAcc(j)].componentType = 5121; });
    mut('type MAT4 for positions', (j) => { j.accessors[posAcc(j)].type = 'MAT4'; });
    mut('type as a number', (j) => { j.accessors[posAcc(j)].type = 3; });
    mut('POSITION accessor index out of range', (j) => { j.meshes[0].primitives[0].attributes.POSITION = 9999; });
    mut('target accessor index out of range', (j) => { j.meshes[0].primitives[0].targets[0].POSITION = 9999; });
    mut('target accessor -1', (j) => { j.meshes[0].primitives[0].targets[0].POSITION = -1; });
    mut('accessors missing', (j) => { delete j.accessors; });
    mut('bufferViews missing', (j) => { delete j.bufferViews; });
    mut('buffers missing', (j) => { delete j.buffers; });
    mut('meshes missing', (j) => { delete j.meshes; });
    mut('nodes missing', (j) => { delete j.nodes; });
    mut('scene index out of range', (j) => { j.scene = 42; });
    mut('scenes empty', (j) => { j.scenes = []; delete j.scene; });
    mut('node mesh index out of range', (j) => { for (const n of j.nodes) if (n.mesh !== undefined) n.mesh = 500; });
    mut('node is its own child', (j) => { j.nodes[0].children = [0]; });
    mut('two nodes children of each other', (j) => { j.nodes.push({ name: 'b', children: [0] }); j.nodes[0].children = [j.nodes.length - 1]; });
    mut('node child out of range', (j) => { j.nodes[0].children = [77]; });
    mut('node matrix with NaN', (j) => { j.nodes[0].matrix = [NaN, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]; delete j.nodes[0].translation; delete j.nodes[0].rotation; delete j.nodes[0].scale; });
    mut('node scale 0', (j) => { j.nodes[0].scale = [0, 0, 0]; });
    mut('node scale 1e30', (j) => { j.nodes[0].scale = [1e30, 1e30, 1e30]; });
    mut('node rotation not unit', (j) => { j.nodes[0].rotation = [5, 5, 5, 5]; });
    mut('node translation strings', (j) => { j.nodes[0].translation = ['a', 'b', 'c']; });
    mut('primitives with mismatched target counts', (j) => { const ps = j.meshes[0].primitives; if (ps.length > 1) ps[1].targets = (ps[1].targets ?? []).slice(0, 1); else ps[0].targets = ps[0].targets.slice(0, 1); });
    mut('second primitive without targets', (j) => { const ps = j.meshes[0].primitives; ps.push({ ...ps[0], targets: undefined }); });
    mut('mesh.weights longer than the targets', (j) => { j.meshes[0].weights = new Array(500).fill(0.5); });
    mut('mesh.weights with NaN and strings', (j) => { j.meshes[0].weights = j.meshes[0].primitives[0].targets.map((_, i) => (i % 2 ? 'x' : null)); });
    mut('mesh.weights 1e38', (j) => { j.meshes[0].weights = j.meshes[0].primitives[0].targets.map(() => 1e38); });
    mut('targetNames shorter than the targets', (j) => { j.meshes[0].extras = { targetNames: ['only one'] }; });
    mut('targetNames numbers and nulls', (j) => { j.meshes[0].extras = { targetNames: j.meshes[0].primitives[0].targets.map((_, i) => (i % 3 === 0 ? null : i % 3 === 1 ? 42 : { x: 1 })) }; });
    mut('targetNames all the same', (j) => { j.meshes[0].extras = { targetNames: j.meshes[0].primitives[0].targets.map(() => 'same') }; });
    mut('targetNames with HTML', (j) => { j.meshes[0].extras = { targetNames: j.meshes[0].primitives[0].targets.map((_, i) => `<img src=x onerror="window.__pwned=${i}"><b>t${i}</b>`) }; });
    mut('mesh name with HTML', (j) => { j.meshes[0].name = '<script>window.__pwned=1</script>'; j.nodes[0].name = '<img src=x onerror="window.__pwned=2">'; });
    mut('targetNames 10 kB long', (j) => { j.meshes[0].extras = { targetNames: j.meshes[0].primitives[0].targets.map((_, i) => `${'x'.repeat(10000)}${i}`) }; });
    mut('in-between knots garbage', (j) => { j.meshes[0].extras = { ...(j.meshes[0].extras ?? {}), blendface: { inbetweens: { jawOpen: ['a', NaN, -1] }, ranges: { jawOpen: [5, -5] } } }; });
    mut('weight ranges ±3e38', (j) => { const names = j.meshes[0].extras?.targetNames ?? []; j.meshes[0].extras = { ...(j.meshes[0].extras ?? {}), blendface: { ranges: Object.fromEntries(names.map((n) => [n, [-3e38, 3e38]])) } }; });
    mut('weight ranges NaN', (j) => { const names = j.meshes[0].extras?.targetNames ?? []; j.meshes[0].extras = { ...(j.meshes[0].extras ?? {}), blendface: { ranges: Object.fromEntries(names.map((n) => [n, [null, 'x']])) } }; });
    mut('sparse indices out of range', (j) => { const a = j.accessors[tgtAcc(j)]; j.buffers[0].byteLength += 16; a.sparse = { count: 2, indices: { bufferView: j.bufferViews.push({ buffer: 0, byteOffset: j.buffers[0].byteLength - 16, byteLength: 8 }) - 1, componentType: 5125 }, values: { bufferView: j.bufferViews.push({ buffer: 0, byteOffset: j.buffers[0].byteLength - 8, byteLength: 8 }) - 1 } }; }, );
    mut('sparse count 1e9', (j) => { const a = j.accessors[tgtAcc(j)]; if (a.sparse) a.sparse.count = 1e9; else a.sparse = { count: 1e9, indices: { bufferView: 0, componentType: 5125 }, values: { bufferView: 0 } }; });
    mut('sparse indices componentType FLOAT', (j) => { const a = j.accessors[tgtAcc(j)]; a.sparse = { count: 1, indices: { bufferView: 0, componentType: 5126 }, values: { bufferView: 0 } }; });
    mut('indices out of range', (j) => { const p = j.meshes[0].primitives[0]; if (p.indices !== undefined) j.accessors[p.indices].max = [1e9]; else p.indices = 9999; });
    mut('material index out of range', (j) => { j.meshes[0].primitives[0].material = 300; });
    mut('texture source out of range', (j) => { j.textures = [{ source: 50 }]; j.materials = [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }]; j.meshes[0].primitives[0].material = 0; });
    mut('image with a broken data: URI', (j) => { j.images = [{ uri: 'data:image/png;base64,@@@not base64@@@' }]; j.textures = [{ source: 0 }]; j.materials = [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }]; j.meshes[0].primitives[0].material = 0; });
    mut('image at another origin', (j) => { j.images = [{ uri: 'http://127.0.0.3:9/skin.png' }]; j.textures = [{ source: 0 }]; j.materials = [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }]; j.meshes[0].primitives[0].material = 0; });
    mut('image that is not an image', (j, bin) => { const off = bin.length; j.bufferViews.push({ buffer: 0, byteOffset: off, byteLength: 64 }); j.buffers[0].byteLength = off + 64; j.images = [{ bufferView: j.bufferViews.length - 1, mimeType: 'image/png' }]; j.textures = [{ source: 0 }]; j.materials = [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }]; j.meshes[0].primitives[0].material = 0; return Buffer.concat([Buffer.from(bin), Buffer.alloc(64, 7)]); });
    mut('extension required that nobody knows', (j) => { j.extensionsUsed = ['EXT_nobody_knows']; j.extensionsRequired = ['EXT_nobody_knows']; });
    mut('Draco declared on a primitive with garbage', (j) => { j.extensionsUsed = ['KHR_draco_mesh_compression']; j.meshes[0].primitives[0].extensions = { KHR_draco_mesh_compression: { bufferView: 0, attributes: { POSITION: 0 } } }; });
    mut('meshopt declared with garbage', (j) => { j.extensionsUsed = ['EXT_meshopt_compression']; j.bufferViews[0].extensions = { EXT_meshopt_compression: { buffer: 0, byteLength: 100, byteStride: 12, count: 1000, mode: 'ATTRIBUTES' } }; });
    mut('skin with joints that do not exist', (j) => { j.skins = [{ joints: [500, 501] }]; j.nodes[0].skin = 0; });
    mut('skin with inverseBindMatrices out of range', (j) => { j.nodes.push({ name: 'bone' }); j.skins = [{ joints: [j.nodes.length - 1], inverseBindMatrices: 999 }]; j.nodes[0].skin = 0; });
    mut('animation sampler out of range', (j) => { j.animations = [{ channels: [{ sampler: 5, target: { node: 0, path: 'weights' } }], samplers: [] }]; });
    mut('animation with NaN times', (j, bin) => { const off = bin.length; j.bufferViews.push({ buffer: 0, byteOffset: off, byteLength: 8 }); j.buffers[0].byteLength = off + 8; j.accessors.push({ bufferView: j.bufferViews.length - 1, componentType: 5126, count: 2, type: 'SCALAR' }); const t = j.accessors.length - 1; j.animations = [{ channels: [{ sampler: 0, target: { node: 0, path: 'rotation' } }], samplers: [{ input: t, output: t }] }]; const b = Buffer.alloc(8); b.writeFloatLE(NaN, 0); b.writeFloatLE(Infinity, 4); return Buffer.concat([Buffer.from(bin), b]); });
    mut('animation targeting a missing node', (j) => { j.animations = [{ channels: [{ sampler: 0, target: { node: 900, path: 'weights' } }], samplers: [{ input: 0, output: 0 }] }]; });
    mut('JSON extras 1 MB deep-ish', (j) => { let o = {}; const root = o; for (let i = 0; i < 200; i++) { o.x = {}; o = o.x; } j.extras = root; });
    mut('asset missing', (j) => { delete j.asset; });
    mut('asset version 1.0', (j) => { j.asset = { version: '1.0' }; });
    mut('asset version 3.0', (j) => { j.asset = { version: '3.0' }; });
    // numbers in the BIN chunk
    const poke = (name, accessor, values) => mut(name, (j, bin) => {
      const a = j.accessors[accessor(j)];
      if (a.bufferView === undefined) return bin;
      const v = j.bufferViews[a.bufferView];
      const out = Buffer.from(bin);
      const at = (v.byteOffset ?? 0) + (a.byteOffset ?? 0);
      values.forEach((x, k) => { if (at + k * 4 + 4 <= out.length) out.writeFloatLE(x, at + k * 4); });
      return out;
    });
    poke('NaN in positions', posAcc, [NaN, NaN, NaN]);
    poke('Infinity in positions', posAcc, [Infinity, -Infinity, 0]);
    poke('1e38 in positions', posAcc, [1e38, -1e38, 1e38]);
    poke('NaN in a target delta', tgtAcc, [NaN, 0, NaN]);
    poke('Infinity in a target delta', tgtAcc, [Infinity, 0, 0]);
    poke('3e38 in a target delta', tgtAcc, [3e38, 3e38, -3e38]);
  }
  // sizes
  add('0 targets (a plain mesh)', file('plain.glb', await tinyRig(0)));
  add('1 target on 3 vertices', file('one.glb', await tinyRig(1)));
  add('10,000 targets', file('ten-thousand.glb', await tinyRig(10000)));
  add('2,000 targets', file('two-thousand.glb', await tinyRig(2000)));
  add('500 targets', file('five-hundred.glb', await tinyRig(500)));
  add('target names with HTML and quotes', file('names.glb', await tinyRig(3, 3, ['<b>bold</b>', '"; alert(1); "', '\u202eevil'])));
  add('target names empty strings', file('empty-names.glb', await tinyRig(3, 3, ['', '', ''])));

  // .gltf with its files
  const cubeDir = join(DATA, 'rigs/khronos/AnimatedMorphCube');
  const cubeFiles = readdirSync(cubeDir).filter((f) => !f.endsWith('.md')).map((f) => file(f, readFileSync(join(cubeDir, f))));
  const cubeJson = JSON.parse(cubeFiles.find((f) => f.name.endsWith('.gltf')).buffer.toString('utf8'));
  const withJson = (name, fn, others = cubeFiles.filter((f) => !f.name.endsWith('.gltf'))) => { const j = structuredClone(cubeJson); fn(j); add(name, [file('cube.gltf', Buffer.from(JSON.stringify(j))), ...others]); };
  add('.gltf alone (its .bin missing)', [cubeFiles.find((f) => f.name.endsWith('.gltf'))]);
  add('.gltf with a short .bin', [cubeFiles.find((f) => f.name.endsWith('.gltf')), ...cubeFiles.filter((f) => f.name.endsWith('.bin')).map((f) => file(f.name, f.buffer.subarray(0, 100)))]);
  add('.gltf with an empty .bin', [cubeFiles.find((f) => f.name.endsWith('.gltf')), ...cubeFiles.filter((f) => f.name.endsWith('.bin')).map((f) => file(f.name, new Uint8Array(0)))]);
  add('.bin alone', cubeFiles.filter((f) => f.name.endsWith('.bin')));
  add('.gltf that is not JSON', [file('cube.gltf', Buffer.from('{"asset": {"version": "2.0"}, "meshes": [')), ...cubeFiles.filter((f) => !f.name.endsWith('.gltf'))]);
  add('.gltf in UTF-16', [file('cube.gltf', Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(JSON.stringify(cubeJson), 'utf16le')])), ...cubeFiles.filter((f) => !f.name.endsWith('.gltf'))]);
  add('.gltf with a BOM', [file('cube.gltf', Buffer.concat([Buffer.from([0xef, 0xbb, 0xbf]), Buffer.from(JSON.stringify(cubeJson))])), ...cubeFiles.filter((f) => !f.name.endsWith('.gltf'))]);
  withJson('.gltf buffer at another origin', (j) => { j.buffers[0].uri = 'http://127.0.0.3:9/cube.bin'; });
  withJson('.gltf buffer at a file: URL', (j) => { j.buffers[0].uri = 'file:///etc/passwd'; });
  withJson('.gltf buffer in a parent folder', (j) => { j.buffers[0].uri = '../../secret.bin'; });
  withJson('.gltf buffer as a broken data: URI', (j) => { j.buffers[0].uri = 'data:application/octet-stream;base64,###'; });
  withJson('.gltf buffer as a data: URI of the wrong length', (j) => { j.buffers[0].uri = 'data:application/octet-stream;base64,AAAA'; });
  withJson('.gltf buffer as a javascript: URI', (j) => { j.buffers[0].uri = 'javascript:alert(1)'; });
  withJson('.gltf image at another origin', (j) => { j.images = [{ uri: 'https://127.0.0.3:9/t.png' }]; j.textures = [{ source: 0 }]; j.materials = [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }]; j.meshes[0].primitives[0].material = 0; });
  withJson('.gltf image missing', (j) => { j.images = [{ uri: 'missing.png' }]; j.textures = [{ source: 0 }]; j.materials = [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }]; j.meshes[0].primitives[0].material = 0; });
  withJson('.gltf image given as garbage bytes', (j) => { j.images = [{ uri: 'bad.png' }]; j.textures = [{ source: 0 }]; j.materials = [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }]; j.meshes[0].primitives[0].material = 0; }, [...cubeFiles.filter((f) => !f.name.endsWith('.gltf')), file('bad.png', Buffer.alloc(300, 9))]);
  withJson('.gltf with no meshes', (j) => { j.meshes = []; j.nodes = [{}]; });
  withJson('.gltf with an empty scene', (j) => { j.scenes = [{ nodes: [] }]; });
  return cases;
}

const LLF = ['EyeBlinkLeft', 'JawOpen', 'MouthSmileLeft'];
/** Every CSV case: encodings, separators, shapes, numbers, timecodes, sizes. */
function csvCases() {
  const cases = [];
  const add = (name, text, fileName = 'take.csv') => cases.push({ name, input: 'csv', files: [file(fileName, typeof text === 'string' ? Buffer.from(text) : text)] });
  const real = readFileSync(join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv'), 'utf8');
  const lines = real.trim().split('\n');
  const row = (t, vals) => `${t},61,${vals.join(',')}`;
  const head = `Timecode,BlendShapeCount,${LLF.join(',')}`;
  const tc = (f) => `00:00:${String(Math.floor(f / 60)).padStart(2, '0')}:${String(f % 60).padStart(2, '0')}.000`;
  const body = (n, fn) => Array.from({ length: n }, (_, f) => row(tc(f), fn(f))).join('\n');
  add('empty', '');
  add('only spaces and newlines', '   \n\n  \n');
  add('header only', `${head}\n`);
  add('binary garbage', Buffer.from(Array.from({ length: 4000 }, (_, i) => (i * 7919) % 256)));
  add('a PNG named .csv', readFileSync(join(DATA, 'images/astronaut.png')).subarray(0, 8000));
  add('no ARKit columns', 'a,b,c\n1,2,3\n4,5,6\n');
  add('NaN values', `${head}\n${body(10, () => ['NaN', 'nan', 'NaN'])}`);
  add('1e30 values', `${head}\n${body(10, () => ['1e30', '-1e30', '0'])}`);
  add('1e39 values (Infinity as float)', `${head}\n${body(10, (f) => [f === 3 ? '1e39' : '0.5', '0.2', '0.1'])}`);
  add('Infinity text', `${head}\n${body(10, () => ['Infinity', '-Infinity', '0'])}`);
  add('values as words', `${head}\n${body(10, () => ['half', 'none', 'x'])}`);
  add('negative values', `${head}\n${body(10, () => ['-0.5', '-1', '-2'])}`);
  add('duplicate columns', `Timecode,JawOpen,JawOpen,jawOpen\n${Array.from({ length: 10 }, (_, f) => `${tc(f)},0.1,0.9,0.5`).join('\n')}`);
  add('semicolon separated', `${head.replace(/,/g, ';')}\n${body(10, () => ['0.1', '0.2', '0.3']).replace(/,/g, ';')}`);
  add('tab separated', `${head.replace(/,/g, '\t')}\n${body(10, () => ['0.1', '0.2', '0.3']).replace(/,/g, '\t')}`);
  add('pipe separated', `${head.replace(/,/g, '|')}\n${body(10, () => ['0.1', '0.2', '0.3']).replace(/,/g, '|')}`);
  add('decimal commas with semicolons', `${head.replace(/,/g, ';')}\n${body(10, () => ['0,1', '0,2', '0,3']).replace(/,(?=\d\d:|61;)/g, ';')}`);
  add('UTF-16 LE with BOM', Buffer.concat([Buffer.from([0xff, 0xfe]), Buffer.from(lines.slice(0, 40).join('\n'), 'utf16le')]));
  add('UTF-16 BE with BOM', Buffer.concat([Buffer.from([0xfe, 0xff]), Buffer.from(lines.slice(0, 40).join('\n'), 'utf16le').swap16()]));
  add('UTF-8 BOM', `\uFEFF${lines.slice(0, 40).join('\n')}`);
  add('CRLF line ends', lines.slice(0, 40).join('\r\n'));
  add('CR-only line ends', lines.slice(0, 40).join('\r'));
  add('quoted cells', lines.slice(0, 40).map((l) => l.split(',').map((c) => `"${c}"`).join(',')).join('\n'));
  add('rows shorter than the header', [lines[0], ...lines.slice(1, 40).map((l) => l.split(',').slice(0, 10).join(','))].join('\n'));
  add('rows longer than the header', [lines[0], ...lines.slice(1, 40).map((l) => `${l},1,2,3`)].join('\n'));
  add('10,000 columns', `Timecode,${Array.from({ length: 10000 }, (_, i) => (i === 5 ? 'JawOpen' : `c${i}`)).join(',')}\n${Array.from({ length: 5 }, (_, f) => `${tc(f)},${Array.from({ length: 10000 }, () => '0.5').join(',')}`).join('\n')}`);
  add('one row with frame 99999', `${head}\n${body(10, () => ['0.1', '0.2', '0.3'])}\n${row('00:00:00:99999.000', ['0.5', '0.5', '0.5'])}`);
  add('one timecode of 999999999:00:00', `${head}\n${body(10, () => ['0.1', '0.2', '0.3'])}\n${row('999999999:00:00:00.000', ['0.5', '0.5', '0.5'])}`);
  add('times going backwards', `${head}\n${Array.from({ length: 10 }, (_, f) => row(tc(10 - f), ['0.1', '0.2', '0.3'])).join('\n')}`);
  add('all the same timecode', `${head}\n${Array.from({ length: 10 }, () => row(tc(3), ['0.1', '0.2', '0.3'])).join('\n')}`);
  add('timecodes as garbage', `${head}\n${Array.from({ length: 10 }, () => row('yesterday', ['0.1', '0.2', '0.3'])).join('\n')}`);
  add('seconds instead of timecodes', `Time,JawOpen\n${Array.from({ length: 30 }, (_, f) => `${f / 30},${f / 30}`).join('\n')}`);
  add('head angles with NaN', `${head},HeadYaw,HeadPitch,HeadRoll\n${Array.from({ length: 10 }, (_, f) => `${row(tc(f), ['0.1', '0.2', '0.3'])},NaN,0,1e30`).join('\n')}`);
  add('eye angles huge', `${head},LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll\n${Array.from({ length: 10 }, (_, f) => `${row(tc(f), ['0.1', '0.2', '0.3'])},1e30,0,0,-1e30,0,0`).join('\n')}`);
  add('HTML in a column name', `Timecode,<img src=x onerror="window.__pwned=9">,JawOpen\n${Array.from({ length: 10 }, (_, f) => `${tc(f)},1,0.5`).join('\n')}`);
  add('a 1 MB single line', `${head}${','.repeat(1_000_000)}`);
  add('100,000 rows', `${head}\n${body(100_000, (f) => [(f % 60) / 60, 0.5, 0.25].map(String))}`);
  add('1,000,000 rows', `Timecode,JawOpen\n${Array.from({ length: 1_000_000 }, (_, f) => `${String(Math.floor(f / 216000)).padStart(2, '0')}:${String(Math.floor(f / 3600) % 60).padStart(2, '0')}:${String(Math.floor(f / 60) % 60).padStart(2, '0')}:${String(f % 60).padStart(2, '0')}.000,${(f % 100) / 100}`).join('\n')}`);
  add('the real take truncated mid-row', real.slice(0, Math.floor(real.length * 0.37)));
  add('the real take with flipped bytes', (() => { const b = Buffer.from(real); const r = seededRandom(5); for (let k = 0; k < 200; k++) b[Math.floor(r() * b.length)] ^= 0x55; return b; })());
  add('a .txt that is a CSV', lines.slice(0, 30).join('\n'), 'take.txt');
  return cases;
}

/** The whole corpus (rig cases then CSV cases). */
export async function corpus() {
  return [...(await rigCases()), ...csvCases()];
}
