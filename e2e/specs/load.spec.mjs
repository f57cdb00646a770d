// Any glTF rig loads: every Khronos morph sample with its own target names and counts (from its
// JSON), a meshopt + quantized GLB, and broken files give a clear message and keep the current rig.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { Document, NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { meshopt, quantize } from '@gltf-transform/functions';
import { MeshoptEncoder, MeshoptDecoder } from 'meshoptimizer';
import { openStudio, DATA, ROOT } from '../harness.mjs';

const KHRONOS = join(DATA, 'rigs/khronos');
let s;
before(async () => { s = await openStudio(); });
after(async () => { await s.close(); });

const files = (dir) => readdirSync(dir).filter((f) => !/\.md$/i.test(f)).map((f) => join(dir, f));
const upload = (paths) => s.page.setInputFiles('#rig-file', paths);
const uploadBuffer = (name, buffer) => s.page.setInputFiles('#rig-file', { name, mimeType: 'application/octet-stream', buffer: Buffer.from(buffer) });
const waitLabel = (label) => s.page.waitForFunction((l) => window.blendface.rig()?.label === l, label);
const waitMessage = () => s.page.waitForFunction(() => window.blendface.message() !== '');

/** Expected target names of a sample, read from its glTF JSON the way any glTF tool would. */
function expectedTargets(gltfPath) {
  const j = JSON.parse(readFileSync(gltfPath, 'utf8'));
  const names = [];
  for (const m of j.meshes) {
    const count = Math.max(...m.primitives.map((p) => p.targets?.length ?? 0));
    const tn = m.extras?.targetNames;
    for (let i = 0; i < count; i++) {
      const n = tn?.[i] ?? `target ${i}`;
      if (count > 0 && !names.includes(n)) names.push(n);
    }
  }
  return { names, weights: j.meshes[0].weights ?? [] };
}

for (const sample of readdirSync(KHRONOS).sort()) {
  test(`Khronos ${sample} loads with its targets, and Wasm matches three.js`, async () => {
    const dir = join(KHRONOS, sample);
    const gltf = files(dir).find((f) => f.endsWith('.gltf'));
    const { names, weights } = expectedTargets(gltf);
    await upload(files(dir));
    await waitLabel(gltf.split('/').pop());
    const rig = await s.page.evaluate(() => window.blendface.rig());
    assert.deepEqual(rig.targets.map((t) => t.name), names);
    // the file's default weights are where the studio starts
    const w = await s.page.evaluate(() => window.blendface.weightArray());
    weights.forEach((v, i) => assert.ok(Math.abs(w[i] - v) < 1e-6, `weight ${i}`));
    for (let trial = 0; trial < 3; trial++) {
      const diff = await s.page.evaluate(() => {
        const b = window.blendface;
        b.setAll(b.names().map(() => Math.random()));
        return b.compareWithThree();
      });
      assert.ok(diff <= 1e-5, `max |Δ| = ${diff}`);
    }
    // no error; a sample with animations says they came in as takes (or asks, when it has several)
    assert.equal(await s.page.locator('#message[data-kind=error]').count(), 0);
    const animations = JSON.parse(readFileSync(gltf, 'utf8')).animations?.length ?? 0;
    const message = await s.page.evaluate(() => window.blendface.message());
    if (animations === 0) assert.equal(message, '');
    else if (animations === 1) assert.match(message, /Imported the animation/);
    else assert.match(message, new RegExp(`has ${animations} animations`));
  });
}

test('a meshopt-compressed, quantized GLB of the built-in face loads with its 52 targets', async () => {
  await MeshoptEncoder.ready;
  await MeshoptDecoder.ready;
  const io = new NodeIO().registerExtensions(ALL_EXTENSIONS).registerDependencies({ 'meshopt.encoder': MeshoptEncoder, 'meshopt.decoder': MeshoptDecoder });
  const doc = await io.read(join(ROOT, 'public/generated/canonical-face.glb'));
  await doc.transform(quantize(), meshopt({ encoder: MeshoptEncoder, level: 'medium' }));
  const used = doc.getRoot().listExtensionsUsed().map((e) => e.extensionName);
  assert.ok(used.includes('EXT_meshopt_compression') && used.includes('KHR_mesh_quantization'), used.join());
  await uploadBuffer('face-meshopt.glb', await io.writeBinary(doc));
  await waitLabel('face-meshopt.glb');
  const rig = await s.page.evaluate(() => window.blendface.rig());
  assert.equal(rig.targets.length, 52);
  assert.equal(await s.page.evaluate(() => window.blendface.message()), '');
});

test('a truncated GLB gets a message and the current rig stays', async () => {
  await upload(files(join(KHRONOS, 'AnimatedMorphCube')));
  await waitLabel('AnimatedMorphCube.gltf');
  const glb = readFileSync(join(ROOT, 'public/generated/canonical-face.glb'));
  await uploadBuffer('broken.glb', glb.subarray(0, Math.floor(glb.length / 2)));
  await waitMessage();
  assert.match(await s.page.evaluate(() => window.blendface.message()), /truncated/i);
  assert.equal((await s.page.evaluate(() => window.blendface.rig())).label, 'AnimatedMorphCube.gltf');
  assert.equal(await s.page.locator('#message[data-kind=error]').isVisible(), true);
});

test('a GLB with no morph targets gets a message and the current rig stays', async () => {
  const doc = new Document();
  const buf = doc.createBuffer();
  const prim = doc.createPrimitive().setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0])).setBuffer(buf));
  doc.createScene().addChild(doc.createNode('tri').setMesh(doc.createMesh('tri').addPrimitive(prim)));
  await uploadBuffer('static.glb', await new NodeIO().writeBinary(doc));
  await s.page.waitForFunction(() => /morph targets/.test(window.blendface.message()));
  assert.match(await s.page.evaluate(() => window.blendface.message()), /no morph targets.*AnimatedMorphCube\.gltf" is still loaded/);
  assert.equal((await s.page.evaluate(() => window.blendface.rig())).label, 'AnimatedMorphCube.gltf');
});

test('a .gltf without its .bin names the missing file', async () => {
  const gltf = join(KHRONOS, 'AnimatedMorphSphere/AnimatedMorphSphere.gltf');
  await upload([gltf]);
  await s.page.waitForFunction(() => /AnimatedMorphSphere\.bin/.test(window.blendface.message()));
  assert.equal((await s.page.evaluate(() => window.blendface.rig())).label, 'AnimatedMorphCube.gltf');
});

test('nothing left the origin while loading', () => {
  assert.deepEqual(s.offOrigin(), []);
});
