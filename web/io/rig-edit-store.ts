/**
 * IndexedDB persistence of unsaved rig edits: after each edit the edited rig's targets (sparse
 * deltas) are written under a key made of the rig's label, vertex count and a fingerprint of its
 * neutral, so reopening the same file (or reloading the page on the built-in face) brings the
 * edits back. *Save rig* clears the entry.
 *
 * @example
 * const store = await RigEditStore.open();
 * await store.put(rigKey(model), model.label, readTargets(model).map(...));
 */
import type { RigModel } from '../rig/rig-model';

export interface StoredShape { knot: number; idx: Uint32Array; xyz: Float32Array }
export interface StoredTarget { name: string; lo: number; hi: number; group?: string; drivers?: string[]; example?: Record<string, number>; shapes: StoredShape[] }
export interface StoredEdits { key: string; label: string; savedAt: number; targets: StoredTarget[] }

function req<T>(r: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => { r.onsuccess = () => resolve(r.result); r.onerror = () => reject(r.error); });
}

/** The key a rig's edits are kept under: label, vertex count and a fingerprint of the neutral. */
export function rigKey(model: RigModel): string {
  const n = model.neutral;
  let h = 2166136261;
  const step = Math.max(1, Math.floor(n.length / 4096));
  const bits = new Uint32Array(n.buffer, n.byteOffset, n.length);
  for (let i = 0; i < bits.length; i += step) h = Math.imul(h ^ bits[i], 16777619) >>> 0;
  return `${model.label}|${model.core.vertexCount}|${h.toString(16)}`;
}

/** A dense delta as the vertices it moves. */
export function sparseShape(knot: number, delta: Float32Array): StoredShape {
  const idx: number[] = [], xyz: number[] = [];
  for (let v = 0; v < delta.length / 3; v++) {
    const x = delta[v * 3], y = delta[v * 3 + 1], z = delta[v * 3 + 2];
    if (x !== 0 || y !== 0 || z !== 0) { idx.push(v); xyz.push(x, y, z); }
  }
  return { knot, idx: Uint32Array.from(idx), xyz: Float32Array.from(xyz) };
}

/** A stored shape as a dense delta over `vertexCount` vertices. */
export function denseShape(s: StoredShape, vertexCount: number): Float32Array {
  const d = new Float32Array(vertexCount * 3);
  s.idx.forEach((v, j) => { if (v < vertexCount) d.set(s.xyz.subarray(j * 3, j * 3 + 3), v * 3); });
  return d;
}

export class RigEditStore {
  private constructor(private db: IDBDatabase) {}

  static async open(name = 'blendface-rigs'): Promise<RigEditStore> {
    const open = indexedDB.open(name, 1);
    open.onupgradeneeded = () => { if (!open.result.objectStoreNames.contains('edits')) open.result.createObjectStore('edits', { keyPath: 'key' }); };
    return new RigEditStore(await req(open));
  }

  async put(edits: StoredEdits) {
    const tx = this.db.transaction('edits', 'readwrite');
    tx.objectStore('edits').put(edits);
    await new Promise<void>((resolve, reject) => { tx.oncomplete = () => resolve(); tx.onerror = () => reject(tx.error); tx.onabort = () => reject(tx.error); });
  }

  async get(key: string): Promise<StoredEdits | undefined> {
    return req(this.db.transaction('edits').objectStore('edits').get(key)) as Promise<StoredEdits | undefined>;
  }

  async delete(key: string) {
    const tx = this.db.transaction('edits', 'readwrite');
    tx.objectStore('edits').delete(key);
    await new Promise<void>((resolve, reject) => { tx.oncomplete = () => resolve(); tx.onerror = () => reject(tx.error); });
  }
}
