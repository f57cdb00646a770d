/**
 * The tracked head rotation as the pose shows it: relative to the calibrated rest (if any), as a
 * quaternion kept on the pose's hemisphere, smoothed by a One-Euro filter (jitter at rest, no lag
 * in motion).
 *
 * @example
 * const head = new HeadFilter();
 * head.rest = fit.rotation.slice();             // after Calibrate neutral
 * head.apply(fit.rotation, pose.rotation, t);   // each frame (t in seconds)
 */
import { Matrix4, Quaternion } from 'three';
import { OneEuro } from './one-euro';

export class HeadFilter {
  /** The rest rotation (row-major 3×3) the head is shown relative to; null: the camera's axes. */
  rest: Float32Array | null = null;
  private readonly filter = new OneEuro(4, { minCutoff: 3, beta: 30 });
  private readonly q = [0, 0, 0, 1];
  private readonly m4 = new Matrix4();
  private readonly quat = new Quaternion();
  private readonly rel = new Float32Array(9);

  /** Writes the smoothed rotation of `rotation` (row-major 3×3) at `timeS` into `out` (a unit quaternion x, y, z, w). */
  apply(rotation: ArrayLike<number>, out: number[], timeS: number): void {
    let r = rotation;
    const b = this.rest;
    if (b) {
      // R · restᵀ
      const a = rotation, m = this.rel;
      for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) m[i * 3 + j] = a[i * 3] * b[j * 3] + a[i * 3 + 1] * b[j * 3 + 1] + a[i * 3 + 2] * b[j * 3 + 2];
      r = m;
    }
    this.m4.set(r[0], r[1], r[2], 0, r[3], r[4], r[5], 0, r[6], r[7], r[8], 0, 0, 0, 0, 1);
    this.quat.setFromRotationMatrix(this.m4).toArray(this.q);
    // on the output's hemisphere, so the filter never averages q with −q
    if (out[0] * this.q[0] + out[1] * this.q[1] + out[2] * this.q[2] + out[3] * this.q[3] < 0) for (let k = 0; k < 4; k++) this.q[k] = -this.q[k];
    this.filter.filter(this.q, timeS);
    const l = Math.hypot(this.q[0], this.q[1], this.q[2], this.q[3]) || 1;
    for (let k = 0; k < 4; k++) out[k] = this.q[k] / l;
  }
}
