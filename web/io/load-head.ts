/**
 * Opens a head for auto-rigging: a GLB/glTF (through the studio's glTF loader, so it is read
 * exactly as a rig would be, with its bytes kept to write the rigged file), or an OBJ or PLY scan
 * (three.js's OBJLoader / PLYLoader; PLY vertex colours are kept).
 *
 * @example
 * const head = await loadHeadFiles(input.files);
 * headChoices(head.scene);
 */
import * as THREE from 'three';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { PLYLoader } from 'three/examples/jsm/loaders/PLYLoader.js';
import { loadGltfFiles, RigFileError, type RigSource } from './load-gltf';
import { decodeText } from './decode-text';
import type { PrimitiveOf } from './save-rig';

export interface LoadedHead {
  scene: THREE.Object3D;
  label: string;
  /** The glTF's bytes (null for OBJ/PLY). */
  source: RigSource | null;
  primitiveOf?: PrimitiveOf;
}

export async function loadHeadFiles(files: File[], renderer?: THREE.WebGLRenderer): Promise<LoadedHead> {
  const obj = files.find((f) => /\.obj$/i.test(f.name)), ply = files.find((f) => /\.ply$/i.test(f.name));
  if (obj || ply) {
    const f = (obj ?? ply)!;
    const bytes = await f.arrayBuffer();
    let scene: THREE.Object3D;
    try {
      if (obj) scene = new OBJLoader().parse(decodeText(bytes));
      else {
        const g = new PLYLoader().parse(bytes);
        const mat = new THREE.MeshStandardMaterial({ color: 0xc9a58f, roughness: 0.7, vertexColors: !!g.attributes.color });
        scene = new THREE.Group().add(new THREE.Mesh(g, mat));
      }
    } catch (e) {
      throw new RigFileError(`"${f.name}" could not be read as ${obj ? 'an OBJ' : 'a PLY'} mesh (${(e as Error).message}).`);
    }
    let vertices = 0;
    scene.traverse((o) => {
      const m = o as THREE.Mesh;
      if (!m.isMesh) return;
      if (!m.geometry.attributes.normal) m.geometry.computeVertexNormals();
      // OBJLoader gives grey Phong without lights' help: a skin-like standard material reads better on the render
      if (obj && !(m.material as THREE.MeshPhongMaterial).map) m.material = new THREE.MeshStandardMaterial({ color: 0xc9a58f, roughness: 0.7 });
      vertices += m.geometry.attributes.position.count;
    });
    if (!vertices) throw new RigFileError(`"${f.name}" has no mesh in it.`);
    return { scene, label: f.name, source: null };
  }
  const { gltf, label, source } = await loadGltfFiles(files, renderer);
  const index = new Map<THREE.Object3D, { mesh: number; primitive: number }>();
  for (const [o, a] of gltf.parser.associations) {
    const at = a as { meshes?: number; primitives?: number } | undefined;
    if (at?.meshes !== undefined && at.primitives !== undefined) index.set(o as THREE.Object3D, { mesh: at.meshes, primitive: at.primitives });
  }
  return { scene: gltf.scene, label, source, primitiveOf: (m) => index.get(m) };
}
