/**
 * The take as performed, beside the rig being posed: a small view of the built-in face (the 52
 * ARKit targets) driven by the selected take's weights at the player's time, by name. With it a
 * user can pose a rig whose targets are not the take's (a VRM face, the Khronos "Key 1..8" rigs,
 * visemes) to match a frame and pair them (Deng et al.'s weights-to-weights cross-map).
 *
 * @example
 * const preview = new SourcePreview(url);
 * panel.append(preview.canvas);
 * await preview.show(take, player.time);
 */
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { mapColumns, sampleTake, type Take } from '../record/take';

export class SourcePreview {
  readonly canvas: HTMLCanvasElement;
  private renderer: THREE.WebGLRenderer | null = null;
  private scene = new THREE.Scene();
  private camera = new THREE.PerspectiveCamera(24, 1, 0.001, 100);
  private meshes: THREE.Mesh[] = [];
  private loading: Promise<void> | null = null;
  private sample = new Float32Array(0);
  /** The names the last `show` drove (for tests). */
  driven: string[] = [];

  constructor(private url: string, size = 168) {
    this.canvas = document.createElement('canvas');
    this.canvas.className = 'source-preview';
    this.canvas.id = 'source-preview';
    this.canvas.width = this.canvas.height = size;
    this.canvas.hidden = true;
  }

  private load(): Promise<void> {
    this.loading ??= (async () => {
      this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, preserveDrawingBuffer: true });
      this.renderer.outputColorSpace = THREE.SRGBColorSpace;
      this.scene.background = new THREE.Color(0x1b1d22);
      const key = new THREE.DirectionalLight(0xfff1e0, 2.4);
      key.position.set(1.5, 2, 4);
      this.scene.add(key, new THREE.AmbientLight(0xffffff, 0.9));
      const gltf = await new GLTFLoader().loadAsync(this.url);
      this.scene.add(gltf.scene);
      gltf.scene.traverse((o) => { const m = o as THREE.Mesh; if (m.isMesh && m.morphTargetDictionary) this.meshes.push(m); });
      // framed on the face, from the front
      const box = new THREE.Box3().setFromObject(gltf.scene), c = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3());
      const d = (0.5 * Math.max(size.x, size.y)) / Math.tan((this.camera.fov * Math.PI) / 360);
      this.camera.position.set(c.x, c.y, c.z + size.z / 2 + d);
      this.camera.lookAt(c);
    })();
    return this.loading;
  }

  /** Poses the face at `take`'s weights at `time` (by name) and draws it; null hides the view. */
  async show(take: Take | null, time: number) {
    if (!take) { this.canvas.hidden = true; return; }
    this.canvas.hidden = false;
    await this.load();
    if (this.sample.length !== take.names.length) this.sample = new Float32Array(take.names.length);
    sampleTake(take, time, this.sample);
    const driven = new Set<string>();
    for (const m of this.meshes) {
      const names = Object.keys(m.morphTargetDictionary!);
      const cols = mapColumns(take.names, names);
      names.forEach((n, k) => {
        const v = cols[k] >= 0 ? this.sample[cols[k]] : 0;
        m.morphTargetInfluences![m.morphTargetDictionary![n]] = v;
        if (cols[k] >= 0) driven.add(n);
      });
    }
    this.driven = [...driven];
    this.renderer!.render(this.scene, this.camera);
  }
}
