/**
 * A structural check of a glTF file before three.js reads it: every index points at something that
 * exists, every accessor's bytes lie inside its buffer view and buffer, counts and types are ones
 * glTF allows, the node graph is a forest, transforms are finite, sparse indices are in range.
 * GLTFLoader trusts all of this, so a damaged file would otherwise fail deep inside it with an
 * internal error; here it gets a sentence saying what is wrong. (The Khronos validator is the
 * reference for well-formed files, but it throws uncaught on some damaged ones.)
 *
 * @example
 * const problem = checkGltf(json, binChunk);   // null, or 'accessor 3 reads past the end of its data'
 */

type J = Record<string, unknown>;
const SIZES: Record<number, number> = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const COMPONENTS: Record<string, number> = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
/** Vertices or keys beyond this are taken as a damaged count, not a real file. */
const MAX_COUNT = 1 << 26;

const arr = (x: unknown): J[] => (Array.isArray(x) ? (x as J[]) : []);
const isIndex = (x: unknown, list: unknown[]) => Number.isInteger(x) && (x as number) >= 0 && (x as number) < list.length;
const isUint = (x: unknown) => Number.isInteger(x) && (x as number) >= 0;
/** A value from the file as it may be quoted to a user. */
const shown = (x: unknown): string => (x === undefined || x === null ? 'none' : typeof x === 'number' && !Number.isFinite(x) ? 'not a number' : String(x).slice(0, 12));

/** Extensions three.js's GLTFLoader (as Blendface sets it up) reads. */
export const SUPPORTED_EXTENSIONS = new Set([
  'KHR_materials_clearcoat', 'KHR_materials_dispersion', 'KHR_materials_emissive_strength', 'KHR_materials_ior', 'KHR_materials_iridescence',
  'KHR_materials_sheen', 'KHR_materials_specular', 'KHR_materials_transmission', 'KHR_materials_unlit', 'KHR_materials_volume', 'KHR_materials_anisotropy', 'KHR_materials_bump',
  'KHR_texture_transform', 'KHR_texture_basisu', 'KHR_mesh_quantization', 'KHR_draco_mesh_compression', 'KHR_lights_punctual', 'KHR_animation_pointer',
  'EXT_meshopt_compression', 'EXT_texture_webp', 'EXT_texture_avif', 'EXT_mesh_gpu_instancing', 'KHR_materials_pbrSpecularGlossiness', 'KHR_materials_variants',
]);

/**
 * The first structural problem of a glTF (`json`, with the GLB's BIN chunk when it has one), in a
 * user's words, or null when the structure holds.
 */
