/**
 * Direct manipulation (survey Eq 4.1): click the face to pin a point, drag a pin in the view plane
 * and the solver finds the smallest weight change that brings every pin where it should be. The
 * dragged pin only asks for its in-plane position; the other pins hold their places in 3D. Pins
 * are spheres that ride on the surface as the face deforms. Shift-click removes a pin.
 *
 * @example
 * const pins = new PinTool(viewport, () => model, pose, history);
 * pins.mirror = true; pins.clear();
 */
import * as THREE from 'three';
import type { RigModel } from '../rig/rig-model';
import type { CorePin } from '../core';
import type { Pose } from '../state/pose';
import type { History } from '../state/history';
import type { Viewport } from './viewport';

export interface Pin {
  vertices: [number, number, number];
  bary: [number, number, number];
  sphere: THREE.Mesh;
  /** Where this pin holds while another one is dragged (rig root space). */
  hold: THREE.Vector3;
  twin?: Pin;
}

const tmp = new THREE.Vector3();

/**
 * A ray hit on a mesh of the rig (its binding's `offset`, the hit `face` and world `point`) as a
 * surface point: the triangle's vertices in the core's numbering and the hit's barycentric weights
 * in the triangle as the core draws it now (morphed, root space); `ok` false for a degenerate one.
 */
export function surfacePointAt(m: RigModel, offset: number, face: THREE.Face, point: THREE.Vector3): { vertices: [number, number, number]; bary: [number, number, number]; ok: boolean } {
  const P = m.core.evaluated();
  const vertices: [number, number, number] = [offset + face.a, offset + face.b, offset + face.c];
  const local = m.root.worldToLocal(point.clone());
  const tri = vertices.map((i) => new THREE.Vector3(P[i * 3], P[i * 3 + 1], P[i * 3 + 2]));
  const w = new THREE.Vector3();
  const ok = !!new THREE.Triangle(tri[0], tri[1], tri[2]).getBarycoord(local, w);
  return { vertices, bary: [w.x, w.y, w.z], ok };
}

export class PinTool {
  readonly pins: Pin[] = [];
  mirror = false;
  private raycaster = new THREE.Raycaster();
  private dragging: { pin: Pin; plane: THREE.Plane; u: THREE.Vector3; v: THREE.Vector3; offset: THREE.Vector3 } | null = null;
  private material = new THREE.MeshStandardMaterial({ color: 0xffb13b, emissive: 0x6a3a00, roughness: 0.4, depthTest: false });
  private activeMaterial = new THREE.MeshStandardMaterial({ color: 0x52d1ff, emissive: 0x0b4a66, roughness: 0.4, depthTest: false });
  /** Called after each solve with the solver status and the worst pin miss (rig units). */
  onSolve: (status: number, miss: number) => void = () => {};

  constructor(private view: Viewport, private model: () => RigModel | null, private pose: Pose, private history: History) {
    const el = view.canvas;
    el.addEventListener('pointerdown', (e) => this.down(e));
    el.addEventListener('pointermove', (e) => this.move(e));
    el.addEventListener('pointerup', (e) => this.up(e));
    el.addEventListener('pointercancel', (e) => this.up(e));
    view.beforeRender(() => this.follow());
  }

  /** Rig-root space ↔ world. */
  private get root() { return this.model()?.root ?? null; }

  /** Position of a pinned surface point at the current weights, as drawn (rig root space). */
  pinPosition(pin: Pin, out = new THREE.Vector3()): THREE.Vector3 {
    const p = this.model()!.core.points(Uint32Array.from(pin.vertices), Float32Array.from(pin.bary));
    return out.set(p[0], p[1], p[2]);
  }

  /** Every pin's position as drawn, in one call into the core (x y z per pin, in `pins` order). */
  private pinPositions(): Float32Array {
    const n = this.pins.length;
    if (this.pinVerts.length !== n * 3) { this.pinVerts = new Uint32Array(n * 3); this.pinBary = new Float32Array(n * 3); }
    this.pins.forEach((p, k) => { this.pinVerts.set(p.vertices, k * 3); this.pinBary.set(p.bary, k * 3); });
    return this.model()!.core.points(this.pinVerts, this.pinBary);
  }
  private pinVerts = new Uint32Array(0);
  private pinBary = new Float32Array(0);

