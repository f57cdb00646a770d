/**
 * Where the user put markers on the built-in face by hand (a label → a surface point: its
 * triangle's vertices and barycentric weights, as a drag pin is), kept in the browser per marker
 * set (the sorted labels), so the next take of the same marker set lands the same way. The
 * automatic correspondence (`correspondMarkers`) places every marker not listed here.
 *
 * @example
 * const placed = loadPlacement(take.labels);
 * placed['Mouth_Lend'] = { vertices: [10, 11, 12], bary: [0.2, 0.3, 0.5] };
 * savePlacement(take.labels, placed);
 * retargetMarkers(take, rig.core, rig.surface, { placed });
 */
export interface SurfacePoint { vertices: [number, number, number]; bary: [number, number, number] }

/** Label → where that marker sits on the face. */
export type Placement = Record<string, SurfacePoint>;

const PREFIX = 'blendface.markerPlacement:';

/** Surface points as the core's point queries take them: 3 vertex indices and 3 weights per point. */
export function bindingOf(points: readonly SurfacePoint[]): { vertices: Uint32Array; bary: Float32Array } {
  return { vertices: Uint32Array.from(points.flatMap((p) => p.vertices)), bary: Float32Array.from(points.flatMap((p) => p.bary)) };
}

/** The storage key of a marker set: its labels, sorted, so the order of a file's columns does not matter. */
export function placementKey(labels: string[]): string {
  return PREFIX + [...labels].sort().join('|');
}

/** A stored surface point that names `vertexCount` vertices at most, with finite weights, or null. */
function checked(p: unknown, vertexCount: number): SurfacePoint | null {
  const q = p as Partial<SurfacePoint> | null;
  if (!q || !Array.isArray(q.vertices) || !Array.isArray(q.bary) || q.vertices.length !== 3 || q.bary.length !== 3) return null;
  if (!q.vertices.every((v) => Number.isInteger(v) && v >= 0 && v < vertexCount)) return null;
  if (!q.bary.every((b) => Number.isFinite(b))) return null;
  return { vertices: [...q.vertices] as SurfacePoint['vertices'], bary: [...q.bary] as SurfacePoint['bary'] };
}

/** The saved placement of this marker set (empty when none, or when what is stored does not fit a surface of `vertexCount` vertices). */
export function loadPlacement(labels: string[], vertexCount = Infinity, storage: Pick<Storage, 'getItem'> = localStorage): Placement {
  let raw: unknown;
  try { raw = JSON.parse(storage.getItem(placementKey(labels)) ?? '{}'); } catch { return {}; }
  const out: Placement = {};
  if (!raw || typeof raw !== 'object') return out;
  for (const l of labels) {
    const p = checked((raw as Record<string, unknown>)[l], vertexCount);
    if (p) out[l] = p;
  }
  return out;
}

/** Keeps `placement` for this marker set (an empty one forgets it). */
export function savePlacement(labels: string[], placement: Placement, storage: Pick<Storage, 'setItem' | 'removeItem'> = localStorage): void {
  if (!Object.keys(placement).length) storage.removeItem(placementKey(labels));
  else storage.setItem(placementKey(labels), JSON.stringify(placement));
}
