/**
 * The one pose of the studio (DESIGN.md): weights w (one per target) and the head transform
 * (rotation as a quaternion, translation). Many writers (sliders, drags, later tracking and
 * playback), a few readers; every change fires one event with who made it.
 *
 * @example
 * pose.set('jawOpen', 0.4, 'slider');
 * pose.on((source) => renderer.apply(pose.weights));
 */
export type PoseSource = 'slider' | 'drag' | 'undo' | 'reset' | 'load' | 'api' | 'track' | 'playback';
type Listener = (source: PoseSource) => void;

export class Pose {
  names: string[] = [];
  lo = new Float32Array(0);
  hi = new Float32Array(0);
  weights = new Float32Array(0);
  /** Head rotation (x, y, z, w) and translation (rig units). */
  rotation: [number, number, number, number] = [0, 0, 0, 1];
  translation: [number, number, number] = [0, 0, 0];
  /** Rig targets that stand in for a name the rig lacks or has empty (`mouthOpen` → `jawOpen`), as the user accepted them. */
  readonly standIns = new Map<string, string>();
  /** Targets the camera and takes do not write (empty ones, or ones the user left out); they keep their weight. */
  readonly undriven = new Set<string>();
  /** When set, the only targets the camera drives (the user's choice in the rig panel). */
  cameraOnly: Set<string> | null = null;
  private listeners = new Set<Listener>();
  private index = new Map<string, number>();

  /** Starts over for a new rig's targets; weights become the rig's rest values (0 clamped into range). */
  reset(targets: { name: string; lo: number; hi: number }[], source: PoseSource = 'load') {
    this.names = targets.map((t) => t.name);
    this.lo = Float32Array.from(targets.map((t) => t.lo));
    this.hi = Float32Array.from(targets.map((t) => t.hi));
    this.weights = Float32Array.from(targets.map((t) => Math.min(t.hi, Math.max(t.lo, 0))));
    this.index = new Map(this.names.map((n, i) => [n, i]));
    this.standIns.clear();
    this.undriven.clear();
    this.cameraOnly = null;
    this.rotation.splice(0, 4, 0, 0, 0, 1);
    this.translation.splice(0, 3, 0, 0, 0);
    this.emit(source);
  }

  /**
   * Takes a new target list for the same rig (after a rig edit): weights kept by name (new targets
   * at their rest value), the head pose and the user's stand-ins and camera choices kept where
   * their targets still exist.
   */
  retarget(targets: { name: string; lo: number; hi: number }[]) {
    const old = new Map(this.names.map((n, i) => [n, this.weights[i]]));
    this.names = targets.map((t) => t.name);
    this.lo = Float32Array.from(targets.map((t) => t.lo));
    this.hi = Float32Array.from(targets.map((t) => t.hi));
    this.weights = Float32Array.from(targets.map((t) => Math.min(t.hi, Math.max(t.lo, old.get(t.name) ?? 0))));
    this.index = new Map(this.names.map((n, i) => [n, i]));
    for (const k of [...this.standIns.keys()]) if (!this.index.has(k)) this.standIns.delete(k);
    this.undriven.clear();
    if (this.cameraOnly) this.cameraOnly = new Set([...this.cameraOnly].filter((n) => this.index.has(n)));
    this.emit('api');
  }

  indexOf(name: string): number {
    return this.index.get(name) ?? -1;
  }

  get(name: string): number {
    const i = this.indexOf(name);
    return i < 0 ? NaN : this.weights[i];
  }

  /** Sets one weight, clamped into its range. Unknown names and NaN are ignored (returns false). */
  set(name: string, value: number, source: PoseSource): boolean {
    const i = this.indexOf(name);
    if (i < 0 || !Number.isFinite(value)) return false;
    this.weights[i] = Math.min(this.hi[i], Math.max(this.lo[i], value));
    this.emit(source);
    return true;
  }

  /** Replaces all weights (clamped; non-finite entries keep their old value). */
  setAll(w: ArrayLike<number>, source: PoseSource) {
    for (let i = 0; i < this.weights.length && i < w.length; i++) {
      if (Number.isFinite(w[i])) this.weights[i] = Math.min(this.hi[i], Math.max(this.lo[i], w[i]));
    }
    this.emit(source);
  }

  on(fn: Listener): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  private emit(source: PoseSource) {
    for (const fn of this.listeners) fn(source);
  }
}
