/**
 * IndexedDB persistence of takes: finished takes, and the chunks of a recording in progress
 * (written every half second) so a crash or reload loses at most the last chunk.
 *
 * @example
 * const store = await TakeStore.open();
 * await store.put(take); const { takes, recovered } = await store.loadAll();
 */
import type { RecordingChunk } from '../record/recorder';
import { takeFromChunks } from '../record/recorder';
import type { Take } from '../record/take';

const DB = 'blendface';
const VERSION = 1;

function req<T>(r: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => { r.onsuccess = () => resolve(r.result); r.onerror = () => reject(r.error); });
}
function done(tx: IDBTransaction): Promise<void> {
  return new Promise((resolve, reject) => { tx.oncomplete = () => resolve(); tx.onerror = () => reject(tx.error); tx.onabort = () => reject(tx.error); });
}

export class TakeStore {
  private constructor(private db: IDBDatabase) {}

  static async open(name = DB): Promise<TakeStore> {
    const open = indexedDB.open(name, VERSION);
    open.onupgradeneeded = () => {
      const db = open.result;
      if (!db.objectStoreNames.contains('takes')) db.createObjectStore('takes', { keyPath: 'id' });
      if (!db.objectStoreNames.contains('chunks')) db.createObjectStore('chunks', { keyPath: ['recordingId', 'seq'] });
    };
    return new TakeStore(await req(open));
  }

  async put(take: Take) {
    const tx = this.db.transaction('takes', 'readwrite');
    tx.objectStore('takes').put(take);
    await done(tx);
  }

  async delete(id: string) {
    const tx = this.db.transaction('takes', 'readwrite');
    tx.objectStore('takes').delete(id);
    await done(tx);
  }

  async putChunk(chunk: RecordingChunk) {
    const tx = this.db.transaction('chunks', 'readwrite');
    tx.objectStore('chunks').put(chunk);
    await done(tx);
  }

  /** Saves the finished take and drops its chunks, in one transaction. */
  async finishRecording(take: Take) {
    const tx = this.db.transaction(['takes', 'chunks'], 'readwrite');
    tx.objectStore('takes').put(take);
    tx.objectStore('chunks').delete(IDBKeyRange.bound([take.id, 0], [take.id, Infinity]));
    await done(tx);
  }

  /** All saved takes (oldest first) including the ones rebuilt from recordings that never finished (also listed in `recovered`). */
  async loadAll(): Promise<{ takes: Take[]; recovered: Take[] }> {
    const tx = this.db.transaction(['takes', 'chunks'], 'readwrite');
    const takes = (await req(tx.objectStore('takes').getAll())) as Take[];
    const chunks = (await req(tx.objectStore('chunks').getAll())) as RecordingChunk[];
    const byRec = new Map<string, RecordingChunk[]>();
    for (const c of chunks) { if (!byRec.has(c.recordingId)) byRec.set(c.recordingId, []); byRec.get(c.recordingId)!.push(c); }
    const recovered: Take[] = [];
    for (const [id, list] of byRec) {
      const t = takeFromChunks(list, `Recovered take (${new Date().toLocaleString()})`);
      if (t) { tx.objectStore('takes').put(t); recovered.push(t); }
      tx.objectStore('chunks').delete(IDBKeyRange.bound([id, 0], [id, Infinity]));
    }
    await done(tx);
    takes.push(...recovered);
    takes.sort((a, b) => a.created - b.created);
    return { takes, recovered };
  }
}
