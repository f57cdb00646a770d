/**
 * A take: a recorded performance as timestamped weights plus head pose, keyed by target *name* so
 * it plays on any rig that shares names (ARKit spellings are matched; see `arkit.ts`).
 *
 * @example
 * const take = createTake('Take 1', ['jawOpen'], [0, 1 / 60], [[0], [0.5]]);
 * sampleTake(take, 0.5 / 60, out);   // out[0] === 0.25 (linear between frames)
 */
import { matchArkitName } from '../rig/arkit';

export interface Take {
  id: string;
  name: string;
  created: number;
  /** Where it came from: 'studio', 'csv:<file>' ... */
  source: string;
  /** Target names, one per weight column. */
  names: string[];
  /** Seconds from 0, strictly increasing. */
  times: Float64Array;
  /** frames × names.length, row-major. */
  weights: Float32Array;
  /** frames × 4: head rotation quaternion (x, y, z, w). */
  rotation: Float32Array;
  /** frames × 3: head translation. */
  translation: Float32Array;
  /** Keyframes after "Reduce keys" (frames are baked from them after each edit). */
  keys?: KeySet;
  /** Where the take's time 0 sits on the source's clock (Live Link Face timecode) and at what frame rate. */
  timecode?: { start: number; fps: number };
  /** frames × 6: LeftEyeYaw, LeftEyePitch, LeftEyeRoll, RightEyeYaw, RightEyePitch, RightEyeRoll (radians), when the source had them. */
  eyes?: Float32Array;
  /** A marker take's markers as solved on the built-in face (its skin mesh's own space, the head's motion out): frames × markers × 3, and which were seen. */
  markers?: { labels: string[]; xyz: Float32Array; valid: Uint8Array };
}

export type TangentMode = 'auto' | 'flat' | 'linear' | 'free';

/** One shared key set (glTF keeps all of a mesh's weights in one sampler): times × targets. */
export interface KeySet {
  times: Float64Array;
  /** keys × names.length values. */
  values: Float32Array;
  /** keys × names.length in- and out-tangents (dv/dt, per second), as glTF CUBICSPLINE stores them. */
  inTangents: Float32Array;
  outTangents: Float32Array;
  /** Per key (shared by its targets), how tangents are made when the key is edited. */
  modes: TangentMode[];
}

let counter = 0;
export const newTakeId = () => `take-${Date.now().toString(36)}-${(counter++).toString(36)}`;

export function frameCount(t: Take) {
  return t.times.length;
}

export function duration(t: Take) {
  return t.times.length ? t.times[t.times.length - 1] : 0;
}

/** A take from rows of weights (and optional head rows); times are shifted to start at 0. */
export function createTake(name: string, names: string[], times: ArrayLike<number>, rows: ArrayLike<number>[], head?: { rotation?: ArrayLike<number>[]; translation?: ArrayLike<number>[] }, source = 'studio'): Take {
  const n = names.length, f = times.length;
  const t0 = f ? times[0] : 0;
  const take: Take = {
    id: newTakeId(), name, created: Date.now(), source, names: [...names],
    times: Float64Array.from(times, (x) => x - t0),
    weights: new Float32Array(f * n),
    rotation: new Float32Array(f * 4),
    translation: new Float32Array(f * 3),
  };
  for (let i = 0; i < f; i++) {
    take.weights.set(Array.from(rows[i]).slice(0, n), i * n);
    take.rotation.set(head?.rotation?.[i] ?? [0, 0, 0, 1], i * 4);
    take.translation.set(head?.translation?.[i] ?? [0, 0, 0], i * 3);
  }
  return take;
}

/** A deep copy with a new id and name. */
export function duplicateTake(t: Take, name = `${t.name} copy`): Take {
  return {
    ...t, id: newTakeId(), name, created: Date.now(),
    names: [...t.names], times: t.times.slice(), weights: t.weights.slice(), rotation: t.rotation.slice(), translation: t.translation.slice(),
    eyes: t.eyes?.slice(), timecode: t.timecode && { ...t.timecode },
    keys: t.keys && { times: t.keys.times.slice(), values: t.keys.values.slice(), inTangents: t.keys.inTangents.slice(), outTangents: t.keys.outTangents.slice(), modes: [...t.keys.modes] },
  };
}

/** Index of the last frame at or before `time` (binary search). */
export function frameAt(t: Take, time: number): number {
  const T = t.times;
  let lo = 0, hi = T.length - 1;
  if (hi < 0 || time <= T[0]) return 0;
  if (time >= T[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (T[mid] <= time) lo = mid; else hi = mid;
  }
  return lo;
}

/** Weights at `time` (linear between frames) into `out` (length names.length). */
export function sampleTake(t: Take, time: number, out: Float32Array | number[]) {
  const n = t.names.length;
  const i = frameAt(t, time);
  const j = Math.min(i + 1, t.times.length - 1);
  const span = t.times[j] - t.times[i];
  const u = span > 0 ? Math.min(1, Math.max(0, (time - t.times[i]) / span)) : 0;
  for (let k = 0; k < n; k++) out[k] = t.weights[i * n + k] * (1 - u) + t.weights[j * n + k] * u;
  return u;
}

/** Head rotation (normalised lerp) and translation at `time`. */
export function sampleHead(t: Take, time: number, rot: number[], pos: number[]) {
  const i = frameAt(t, time);
  const j = Math.min(i + 1, t.times.length - 1);
  const span = t.times[j] - t.times[i];
  const u = span > 0 ? Math.min(1, Math.max(0, (time - t.times[i]) / span)) : 0;
  const R = t.rotation;
  const dot = R[i * 4] * R[j * 4] + R[i * 4 + 1] * R[j * 4 + 1] + R[i * 4 + 2] * R[j * 4 + 2] + R[i * 4 + 3] * R[j * 4 + 3];
  const s = dot < 0 ? -1 : 1;
  let l = 0;
  for (let a = 0; a < 4; a++) { rot[a] = R[i * 4 + a] * (1 - u) + s * R[j * 4 + a] * u; l += rot[a] * rot[a]; }
  l = Math.sqrt(l) || 1;
  for (let a = 0; a < 4; a++) rot[a] /= l;
  for (let a = 0; a < 3; a++) pos[a] = t.translation[i * 3 + a] * (1 - u) + t.translation[j * 3 + a] * u;
}

/**
 * Maps a take's columns onto a rig's target names: exact name first, then ARKit spelling
 * (`EyeBlink_L` ↔ `eyeBlinkLeft`), case-insensitively. `standIns` (rig target → the name it stands
 * in for, e.g. `mouthOpen` → `jawOpen`) lets a rig target take another name's column when it has
 * none of its own. Returns, per rig target, the take column or -1.
 */
export function mapColumns(takeNames: string[], rigNames: string[], standIns?: ReadonlyMap<string, string>): Int32Array {
  const key = (s: string) => matchArkitName(s) ?? s.trim().toLowerCase();
  const byKey = new Map<string, number>();
  takeNames.forEach((n, i) => { if (!byKey.has(n)) byKey.set(n, i); });
  takeNames.forEach((n, i) => { const k = key(n); if (!byKey.has(k)) byKey.set(k, i); });
  return Int32Array.from(rigNames, (n) => {
    const own = byKey.get(n) ?? byKey.get(key(n)) ?? -1;
    const s = standIns?.get(n);
    return own < 0 && s ? byKey.get(s) ?? byKey.get(key(s)) ?? -1 : own;
  });
}