  private follow() {
    const m = this.model();
    if (!m || !this.pins.length) return;
    const root = m.root;
    const p = this.pinPositions();
    this.pins.forEach((pin, k) => {
      pin.sphere.position.copy(root.localToWorld(tmp.set(p[k * 3], p[k * 3 + 1], p[k * 3 + 2])));
      pin.sphere.scale.setScalar(this.view.rigRadius * 0.025);
    });
  }

  private hitPin(ndc: THREE.Vector2): Pin | null {
    this.raycaster.setFromCamera(ndc, this.view.camera);
    const hits = this.raycaster.intersectObjects(this.pins.map((p) => p.sphere), false);
    return hits.length ? this.pins.find((p) => p.sphere === hits[0].object) ?? null : null;
  }

  /** Pins the surface under a normalised device coordinate; returns the pin or null on a miss. */
  pinAt(ndc: THREE.Vector2): Pin | null {
    const m = this.model();
    if (!m) return null;
    this.raycaster.setFromCamera(ndc, this.view.camera);
    const hits = this.raycaster.intersectObjects(m.meshes, false);
    const hit = hits.find((h) => h.face);
    if (!hit || !hit.face) return null;
    const binding = m.bindings.find((b) => b.mesh === hit.object)!;
    const pin = this.makePin(binding.offset, hit.object as THREE.Mesh, hit.face, hit.point);
    if (this.mirror) {
      const local = this.root!.worldToLocal(hit.point.clone());
      const twin = this.pinAtRootPoint(new THREE.Vector3(-local.x, local.y, local.z));
      if (twin) { pin.twin = twin; twin.twin = pin; }
    }
    return pin;
  }

  /** Pins the surface point nearest a rig-space point, by casting along the camera's view through it. */
  private pinAtRootPoint(p: THREE.Vector3): Pin | null {
    const m = this.model()!;
    const world = m.root.localToWorld(p.clone());
    const dir = world.clone().sub(this.view.camera.position).normalize();
    this.raycaster.set(world.clone().addScaledVector(dir, -this.view.rigRadius * 4), dir);
    const hits = this.raycaster.intersectObjects(m.meshes, false);
    const hit = hits.find((h) => h.face && h.point.distanceTo(world) < this.view.rigRadius * 0.05);
    if (!hit || !hit.face) return null;
    const binding = m.bindings.find((b) => b.mesh === hit.object)!;
    return this.makePin(binding.offset, hit.object as THREE.Mesh, hit.face, hit.point);
  }

  private makePin(offset: number, mesh: THREE.Mesh, face: THREE.Face, point: THREE.Vector3): Pin {
    const { vertices: vi, bary } = surfacePointAt(this.model()!, offset, face, point);
    const sphere = new THREE.Mesh(new THREE.SphereGeometry(1, 16, 12), this.material);
    sphere.renderOrder = 10;
    this.view.overlay.add(sphere);
    const pin: Pin = { vertices: vi, bary, sphere, hold: new THREE.Vector3() };
    this.pins.push(pin);
    this.view.requestRender();
    return pin;
  }

  remove(pin: Pin) {
    for (const p of [pin, pin.twin]) {
      if (!p) continue;
      const i = this.pins.indexOf(p);
      if (i >= 0) this.pins.splice(i, 1);
      this.view.overlay.remove(p.sphere);
      p.sphere.geometry.dispose();
    }
    this.view.requestRender();
  }

  clear() {
    for (const p of [...this.pins]) this.remove(p);
  }

  private down(e: PointerEvent) {
    if (e.button !== 0 || !this.model()) return;
    const ndc = this.view.ndc(e);
    let pin = this.hitPin(ndc);
    if (pin && e.shiftKey) {
      this.remove(pin);
      e.preventDefault();
      return;
    }
    if (!pin && !e.altKey) pin = this.pinAt(ndc);
    if (!pin) return; // a miss: the orbit controls get the gesture
    e.preventDefault();
    e.stopImmediatePropagation();
    this.view.holdPointer(e);
    this.startDrag(pin, ndc);
  }

