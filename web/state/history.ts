/**
 * Undo/redo of weight edits: a snapshot before each edit (a slider gesture, a drag), restored
 * exactly.
 *
 * @example
 * history.record(pose.weights);   // before an edit
 * history.undo(pose.weights)      // → the snapshot to restore, or null
 */
export class History {
  private undoStack: Float32Array[] = [];
  private redoStack: Float32Array[] = [];
  constructor(private readonly limit = 200) {}

  /** Remembers `current` as the state to return to; clears redo. */
  record(current: Float32Array) {
    const last = this.undoStack[this.undoStack.length - 1];
    if (last && last.length === current.length && last.every((v, i) => v === current[i])) return;
    this.undoStack.push(current.slice());
    if (this.undoStack.length > this.limit) this.undoStack.shift();
    this.redoStack = [];
  }

  undo(current: Float32Array): Float32Array | null {
    const s = this.undoStack.pop();
    if (!s) return null;
    this.redoStack.push(current.slice());
    return s;
  }

  redo(current: Float32Array): Float32Array | null {
    const s = this.redoStack.pop();
    if (!s) return null;
    this.undoStack.push(current.slice());
    return s;
  }

  clear() {
    this.undoStack = [];
    this.redoStack = [];
  }

  get canUndo() { return this.undoStack.length > 0; }
  get canRedo() { return this.redoStack.length > 0; }
}
