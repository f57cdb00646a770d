/**
 * Undo/redo of edits: a snapshot before each edit (a slider gesture, a drag, a rig edit), restored
 * exactly. A snapshot holds the weights and the rig's state token (what the rig editor hands out
 * after each edit; unchanged by posing), so undoing a rig edit puts the rig back as well.
 *
 * @example
 * history.record(pose.weights);   // before an edit
 * history.undo(pose.weights)      // → { weights, rig } to restore, or null
 */
export interface Snapshot {
  weights: Float32Array;
  /** The rig state token at the time (compare with the current one; restore it when it differs). */
  rig: unknown;
}

export class History {
  private undoStack: Snapshot[] = [];
  private redoStack: Snapshot[] = [];
  /** @param rig the current rig state token (default: none) */
  constructor(private readonly limit = 200, private readonly rig: () => unknown = () => null) {}

  private now(current: Float32Array): Snapshot {
    return { weights: current.slice(), rig: this.rig() };
  }

  /** Remembers `current` (and the rig's state) as the state to return to; clears redo. */
  record(current: Float32Array) {
    const last = this.undoStack[this.undoStack.length - 1];
    const rig = this.rig();
    if (last && last.rig === rig && last.weights.length === current.length && last.weights.every((v, i) => v === current[i])) return;
    this.undoStack.push(this.now(current));
    if (this.undoStack.length > this.limit) this.undoStack.shift();
    this.redoStack = [];
  }

  undo(current: Float32Array): Snapshot | null {
    const s = this.undoStack.pop();
    if (!s) return null;
    this.redoStack.push(this.now(current));
    return s;
  }

  redo(current: Float32Array): Snapshot | null {
    const s = this.redoStack.pop();
    if (!s) return null;
    this.undoStack.push(this.now(current));
    return s;
  }

  clear() {
    this.undoStack = [];
    this.redoStack = [];
  }

  get canUndo() { return this.undoStack.length > 0; }
  get canRedo() { return this.redoStack.length > 0; }
}
