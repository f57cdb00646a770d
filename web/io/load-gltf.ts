/**
 * Opens glTF rigs the way users hand them over: a `.glb`, or a `.gltf` with its `.bin` and
 * textures (picked together or dropped together), or a URL. Compressed forms real rigs use are
 * decoded with decoders served from our own origin: EXT_meshopt_compression (meshoptimizer),
 * KHR_draco_mesh_compression, KHR_texture_basisu (Basis transcoder), EXT_texture_webp and
 * KHR_mesh_quantization (native in GLTFLoader). Problems come back as `RigFileError` with a
 * message meant for the user.
 *
 * @example
 * const gltf = await loadGltfFiles([...input.files], renderer);
 */
import type * as THREE from 'three';
import { GLTFLoader, type GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/examples/jsm/loaders/DRACOLoader.js';
import { KTX2Loader } from 'three/examples/jsm/loaders/KTX2Loader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';
import { LoadingManager } from 'three';

import { checkGltf, glbChunks } from './check-gltf';
import { decodeText } from './decode-text';

export class RigFileError extends Error {}

/** Refuses a GLB or glTF JSON whose structure is broken, saying what is wrong. */
function checkStructure(name: string, bytes: ArrayBuffer, json?: unknown) {
  let problem: string | null;
  if (json === undefined) {
    const chunks = glbChunks(bytes);
    problem = typeof chunks === 'string' ? chunks : checkGltf(chunks.json, chunks.bin);
  } else problem = checkGltf(json);
  if (problem) throw new RigFileError(`"${name}" cannot be opened: ${problem}`);
}

/** The bytes a rig came from, kept so exports can rewrite the same file with animations added. */
export type RigSource =
  | { kind: 'glb'; bytes: Uint8Array }
  | { kind: 'gltf'; json: string; resources: Record<string, Uint8Array> };

const LIBS = `${import.meta.env?.BASE_URL ?? '/'}generated/libs/`;
let draco: DRACOLoader | null = null;
let ktx2: KTX2Loader | null = null;

function makeLoader(manager: LoadingManager, renderer?: THREE.WebGLRenderer): GLTFLoader {
  const loader = new GLTFLoader(manager);
  draco ??= new DRACOLoader().setDecoderPath(`${LIBS}draco/`);
  loader.setDRACOLoader(draco);
  if (renderer) {
    ktx2 ??= new KTX2Loader().setTranscoderPath(`${LIBS}basis/`).detectSupport(renderer);
    loader.setKTX2Loader(ktx2);
  }
  loader.setMeshoptDecoder(MeshoptDecoder);
  return loader;
}

/** Checks a GLB's header against its size so a truncated download gets a precise message. */
export function checkGlbHeader(name: string, bytes: ArrayBuffer) {
  if (bytes.byteLength < 12) throw new RigFileError(`"${name}" is ${bytes.byteLength} bytes long: too short to be a GLB file`);
  const v = new DataView(bytes);
  if (v.getUint32(0, true) !== 0x46546c67) throw new RigFileError(`"${name}" is not a GLB file (it does not start with "glTF")`);
  const declared = v.getUint32(8, true);
  if (declared > bytes.byteLength) {
    throw new RigFileError(`"${name}" is truncated: its header says ${declared} bytes but the file has ${bytes.byteLength}. Download or export it again.`);
  }
}

const baseName = (p: string) => decodeURIComponent(p.split(/[\\/]/).pop() ?? p);

/** What a load gives: the parsed file, its label, its bytes, and the references it made that were not followed. */
export interface LoadedRig {
  gltf: GLTF;
  label: string;
  source: RigSource;
  /** URIs the file names outside the files it was given (other origins, other folders): never fetched. */
  ignored: string[];
  /** Images that could not be read (broken or missing data): the rig is shown without them. */
  failed: string[];
}

/** A URI with a scheme or host of its own (http:, file:, data:, //host…), as opposed to a file name next to the .gltf. */
const HAS_SCHEME = /^([a-z][a-z0-9+.-]*:|\/\/)/i;

/** An empty resource for a reference that is not followed (the loader then goes on without it). */
const NOTHING = 'data:application/octet-stream;base64,';

/**
 * Whether a URL the loader asks for may be fetched: the files the user gave (blob:), data in the
 * file itself (data:), and, for rigs loaded by URL, the studio's own origin. Nothing else: a file
 * must never make the studio contact another host.
 */
function allowed(url: string, sameOrigin: boolean): boolean {
  if (/^(data|blob):/i.test(url)) return true;
  if (!sameOrigin || typeof location === 'undefined') return false;
  try { return new URL(url, location.href).origin === location.origin; } catch { return false; }
}

/** Loads a rig from user-picked files (one .glb, or one .gltf plus the files it references). */
export async function loadGltfFiles(files: File[], renderer?: THREE.WebGLRenderer): Promise<LoadedRig> {
  const main = files.find((f) => /\.glb$/i.test(f.name)) ?? files.find((f) => /\.gltf$/i.test(f.name));
  if (!main) {
    const names = files.map((f) => f.name).join(', ') || 'nothing';
    throw new RigFileError(`No .glb or .gltf among the files (${names}). Open a glTF rig: a .glb, or a .gltf with its .bin and textures.`);
  }
  const byName = new Map(files.map((f) => [f.name, f]));
  const bytes = await main.arrayBuffer();
  if (/\.glb$/i.test(main.name)) {
    checkGlbHeader(main.name, bytes);
    checkStructure(main.name, bytes);
  } else {
    let json: { buffers?: { uri?: string }[]; images?: { uri?: string }[] };
    try {
      json = JSON.parse(decodeText(bytes));
    } catch {
      throw new RigFileError(`"${main.name}" is not valid glTF JSON: it does not parse (is it damaged, or another kind of file?)`);
    }
    checkStructure(main.name, bytes, json);
    // files next to it; a URI with a scheme or host of its own is never fetched (reported after loading)
    const needed = [...(json.buffers ?? []), ...(json.images ?? [])].map((b) => b.uri).filter((u): u is string => !!u && !HAS_SCHEME.test(u));
    const remote = (json.buffers ?? []).map((b) => b.uri).filter((u): u is string => !!u && HAS_SCHEME.test(u) && !/^data:/i.test(u));
    if (remote.length) throw new RigFileError(`"${main.name}" keeps its geometry at ${remote.map((u) => `"${u.slice(0, 80)}"`).join(', ')}, outside the files you opened; Blendface never fetches from other places. Download the .bin and open it together with the .gltf`);
    const missing = needed.map(baseName).filter((n) => !byName.has(n));
    if (missing.length) {
      throw new RigFileError(`"${main.name}" needs ${missing.map((m) => `"${m}"`).join(', ')}: open or drop ${missing.length > 1 ? 'them' : 'it'} together with the .gltf.`);
    }
  }
  const urls = new Map<string, string>();
  const ignored: string[] = [];
  const failed: string[] = [];
  const manager = new LoadingManager();
  manager.onError = (url) => { if (url !== NOTHING && !failed.includes(url)) failed.push(url); };
  manager.setURLModifier((url) => {
    // only the files given, by name, and the file's own data: nothing is fetched from anywhere else
    const f = /^[a-z][a-z0-9+.-]*:\/\//i.test(url) && !url.startsWith(location.origin) ? undefined : byName.get(baseName(url));
    if (!f) {
      if (allowed(url, false)) return url;
      if (!ignored.includes(url)) ignored.push(url);
      return NOTHING;
    }
    if (!urls.has(f.name)) urls.set(f.name, URL.createObjectURL(f));
    return urls.get(f.name)!;
  });
  try {
    const gltf = await parse(makeLoader(manager, renderer), /\.glb$/i.test(main.name) ? bytes : decodeText(bytes), main.name);
    let source: RigSource;
    if (/\.glb$/i.test(main.name)) source = { kind: 'glb', bytes: new Uint8Array(bytes) };
    else {
      const resources: Record<string, Uint8Array> = {};
      for (const f of files) if (f !== main) resources[f.name] = new Uint8Array(await f.arrayBuffer());
      source = { kind: 'gltf', json: decodeText(bytes), resources };
    }
    // a texture that failed to decode reports after the scene is built: give it a moment
    await new Promise((r) => setTimeout(r, 0));
    const names = new Map([...urls].map(([n, u]) => [u, n]));
    return { gltf, label: main.name, source, ignored, failed: failed.map((u) => names.get(u) ?? (u.startsWith('blob:') ? 'an embedded image' : u.startsWith('data:') ? 'an embedded image' : u)) };
  } finally {
    for (const u of urls.values()) URL.revokeObjectURL(u);
  }
}

/** Loads a rig from a URL on our own origin. */
export async function loadGltfUrl(url: string, renderer?: THREE.WebGLRenderer): Promise<LoadedRig> {
  if (!/\.glb$/i.test(url)) throw new RigFileError('loadGltfUrl takes .glb files');
  const res = await fetch(url);
  if (!res.ok) throw new RigFileError(`Could not fetch ${url}: HTTP ${res.status}`);
  const bytes = await res.arrayBuffer();
  const label = baseName(url);
  checkGlbHeader(label, bytes);
  const base = url.slice(0, url.lastIndexOf('/') + 1);
  const ignored: string[] = [];
  const manager = new LoadingManager();
  manager.setURLModifier((u) => { if (allowed(u, true)) return u; if (!ignored.includes(u)) ignored.push(u); return NOTHING; });
  const loader = makeLoader(manager, renderer);
  loader.setPath(base);
  return { gltf: await parse(loader, bytes, label, base), label, source: { kind: 'glb', bytes: new Uint8Array(bytes) }, ignored, failed: [] };
}

function parse(loader: GLTFLoader, bytes: ArrayBuffer | string, name: string, base = ''): Promise<GLTF> {
  return new Promise((resolve, reject) => {
    try {
      loader.parse(bytes, base, resolve, (err) => reject(new RigFileError(`Could not open "${name}": ${describe(err)}`)));
    } catch (err) {
      reject(new RigFileError(`Could not open "${name}": ${describe(err)}`));
    }
  });
}

/** The loader's reason, when it is one a user can act on; otherwise a plain statement. */
function describe(err: unknown): string {
  const msg = (err instanceof Error ? err.message : typeof err === 'string' ? err : '').replace(/^THREE\.GLTFLoader:\s*/, '');
  if (/^(Unsupported asset|Unknown extension|Failed to load|Couldn't load texture|Setting the DRACOLoader|Setting the KTX2Loader)/i.test(msg) && !/undefined|null|NaN|\[object/.test(msg)) return msg.replace(/\.$/, '');
  return 'its data is damaged or inconsistent (three.js could not read it)';
}
