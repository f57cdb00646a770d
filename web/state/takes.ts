/**
 * The studio's takes: the list, the selection, and their persistence (every change is saved to
 * IndexedDB; a failed save is reported, never silently dropped). Change events for the UI.
 *
 * @example
 * const lib = new TakeLibrary(store); lib.add(take); lib.select(take.id);
 */
import type { TakeStore } from '../io/take-store';
import { duplicateTake, type Take } from '../record/take';

export class TakeLibrary {
  takes: Take[] = [];
  selectedId: string | null = null;
  private listeners = new Set<() => void>();
  /** Told about storage failures (the takes stay in memory). */
  onError: (message: string) => void = () => {};

  constructor(private store: TakeStore | null = null) {}

  /** Starts saving to `store` (once it has opened). */
  attach(store: TakeStore) { this.store = store; }

  get selected(): Take | null {
    return this.takes.find((t) => t.id === this.selectedId) ?? null;
  }

  on(fn: () => void) { this.listeners.add(fn); return () => this.listeners.delete(fn); }
  private emit() { for (const fn of this.listeners) fn(); }

  private save(t: Take) {
    this.store?.put(t).catch((e) => this.onError(`Could not save take "${t.name}" in this browser: ${(e as Error).message}`));
  }

  /** Takes restored from storage at start-up. */
  restore(takes: Take[]) {
    this.takes = [...takes];
    this.selectedId = takes.at(-1)?.id ?? null;
    this.emit();
  }

  /** Adds a take (saved unless `persist` is false) and selects it unless `select` is false. */
  add(t: Take, persist = true, select = true) {
    this.takes.push(t);
    if (select) this.selectedId = t.id;
    if (persist) this.save(t);
    this.emit();
  }

  select(id: string | null) { this.selectedId = id; this.emit(); }

  rename(id: string, name: string) {
    const t = this.takes.find((x) => x.id === id);
    if (!t) return;
    t.name = name;
    this.save(t);
    this.emit();
  }

  duplicate(id: string) {
    const t = this.takes.find((x) => x.id === id);
    if (t) this.add(duplicateTake(t));
  }

  remove(id: string) {
    this.takes = this.takes.filter((t) => t.id !== id);
    if (this.selectedId === id) this.selectedId = this.takes.at(-1)?.id ?? null;
    this.store?.delete(id).catch((e) => this.onError(`Could not delete the take from storage: ${(e as Error).message}`));
    this.emit();
  }

  /** The take's frames or keys changed. */
  changed(t: Take) { this.save(t); this.emit(); }

  /** A name not used yet: "Take 1", "Take 2", … */
  nextName(prefix = 'Take') {
    for (let i = 1; ; i++) if (!this.takes.some((t) => t.name === `${prefix} ${i}`)) return `${prefix} ${i}`;
  }
}
