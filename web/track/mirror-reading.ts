/**
 * Reading the face both ways round: the landmark network also reads the crop flipped left to right,
 * and each landmark takes its mirror twin's reading, flipped back. The network's own left/right
 * bias (MediaPipe's right eye reads smaller than its left) cancels in the mean of the two, and so
 * does much of its frame-to-frame wobble.
 *
 * Two readings per frame would double the network's time, so the tracker alternates: one frame
 * direct, the next mirrored, each averaged with the last frame's reading (the other way round),
 * moved on by half the head motion seen over the last two frames (readings the same way round
 * share a bias, so their difference is motion; without that step the head would lag half a
 * frame). Frames further apart than 50 ms are read direct (see `AlternateMirror.next`). The
 * measurements are in docs/tracking.md.
 *
 * @example
 * const twins = landmarkTwins(neutral);          // once, from the canonical face
 * flipX(input, 192);                             // the crop, HWC, in place
 * unflip(raw, mirrored, twins, 192);             // raw[i] ← mirrored[twins[i]] flipped back
 * const avg = new AlternateMirror(); avg.push(lm, mirrored); // per tracked frame (image px), averaged in place
 */
import { nearestMirrorImage } from '../math/mirror-image';

/** The attention model's iris points (468–477: a centre, then four on the rim, per eye) and their twins, as measured on a frontal face. */
export const IRIS_TWINS: readonly number[] = [473, 476, 475, 474, 477, 468, 471, 470, 469, 472];

/**
 * Each mesh landmark's mirror twin across the face's midline (x = 0 in the rig's frame), by the
 * nearest reflected point of `neutral` (3 per landmark; itself on the midline).
 * Throws if the pairing is not its own inverse (the face is not left/right symmetric).
 *
 * @example
 * landmarkTwins(basis.neutral.subarray(0, 468 * 3)); // Int32Array(468)
 */
export function landmarkTwins(neutral: ArrayLike<number>, count = neutral.length / 3): Int32Array {
  const twins = new Int32Array(count);
  for (let i = 0; i < count; i++) twins[i] = nearestMirrorImage(neutral, i, count).index;
  for (let i = 0; i < count; i++) if (twins[twins[i]] !== i) throw new Error(`the face is not symmetric: landmark ${i}'s mirror twin ${twins[i]} pairs with ${twins[twins[i]]}`);
  return twins;
}

/**
 * Flips an HWC image tensor (3 channels, `size`×`size`) left to right, in place.
 *
 * @example
 * flipX(lmInput, 192);
 */
export function flipX(t: Float32Array, size: number): void {
  for (let y = 0; y < size; y++) {
    const row = y * size * 3;
    for (let x = 0, xe = size - 1; x < xe; x++, xe--) {
      for (let c = 0; c < 3; c++) {
        const i = row + x * 3 + c, j = row + xe * 3 + c, v = t[i];
        t[i] = t[j];
        t[j] = v;
      }
    }
  }
}

/**
 * The reading of the mirrored crop brought back to the face: landmark i is its twin's reading with x
 * flipped back (crop pixels, `size` wide; 3 per landmark). `weight` of it is blended into `out`
 * (default 1: replaced; ½: the mean of the two readings).
 *
 * @example
 * unflip(raw, mirrored, twins, 192, 0.5);
 */
export function unflip(out: Float32Array, mirrored: Float32Array, twins: ArrayLike<number>, size: number, weight = 1): void {
  const k = 1 - weight;
  for (let i = 0; i < twins.length; i++) {
    const j = twins[i];
    out[i * 3] = k * out[i * 3] + weight * (size - mirrored[j * 3]);
    out[i * 3 + 1] = k * out[i * 3 + 1] + weight * mirrored[j * 3 + 1];
    out[i * 3 + 2] = k * out[i * 3 + 2] + weight * mirrored[j * 3 + 2];
  }
}

/**
 * The least-squares affine map (3×4, row-major) of the points `p` onto `q` (3 per point): q ≈ M [p; 1].
 * Degenerate point sets give the translation of their centroids.
 *
 * @example
 * const m = fitAffine(before, now); // now[i] ≈ m · [before[i]; 1]
 */
