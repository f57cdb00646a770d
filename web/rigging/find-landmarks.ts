/**
 * Landmarks on a head mesh, found the way the studio finds them on a camera frame: the head is
 * rendered from the front (three.js, offscreen, neutral light; the front and up axes are searched
 * when the file's orientation is not the usual one), the studio's face detector and landmark
 * network read the render, and each 2D landmark is lifted onto the mesh through a position pass
 * (each pixel's scene-space surface point). Landmark i is the template's vertex i.
 *
 * @example
 * const found = await findLandmarks(head, { draw: [...head meshes, ...eyes], detect: (c) => tracker.landmarksOf(c) });
 * if (!found) showMessage('no face found on the render: place the landmarks by hand');
 */
import * as THREE from 'three';
import type { HeadMesh } from './head-mesh';

export const LANDMARKS = 468;

export interface FoundLandmarks {
  /** Scene-space points on the head, 3 per landmark (NaN where the landmark is not on the head). */
  points: Float32Array;
  /** The view the face was found in. */
  front: THREE.Vector3;
  up: THREE.Vector3;
  /** The render the network read (a data URL), for showing, and the landmarks on it (x y pixels, top-left origin). */
  image: string;
  pixels: Float32Array;
  size: number;
  /** The head's surface point under a pixel of the render (the head pixel nearest within 4), or null. */
  lift(x: number, y: number): [number, number, number] | null;
}

export interface FindOptions {
  /** Objects drawn on the render besides the head (its eyes, teeth): they hide what is behind them. */
  draw: THREE.Object3D[];
  /** The landmark network on an image: pixel coordinates, 3 per landmark, or null with no face. */
  detect: (image: HTMLCanvasElement) => Promise<Float32Array | null>;
  /** The render's size in pixels (default 512). */
  size?: number;
}

/** Front and up axes tried in turn: glTF's +Z/+Y first, then Z-up files and the other sides. */
const VIEWS: [number[], number[]][] = [
  [[0, 0, 1], [0, 1, 0]], [[0, -1, 0], [0, 0, 1]], [[0, 1, 0], [0, 0, 1]], [[0, 0, -1], [0, 1, 0]],
  [[1, 0, 0], [0, 1, 0]], [[-1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 0, 1]], [[-1, 0, 0], [0, 0, 1]],
];

function headProxy(head: HeadMesh): THREE.BufferGeometry {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(head.positions, 3));
  g.setIndex(new THREE.BufferAttribute(head.triangles, 1));
  return g;
}

/** Writes each fragment's scene-space position (alpha 1); occluders write alpha 0. */
const positionMaterial = (occluder: boolean) => new THREE.ShaderMaterial({
  vertexShader: 'varying vec3 vP; void main() { vec4 w = modelMatrix * vec4(position, 1.0); vP = w.xyz; gl_Position = projectionMatrix * viewMatrix * w; }',
  fragmentShader: `varying vec3 vP; void main() { gl_FragColor = vec4(vP, ${occluder ? '0.0' : '1.0'}); }`,
  side: THREE.DoubleSide,
});

