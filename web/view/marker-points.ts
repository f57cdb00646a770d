/**
 * A marker take's markers drawn over the built-in face as it plays: small points in the face
 * mesh's own space (so they turn with the head), at the take's frame for the player's time,
 * drawn over the surface; markers not seen in that frame are left out. Beside them (`showFit`),
 * smaller, where the rig puts each marker at the pose drawn: the gap is what the solve left.
 *
 * @example
 * const dots = new MarkerPoints();
 * dots.show(faceMesh, take, player.time);
 */
import * as THREE from 'three';
import { frameAt, type Take } from '../record/take';

/** `n` points drawn over everything, positions to fill in. */
function pointsOf(n: number, material: THREE.PointsMaterial, name: string, order: number): THREE.Points {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(n * 3), 3));
  const p = new THREE.Points(g, material);
  p.renderOrder = order;
  p.frustumCulled = false;
  p.name = name;
  return p;
}

/** Whether `p` exists, hangs on `parent` and holds `n` points. */
const fits = (p: THREE.Points | null, parent: THREE.Object3D, n: number): p is THREE.Points => !!p && p.parent === parent && (p.geometry.attributes.position as THREE.BufferAttribute).count === n;

export class MarkerPoints {
  private points: THREE.Points | null = null;
  private material = new THREE.PointsMaterial({ color: 0x52d1ff, size: 7, sizeAttenuation: false, depthTest: false, transparent: true, opacity: 0.95 });
  /** Where the rig puts the markers at the pose drawn (smaller, orange): the solve's fit beside the take's markers. */
  private fit: THREE.Points | null = null;
  private fitMaterial = new THREE.PointsMaterial({ color: 0xff7a1a, size: 5, sizeAttenuation: false, depthTest: false, transparent: true, opacity: 0.95 });
  /** How many markers the last `show` drew. */
  shown = 0;

  /** Draws `take`'s markers at `time` on `mesh` (hides them when either has none). */
  show(mesh: THREE.Mesh | null, take: Take | null, time: number) {
    const mk = take?.markers;
    if (!mesh || !take || !mk || !take.times.length) { this.hide(); return; }
    const M = mk.labels.length;
    if (!fits(this.points, mesh, M)) {
      this.hide();
      this.points = pointsOf(M, this.material, 'markers', 15);
      mesh.add(this.points);
    }
    const f = frameAt(take, time);
    const attr = this.points.geometry.attributes.position as THREE.BufferAttribute;
    const out = attr.array as Float32Array;
    let n = 0;
    for (let m = 0; m < M; m++) {
      if (!mk.valid[f * M + m]) continue;
      out.set(mk.xyz.subarray((f * M + m) * 3, (f * M + m) * 3 + 3), n * 3);
      n++;
    }
    this.points.geometry.setDrawRange(0, n);
    attr.needsUpdate = true;
    this.shown = n;
  }

  /**
   * Draws where the rig puts each marker at the pose drawn (`at`: x y z per marker, the core's
   * points at the take's marker binding, in the rig root's space; `root`: that root); null hides
   * them. Call it before each render while a marker take plays.
   */
  showFit(at: Float32Array | null, root?: THREE.Object3D) {
    if (!this.points || !at) { this.hideFit(); return; }
    const n = at.length / 3;
    if (!fits(this.fit, this.points.parent!, n)) {
      this.hideFit();
      this.fit = pointsOf(n, this.fitMaterial, 'marker-fit', 16);
      this.points.parent!.add(this.fit);
    }
    const attr = this.fit.geometry.attributes.position as THREE.BufferAttribute;
    // root space → the face mesh's own space (the markers' space)
    const mesh = this.points.parent!;
    root?.updateMatrixWorld(true);
    const m = new THREE.Matrix4().copy(mesh.matrixWorld).invert();
    if (root) m.multiply(root.matrixWorld);
    const v = new THREE.Vector3(), out = attr.array as Float32Array;
    for (let i = 0; i < n; i++) v.fromArray(at, i * 3).applyMatrix4(m).toArray(out, i * 3);
    attr.needsUpdate = true;
  }

  private hideFit() {
    if (this.fit) { this.fit.removeFromParent(); this.fit.geometry.dispose(); this.fit = null; }
  }

  hide() {
    if (this.points) { this.points.removeFromParent(); this.points.geometry.dispose(); this.points = null; }
    this.hideFit();
    this.shown = 0;
  }

  /** The drawn markers' world positions (for tests); `fit`: where the rig puts them instead (every marker). */
  worldPositions(fit = false): number[][] {
    const pts = fit ? this.fit : this.points;
    if (!pts) return [];
    const a = pts.geometry.attributes.position, v = new THREE.Vector3(), out: number[][] = [];
    pts.updateMatrixWorld(true);
    const n = fit ? a.count : this.shown;
    for (let i = 0; i < n; i++) out.push(v.fromBufferAttribute(a, i).applyMatrix4(pts.matrixWorld).toArray());
    return out;
  }
}
