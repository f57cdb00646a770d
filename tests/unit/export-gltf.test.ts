import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { MeshoptDecoder, MeshoptEncoder } from 'meshoptimizer';
// @ts-expect-error no types shipped
import validator from 'gltf-validator';
import { exportTakes } from '../../web/io/export-gltf';
import { parseLiveLinkCsv } from '../../web/io/llf-csv';
import { reduceKeys } from '../../web/record/reduce-keys';
import { evalKeys } from '../../web/record/key-curves';
import { createTake, type Take } from '../../web/record/take';
import type { RigSource } from '../../web/io/load-gltf';

const ROOT = join(__dirname, '../..');
const DATA = process.env.BLENDFACE_DATA ?? join(ROOT, '../shared/data');
const io = new NodeIO().registerExtensions(ALL_EXTENSIONS).registerDependencies({ 'meshopt.decoder': MeshoptDecoder, 'meshopt.encoder': MeshoptEncoder });
const face: RigSource = { kind: 'glb', bytes: new Uint8Array(readFileSync(join(ROOT, 'public/generated/canonical-face.glb'))) };

async function validate(bytes: Uint8Array | string, name: string) {
  const data = typeof bytes === 'string' ? new TextEncoder().encode(bytes) : bytes;
  const report = await validator.validateBytes(data, { uri: name, maxIssues: 50 });
  const issues = report.issues.messages.filter((m: { severity: number }) => m.severity <= 1).map((m: { code: string; message: string; pointer: string }) => `${m.code} ${m.pointer}: ${m.message}`);
  return { errors: report.issues.numErrors, warnings: report.issues.numWarnings, issues };
}

function syntheticTake(names: string[], frames = 90, fps = 30): Take {
  const times = Array.from({ length: frames }, (_, i) => i / fps);
  return createTake('synthetic', names, times, times.map((t) => names.map((_, k) => 0.5 + 0.5 * Math.sin(t * (k + 1)))),
    { rotation: times.map((t) => [0, Math.sin(t * 0.3) * 0.2, 0, Math.cos(t * 0.3) * 0.2].map((v, i, a) => (i === 3 ? Math.sqrt(1 - a[1] * a[1]) : v))) });
}

/** Reads back a sampler with glTF-Transform and checks every LINEAR key equals the take's weight. */
async function checkLinear(bytes: Uint8Array, take: Take, targetName: string, shapeIndex: number) {
  const doc = await io.readBinary(bytes);
  const anim = doc.getRoot().listAnimations().find((a) => a.getName() === take.name)!;
  const ch = anim.listChannels().find((c) => c.getTargetPath() === 'weights')!;
  const s = ch.getSampler()!;
  const input = s.getInput()!.getArray()!, output = s.getOutput()!.getArray()!;
  const S = output.length / input.length;
  const col = take.names.indexOf(targetName);
  let worst = 0;
  for (let f = 0; f < input.length; f++) worst = Math.max(worst, Math.abs(output[f * S + shapeIndex] - take.weights[f * take.names.length + col]));
  expect(input[0]).toBe(0);
  for (let f = 1; f < input.length; f++) expect(input[f]).toBeGreaterThan(input[f - 1]);
  expect(s.getInput()!.getMin([])[0]).toBe(0);
  return worst;
}