export async function findLandmarks(head: HeadMesh, o: FindOptions): Promise<FoundLandmarks | null> {
  const size = o.size ?? 512;
  const box = new THREE.Box3().setFromBufferAttribute(new THREE.BufferAttribute(head.positions, 3));
  const center = box.getCenter(new THREE.Vector3());
  const radius = box.getSize(new THREE.Vector3()).length() / 2;
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = size;
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setSize(size, size, false);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  const camera = new THREE.PerspectiveCamera(24, 1, radius * 0.05, radius * 20);
  // what is drawn: the head's own meshes and the given objects, under neutral light
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x8a8f96);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x555555, 2.2));
  const key = new THREE.DirectionalLight(0xffffff, 1.4);
  scene.add(key, key.target);
  const drawn = [...new Set([...head.primitives.map((p) => p.mesh), ...o.draw])];
  const target = new THREE.WebGLRenderTarget(size, size, { type: renderer.extensions.has('EXT_color_buffer_float') ? THREE.FloatType : THREE.HalfFloatType });
  const posScene = new THREE.Scene();
  posScene.background = new THREE.Color(0, 0, 0);
  const proxy = new THREE.Mesh(headProxy(head), positionMaterial(false));
  posScene.add(proxy);
  const occluders = o.draw.map((d) => { const c = d.clone(); c.traverse((x) => { if ((x as THREE.Mesh).isMesh) (x as THREE.Mesh).material = positionMaterial(true); }); return c; });
  try {
    // draw the objects where they are in the file's scene, without taking them out of it
    for (const d of drawn) {
      const holder = new THREE.Group();
      holder.matrixAutoUpdate = false;
      holder.matrix.copy(d.parent ? d.parent.matrixWorld : new THREE.Matrix4());
      scene.add(holder);
      const c = d.clone();
      holder.add(c);
      c.updateMatrixWorld(true);
    }
    for (const c of occluders) {
      const holder = new THREE.Group();
      holder.matrixAutoUpdate = false;
      const src = o.draw[occluders.indexOf(c)];
      holder.matrix.copy(src.parent ? src.parent.matrixWorld : new THREE.Matrix4());
      holder.add(c);
      posScene.add(holder);
    }
    for (const [front, up] of VIEWS) {
      const f = new THREE.Vector3(...front), u = new THREE.Vector3(...up);
      camera.position.copy(center).addScaledVector(f, radius / Math.tan(THREE.MathUtils.degToRad(12)) * 0.9);
      camera.up.copy(u);
      camera.lookAt(center);
      camera.updateMatrixWorld();
      key.position.copy(camera.position).addScaledVector(u, radius);
      key.target.position.copy(center);
      renderer.setRenderTarget(null);
      renderer.render(scene, camera);
      const lm = await o.detect(canvas);
      if (!lm) continue;
      // the position pass, read back whole (small) and sampled at each landmark
      renderer.setRenderTarget(target);
      renderer.render(posScene, camera);
      const buf = new Float32Array(size * size * 4);
      if (target.texture.type === THREE.FloatType) renderer.readRenderTargetPixels(target, 0, 0, size, size, buf);
      else {
        const half = new Uint16Array(size * size * 4);
        renderer.readRenderTargetPixels(target, 0, 0, size, size, half);
        for (let i = 0; i < half.length; i++) buf[i] = THREE.DataUtils.fromHalfFloat(half[i]);
      }
      renderer.setRenderTarget(null);
      const w = size, h = size;
      const lift = (px: number, py: number): [number, number, number] | null => {
        let best = Infinity, out: [number, number, number] | null = null;
        for (let dy = -4; dy <= 4; dy++) {
          for (let dx = -4; dx <= 4; dx++) {
            const x = Math.round(px) + dx, y = h - 1 - (Math.round(py) + dy);
            if (x < 0 || y < 0 || x >= w || y >= h) continue;
            const k = (y * w + x) * 4;
            if (buf[k + 3] < 0.5) continue;
            const d2 = dx * dx + dy * dy;
            if (d2 < best) { best = d2; out = [buf[k], buf[k + 1], buf[k + 2]]; }
          }
        }
        return out;
      };
      const points = new Float32Array(LANDMARKS * 3).fill(NaN), pixels = new Float32Array(LANDMARKS * 2);
      for (let i = 0; i < LANDMARKS; i++) {
        pixels[i * 2] = lm[i * 3];
        pixels[i * 2 + 1] = lm[i * 3 + 1];
        const p = lift(lm[i * 3], lm[i * 3 + 1]);
        if (p) points.set(p, i * 3);
      }
      return { points, front: f, up: u, image: canvas.toDataURL('image/jpeg', 0.85), pixels, size, lift };
    }
    return null;
  } finally {
    target.dispose();
    proxy.geometry.dispose();
    renderer.dispose();
    renderer.forceContextLoss();
  }
}
