/**
 * A marker take: labelled 3D marker positions per frame, as C3D, TRC and marker CSV files hold
 * them. Missing samples (gaps, points flagged invalid) are marked in `valid`, never stored as NaN:
 * their `xyz` is 0 and every reader of the take checks `valid` first.
 *
 * @example
 * const t = readC3d(bytes, 'jaw.c3d');
 * t.labels[3]; t.xyz[(f * t.labels.length + 3) * 3]; t.valid[f * t.labels.length + 3];
 */
export interface MarkerTake {
  name: string;
  labels: string[];
  /** Frames per second. */
  rate: number;
  /** Length unit of `xyz` as the file states it ('mm', 'cm', 'm'; '' if unstated). */
  units: string;
  frames: number;
  /** x y z per marker per frame (frame-major). */
  xyz: Float32Array;
  /** 1 where a sample exists, per marker per frame. */
  valid: Uint8Array;
  /** What the reader had to leave out (a truncated file), for the user. */
  warning?: string;
}

/** A marker file that cannot be read, with what is wrong (for the user). */
export class MarkerFileError extends Error {}

/** Metres per unit of a take's `units` (1e-3 for mm; unknown units are taken as millimetres, as C3D's default). */
export function metresPerUnit(units: string): number {
  const u = units.trim().toLowerCase();
  if (u === 'm' || u === 'meters' || u === 'metres') return 1;
  if (u === 'cm') return 0.01;
  if (u === 'in' || u === 'inch' || u === 'inches') return 0.0254;
  return 1e-3;
}

/** A take from frame-major positions, with samples that are not finite marked missing. */
export function markerTake(name: string, labels: string[], rate: number, units: string, xyz: Float32Array, valid?: Uint8Array): MarkerTake {
  const m = labels.length, frames = m ? xyz.length / (3 * m) : 0;
  const ok = valid ?? new Uint8Array(frames * m).fill(1);
  for (let i = 0; i < frames * m; i++) {
    if (!ok[i] || !(Number.isFinite(xyz[i * 3]) && Number.isFinite(xyz[i * 3 + 1]) && Number.isFinite(xyz[i * 3 + 2]))) {
      ok[i] = 0;
      xyz[i * 3] = xyz[i * 3 + 1] = xyz[i * 3 + 2] = 0;
    }
  }
  return { name, labels, rate, units, frames, xyz, valid: ok };
}