describe('glTF export', () => {
  it('exports the built-in face with a take as GLB (LINEAR): validator-clean, weights exact at every frame', async () => {
    const { take } = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv'), 'utf8'), 'slate.csv');
    const bytes = (await exportTakes(face, [take], { io })) as Uint8Array;
    const v = await validate(bytes, 'face.glb');
    expect(v.issues).toEqual([]);
    expect([v.errors, v.warnings]).toEqual([0, 0]);
    const doc = await io.readBinary(bytes);
    const names = (doc.getRoot().listMeshes()[0].getExtras() as { targetNames: string[] }).targetNames;
    expect(names).toContain('jawOpen@0.5');
    expect(await checkLinear(bytes, take, 'mouthSmileLeft', names.indexOf('mouthSmileLeft'))).toBeLessThan(1e-4);
    // an in-between target exports its hat-function coefficients: at w = 0.6 jawOpen@0.5 and @0.75 share it
    const one = createTake('jaw', ['jawOpen'], [0, 1], [[0.6], [0.6]]);
    const d2 = await io.readBinary((await exportTakes(face, [one], { io })) as Uint8Array);
    const out = d2.getRoot().listAnimations()[0].listChannels()[0].getSampler()!.getOutput()!.getArray()!;
    expect(out[names.indexOf('jawOpen@0.5')]).toBeCloseTo(0.6, 5);
    expect(out[names.indexOf('jawOpen@0.75')]).toBeCloseTo(0.4, 5);
    expect(out[names.indexOf('jawOpen@0.25')]).toBe(0);
    // these takes hold the head still: weights only
    expect(doc.getRoot().listAnimations()[0].listChannels().map((c) => c.getTargetPath())).toEqual(['weights']);
    // a take that turns the head exports the head's node tracks (the studio makes them with HeadRig) on that node
    const turning = syntheticTake(['jawOpen']);
    const headIndex = doc.getRoot().listNodes().findIndex((n) => n.getName() === 'Head');
    expect(headIndex).toBeGreaterThanOrEqual(0);
    const noHead = await io.readBinary((await exportTakes(face, [turning], { io })) as Uint8Array);
    expect(noHead.getRoot().listAnimations()[0].listChannels().map((c) => c.getTargetPath())).toEqual(['weights']);
    const d3 = await io.readBinary((await exportTakes(face, [turning], { io, nodeTracks: (t) => [{ node: headIndex, rotation: t.rotation }] })) as Uint8Array);
    const ch = d3.getRoot().listAnimations()[0].listChannels();
    expect(ch.map((c) => `${c.getTargetNode()!.getName()}.${c.getTargetPath()}`).sort()).toEqual(['Head.rotation', 'Head.weights']);
    const rot = ch.find((c) => c.getTargetPath() === 'rotation')!.getSampler()!.getOutput()!.getArray()!;
    expect(Array.from(rot.subarray(40, 44)).map((v) => (v as number).toFixed(5))).toEqual(Array.from(turning.rotation.subarray(40, 44)).map((v) => v.toFixed(5)));
  });

  it('a combination target\'s weight track is the product of its drivers\' columns, not its own column', async () => {
    const doc = await io.readBinary(face.bytes as Uint8Array);
    const mesh = doc.getRoot().listMeshes()[0];
    const extras = mesh.getExtras() as Record<string, unknown>;
    mesh.setExtras({ ...extras, blendface: { ...(extras.blendface as object), combinations: { cheekPuff: ['jawOpen', 'mouthSmileLeft'] } } });
    const combo: RigSource = { kind: 'glb', bytes: await io.writeBinary(doc) };
    const take = createTake('combo', ['jawOpen', 'mouthSmileLeft', 'cheekPuff'], [0, 1], [[0.5, 0.6, 0.9], [1, 0.2, 0]]);
    const out = await io.readBinary((await exportTakes(combo, [take], { io })) as Uint8Array);
    const names = (out.getRoot().listMeshes()[0].getExtras() as { targetNames: string[] }).targetNames;
    const w = out.getRoot().listAnimations()[0].listChannels()[0].getSampler()!.getOutput()!.getArray()!;
    const S = names.length, k = names.indexOf('cheekPuff');
    expect(w[k]).toBeCloseTo(0.3, 6);
    expect(w[S + k]).toBeCloseTo(0.2, 6);
    expect(w[names.indexOf('mouthSmileLeft')]).toBeCloseTo(0.6, 6);
  });

  it('on a rig with in-betweens, CUBICSPLINE keeps a key per frame (reduced keys are not used there), and .gltf export; both validator-clean', async () => {
    const { take } = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv'), 'utf8'), 'slate.csv');
    take.keys = reduceKeys(take, { tolerance: 0.01 });
    // the built-in face has in-betweens: CUBICSPLINE keeps a key per frame so the coefficients stay exact
    const glb = (await exportTakes(face, [take], { io, interpolation: 'CUBICSPLINE' })) as Uint8Array;
    expect(await validate(glb, 'c.glb')).toMatchObject({ errors: 0, warnings: 0 });
    const doc = await io.readBinary(glb);
    const s = doc.getRoot().listAnimations()[0].listChannels().find((c) => c.getTargetPath() === 'weights')!.getSampler()!;
    expect(s.getInterpolation()).toBe('CUBICSPLINE');
    expect(s.getInput()!.getCount()).toBe(take.times.length);
    const gltf = (await exportTakes(face, [take], { io, format: 'gltf' })) as string;
    expect(await validate(gltf, 'c.gltf')).toMatchObject({ errors: 0, warnings: 0 });
    expect(JSON.parse(gltf).buffers[0].uri).toMatch(/^data:/);
  });

  it('exports the reduced key set itself onto a rig without in-betweens, matching the key curves', async () => {
    const dir = join(DATA, 'rigs/khronos/AnimatedMorphSphere');
    const json = readFileSync(join(dir, 'AnimatedMorphSphere.gltf'), 'utf8');
    const resources = { 'AnimatedMorphSphere.bin': new Uint8Array(readFileSync(join(dir, 'AnimatedMorphSphere.bin'))) };
    const take = syntheticTake(['target 0', 'target 1'], 300, 60);
    take.keys = reduceKeys(take, { tolerance: 0.005 });
    const glb = (await exportTakes({ kind: 'gltf', json, resources }, [take], { io, interpolation: 'CUBICSPLINE' })) as Uint8Array;
    expect(await validate(glb, 's.glb')).toMatchObject({ errors: 0, warnings: 0 });
    const doc = await io.readBinary(glb);
    const anim = doc.getRoot().listAnimations().find((a) => a.getName() === take.name)!;
    const s = anim.listChannels().find((c) => c.getTargetPath() === 'weights')!.getSampler()!;
    expect(s.getInput()!.getCount()).toBe(take.keys.times.length);
    expect(take.keys.times.length).toBeLessThan(60);
    // evaluate the exported CUBICSPLINE (glTF formula) at every frame against the take
    const T = s.getInput()!.getArray()!, V = s.getOutput()!.getArray()!;
    let worst = 0;
    for (let f = 0; f < take.times.length; f++) {
      const t = take.times[f];
      let k = 0;
      while (k + 2 < T.length && T[k + 1] <= t) k++;
      const h = T[k + 1] - T[k], u = Math.min(1, Math.max(0, (t - T[k]) / h));
      for (let j = 0; j < 2; j++) {
        const v0 = V[(k * 3 + 1) * 2 + j], b0 = V[(k * 3 + 2) * 2 + j], v1 = V[((k + 1) * 3 + 1) * 2 + j], a1 = V[((k + 1) * 3) * 2 + j];
        const p = (2 * u ** 3 - 3 * u ** 2 + 1) * v0 + h * (u ** 3 - 2 * u ** 2 + u) * b0 + (-2 * u ** 3 + 3 * u ** 2) * v1 + h * (u ** 3 - u ** 2) * a1;
        worst = Math.max(worst, Math.abs(p - take.weights[f * 2 + j]));
      }
    }
    expect(worst).toBeLessThanOrEqual(0.005 + 1e-5);
    void evalKeys;
  });

  for (const sample of readdirSync(join(DATA, 'rigs/khronos')).sort()) {
    it(`round-trips Khronos ${sample}: keeps its animations, adds the take, validator-clean`, async () => {
      const dir = join(DATA, 'rigs/khronos', sample);
      const file = readdirSync(dir).find((f) => f.endsWith('.gltf'))!;
      const json = readFileSync(join(dir, file), 'utf8');
      const resources: Record<string, Uint8Array> = {};
      for (const f of readdirSync(dir)) if (!/\.(gltf|md)$/.test(f)) resources[f] = new Uint8Array(readFileSync(join(dir, f)));
      const before = (JSON.parse(json).animations ?? []).length;
      const doc0 = await io.readJSON({ json: JSON.parse(json), resources: resources as Record<string, Uint8Array<ArrayBuffer>> });
      const names = (doc0.getRoot().listMeshes()[0].getExtras() as { targetNames?: string[] }).targetNames ?? doc0.getRoot().listMeshes()[0].listPrimitives()[0].listTargets().map((_, i) => `target ${i}`);
      const take = syntheticTake(names);
      const bytes = (await exportTakes({ kind: 'gltf', json, resources }, [take], { io })) as Uint8Array;
      const v = await validate(bytes, `${sample}.glb`);
      expect(v.errors).toBe(0);
      expect(v.issues).toEqual([]);
      const doc = await io.readBinary(bytes);
      expect(doc.getRoot().listAnimations().length).toBe(before + 1);
      expect(await checkLinear(bytes, take, names[0], 0)).toBeLessThan(1e-4);
    });
  }
});
