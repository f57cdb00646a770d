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

test('a rig with more targets on a mesh than the GPU can morph is drawn by morphing on the CPU, exactly', async () => {
  // 6,000 targets on one 60-vertex mesh: target t lifts vertex t mod 60 by 0.001 × (1 + t div 60)
  const T = 6000, N = 60;
  const doc = new Document();
  const buf = doc.createBuffer();
  const pos = Float32Array.from({ length: N * 3 }, (_, i) => (i % 3 === 0 ? Math.floor(i / 3) % 10 : i % 3 === 1 ? Math.floor(i / 30) : 0));
  const prim = doc.createPrimitive().setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(pos).setBuffer(buf));
  for (let t = 0; t < T; t++) {
    const d = new Float32Array(N * 3);
    d[(t % N) * 3 + 2] = 0.001 * (1 + Math.floor(t / N));
    // glTF-Transform writes extras.targetNames from the targets' own names
    prim.addTarget(doc.createPrimitiveTarget(`t${t}`).setAttribute('POSITION', doc.createAccessor().setType('VEC3').setArray(d).setBuffer(buf)));
  }
  const mesh = doc.createMesh('many').addPrimitive(prim).setWeights(new Array(T).fill(0));
  doc.createScene().addChild(doc.createNode('many').setMesh(mesh));
  await s.page.evaluate(() => window.blendface.clearMessage());
  await uploadBuffer('six-thousand.glb', await new NodeIO().writeBinary(doc));
  await waitLabel('six-thousand.glb');
  assert.match(await s.page.evaluate(() => window.blendface.message()), /6000 morph targets on one mesh.*drawn by morphing on the CPU/);
  const before = await s.page.evaluate(() => window.blendface.drawn('many'));
  await s.page.evaluate(() => { window.blendface.set('t5999', 1); window.blendface.set('t100', 0.5); });
  await s.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
  const after = await s.page.evaluate(() => window.blendface.drawn('many'));
  // vertex 59 rises by target 5999's 0.1, vertex 40 by half of target 100's 0.002; nothing else moves
  for (let v = 0; v < N; v++) {
    const want = v === 59 ? 0.1 : v === 40 ? 0.001 : 0;
    assert.ok(Math.abs(after[v * 3 + 2] - before[v * 3 + 2] - want) < 1e-6, `vertex ${v}: ${after[v * 3 + 2] - before[v * 3 + 2]} (want ${want})`);
  }
  assert.ok(await s.page.evaluate(() => window.blendface.compareWithThree()) < 1e-6);
  await upload(files(join(KHRONOS, 'AnimatedMorphCube')));
  await waitLabel('AnimatedMorphCube.gltf');
});

test('the built-in face drawn by CPU morphing matches GPU morph targets vertex for vertex', async () => {
  const face = readFileSync(join(ROOT, 'public/generated/canonical-face.glb'));
  const pose = { jawOpen: 1, eyeBlinkLeft: 1, mouthSmileRight: 0.6, browInnerUp: 0.5 };
  const drawnAt = async (name, cpu) => {
    await s.page.evaluate((on) => window.blendface.setMorphOnCpu(on), cpu);
    await uploadBuffer(name, face);
    await waitLabel(name);
    assert.equal(await s.page.evaluate(() => window.blendface.morphOnCpu()), cpu);
    await s.page.evaluate((w) => { for (const [n, v] of Object.entries(w)) window.blendface.set(n, v); window.blendface.renderNow(); }, pose);
    const meshes = (await s.page.evaluate(() => window.blendface.rig())).meshNames;
    await s.page.locator('#canvas').screenshot({ path: join(ROOT, `test-results/morph-${cpu ? 'cpu' : 'gpu'}.png`) });
    return s.page.evaluate((ms) => ms.map((m) => window.blendface.drawn(m)), meshes);
  };
  const gpu = await drawnAt('face-gpu.glb', false);
  const cpu = await drawnAt('face-cpu.glb', true);
  await s.page.evaluate(() => window.blendface.setMorphOnCpu(false));
  assert.equal(cpu.length, gpu.length);
  let worst = 0, moved = 0;
  gpu.forEach((g, m) => g.forEach((v, i) => { worst = Math.max(worst, Math.abs(v - cpu[m][i])); }));
  // the pose moves the face (so the comparison is not of two neutral faces)
  const neutral = await (async () => { await s.page.evaluate(() => window.blendface.setAll(window.blendface.names().map(() => 0))); return s.page.evaluate(() => window.blendface.drawn(window.blendface.rig().meshNames[0])); })();
  neutral.forEach((v, i) => { moved = Math.max(moved, Math.abs(v - cpu[0][i])); });
  console.log(`CPU vs GPU morphing: worst ${worst.toExponential(2)} (the pose moves vertices up to ${moved.toFixed(3)})`);
  assert.ok(moved > 0.01, `the pose moved the face by ${moved}`);
  assert.ok(worst < 1e-5, `CPU and GPU morphing differ by ${worst}`);
});

test('nothing left the origin while loading', () => {
  assert.deepEqual(s.offOrigin(), []);
});