export function checkGltf(json: unknown, bin?: Uint8Array): string | null {
  if (!json || typeof json !== 'object' || Array.isArray(json)) return 'its JSON is not a glTF object';
  const g = json as J;
  const version = String((g.asset as J | undefined)?.version ?? '');
  if (!/^2\./.test(version)) return version ? `it is glTF version ${version.slice(0, 10)}; Blendface reads glTF 2.0` : 'it does not say which glTF version it is (asset.version is missing)';
  for (const key of ['accessors', 'bufferViews', 'buffers', 'meshes', 'nodes', 'scenes', 'skins', 'animations', 'materials', 'textures', 'images', 'samplers']) {
    if (g[key] !== undefined && !Array.isArray(g[key])) return `its "${key}" is not a list`;
  }
  const required = arr(g.extensionsRequired as unknown as J[]).map(String).filter((e) => !SUPPORTED_EXTENSIONS.has(e));
  if (required.length) return `it needs the extension${required.length > 1 ? 's' : ''} ${required.join(', ')}, which Blendface cannot read`;
  const buffers = arr(g.buffers), views = arr(g.bufferViews), accessors = arr(g.accessors), meshes = arr(g.meshes), nodes = arr(g.nodes);
  const skins = arr(g.skins), materials = arr(g.materials), textures = arr(g.textures), images = arr(g.images), samplers = arr(g.samplers);

  for (const [i, b] of buffers.entries()) {
    if (!isUint(b.byteLength)) return `buffer ${i} has no valid length`;
    if (i === 0 && b.uri === undefined && bin && (b.byteLength as number) > bin.length) return `its binary data is ${bin.length} bytes but the file says ${b.byteLength}: it is truncated or damaged`;
    if (i === 0 && b.uri === undefined && !bin && (b.byteLength as number) > 0) return 'its binary data is missing';
  }
  for (const [i, v] of views.entries()) {
    if (!isIndex(v.buffer, buffers)) return `buffer view ${i} points at buffer ${shown(v.buffer)}, which does not exist`;
    if (!isUint(v.byteLength) || (v.byteOffset !== undefined && !isUint(v.byteOffset))) return `buffer view ${i} has an invalid size or offset`;
    if ((Number(v.byteOffset ?? 0)) + (v.byteLength as number) > (buffers[v.buffer as number].byteLength as number)) return `buffer view ${i} reaches past the end of its buffer`;
    if (v.byteStride !== undefined && (!Number.isInteger(v.byteStride) || (v.byteStride as number) < 4 || (v.byteStride as number) > 252)) return `buffer view ${i} has an invalid stride`;
  }
  const viewEnd = (vi: number, offset: number, bytes: number) => offset + bytes <= (views[vi].byteLength as number);
  for (const [i, a] of accessors.entries()) {
    const size = SIZES[a.componentType as number], comps = COMPONENTS[a.type as string];
    if (!size) return `accessor ${i} has an unknown number type (${shown(a.componentType)})`;
    if (!comps) return `accessor ${i} has an unknown element type (${shown(a.type)})`;
    if (!Number.isInteger(a.count) || (a.count as number) < 1) return `accessor ${i} holds ${shown(a.count)} elements`;
    if ((a.count as number) > MAX_COUNT) return `accessor ${i} claims ${a.count} elements, more than any real rig: the file is damaged`;
    if (a.byteOffset !== undefined && !isUint(a.byteOffset)) return `accessor ${i} has an invalid offset`;
    if (a.bufferView !== undefined) {
      if (!isIndex(a.bufferView, views)) return `accessor ${i} points at buffer view ${shown(a.bufferView)}, which does not exist`;
      const stride = Number(views[a.bufferView as number].byteStride ?? size * comps);
      const bytes = stride * ((a.count as number) - 1) + size * comps;
      if (!viewEnd(a.bufferView as number, Number(a.byteOffset ?? 0), bytes)) return `accessor ${i} reads past the end of its data`;
    }
    const sp = a.sparse as J | undefined;
    if (sp) {
      const ind = sp.indices as J | undefined, val = sp.values as J | undefined;
      if (!Number.isInteger(sp.count) || (sp.count as number) < 1 || (sp.count as number) > (a.count as number)) return `accessor ${i} has an invalid sparse count`;
      if (!ind || !val || !isIndex(ind.bufferView, views) || !isIndex(val.bufferView, views)) return `accessor ${i}'s sparse data points at nothing`;
      const isz = { 5121: 1, 5123: 2, 5125: 4 }[ind.componentType as number];
      if (!isz) return `accessor ${i}'s sparse indices have an invalid type`;
      const io = Number(ind.byteOffset ?? 0), vo = Number(val.byteOffset ?? 0);
      if (!viewEnd(ind.bufferView as number, io, isz * (sp.count as number)) || !viewEnd(val.bufferView as number, vo, size * comps * (sp.count as number))) return `accessor ${i}'s sparse data reaches past its buffer view`;
      // the indices themselves, when the data is in the file
      const v = views[ind.bufferView as number];
      if (bin && v.buffer === 0 && buffers[0].uri === undefined) {
        const start = Number(v.byteOffset ?? 0) + io;
        const dv = new DataView(bin.buffer, bin.byteOffset, bin.byteLength);
        for (let k = 0; k < (sp.count as number); k++) {
          const at = start + k * isz;
          if (at + isz > bin.length) return `accessor ${i}'s sparse indices reach past the file's data`;
          const x = isz === 1 ? dv.getUint8(at) : isz === 2 ? dv.getUint16(at, true) : dv.getUint32(at, true);
          if (x >= (a.count as number)) return `accessor ${i} changes element ${x} of ${a.count}: its sparse indices are out of range`;
        }
      }
    }
  }
  const accessor = (x: unknown, what: string) => (x === undefined || isIndex(x, accessors) ? null : `${what} points at accessor ${shown(x)}, which does not exist`);
  for (const [mi, m] of meshes.entries()) {
    const prims = arr(m.primitives);
    if (!prims.length) return `mesh ${mi} has no primitives`;
    let targetCount = -1;
    for (const [pi, p] of prims.entries()) {
      const attrs = (p.attributes ?? {}) as J;
      if (attrs.POSITION === undefined && !(p.extensions as J | undefined)?.KHR_draco_mesh_compression) return `mesh ${mi} primitive ${pi} has no vertex positions`;
      for (const [k, v] of Object.entries(attrs)) { const e = accessor(v, `mesh ${mi}'s ${k}`); if (e) return e; }
      const e = accessor(p.indices, `mesh ${mi}'s indices`);
      if (e) return e;
      if (p.material !== undefined && !isIndex(p.material, materials)) return `mesh ${mi} uses material ${shown(p.material)}, which does not exist`;
      const targets = p.targets === undefined ? [] : Array.isArray(p.targets) ? (p.targets as J[]) : null;
      if (!targets) return `mesh ${mi}'s targets are not a list`;
      if (targetCount >= 0 && targets.length !== targetCount) return `mesh ${mi}'s primitives have different numbers of morph targets (${targetCount} and ${targets.length})`;
      targetCount = targets.length;
      const nv = attrs.POSITION !== undefined ? (accessors[attrs.POSITION as number].count as number) : -1;
      for (const [ti, t] of targets.entries()) {
        for (const [k, v] of Object.entries(t ?? {})) {
          const e2 = accessor(v, `mesh ${mi}'s target ${ti} ${k}`);
          if (e2) return e2;
          if (nv >= 0 && (accessors[v as number].count as number) !== nv) return `mesh ${mi}'s target ${ti} has ${accessors[v as number].count} vertices, the mesh ${nv}`;
        }
      }
    }
    if (m.weights !== undefined && (!Array.isArray(m.weights) || (m.weights as unknown[]).length !== targetCount)) return `mesh ${mi} lists ${Array.isArray(m.weights) ? (m.weights as unknown[]).length : 'no'} default weights for ${targetCount} targets`;
  }
  // nodes: indices in range, finite transforms, a forest (no node with two parents, no loop)
  const parent = new Array<number>(nodes.length).fill(-1);
  for (const [ni, n] of nodes.entries()) {
    if (n.mesh !== undefined && !isIndex(n.mesh, meshes)) return `node ${ni} uses mesh ${shown(n.mesh)}, which does not exist`;
    if (n.skin !== undefined && !isIndex(n.skin, skins)) return `node ${ni} uses skin ${shown(n.skin)}, which does not exist`;
    for (const key of ['matrix', 'translation', 'rotation', 'scale']) {
      const v = n[key];
      if (v !== undefined && (!Array.isArray(v) || !(v as unknown[]).every((x) => typeof x === 'number' && Number.isFinite(x)))) return `node ${ni} has a ${key} that is not a list of finite numbers`;
    }
    for (const c of arr(n.children as unknown as J[])) {
      if (!isIndex(c, nodes)) return `node ${ni} has a child ${shown(c)} that does not exist`;
      if ((c as unknown as number) === ni || parent[c as unknown as number] >= 0) return `node ${c as unknown as number} has two parents or is its own ancestor`;
      parent[c as unknown as number] = ni;
    }
  }
  for (let ni = 0; ni < nodes.length; ni++) {
    let p = parent[ni], steps = 0;
    while (p >= 0 && steps++ <= nodes.length) { if (p === ni) return `node ${ni} is its own ancestor`; p = parent[p]; }
  }
  for (const [si, s] of arr(g.scenes).entries()) for (const n of arr(s.nodes as unknown as J[])) if (!isIndex(n, nodes)) return `scene ${si} lists node ${shown(n)}, which does not exist`;
  if (g.scene !== undefined && !isIndex(g.scene, arr(g.scenes))) return `its default scene ${shown(g.scene)} does not exist`;
  for (const [si, s] of skins.entries()) {
    const joints = arr(s.joints as unknown as J[]);
    if (!joints.length) return `skin ${si} has no joints`;
    for (const j of joints) if (!isIndex(j, nodes)) return `skin ${si} uses joint ${shown(j)}, which is not a node of the file`;
    const e = accessor(s.inverseBindMatrices, `skin ${si}'s bind matrices`);
    if (e) return e;
    if (s.inverseBindMatrices !== undefined) {
      const a = accessors[s.inverseBindMatrices as number];
      if (a.type !== 'MAT4' || (a.count as number) < joints.length) return `skin ${si}'s bind matrices do not match its ${joints.length} joints`;
    }
    if (s.skeleton !== undefined && !isIndex(s.skeleton, nodes)) return `skin ${si}'s skeleton root does not exist`;
  }
  for (const [ai, a] of arr(g.animations).entries()) {
    const smp = arr(a.samplers);
    for (const [k, sm] of smp.entries()) {
      const e = accessor(sm.input, `animation ${ai} sampler ${k}'s times`) ?? accessor(sm.output, `animation ${ai} sampler ${k}'s values`);
      if (e) return e;
      if (sm.input === undefined || sm.output === undefined) return `animation ${ai} sampler ${k} has no times or values`;
    }
    for (const [k, ch] of arr(a.channels).entries()) {
      if (!isIndex(ch.sampler, smp)) return `animation ${ai} channel ${k} uses a sampler that does not exist`;
      const t = (ch.target ?? {}) as J;
      if (t.node !== undefined && !isIndex(t.node, nodes)) return `animation ${ai} animates node ${shown(t.node)}, which does not exist`;
    }
  }
  for (const [ti, t] of textures.entries()) {
    if (t.source !== undefined && !isIndex(t.source, images)) return `texture ${ti} uses image ${shown(t.source)}, which does not exist`;
    if (t.sampler !== undefined && !isIndex(t.sampler, samplers)) return `texture ${ti} uses a sampler that does not exist`;
  }
  for (const [ii, im] of images.entries()) if (im.bufferView !== undefined && !isIndex(im.bufferView, views)) return `image ${ii} points at buffer view ${shown(im.bufferView)}, which does not exist`;
  const texRef = (x: unknown) => x && typeof x === 'object' && 'index' in (x as J) ? (x as J).index : undefined;
  for (const [mi, m] of materials.entries()) {
    const pbr = (m.pbrMetallicRoughness ?? {}) as J;
    for (const ref of [pbr.baseColorTexture, pbr.metallicRoughnessTexture, m.normalTexture, m.occlusionTexture, m.emissiveTexture]) {
      const idx = texRef(ref);
      if (idx !== undefined && !isIndex(idx, textures)) return `material ${mi} uses texture ${shown(idx)}, which does not exist`;
    }
  }
  return null;
}

