/**
 * Exports takes as glTF morph-target animations, written with glTF-Transform onto the rig's own
 * file: each take becomes an animation with a `weights` channel on every node that uses a morph
 * mesh (one sampler holds all of a mesh's weights), LINEAR or CUBICSPLINE, input times from 0 and
 * strictly increasing, and — when the take moved the head — rotation/translation channels on the
 * rig's head node (bone, common ancestor or face node: see `find-head.ts`), given as `nodeTracks`. Targets are matched by name (ARKit spellings too), so a take exports onto any
 * rig; in-betweens (`name@knot`) get their hat-function coefficients. Existing animations and
 * `mesh.extras.targetNames` are kept.
 *
 * @example
 * const bytes = await exportTakes(model.source, [take], { format: 'glb', interpolation: 'LINEAR' });
 */
import { Document, Format, WebIO, type Animation, type Mesh, type Node, type PlatformIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { MeshoptDecoder, MeshoptEncoder } from 'meshoptimizer';
import { groupShapes, shapeCoefficients } from '../rig/inbetweens';
import { evalKeys } from '../record/key-curves';
import { mapColumns, type Take } from '../record/take';
import type { RigSource } from './load-gltf';
import { bytesToBase64 } from './base64';

export interface ExportOptions {
  /** 'glb' (default) or 'gltf' (one self-contained .gltf with embedded buffers). */
  format?: 'glb' | 'gltf';
  /** 'LINEAR' (default): one key per recorded frame. 'CUBICSPLINE': the take's reduced keys if it has them (and the rig has no in-betweens), else every frame with Catmull-Rom tangents. */
  interpolation?: 'LINEAR' | 'CUBICSPLINE';
  /** The IO to use (default: a WebIO with every extension; pass a NodeIO in Node). */
  io?: PlatformIO;
  /** The head's node transforms per take frame (default: none, weights only). See `NodeTrack`. */
  nodeTracks?: (take: Take) => NodeTrack[];
}

export class ExportError extends Error {}

export async function makeIO(io?: PlatformIO): Promise<PlatformIO> {
  if (io) return io;
  await Promise.all([MeshoptDecoder.ready, MeshoptEncoder.ready]);
  return new WebIO().registerExtensions(ALL_EXTENSIONS).registerDependencies({ 'meshopt.decoder': MeshoptDecoder, 'meshopt.encoder': MeshoptEncoder });
}

/** Reads the rig's own file into a glTF-Transform document. */
export async function readRigDocument(source: RigSource, io?: PlatformIO): Promise<Document> {
  const pio = await makeIO(io);
  if (source.kind === 'glb') return pio.readBinary(source.bytes);
  const json = JSON.parse(source.json);
  const resources: Record<string, Uint8Array<ArrayBuffer>> = {};
  const base = (u: string) => decodeURIComponent(u.split(/[\\/]/).pop() ?? u);
  for (const item of [...(json.buffers ?? []), ...(json.images ?? [])]) {
    if (!item.uri || item.uri.startsWith('data:')) continue;
    const data = source.resources[base(item.uri)];
    if (!data) throw new ExportError(`the rig's file "${base(item.uri)}" is missing`);
    resources[item.uri] = data as Uint8Array<ArrayBuffer>;
  }
  return pio.readJSON({ json, resources });
}

const meshTargetNames = (mesh: Mesh): string[] => {
  const count = Math.max(0, ...mesh.listPrimitives().map((p) => p.listTargets().length));
  const names = (mesh.getExtras() as { targetNames?: string[] }).targetNames;
  return Array.from({ length: count }, (_, i) => names?.[i] ?? `target ${i}`);
};

/**
 * Per-frame local transforms of nodes that move with a take (the head, and the neck when it takes a
 * share), one entry per frame of `take.times`: the node's glTF index and x y z w rotations and/or
 * x y z translations. The studio makes them with `HeadRig` from the take's head pose.
 */
export interface NodeTrack {
  node: number;
  rotation?: Float32Array;
  translation?: Float32Array;
}

/** Adds one animation per take to `doc`. */
export function addTakeAnimations(doc: Document, takes: Take[], interpolation: 'LINEAR' | 'CUBICSPLINE' = 'LINEAR', nodeTracks?: (take: Take) => NodeTrack[]): Animation[] {
  const root = doc.getRoot();
  const buffer = root.listBuffers().at(-1) ?? doc.createBuffer();
  const morphMeshes = root.listMeshes().filter((m) => m.listPrimitives().some((p) => p.listTargets().length));
  if (!morphMeshes.length) throw new ExportError('the rig has no morph targets to animate');
  const nodesOf = (m: Mesh) => root.listNodes().filter((n) => n.getMesh() === m);
  const allNodes = root.listNodes();
  const out: Animation[] = [];
  // per mesh, its targets (in-betweens grouped, knots ascending), worked out once for all takes
  const meshTargets = new Map(morphMeshes.map((m) => [m, { targets: groupShapes(meshTargetNames(m)), shapes: meshTargetNames(m).length }]));
  // reduced keys are used for CUBICSPLINE unless a driven target has in-betweens: its hat-function
  // coefficients bend at the knots, which a cubic between sparse keys cannot follow
  const inbetweens = [...meshTargets.values()].some((m) => m.targets.some((t) => t.knots.length !== 1 || t.knots[0] !== 1));
  for (const take of takes) {
    const F = take.times.length;
    if (F < 1) throw new ExportError(`take "${take.name}" has no frames`);
    for (let i = 1; i < F; i++) if (!(take.times[i] > take.times[i - 1])) throw new ExportError(`take "${take.name}": times must increase (frame ${i})`);
    const anim = doc.createAnimation(take.name);
    const nT = take.names.length;
    const keyed = interpolation === 'CUBICSPLINE' && !inbetweens && take.keys && take.keys.times.length >= 2 ? take.keys : null;
    const times = keyed ? keyed.times : take.times;
    const K = times.length;
    const input = doc.createAccessor(`${take.name} time`).setType('SCALAR').setArray(Float32Array.from(times, (t) => t - times[0])).setBuffer(buffer);
    for (const mesh of morphMeshes) {
      const { targets, shapes: S } = meshTargets.get(mesh)!;
      const cols = mapColumns(take.names, targets.map((t) => t.name));
      // a combination target's weight is its drivers' product (a driver without a column is 0)
      const combos = ((mesh.getExtras() as { blendface?: { combinations?: Record<string, string[]> } }).blendface?.combinations) ?? {};
      const driverCols = targets.map((t) => (Array.isArray(combos[t.name]) ? mapColumns(take.names, combos[t.name]) : null));
      const cubic = interpolation === 'CUBICSPLINE';
      // coefficient of every shape at every key (hat functions for in-betweens)
      const coeffs = new Float32Array(K * S);
      const tmp = new Float32Array(Math.max(1, ...targets.map((t) => t.knots.length)));
      for (let f = 0; f < K; f++) {
        targets.forEach((t, ti) => {
          const c = cols[ti];
          const dc = driverCols[ti];
          if (c < 0 && !dc) return;
          const at = (col: number) => (col < 0 ? 0 : keyed ? keyed.values[f * nT + col] : take.weights[f * nT + col]);
          const w = dc ? dc.reduce((p, col) => p * at(col), 1) : at(c);
          if (t.knots.length === 1 && t.knots[0] === 1) { coeffs[f * S + t.shapeIdx[0]] = w; return; }
          shapeCoefficients(t.knots, w, tmp);
          t.shapeIdx.forEach((j, q) => { coeffs[f * S + j] = tmp[q]; });
        });
      }
      let values = coeffs;
      if (cubic) {
        values = new Float32Array(K * S * 3);
        for (let f = 0; f < K; f++) {
          const a = Math.max(0, f - 1), b = Math.min(K - 1, f + 1);
          for (let j = 0; j < S; j++) {
            const v = coeffs[f * S + j];
            // Catmull-Rom tangents from the coefficient curve itself; fitted key tangents for plain targets
            const fd = b > a ? (coeffs[b * S + j] - coeffs[a * S + j]) / (times[b] - times[a]) : 0;
            values[f * S * 3 + j] = fd;
            values[f * S * 3 + S + j] = v;
            values[f * S * 3 + 2 * S + j] = fd;
          }
        }
        if (keyed) {
          targets.forEach((t, ti) => {
            const c = cols[ti];
            if (c < 0 || driverCols[ti] || !(t.knots.length === 1 && t.knots[0] === 1)) return;
            const j = t.shapeIdx[0];
            for (let f = 0; f < K; f++) {
              values[f * S * 3 + j] = keyed.inTangents[f * nT + c];
              values[f * S * 3 + 2 * S + j] = keyed.outTangents[f * nT + c];
            }
          });
        }
      }
      const output = doc.createAccessor(`${take.name} ${mesh.getName()} weights`).setType('SCALAR').setArray(values).setBuffer(buffer);
      const sampler = doc.createAnimationSampler().setInput(input).setOutput(output).setInterpolation(interpolation);
      anim.addSampler(sampler);
      for (const node of nodesOf(mesh)) anim.addChannel(doc.createAnimationChannel().setTargetNode(node).setTargetPath('weights').setSampler(sampler));
    }
    // head pose, when the take has any: rotation/translation channels on the nodes that carry it
    const rotates = take.rotation.some((v, i) => (i % 4 === 3 ? Math.abs(v - 1) > 1e-6 : Math.abs(v) > 1e-6));
    const translates = take.translation.some((v) => Math.abs(v) > 1e-9);
    if (nodeTracks && (rotates || translates)) {
      const hin = keyed ? doc.createAccessor(`${take.name} head time`).setType('SCALAR').setArray(Float32Array.from(take.times)).setBuffer(buffer) : input;
      for (const tr of nodeTracks(take)) {
        const node = allNodes[tr.node];
        if (!node) throw new ExportError(`the head node (#${tr.node}) is not in the rig's file`);
        const channels = [...(tr.rotation ? [['rotation', tr.rotation, 'VEC4'] as const] : []), ...(tr.translation ? [['translation', tr.translation, 'VEC3'] as const] : [])];
        for (const [path, arr, type] of channels) {
          const acc = doc.createAccessor(`${take.name} ${node.getName() || `node ${tr.node}`} ${path}`).setType(type).setArray(arr).setBuffer(buffer);
          const sampler = doc.createAnimationSampler().setInput(hin).setOutput(acc).setInterpolation('LINEAR');
          anim.addSampler(sampler);
          anim.addChannel(doc.createAnimationChannel().setTargetNode(node).setTargetPath(path).setSampler(sampler));
        }
      }
    }
    out.push(anim);
  }
  return out;
}

/**
 * Moves every accessor into the document's first buffer, as a GLB needs (what glTF-Transform's
 * `unpartition` does; that package evaluates code strings at load, which the studio's content
 * security policy refuses).
 */
export function oneBuffer(doc: Document): Document {
  const buffers = doc.getRoot().listBuffers();
  if (buffers.length <= 1) return doc;
  const [first, ...rest] = buffers;
  for (const a of doc.getRoot().listAccessors()) a.setBuffer(first);
  for (const b of rest) b.dispose();
  first.setURI(first.getURI() || 'buffer.bin');
  return doc;
}

/** Parsed rig documents, kept per loaded rig so repeated exports do not parse the file again. */
const parsed = new WeakMap<RigSource, Promise<Document>>();

/** The whole export path: the rig's file + the takes → GLB bytes or .gltf text. */
export async function exportTakes(source: RigSource, takes: Take[], options: ExportOptions = {}): Promise<Uint8Array | string> {
  const io = await makeIO(options.io);
  if (!parsed.has(source)) parsed.set(source, readRigDocument(source, io).then((d) => oneBuffer(d)));
  let doc: Document;
  try {
    doc = await parsed.get(source)!;
  } catch (e) {
    parsed.delete(source);
    throw e;
  }
  // the takes are added to the cached document for this write and removed again afterwards,
  // also when adding them fails half way
  const root = doc.getRoot();
  const accessorsBefore = new Set(root.listAccessors()), animationsBefore = new Set(root.listAnimations());
  try {
    addTakeAnimations(doc, takes, options.interpolation ?? 'LINEAR', options.nodeTracks);
    root.getAsset().generator = 'Blendface';
    // the cached document was unpartitioned into one buffer, as a GLB needs (SimpleMorph, for one, has two)
    if ((options.format ?? 'glb') === 'glb') return await io.writeBinary(doc);
    const { json, resources } = await io.writeJSON(doc, { format: Format.GLTF });
    for (const b of json.buffers ?? []) if (b.uri && resources[b.uri]) b.uri = `data:application/octet-stream;base64,${bytesToBase64(resources[b.uri])}`;
    for (const img of json.images ?? []) if (img.uri && resources[img.uri]) img.uri = `data:${img.mimeType ?? 'image/png'};base64,${bytesToBase64(resources[img.uri])}`;
    return JSON.stringify(json);
  } finally {
    for (const a of root.listAnimations()) {
      if (animationsBefore.has(a)) continue;
      for (const smp of a.listSamplers()) smp.dispose();
      for (const ch of a.listChannels()) ch.dispose();
      a.dispose();
    }
    for (const acc of root.listAccessors()) if (!accessorsBefore.has(acc)) acc.dispose();
  }
}
