/**
 * A marker take's markers drawn over the built-in face as it plays: small points in the face
 * mesh's own space (so they turn with the head), at the take's frame for the player's time,
 * drawn over the surface; markers not seen in that frame are left out.
 *
 * @example
 * const dots = new MarkerPoints();
 * dots.show(faceMesh, take, player.time);
 */
import * as THREE from 'three';
import type { Take } from '../record/take';

export class MarkerPoints {
  private points: THREE.Points | null = null;
  private material = new THREE.PointsMaterial({ color: 0x52d1ff, size: 7, sizeAttenuation: false, depthTest: false, transparent: true, opacity: 0.95 });
  /** How many markers the last `show` drew. */
  shown = 0;

  /** Draws `take`'s markers at `time` on `mesh` (hides them when either has none). */
  show(mesh: THREE.Mesh | null, take: Take | null, time: number) {
    const mk = take?.markers;
    if (!mesh || !take || !mk || !take.times.length) { this.hide(); return; }
    const M = mk.labels.length;
    if (!this.points || this.points.parent !== mesh || (this.points.geometry.attributes.position as THREE.BufferAttribute).count !== M) {
      this.hide();
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(M * 3), 3));
      this.points = new THREE.Points(g, this.material);
      this.points.renderOrder = 15;
      this.points.frustumCulled = false;
      this.points.name = 'markers';
      mesh.add(this.points);
    }
    // the frame at or before `time`
    let lo = 0, hi = take.times.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (take.times[mid] <= time) lo = mid; else hi = mid - 1; }
    const f = lo;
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

  hide() {
    if (this.points) { this.points.removeFromParent(); this.points.geometry.dispose(); this.points = null; }
    this.shown = 0;
  }

  /** The drawn markers' world positions (for tests). */
  worldPositions(): number[][] {
    if (!this.points) return [];
    const a = this.points.geometry.attributes.position, v = new THREE.Vector3(), out: number[][] = [];
    this.points.updateMatrixWorld(true);
    for (let i = 0; i < this.shown; i++) out.push(v.fromBufferAttribute(a, i).applyMatrix4(this.points.matrixWorld).toArray());
    return out;
  }
}
