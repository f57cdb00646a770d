/**
 * The rig editor's controller: runs an editing operation on the loaded rig's targets, writes the
 * result into the scene, has the studio build the rig again from it, and makes every edit one
 * undoable step (the history's rig token is a `RigSnapshot`). Refusals (`EditError`) leave the rig
 * as it was and say why.
 *
 * @example
 * const editor = new RigEditor(host);
 * editor.apply('Rename', (targets) => renameTarget(targets, 'Key 1', 'smile'));
 */
import type * as THREE from 'three';
import type { RigModel } from '../rig/rig-model';
import { EditError, readTargets, type EditTarget } from './rig-targets';
import { restoreRig, snapshotRig, writeTargets, type RigSnapshot } from './write-targets';

export interface EditorHost {
  model(): RigModel | null;
  /** Records the pose and rig state before an edit (the history). */
  record(): void;
  /** Builds the rig again from the scene (weights kept by name); throws when the scene cannot make a rig. */
  rebuild(): void;
  /** The glTF mesh a three.js mesh was loaded from (its primitives share one target list). */
  groupOf(mesh: THREE.Mesh): string;
  /** After every edit, undo or redo of an edit: panels refresh, the edits are kept. */
  changed(what: string): void;
}

export class RigEditor {
  /** The rig's state now (the history's token); null before a rig is attached. */
  token: RigSnapshot | null = null;
  /** The state the rig was loaded (or last saved) in: edits since make it unsaved. */
  private saved: RigSnapshot | null = null;

  constructor(private host: EditorHost) {}

  /** The state the rig was loaded in. */
  private loaded: RigSnapshot | null = null;

  /** A new rig was loaded: its state is the saved one. */
  attach(model: RigModel) {
    this.token = snapshotRig(model);
    this.saved = this.token;
    this.loaded = this.token;
  }

  /** Whether the rig differs from the file it was loaded from. */
  get edited(): boolean { return this.token !== this.loaded; }

  /** Whether the rig has edits that were not saved to a file. */
  get unsaved(): boolean { return this.token !== this.saved; }

  /** Marks the current state as saved (after *Save rig*). */
  markSaved() { this.saved = this.token; }

  /** Why the loaded rig cannot be edited, or '' when it can. */
  problem(): string {
    const m = this.host.model();
    if (!m) return 'no rig is loaded';
    if (m.morphOnCpu) return `"${m.label}" has more morph targets than this browser's graphics can morph, so it is drawn by CPU morphing, which the editor does not support`;
    if (m.core.stroking) return 'a brush stroke is in progress: finish it first';
    return '';
  }

  /**
   * Runs `op` on the rig's targets and puts the result in place as one undoable edit. Returns the
   * op's extra result, or throws an `EditError` (nothing changed) with the reason.
   */
  apply<T = void>(what: string, op: (targets: EditTarget[], model: RigModel) => EditTarget[] | { targets: EditTarget[] } & T): T | undefined {
    const why = this.problem();
    if (why) throw new EditError(why);
    const model = this.host.model()!;
    const result = op(readTargets(model), model);
    const targets = Array.isArray(result) ? result : result.targets;
    if (!targets.length) throw new EditError('a rig keeps at least one target');
    const before = snapshotRig(model);
    this.host.record();
    writeTargets(model, targets, (m) => this.host.groupOf(m));
    try {
      this.host.rebuild();
    } catch (e) {
      restoreRig(before);
      this.host.rebuild();
      throw new EditError(`the edited rig could not be built (${(e as Error).message}); it is back as it was`);
    }
    this.token = snapshotRig(this.host.model()!);
    this.host.changed(what);
    return Array.isArray(result) ? undefined : (result as T);
  }

  /** Takes the scene as it is now as the rig's state (after a brush stroke wrote into it). */
  commit(what: string) {
    const m = this.host.model();
    if (!m) return;
    this.token = snapshotRig(m);
    this.host.changed(what);
  }

  /** Puts the rig back in state `token` (undo/redo of an edit). */
  restore(token: RigSnapshot) {
    restoreRig(token);
    this.host.rebuild();
    // the snapshot object itself becomes the token again, so history entries keep matching it
    this.token = token;
    this.host.changed('undo');
  }
}
