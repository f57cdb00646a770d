/**
 * The built-in canonical face rendered with a photo of a face as its skin: the photo's own 468
 * landmarks (found by the tracker) become the UVs of the 468 skin vertices, the eye openings are
 * closed over with the photo's eyes, and the inner parts (mouth cavity, teeth, tongue) stay as
 * they are. Used to learn how the landmark network responds to each target on the user's face
 * (`learnResponse`) and by the closed-loop quality harness.
 *
 * @example
 * const face = await FaceRender.load(photo, photoLandmarks, photo.width, photo.height);
 * const canvas = face.render(weights, yawRadians, 0, 0); // a frame, as a camera would see it
 * face.project(out);                                      // where its 468 landmark vertices are
 */
import * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { loadGltfUrl } from '../../web/io/load-gltf';
import { RigModel } from '../../web/rig/rig-model';
import * as L from '../../web/rig/default-face/landmarks';

export interface FaceRenderOptions {
  /** Frame size in pixels (default 640×480). */
  size?: [number, number];
  /** Vertical field of view (default 40°) and camera distance (default 0.42 m: the face fills ~half the height). */
  fovDeg?: number;
  distance?: number;
  /**
   * The eyes: 'photo' (default) closes the eye openings over with the photo's own eyes (they do
   * not turn); 'rig' shows the rig's eyeballs through the openings (they turn with eyeLook*).
   */
  eyes?: 'photo' | 'rig';
  /** Ambient and key light intensities (defaults 1.6, 1.2) and the key light's direction (default (0.3, 0.4, 1)). */
  ambient?: number;
  key?: number;
  keyDir?: [number, number, number];
}

/** Quads between matching upper and lower lid vertices: the closed eye, skinned with the photo's eyes. */
function eyeFill(): number[] {
  const out: number[] = [];
  for (const [u, l] of [[L.LEFT_EYE_UPPER, L.LEFT_EYE_LOWER], [L.RIGHT_EYE_UPPER, L.RIGHT_EYE_LOWER]]) {
    for (let k = 0; k + 1 < u.length; k++) out.push(u[k], l[k], u[k + 1], u[k + 1], l[k], l[k + 1]);
  }
  return out;
}

export class FaceRender {
  readonly canvas: HTMLCanvasElement;
  /** Focal length of the camera in pixels. */
  readonly focalPx: number;
  readonly width: number;
  readonly height: number;
  private readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly head = new THREE.Group();
  private readonly camera: THREE.PerspectiveCamera;
  private readonly v = new THREE.Vector3();

  private constructor(readonly model: RigModel, private readonly skin: THREE.Mesh, root: THREE.Object3D, private readonly texture: THREE.Texture, o: FaceRenderOptions) {
    [this.width, this.height] = o.size ?? [640, 480];
    const fov = o.fovDeg ?? 40;
    this.focalPx = this.height / 2 / Math.tan((fov * Math.PI) / 360);
    this.scene.background = new THREE.Color(0x404040);
    this.scene.add(new THREE.AmbientLight(0xffffff, o.ambient ?? 1.6));
    const key = new THREE.DirectionalLight(0xffffff, o.key ?? 1.2);
    key.position.set(...(o.keyDir ?? [0.3, 0.4, 1]));
    this.scene.add(key);
    this.head.add(root);
    this.scene.add(this.head);
    this.camera = new THREE.PerspectiveCamera(fov, this.width / this.height, 0.01, 10);
    this.camera.position.set(0, 0, o.distance ?? 0.42);
    this.camera.updateMatrixWorld();
    this.canvas = document.createElement('canvas');
    this.canvas.width = this.width;
    this.canvas.height = this.height;
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setSize(this.width, this.height, false);
  }

  /**
   * Loads a fresh copy of the built-in face and skins it with `photo`, whose landmarks (image
   * pixels, 3 per landmark) are `landmarks` in a `photoWidth`×`photoHeight` image.
   */
  static async load(photo: TexImageSource, landmarks: Float32Array, photoWidth: number, photoHeight: number, o: FaceRenderOptions = {}): Promise<FaceRender> {
    const { gltf } = await loadGltfUrl(`${import.meta.env.BASE_URL}generated/canonical-face.glb`);
    return FaceRender.fromGltf(gltf, photo, landmarks, photoWidth, photoHeight, o);
  }

  /** As `load`, on a loaded copy of the built-in face, which it takes over (its skin is retextured). */
  static fromGltf(gltf: GLTF, photo: TexImageSource, landmarks: Float32Array, photoWidth: number, photoHeight: number, o: FaceRenderOptions = {}): FaceRender {
    const model = RigModel.fromObject(gltf.scene, 'face render');
    const texture = new THREE.Texture(photo as HTMLImageElement);
    texture.flipY = false;
    texture.colorSpace = THREE.SRGBColorSpace;
    texture.needsUpdate = true;
    const uvs = new Float32Array(468 * 2);
    for (let i = 0; i < 468; i++) { uvs[i * 2] = landmarks[i * 3] / photoWidth; uvs[i * 2 + 1] = landmarks[i * 3 + 1] / photoHeight; }
    let skin: THREE.Mesh | null = null;
    for (const b of model.bindings) {
      const g = b.mesh.geometry;
      if (g.attributes.position.count !== 468) continue;
      skin = b.mesh;
      g.setAttribute('uv', new THREE.BufferAttribute(uvs, 2));
      if (o.eyes !== 'rig') g.setIndex([...Array.from(g.index!.array), ...eyeFill()]);
      g.deleteAttribute('color');
      b.mesh.material = new THREE.MeshStandardMaterial({ map: texture, roughness: 0.8, metalness: 0, side: THREE.DoubleSide });
    }
    if (!skin) throw new Error('the built-in face has no 468-vertex skin');
    return new FaceRender(model, skin, gltf.scene, texture, o);
  }

  /** The rig's target names (the order `render` takes weights in). */
  get names(): string[] { return this.model.names; }

  /** Renders the face at `weights` with the head turned (radians, Euler YXZ); returns the canvas. */
  render(weights: ArrayLike<number>, yaw = 0, pitch = 0, roll = 0): HTMLCanvasElement {
    this.model.apply(weights);
    this.head.quaternion.setFromEuler(new THREE.Euler(pitch, yaw, roll, 'YXZ'));
    this.scene.updateMatrixWorld();
    this.renderer.render(this.scene, this.camera);
    return this.canvas;
  }

  /**
   * Where the last render's 468 landmark vertices are, as the landmark network reports them:
   * image pixels (x right, y down) and z away from the camera relative to the head's centre, in
   * pixels at the head's depth.
   */
  project(out: Float32Array): Float32Array {
    const { v, camera, width: W, height: H, focalPx: f } = this;
    const dRef = -new THREE.Vector3().setFromMatrixPosition(this.head.matrixWorld).applyMatrix4(camera.matrixWorldInverse).z;
    for (let i = 0; i < 468; i++) {
      this.skin.getVertexPosition(i, v).applyMatrix4(this.skin.matrixWorld).applyMatrix4(camera.matrixWorldInverse);
      const d = -v.z;
      out[i * 3] = W / 2 + (f * v.x) / d;
      out[i * 3 + 1] = H / 2 - (f * v.y) / d;
      out[i * 3 + 2] = ((d - dRef) * f) / dRef;
    }
    return out;
  }

  dispose() {
    this.renderer.dispose();
    this.texture.dispose();
    this.model.dispose();
  }
}