export function fitAffine(p: ArrayLike<number>, q: ArrayLike<number>): Float64Array {
  const n = Math.floor(p.length / 3);
  const mp = [0, 0, 0], mq = [0, 0, 0];
  for (let i = 0; i < n; i++) for (let a = 0; a < 3; a++) { mp[a] += p[i * 3 + a] / n; mq[a] += q[i * 3 + a] / n; }
  // centred: S = Σ p pᵀ, T = Σ q pᵀ, M = T S⁻¹
  const S = new Float64Array(9), T = new Float64Array(9);
  for (let i = 0; i < n; i++) {
    for (let b = 0; b < 3; b++) {
      const pb = p[i * 3 + b] - mp[b];
      for (let a = 0; a < 3; a++) {
        S[a * 3 + b] += (p[i * 3 + a] - mp[a]) * pb;
        T[a * 3 + b] += (q[i * 3 + a] - mq[a]) * pb;
      }
    }
  }
  const [s0, s1, s2, s3, s4, s5, s6, s7, s8] = S;
  const c0 = s4 * s8 - s5 * s7, c1 = s5 * s6 - s3 * s8, c2 = s3 * s7 - s4 * s6;
  const det = s0 * c0 + s1 * c1 + s2 * c2;
  const m = new Float64Array(12);
  if (!(Math.abs(det) > 1e-9 * (s0 + s4 + s8) ** 3)) {
    m[0] = m[5] = m[10] = 1;
    for (let a = 0; a < 3; a++) m[a * 4 + 3] = mq[a] - mp[a];
    return m;
  }
  const inv = [c0, s2 * s7 - s1 * s8, s1 * s5 - s2 * s4, c1, s0 * s8 - s2 * s6, s2 * s3 - s0 * s5, c2, s1 * s6 - s0 * s7, s0 * s4 - s1 * s3].map((v) => v / det);
  for (let a = 0; a < 3; a++) {
    for (let b = 0; b < 3; b++) m[a * 4 + b] = T[a * 3] * inv[b] + T[a * 3 + 1] * inv[3 + b] + T[a * 3 + 2] * inv[6 + b];
    m[a * 4 + 3] = mq[a] - m[a * 4] * mp[0] - m[a * 4 + 1] * mp[1] - m[a * 4 + 2] * mp[2];
  }
  return m;
}

/**
 * The alternating average: feed each tracked frame's reading (direct and mirrored in turn, image
 * px, 3 per landmark); it is replaced in place by its mean with the last frame's reading, moved on
 * by half the motion between the two frames before (x ↦ (x + M x) / 2, M the affine map from the
 * reading two frames back onto this one). A reading the same way round as the last is left as it
 * is. `reset()` when the face is lost. Frames further apart than `maxGapMs` are not averaged
 * (see `next`).
 *
 * @example
 * const avg = new AlternateMirror();
 * const mirrored = avg.next(frameTimeMs); // read the frame that way, then
 * avg.push(lm, mirrored);       // lm now holds the average
 */
export class AlternateMirror {
  private last: Float32Array | null = null;
  private before: Float32Array | null = null;
  private lastMirrored = false;
  private flip = true;
  private lastTime = -Infinity;
  /** The longest gap between frames (ms) that they are averaged across (default 50: 20 frames/s). */
  readonly maxGapMs: number;

  constructor({ maxGapMs = 50 }: { maxGapMs?: number } = {}) {
    this.maxGapMs = maxGapMs;
  }

  /**
   * Whether the coming frame is to be read mirrored (alternates on each call). Given the frame's
   * time: after a longer gap than `maxGapMs` the history is dropped and the frame read direct, so
   * a slow camera (or a busy machine) gets plain readings rather than averages that lag.
   */
  next(timeMs?: number): boolean {
    if (timeMs !== undefined) {
      const gap = timeMs - this.lastTime;
      this.lastTime = timeMs;
      if (!(gap <= this.maxGapMs)) {
        this.reset();
        this.flip = false;
        return false;
      }
    }
    this.flip = !this.flip;
    return this.flip;
  }

  /** Averages `reading` (read mirrored or not) in place with the last one, if that was read the other way round. */
  push(reading: Float32Array, mirrored: boolean): void {
    const now = reading.slice();
    const last = this.last;
    if (last && last.length === now.length && this.lastMirrored !== mirrored) {
      const h = new Float64Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]);
      if (this.before && this.before.length === now.length) {
        const m = fitAffine(this.before, now);
        for (let k = 0; k < 12; k++) h[k] = 0.5 * (h[k] + m[k]);
      }
      for (let i = 0; i < now.length; i += 3) {
        const x = last[i], y = last[i + 1], z = last[i + 2];
        for (let a = 0; a < 3; a++) reading[i + a] = 0.5 * (now[i + a] + h[a * 4] * x + h[a * 4 + 1] * y + h[a * 4 + 2] * z + h[a * 4 + 3]);
      }
      this.before = last;
    } else this.before = null;
    this.last = now;
    this.lastMirrored = mirrored;
  }

  reset(): void {
    this.last = this.before = null;
  }
}
