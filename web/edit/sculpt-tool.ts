/**
 * Sculpting on the mesh: pointer strokes that run the core's brushes (grab, smooth, inflate,
 * relax, mask; see `wasm-core/src/edit/brush.rs`) on the target being edited, with a brush cursor
 * on the surface. The radius is set in screen pixels and mapped to the surface at the brush's
 * depth. While a stroke runs, the mesh under it is drawn from the core's morphed positions and
 * normals (so what you see is exactly what the core holds); when it ends, the edited shape's morph
 * attributes (positions and normals) replace the old ones in a new geometry and the edit becomes
 * one undo step.
 *
 * @example
 * const tool = new SculptTool(view, () => model, hooks);
 * tool.settings.brush = 'grab'; tool.enabled = true;
 */
import * as THREE from 'three';
import type { Viewport } from '../view/viewport';
import type { RigModel, MorphBinding } from '../rig/rig-model';
import { rigMirrorMap } from './mirror-maps';
import { normalDelta, positionsOf, shallowGeometry, triangles } from './write-targets';
import { vertexNormals } from '../rig/default-face/mesh-tools';

export const BRUSHES = ['grab', 'smooth', 'inflate', 'relax', 'mask'] as const;
export type BrushKind = (typeof BRUSHES)[number];

export interface SculptSettings {
  brush: BrushKind;
  /** Brush radius in screen pixels (default 40). */
  radiusPx: number;
  /** Strength in [-1, 1] (default 0.5; negative deflates or erases the mask). */
  strength: number;
  /** Mirror strokes across x = 0 (default true). */
  symmetric: boolean;
  /** The target being edited (its shape nearest the current weight takes the strokes). */
  target: string | null;
}

export interface SculptHooks {
  /** Before a stroke changes the rig (record the undo step). */
  before(): void;
  /** After a stroke wrote into the scene (`inPlace`), or when the edited shape is new on the mesh it touched and the rig must be rewritten with `delta`. */
  committed(result: { inPlace: true } | { inPlace: false; shape: number; delta: Float32Array }): void;
  /** Why a stroke could not start. */
  refuse(message: string): void;
}

interface Stroke {
  model: RigModel;
  binding: MorphBinding;
  shape: number;
  original: THREE.BufferGeometry;
  live: THREE.BufferGeometry;
  plane: THREE.Plane;
  start: THREE.Vector3;
  lastDab: THREE.Vector3;
  radius: number;
}

const CODES: Record<BrushKind, number> = { grab: 0, smooth: 1, inflate: 2, relax: 3, mask: 4 };

export class SculptTool {
  readonly settings: SculptSettings = { brush: 'grab', radiusPx: 40, strength: 0.5, symmetric: true, target: null };
  private on = false;
  private stroke: Stroke | null = null;
  private raycaster = new THREE.Raycaster();
  private cursor: THREE.Mesh;
  private setUp = new WeakSet<RigModel>();
  /** The mask survives the rig being rebuilt (edits rebuild the core). */
  private mask: Float32Array | null = null;
  /** Unmatched mirror vertices were reported for this rig. */
  private reported = new WeakSet<RigModel>();
  onInfo: (message: string) => void = () => {};

  constructor(private view: Viewport, private model: () => RigModel | null, private hooks: SculptHooks) {
    const ring = new THREE.RingGeometry(0.92, 1, 48);
    this.cursor = new THREE.Mesh(ring, new THREE.MeshBasicMaterial({ color: 0xffb13b, side: THREE.DoubleSide, depthTest: false, transparent: true, opacity: 0.9 }));
    this.cursor.renderOrder = 20;
    this.cursor.visible = false;
    this.cursor.name = 'brush-cursor';
    view.overlay.add(this.cursor);
    const el = view.canvas;
    // capture: the brush gets the pointer before the pins and the orbit controls
    el.addEventListener('pointerdown', (e) => this.down(e), { capture: true });
    el.addEventListener('pointermove', (e) => this.move(e), { capture: true });
    el.addEventListener('pointerup', (e) => this.up(e), { capture: true });
    el.addEventListener('pointercancel', (e) => this.up(e), { capture: true });
    el.addEventListener('pointerleave', () => { if (!this.stroke) { this.cursor.visible = false; view.requestRender(); } });
  }

  get enabled() { return this.on; }
  set enabled(v: boolean) {
    this.on = v;
    if (!v) { this.cursor.visible = false; this.view.requestRender(); }
  }
  get stroking() { return !!this.stroke; }
  /** The sculpt mask, one value per core vertex (1: protected), or null before any mask paint. */
  get maskValues(): Float32Array | null { return this.mask; }
  clearMask() { this.mask = null; const m = this.model(); if (m && this.setUp.has(m)) m.core.mask.fill(0); }
  invertMask() {
    const m = this.model();
    if (!m) return;
    this.ensureSetUp(m);
    const k = m.core.mask;
    for (let i = 0; i < k.length; i++) k[i] = 1 - k[i];
    this.mask = k.slice();
  }

