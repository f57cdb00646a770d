// The browser's protections: the studio is served with a content security policy that allows its
// own origin only (plus COOP/COEP), and a file the user opens cannot make it contact another host:
// a texture at another origin is ignored with a message, geometry elsewhere is refused. A second
// loopback address stands in for the other host and counts what reaches it.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { openStudio, URL_ } from '../harness.mjs';
import { FACE } from '../fixtures/characters.mjs';

let s, other, hits = 0, otherUrl;
before(async () => {
  other = createServer((req, res) => { hits++; res.writeHead(200, { 'Content-Type': 'image/png', 'Access-Control-Allow-Origin': '*' }); res.end(); });
  await new Promise((r) => other.listen(0, '127.0.0.2', r));
  otherUrl = `http://127.0.0.2:${other.address().port}`;
  s = await openStudio();
});
after(async () => { await s?.close(); other?.close(); });

// a 1×1 PNG
const PNG = Buffer.from('iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR4nGP4//8/AwAI/AL+hc2rNAAAAABJRU5ErkJggg==', 'base64');

/** The built-in face as a .gltf + .bin with a texture, its image URI then pointed at `imageUri` (and the buffer at `bufferUri`). */
async function texturedFace(imageUri, bufferUri = 'face.bin') {
  const io = new NodeIO().registerExtensions(ALL_EXTENSIONS);
  const doc = await io.read(FACE);
  const tex = doc.createTexture('skin').setImage(new Uint8Array(PNG)).setMimeType('image/png').setURI('skin.png');
  const mat = doc.createMaterial('skin').setBaseColorTexture(tex);
  for (const p of doc.getRoot().listMeshes()[0].listPrimitives()) p.setMaterial(mat);
  const { json, resources } = await io.writeJSON(doc);
  const bin = Object.entries(resources).find(([k]) => k.endsWith('.bin'));
  json.buffers[0].uri = bufferUri;
  json.images[0].uri = imageUri;
  return [{ name: 'face.gltf', mimeType: 'model/gltf+json', buffer: Buffer.from(JSON.stringify(json)) }, { name: 'face.bin', mimeType: 'application/octet-stream', buffer: Buffer.from(bin[1]) }];
}

test('the studio is served with a content security policy for its own origin, and cross-origin isolation', async () => {
  const res = await fetch(URL_);
  const csp = res.headers.get('content-security-policy') ?? '';
  for (const d of ["default-src 'self'", "script-src 'self' 'wasm-unsafe-eval'", "connect-src 'self' blob: data:", "img-src 'self' blob: data:", "worker-src 'self' blob:", "object-src 'none'"]) assert.ok(csp.includes(d), `${d} in ${csp}`);
  assert.doesNotMatch(csp, /\s'unsafe-eval'/, 'no string evaluation');
  assert.doesNotMatch(csp, /\s\*(\s|;|$)|https?:/, 'no wildcard or other host');
  assert.equal(res.headers.get('cross-origin-opener-policy'), 'same-origin');
  assert.equal(res.headers.get('cross-origin-embedder-policy'), 'require-corp');
  // the page itself cannot reach the other host either
  const blocked = await s.page.evaluate((u) => fetch(`${u}/probe`).then(() => 'fetched', (e) => `refused: ${e.message}`), otherUrl);
  assert.match(blocked, /refused/);
  assert.equal(hits, 0);
});

test('a texture at another origin is not fetched: the rig loads without it and the message says so', async () => {
  await s.page.setInputFiles('#rig-file', await texturedFace(`${otherUrl}/skin.png`));
  await s.page.waitForFunction(() => window.blendface.rig()?.label === 'face.gltf');
  await s.page.waitForFunction(() => /never fetches/.test(window.blendface.message()));
  const m = await s.page.evaluate(() => window.blendface.message());
  assert.ok(m.includes(`${otherUrl}/skin.png`), m);
  await s.page.waitForTimeout(300);
  assert.equal(hits, 0, 'nothing reached the other host');
  assert.deepEqual(s.offOrigin(), []);
});

test('geometry kept at another origin is refused with a message, and the rig stays', async () => {
  await s.page.setInputFiles('#rig-file', (await texturedFace('skin.png', `${otherUrl}/face.bin`)).slice(0, 1));
  await s.page.waitForFunction(() => /outside the files you opened/.test(window.blendface.message()));
  assert.equal((await s.page.evaluate(() => window.blendface.rig())).label, 'face.gltf');
  assert.equal(hits, 0);
  assert.deepEqual(s.errors, []);
});