  /** Begins dragging `pin` from the pointer at `ndc`. */
  startDrag(pin: Pin, ndc: THREE.Vector2) {
    const m = this.model()!;
    const held = this.pinPositions();
    this.pins.forEach((p, k) => p.hold.set(held[k * 3], held[k * 3 + 1], held[k * 3 + 2]));
    const world = m.root.localToWorld(pin.hold.clone());
    const normal = this.view.camera.getWorldDirection(new THREE.Vector3());
    const plane = new THREE.Plane().setFromNormalAndCoplanarPoint(normal, world);
    // view-plane axes in rig root space
    const toRoot = new THREE.Matrix3().setFromMatrix4(new THREE.Matrix4().copy(m.root.matrixWorld).invert());
    const u = new THREE.Vector3().setFromMatrixColumn(this.view.camera.matrixWorld, 0).applyMatrix3(toRoot).normalize();
    const v = new THREE.Vector3().setFromMatrixColumn(this.view.camera.matrixWorld, 1).applyMatrix3(toRoot).normalize();
    this.raycaster.setFromCamera(ndc, this.view.camera);
    const at = this.raycaster.ray.intersectPlane(plane, new THREE.Vector3()) ?? world.clone();
    this.dragging = { pin, plane, u, v, offset: world.clone().sub(at) };
    this.history.record(this.pose.weights);
    m.core.weights.set(this.pose.weights);
    m.core.beginDrag();
    pin.sphere.material = this.activeMaterial;
    if (pin.twin) pin.twin.sphere.material = this.activeMaterial;
  }

  private move(e: PointerEvent) {
    if (!this.dragging) return;
    this.dragTo(this.view.ndc(e));
  }

  /** Moves the dragged pin under `ndc` and solves. */
  dragTo(ndc: THREE.Vector2) {
    const d = this.dragging;
    const m = this.model();
    if (!d || !m) return;
    this.raycaster.setFromCamera(ndc, this.view.camera);
    const at = this.raycaster.ray.intersectPlane(d.plane, new THREE.Vector3());
    if (!at) return;
    const target = m.root.worldToLocal(at.add(d.offset));
    this.solveFor(d.pin, target, d.u, d.v);
  }

  /** Solves with `pin` wanted at `target` (root space, in the view plane spanned by u, v). */
  solveFor(pin: Pin, target: THREE.Vector3, u: THREE.Vector3, v: THREE.Vector3) {
    const m = this.model()!;
    const list: CorePin[] = [];
    const twin = pin.twin;
    for (const p of this.pins) {
      if (p === pin) list.push({ vertices: p.vertices, bary: p.bary, target: [target.x, target.y, target.z], plane: { u: [u.x, u.y, u.z], v: [v.x, v.y, v.z] } });
      else if (p === twin) list.push({ vertices: p.vertices, bary: p.bary, target: [-target.x, target.y, target.z], plane: { u: [-u.x, u.y, u.z], v: [-v.x, v.y, v.z] } });
      else list.push({ vertices: p.vertices, bary: p.bary, target: [p.hold.x, p.hold.y, p.hold.z] });
    }
    const status = m.core.drag(list);
    const at = m.core.dragPoints, k = this.pins.indexOf(pin) * 3;
    const miss = new THREE.Vector3(at[k], at[k + 1], at[k + 2]).sub(target);
    const inPlane = Math.hypot(miss.dot(u), miss.dot(v));
    this.pose.setAll(m.core.weights, 'drag');
    this.onSolve(status, inPlane);
  }

  private up(e: PointerEvent) {
    if (!this.dragging) return;
    const { pin } = this.dragging;
    pin.sphere.material = this.material;
    if (pin.twin) pin.twin.sphere.material = this.material;
    this.dragging = null;
    this.view.releasePointer(e);
    this.view.requestRender();
  }
}