  private hit(ndc: THREE.Vector2, m: RigModel) {
    this.raycaster.setFromCamera(ndc, this.view.camera);
    return this.raycaster.intersectObjects(m.meshes, false).find((h) => h.face) ?? null;
  }

  /** World units per screen pixel at `point`. */
  private worldPerPixel(point: THREE.Vector3): number {
    const cam = this.view.camera;
    const d = point.clone().sub(cam.position).dot(cam.getWorldDirection(new THREE.Vector3()));
    return (2 * d * Math.tan(THREE.MathUtils.degToRad(cam.fov / 2))) / (this.view.canvas.clientHeight || 1);
  }

  /** The core is set up for sculpting this rig (triangles of every mesh, mirror twins, the mask). */
  private ensureSetUp(m: RigModel) {
    if (this.setUp.has(m)) return;
    const tris: number[] = [];
    for (const b of m.bindings) for (const i of triangles(b.mesh.geometry)) tris.push(i + b.offset);
    const mirror = rigMirrorMap(m);
    m.core.sculptSetup(Uint32Array.from(tris), mirror.twin);
    if (this.mask && this.mask.length === m.core.vertexCount) m.core.mask.set(this.mask);
    this.setUp.add(m);
    if (mirror.unmatched.length && !this.reported.has(m)) {
      this.reported.add(m);
      this.onInfo(`X-symmetry: ${mirror.unmatched.map((u) => `${u.count} vertices of ${u.mesh}`).join(', ')} have no mirror twin; strokes there are not mirrored.`);
    }
  }

  /** The flattened index of the edited target's shape with the largest coefficient now (or its last shape). */
  private shapeOf(m: RigModel, name: string): number {
    let s = 0;
    for (const t of m.targets) {
      if (t.name === name) {
        const c = m.core.coefficients;
        let best = s + t.knots.length - 1;
        for (let j = 0; j < t.knots.length; j++) if (Math.abs(c[s + j]) > Math.abs(c[best])) best = s + j;
        return best;
      }
      s += t.knots.length;
    }
    return -1;
  }

  private down(e: PointerEvent) {
    if (!this.on || e.button !== 0 || e.altKey || this.stroke) return;
    const m = this.model();
    if (!m) return;
    const h = this.hit(this.view.ndc(e), m);
    if (!h) return; // a miss orbits
    e.preventDefault();
    e.stopImmediatePropagation();
    const brush = this.settings.brush;
    let shape = 0;
    if (brush !== 'mask') {
      if (!this.settings.target) { this.hooks.refuse('Pick the target to sculpt in the Edit panel first.'); return; }
      shape = this.shapeOf(m, this.settings.target);
      if (shape < 0) { this.hooks.refuse(`There is no target "${this.settings.target}" to sculpt.`); return; }
    }
    const binding = m.bindings.find((b) => b.mesh === h.object)!;
    this.ensureSetUp(m);
    const scale = m.root.matrixWorld.getMaxScaleOnAxis() || 1;
    const radius = (this.settings.radiusPx * this.worldPerPixel(h.point)) / scale;
    const center = m.root.worldToLocal(h.point.clone());
    if (brush !== 'mask') this.hooks.before();
    try {
      m.core.strokeBegin({ shape, brush: CODES[brush], center: center.toArray(), radius, first: binding.offset, end: binding.offset + binding.mesh.geometry.attributes.position.count, strength: this.settings.strength, symmetric: this.settings.symmetric });
    } catch (err) {
      const msg = (err as Error).message;
      this.hooks.refuse(/weight ~0/.test(msg) ? `Dial "${this.settings.target}" in first: its weight is 0 in this mix, and a sculpt is stored divided by it (edit in context).` : `The stroke could not start: ${msg}`);
      return;
    }
    this.view.holdPointer(e);
    const original = binding.mesh.geometry;
    const live = this.liveGeometry(original, m, binding);
    binding.mesh.geometry = live;
    const normal = this.view.camera.getWorldDirection(new THREE.Vector3());
    this.stroke = { model: m, binding, shape, original, live, plane: new THREE.Plane().setFromNormalAndCoplanarPoint(normal, h.point), start: h.point.clone(), lastDab: center.clone(), radius };
    if (brush !== 'grab') this.dabAt(center);
    this.showCursor(h.point, h.face!.normal, h.object, radius * scale);
  }

  /** A plain geometry for the stroke's mesh, drawn from the core's morphed positions and normals. */
  private liveGeometry(g: THREE.BufferGeometry, m: RigModel, b: MorphBinding): THREE.BufferGeometry {
    const live = shallowGeometry(g);
    live.morphAttributes = {};
    const n = g.attributes.position.count;
    const pos = new THREE.Float32BufferAttribute(m.core.morphedView.slice(b.offset * 3, (b.offset + n) * 3), 3);
    pos.setUsage(THREE.DynamicDrawUsage);
    live.setAttribute('position', pos);
    const nrm = new THREE.Float32BufferAttribute(m.core.normals.slice(b.offset * 3, (b.offset + n) * 3), 3);
    nrm.setUsage(THREE.DynamicDrawUsage);
    live.setAttribute('normal', nrm);
    live.computeBoundingSphere();
    return live;
  }