/** The JSON and BIN chunks of a GLB (after `checkGlbHeader`), or a problem in a user's words. */
export function glbChunks(bytes: ArrayBuffer): { json: unknown; bin?: Uint8Array } | string {
  const v = new DataView(bytes);
  const total = Math.min(v.getUint32(8, true), bytes.byteLength);
  if (v.getUint32(4, true) !== 2) return `it is GLB version ${v.getUint32(4, true)}; Blendface reads version 2`;
  if (total < 20) return 'it ends before its first chunk';
  const jsonLen = v.getUint32(12, true);
  if (v.getUint32(16, true) !== 0x4e4f534a) return 'its first chunk is not JSON';
  if (jsonLen === 0 || 20 + jsonLen > total) return 'its JSON chunk is cut short';
  let json: unknown;
  try {
    json = JSON.parse(new TextDecoder('utf-8', { fatal: false }).decode(new Uint8Array(bytes, 20, jsonLen)));
  } catch {
    return 'its JSON is damaged (it does not parse)';
  }
  const at = 20 + jsonLen;
  if (at + 8 > total) return { json };
  const binLen = v.getUint32(at, true);
  if (v.getUint32(at + 4, true) !== 0x004e4942) return { json };
  if (at + 8 + binLen > total) return `its binary chunk says ${binLen} bytes but ${total - at - 8} are there: it is truncated`;
  return { json, bin: new Uint8Array(bytes, at + 8, binLen) };
}
