/**
 * The three.js view: renderer, camera with orbit controls, an environment plus key/fill/rim
 * lights, and framing that fits any rig. Renders on demand (when something changed).
 *
 * @example
 * const view = new Viewport(canvas);
 * view.setRig(gltf.scene); view.requestRender();
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { RoomEnvironment } from 'three/examples/jsm/environments/RoomEnvironment.js';

export class Viewport {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(30, 1, 0.001, 100);
  readonly controls: OrbitControls;
  /** Holds the rig (the head pose goes on the rig's own head node, not here). */
  readonly head = new THREE.Group();
  /** Overlay objects (pins) drawn on top of the rig. */
  readonly overlay = new THREE.Group();
  private rig: THREE.Object3D | null = null;
  private pending = false;
  private onFrame: (() => void)[] = [];
  /** Size of the current rig's bounding sphere, for sizing manipulators. */
  rigRadius = 1;
  /** Pixels on the right covered by an overlay panel: the picture is centred in what is left. */
  private insetRight = 0;

  constructor(readonly canvas: HTMLCanvasElement) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio));
    this.renderer.toneMapping = THREE.ACESFilmicToneMapping;
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.scene.background = new THREE.Color(0x24272e);
    const pmrem = new THREE.PMREMGenerator(this.renderer);
    this.scene.environment = pmrem.fromScene(new RoomEnvironment(), 0.04).texture;
    this.scene.environmentIntensity = 0.55;
    const key = new THREE.DirectionalLight(0xfff1e0, 2.2);
    key.position.set(2, 3, 4);
    const fill = new THREE.DirectionalLight(0xdde8ff, 0.7);
    fill.position.set(-4, 1, 2);
    const rim = new THREE.DirectionalLight(0xffffff, 1.4);
    rim.position.set(0, 3, -4);
    this.scene.add(key, fill, rim, this.head, this.overlay);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => this.requestRender());
    new ResizeObserver(() => this.resize()).observe(canvas.parentElement ?? canvas);
    this.resize();
  }

  resize() {
    const el = this.canvas.parentElement ?? this.canvas;
    const w = Math.max(1, el.clientWidth), h = Math.max(1, el.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.applyInset(w, h);
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  /** Keeps the picture centred in the part of the view an overlay of `px` on the right leaves free. */
  setInsetRight(px: number) {
    if (Math.abs(px - this.insetRight) < 1) return;
    this.insetRight = px;
    this.resize();
  }

  private applyInset(w: number, h: number) {
    const inset = this.insetRight < w * 0.6 ? this.insetRight : 0;
    if (inset > 0) this.camera.setViewOffset(w, h, inset / 2, 0, w, h);
    else this.camera.clearViewOffset();
  }

  /** The free part of the view's width over its height (the aspect framing fits into). */
  private get freeAspect() {
    const el = this.canvas.parentElement ?? this.canvas;
    const w = Math.max(1, el.clientWidth), h = Math.max(1, el.clientHeight);
    const inset = this.insetRight < w * 0.6 ? this.insetRight : 0;
    return (w - inset) / h;
  }

  /** Shows a rig (replacing the previous one); frame it with `frame`. */
  setRig(root: THREE.Object3D) {
    if (this.rig) this.head.remove(this.rig);
    this.rig = root;
    this.head.add(root);
    this.head.updateMatrixWorld(true);
  }

  /**
   * Points the camera at the rig from the front, fitting `box` (in the rig root's space; default:
   * the whole rig). The rig is expected to face +z, as glTF characters do.
   */
  frame(box?: THREE.Box3) {
    if (!this.rig) return;
    this.head.updateMatrixWorld(true);
    const world = box && !box.isEmpty() ? box.clone().applyMatrix4(this.rig.matrixWorld) : new THREE.Box3().setFromObject(this.rig, true);
    const sphere = world.getBoundingSphere(new THREE.Sphere());
    const r = sphere.radius || 1;
    this.rigRadius = r;
    const vHalf = THREE.MathUtils.degToRad(this.camera.fov / 2);
    const hHalf = Math.atan(Math.tan(vHalf) * this.freeAspect);
    const dist = r / Math.sin(Math.min(vHalf, hHalf)) * 1.05;
    this.camera.near = dist / 100;
    this.camera.far = dist * 100;
    this.camera.position.copy(sphere.center).add(new THREE.Vector3(0, r * 0.05, dist));
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(sphere.center);
    this.controls.update();
    this.requestRender();
  }

  /** Calls `fn` before every rendered frame. */
  beforeRender(fn: () => void) {
    this.onFrame.push(fn);
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      for (const fn of this.onFrame) fn();
      this.renderer.render(this.scene, this.camera);
    });
  }

  /** Renders now (for tests and screenshots). */
  /** A pointer's position in the canvas's normalised device coordinates (x right, y up, −1…1). */
  ndc(e: { clientX: number; clientY: number }): THREE.Vector2 {
    const r = this.canvas.getBoundingClientRect();
    return new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
  }

  /** A tool takes the pointer for a drag: the orbit controls pause and the pointer is captured (synthetic pointers cannot be; the drag works without). */
  holdPointer(e: PointerEvent) {
    this.controls.enabled = false;
    try { this.canvas.setPointerCapture(e.pointerId); } catch { /* no active pointer */ }
  }

  /** …and gives it back when the drag ends. */
  releasePointer(e: PointerEvent) {
    this.controls.enabled = true;
    try { if (this.canvas.hasPointerCapture(e.pointerId)) this.canvas.releasePointerCapture(e.pointerId); } catch { /* already released */ }
  }

  renderNow() {
    for (const fn of this.onFrame) fn();
    this.renderer.render(this.scene, this.camera);
  }
}