  /** Copies the core's morphed positions and normals into the stroke's geometry. */
  private redraw() {
    const s = this.stroke!;
    const n = s.live.attributes.position.count, o = s.binding.offset * 3;
    const pos = s.live.attributes.position as THREE.BufferAttribute, nrm = s.live.attributes.normal as THREE.BufferAttribute;
    (pos.array as Float32Array).set(s.model.core.morphedView.subarray(o, o + n * 3));
    (nrm.array as Float32Array).set(s.model.core.normals.subarray(o, o + n * 3));
    pos.needsUpdate = true;
    nrm.needsUpdate = true;
    this.view.requestRender();
  }

  private dabAt(center: THREE.Vector3) {
    const s = this.stroke!;
    s.model.core.strokeDab(center.x, center.y, center.z);
    s.lastDab.copy(center);
    this.redraw();
  }

  private showCursor(point: THREE.Vector3, faceNormal: THREE.Vector3, object: THREE.Object3D, radiusWorld: number) {
    const n = faceNormal.clone().transformDirection(object.matrixWorld);
    this.cursor.position.copy(point).addScaledVector(n, radiusWorld * 0.02);
    this.cursor.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), n);
    this.cursor.scale.setScalar(radiusWorld);
    (this.cursor.material as THREE.MeshBasicMaterial).color.set(this.settings.brush === 'mask' ? 0x52d1ff : 0xffb13b);
    this.cursor.visible = true;
    this.view.requestRender();
  }

  private move(e: PointerEvent) {
    if (!this.on) return;
    const m = this.model();
    if (!m) return;
    const ndc = this.view.ndc(e);
    const s = this.stroke;
    if (!s) {
      // hover: the cursor on the surface, sized as the brush would be
      const h = this.hit(ndc, m);
      if (!h) { if (this.cursor.visible) { this.cursor.visible = false; this.view.requestRender(); } return; }
      this.showCursor(h.point, h.face!.normal, h.object, this.settings.radiusPx * this.worldPerPixel(h.point));
      return;
    }
    e.stopImmediatePropagation();
    this.raycaster.setFromCamera(ndc, this.view.camera);
    if (this.settings.brush === 'grab') {
      const at = this.raycaster.ray.intersectPlane(s.plane, new THREE.Vector3());
      if (!at) return;
      const toRoot = new THREE.Matrix3().setFromMatrix4(new THREE.Matrix4().copy(m.root.matrixWorld).invert());
      const moved = at.clone().sub(s.start).applyMatrix3(toRoot);
      m.core.strokeGrab(moved.x, moved.y, moved.z);
      this.redraw();
      this.cursor.position.copy(at);
      return;
    }
    const h = this.raycaster.intersectObject(s.binding.mesh, false).find((x) => x.face);
    if (!h) return;
    const c = m.root.worldToLocal(h.point.clone());
    this.showCursor(h.point, h.face!.normal, h.object, s.radius * (m.root.matrixWorld.getMaxScaleOnAxis() || 1));
    if (c.distanceTo(s.lastDab) >= s.radius * 0.2) this.dabAt(c);
  }

  private up(e: PointerEvent) {
    const s = this.stroke;
    if (!s) return;
    e.stopImmediatePropagation();
    this.stroke = null;
    this.view.releasePointer(e);
    this.finish(s);
  }

  /** Ends a stroke in progress (e.g. before saving); returns whether there was one. */
  end(): boolean {
    const s = this.stroke;
    if (!s) return false;
    this.stroke = null;
    this.view.controls.enabled = true;
    this.finish(s);
    return true;
  }

  private finish(s: Stroke) {
    const core = s.model.core;
    core.strokeEnd();
    s.binding.mesh.geometry = s.original;
    s.live.dispose();
    if (this.settings.brush === 'mask') { this.mask = core.mask.slice(); this.view.requestRender(); return; }
    const delta = core.shapeDelta(s.shape);
    const j = s.binding.influence[s.shape];
    if (j < 0 || !s.original.morphTargetsRelative) { this.hooks.committed({ inPlace: false, shape: s.shape, delta }); return; }
    // the edited shape's attributes replaced in a new geometry (the old one stays with the undo step)
    const g = s.original, n = g.attributes.position.count, o = s.binding.offset * 3;
    const ng = shallowGeometry(g);
    const d = delta.slice(o, o + n * 3);
    ng.morphAttributes.position = g.morphAttributes.position!.map((a, i) => (i === j ? new THREE.Float32BufferAttribute(d, 3) : a));
    if (g.morphAttributes.normal?.length) {
      const base = positionsOf(g);
      const tris = triangles(g);
      const nd = normalDelta(base, d, tris, vertexNormals(base, tris));
      ng.morphAttributes.normal = g.morphAttributes.normal.map((a, i) => (i === j ? new THREE.Float32BufferAttribute(nd, 3) : a));
    }
    s.binding.mesh.geometry = ng;
    this.hooks.committed({ inPlace: true });
    this.view.requestRender();
  }
}
