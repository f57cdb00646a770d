/**
 * Placing markers by hand: while on, each marker of a marker take is a small sphere where it sits
 * on the built-in face (riding on the surface as the face deforms); drag one over the face and it
 * lands on the surface point under the pointer (its triangle and barycentric weights, as a drag pin
 * does). The tool only reports the new place (`onPlaced`); the caller keeps it and solves again.
 *
 * @example
 * const placer = new MarkerPlacer(view, () => model);
 * placer.onPlaced = (label, point) => { placed[label] = point; };
 * placer.show(take.labels, points);
 */
import * as THREE from 'three';
import type { RigModel } from '../rig/rig-model';
import { bindingOf, type SurfacePoint } from '../mocap/marker-placement';
import type { Viewport } from './viewport';
import { surfacePointAt } from './pins';

const tmp = new THREE.Vector3();

export class MarkerPlacer {
  private labels: string[] = [];
  private points: SurfacePoint[] = [];
  private spheres: THREE.Mesh[] = [];
  /** `points` as the core takes them (made again when a point moves). */
  private binding: ReturnType<typeof bindingOf> | null = null;
  private dragging: { index: number; point: SurfacePoint | null } | null = null;
  private raycaster = new THREE.Raycaster();
  private material = new THREE.MeshStandardMaterial({ color: 0x52d1ff, emissive: 0x0b4a66, roughness: 0.4, depthTest: false });
  private placedMaterial = new THREE.MeshStandardMaterial({ color: 0x7dff8a, emissive: 0x125a1a, roughness: 0.4, depthTest: false });
  private activeMaterial = new THREE.MeshStandardMaterial({ color: 0xffb13b, emissive: 0x6a3a00, roughness: 0.4, depthTest: false });
  /** Labels placed by hand (drawn green). */
  private manual = new Set<string>();
  /** Called when a marker is dropped on the face, with its new surface point. */
  onPlaced: (label: string, point: SurfacePoint) => void = () => {};
  /** Called as a drag starts (the label), for the status line. */
  onPick: (label: string) => void = () => {};

  constructor(private view: Viewport, private model: () => RigModel | null) {
    const el = view.canvas;
    // capture: the placer gets the pointer before the pins and the orbit controls
    el.addEventListener('pointerdown', (e) => this.down(e), { capture: true });
    el.addEventListener('pointermove', (e) => this.move(e), { capture: true });
    el.addEventListener('pointerup', (e) => this.up(e), { capture: true });
    el.addEventListener('pointercancel', (e) => this.up(e), { capture: true });
    view.beforeRender(() => this.follow());
  }

  get active() { return this.spheres.length > 0; }

  /** Shows `labels`' markers at `points` (vertex indices of the face's first mesh); `manual`: those placed by hand. */
  show(labels: string[], points: SurfacePoint[], manual: Iterable<string> = []) {
    this.hide();
    this.labels = [...labels];
    this.points = points.map((p) => ({ vertices: [...p.vertices], bary: [...p.bary] }) as SurfacePoint);
    this.binding = null;
    this.manual = new Set(manual);
    for (const l of labels) {
      const s = new THREE.Mesh(new THREE.SphereGeometry(1, 12, 8), this.manual.has(l) ? this.placedMaterial : this.material);
      s.renderOrder = 12;
      s.name = `marker:${l}`;
      this.view.overlay.add(s);
      this.spheres.push(s);
    }
    this.view.requestRender();
  }

  hide() {
    for (const s of this.spheres) { this.view.overlay.remove(s); s.geometry.dispose(); }
    this.spheres = [];
    this.dragging = null;
    this.view.requestRender();
  }

  /** Where marker `label` is drawn, in client pixels (null: not shown). */
  screenPosition(label: string): [number, number] | null {
    const i = this.labels.indexOf(label);
    if (i < 0 || !this.spheres[i]) return null;
    this.follow();
    const p = this.spheres[i].position.clone().project(this.view.camera);
    const r = this.view.canvas.getBoundingClientRect();
    return [r.left + ((p.x + 1) / 2) * r.width, r.top + ((1 - p.y) / 2) * r.height];
  }

  private follow() {
    const m = this.model();
    if (!m || !this.spheres.length) return;
    this.binding ??= bindingOf(this.points);
    const at = m.core.points(this.binding.vertices, this.binding.bary);
    this.spheres.forEach((s, k) => {
      s.position.copy(m.root.localToWorld(tmp.set(at[k * 3], at[k * 3 + 1], at[k * 3 + 2])));
      s.scale.setScalar(this.view.rigRadius * (this.dragging?.index === k ? 0.016 : 0.011));
    });
  }

  /** The marker drawn nearest the pointer, within 12 px. */
  private nearest(e: PointerEvent): number {
    let best = -1, bestD = 12;
    this.labels.forEach((l, i) => {
      const p = this.screenPosition(l);
      if (!p) return;
      const d = Math.hypot(p[0] - e.clientX, p[1] - e.clientY);
      if (d < bestD) { bestD = d; best = i; }
    });
    return best;
  }

  /** The face's surface point under the pointer (its first mesh, the skin, which markers sit on). */
  private surfaceAt(ndc: THREE.Vector2): SurfacePoint | null {
    const m = this.model();
    const skin = m?.bindings[0];
    if (!m || !skin) return null;
    this.raycaster.setFromCamera(ndc, this.view.camera);
    const hit = this.raycaster.intersectObject(skin.mesh, false).find((h) => h.face);
    if (!hit || !hit.face) return null;
    const { vertices, bary, ok } = surfacePointAt(m, skin.offset, hit.face, hit.point);
    return ok ? { vertices, bary } : null;
  }

  private down(e: PointerEvent) {
    if (e.button !== 0 || !this.spheres.length) return;
    const i = this.nearest(e);
    if (i < 0) return; // not on a marker: the pins and the orbit controls get the gesture
    e.preventDefault();
    e.stopImmediatePropagation();
    this.view.holdPointer(e);
    this.dragging = { index: i, point: null };
    this.spheres[i].material = this.activeMaterial;
    this.onPick(this.labels[i]);
    this.view.requestRender();
  }

  private move(e: PointerEvent) {
    const d = this.dragging;
    if (!d) return;
    e.stopImmediatePropagation();
    const at = this.surfaceAt(this.view.ndc(e));
    if (!at) return; // off the face: the marker stays where it was last on it
    d.point = at;
    this.points[d.index] = at;
    this.binding = null;
    this.view.requestRender();
  }

  private up(e: PointerEvent) {
    const d = this.dragging;
    if (!d) return;
    e.stopImmediatePropagation();
    this.dragging = null;
    this.view.releasePointer(e);
    const label = this.labels[d.index];
    if (d.point) {
      this.manual.add(label);
      this.onPlaced(label, d.point);
    }
    this.spheres[d.index].material = this.manual.has(label) ? this.placedMaterial : this.material;
    this.view.requestRender();
  }
}
