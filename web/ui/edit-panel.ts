/**
 * The Edit panel (beside the sliders): the target list with multi-select and its operations
 * (rename, delete, duplicate, reorder, range, group, new from mix, split, mirror, in-betweens,
 * combination targets, transfer from another rig), the sculpt brushes, personalisation from
 * examples, PCA with its variance chart, and *Save rig*. It only calls its callbacks and shows what it is given.
 */
import { REGIONS } from '../rig/arkit';
import { BRUSHES, type BrushKind, type SculptSettings } from '../edit/sculpt-tool';
import type { TargetPca } from '../edit/ops/pca-rebuild';
import { el } from './el';

export interface EditTargetRow {
  name: string;
  lo: number;
  hi: number;
  knots: number[];
  group?: string;
  drivers?: string[];
  /** A personalisation example: its approximate weights ({} when not known). */
  example?: Record<string, number>;
  weight: number;
}

export interface EditPanelActions {
  rename(from: string, to: string): void;
  remove(names: string[]): void;
  duplicate(name: string): void;
  move(names: string[], by: number): void;
  setRange(names: string[], lo: number, hi: number): void;
  setGroup(names: string[], group: string): void;
  newFromMix(zero: boolean): void;
  split(name: string, width: number): void;
  /** Shows (width) or hides (null) the split's falloff on the face. */
  previewSplit(width: number | null): void;
  mirror(name: string): void;
  addInbetween(name: string, knot: number, fromMix: boolean): void;
  moveInbetween(name: string, from: number, to: number): void;
  deleteInbetween(name: string, knot: number): void;
  combination(drivers: string[]): void;
  analyse(k: number): void;
  rebuildPca(k: number): void;
  transferFrom(files: File[]): void;
  transfer(names: string[]): void;
  sculpt(on: boolean): void;
  /** Marks (or unmarks) targets as personalisation examples. */
  markExamples(names: string[], on: boolean): void;
  /** Sets an example's approximate weights from text ("jawOpen 0.3, mouthSmileLeft 0.7"; empty: not known). */
  setExampleWeights(name: string, text: string): void;
  /** Dials in an example's weights (the example itself at 0): the rig's own version of it. */
  poseExample(name: string): void;
  examplesFromFile(files: File[]): void;
  /** Personalises the targets from the examples (pressed again while it runs: cancels). */
  personalise(mirror: boolean, removeExamples: boolean): void;
  clearMask(): void;
  invertMask(): void;
  save(format: 'glb' | 'gltf'): void;
  /** The selection changed (the first selected target is the one sculpted). */
  select(names: string[]): void;
}

const num = (id: string, value: string, step = '0.01', title = '') => el('input', { id, type: 'number', value, step, title, className: 'edit-num' });
const btn = (id: string, text: string, title: string, on: () => void) => { const b = el('button', { id, textContent: text, title }); b.addEventListener('click', on); return b; };
const row = (...kids: (Node | string)[]) => el('div', { className: 'edit-row' }, ...kids);

export class EditPanel {
  readonly root = el('details', { className: 'rig-panel edit-panel', id: 'edit-panel' });
  private list = el('select', { id: 'edit-list', multiple: true, size: 9, title: 'Targets (Ctrl/Shift-click to select several)' });
  private name = el('input', { id: 'edit-name', type: 'text', placeholder: 'name', className: 'edit-text' });
  private lo = num('edit-lo', '0', '0.1', 'Slider minimum (negative allowed)');
  private hi = num('edit-hi', '1', '0.1', 'Slider maximum');
  private group = el('input', { id: 'edit-group', type: 'text', placeholder: 'group', className: 'edit-text', title: 'Region group (empty: from the name)' });
  private zero = el('input', { id: 'edit-zero', type: 'checkbox', checked: true });
  private width = num('edit-split-width', '0', '0.001', 'Falloff width across the mid-plane (rig units; 0: a hard cut)');
  private preview = el('input', { id: 'edit-split-preview', type: 'checkbox' });
  private knot = num('edit-knot', '0.5', '0.05', 'In-between weight');
  private knots = el('select', { id: 'edit-knots', title: 'The selected target\'s shapes (by weight)' });
  private fromMix = el('input', { id: 'edit-knot-mix', type: 'checkbox' });
  private sculptOn = el('input', { id: 'sculpt-on', type: 'checkbox' });
  private brush = el('select', { id: 'sculpt-brush' });
  private radius = el('input', { id: 'sculpt-radius', type: 'range', min: '5', max: '200', step: '1', value: '40' });
  private strength = el('input', { id: 'sculpt-strength', type: 'range', min: '-1', max: '1', step: '0.05', value: '0.5' });
  private symmetric = el('input', { id: 'sculpt-symmetric', type: 'checkbox', checked: true });
  private sculptNote = el('p', { className: 'rig-line rig-muted', id: 'sculpt-note' });
  private k = num('pca-k', '20', '1', 'Components to keep');
  private chart = el('canvas', { id: 'pca-chart', width: 360, height: 150, className: 'pca-chart' });
  private pcaNote = el('p', { className: 'rig-line rig-muted', id: 'pca-note' });
  private transferFile = el('input', { id: 'transfer-file', type: 'file', accept: '.glb,.gltf,.bin', multiple: true, hidden: true });
  private transferList = el('select', { id: 'transfer-list', multiple: true, size: 5, hidden: true, title: 'Targets of the other rig to copy here' });
  private transferGo: HTMLButtonElement;
  private exampleWeights = el('input', { id: 'example-weights', type: 'text', placeholder: 'not known: found from the targets', className: 'edit-text', title: 'The selected example\'s approximate weights, e.g. "jawOpen 0.3, mouthSmileLeft 0.7" (empty: Personalise finds them)' });
  private examplesFile = el('input', { id: 'examples-file', type: 'file', accept: '.glb,.gltf,.bin,.obj', multiple: true, hidden: true });
  private mirrorExamples = el('input', { id: 'personalise-mirror', type: 'checkbox', checked: true });
  private removeExamples = el('input', { id: 'personalise-remove', type: 'checkbox' });
  private personaliseNote = el('p', { className: 'rig-line rig-muted', id: 'personalise-note' });
  private personaliseGo!: HTMLButtonElement;
  private rows: EditTargetRow[] = [];

  constructor(container: HTMLElement, private a: EditPanelActions, private settings: SculptSettings) {
    const sel = () => [...this.list.selectedOptions].map((o) => o.value);
    const first = () => sel()[0];
    const need = (fn: (n: string) => void) => () => { const n = first(); if (n) fn(n); };
    this.brush.append(...BRUSHES.map((b) => el('option', { value: b, textContent: b[0].toUpperCase() + b.slice(1) })));
    this.transferGo = btn('transfer-go', 'Copy selected', 'Copy the selected targets of the other rig onto this one', () => a.transfer([...this.transferList.selectedOptions].map((o) => o.value)));
    this.transferGo.hidden = true;
    const groups = el('datalist', { id: 'edit-groups' }, ...REGIONS.map((r) => el('option', { value: r })));
    this.group.setAttribute('list', 'edit-groups');
    this.root.append(
      el('summary', { textContent: 'Edit targets' }),
      this.list,
      row(this.name, btn('edit-rename', 'Rename', 'Rename the selected target', need((n) => a.rename(n, this.name.value)))),
      row(btn('edit-delete', 'Delete', 'Delete the selected targets', () => { if (sel().length) a.remove(sel()); }),
        btn('edit-duplicate', 'Duplicate', 'Duplicate the selected target', need((n) => a.duplicate(n))),
        btn('edit-up', '↑', 'Move up', () => a.move(sel(), -1)), btn('edit-down', '↓', 'Move down', () => a.move(sel(), 1))),
      row('Range ', this.lo, this.hi, btn('edit-range', 'Set', 'Set the slider range of the selected targets', () => a.setRange(sel(), Number(this.lo.value), Number(this.hi.value)))),
      row('Group ', this.group, groups, btn('edit-set-group', 'Set', 'Put the selected targets in this group', () => a.setGroup(sel(), this.group.value))),
      row(btn('edit-from-mix', 'New from mix', 'The face as it is now becomes a new target', () => a.newFromMix(this.zero.checked)), el('label', { title: 'Zero the weights that made it' }, this.zero, ' zero weights')),
      row(btn('edit-split', 'Split L/R', 'Split the selected target into left and right halves', need((n) => { this.preview.checked = false; a.split(n, Number(this.width.value)); })), 'width ', this.width,
        el('label', { title: 'Show the split\'s falloff on the face: orange goes to the left half, blue to the right' }, this.preview, ' preview'),
        btn('edit-mirror', 'Mirror', 'Flip the selected target to the other side (…Left → …Right)', need((n) => a.mirror(n)))),
      row('In-between ', this.knot, btn('edit-add-knot', 'Add', 'Add an in-between to the selected target at this weight', need((n) => a.addInbetween(n, Number(this.knot.value), this.fromMix.checked))),
        el('label', { title: 'Take the in-between from the current mix (else from the target itself)' }, this.fromMix, ' from mix')),
      row('Shapes ', this.knots, btn('edit-move-knot', 'Move here', 'Move the chosen shape to the weight in the in-between field', need((n) => a.moveInbetween(n, Number(this.knots.value), Number(this.knot.value)))),
        btn('edit-delete-knot', 'Delete', 'Delete the chosen shape', need((n) => a.deleteInbetween(n, Number(this.knots.value))))),
      row(btn('edit-combination', 'Combination of selected', 'A corrective target driven by the product of the selected targets\' weights', () => a.combination(sel()))),
      row(btn('transfer-open', 'Transfer from rig…', 'Copy targets from another rig with the same vertices', () => this.transferFile.click()), this.transferFile), this.transferList, row(this.transferGo),
      el('h4', { textContent: 'Sculpt' }),
      row(el('label', { title: 'Strokes on the face sculpt the selected target (Alt-drag orbits)' }, this.sculptOn, ' Sculpt'), this.brush, el('label', { title: 'Mirror strokes across the mid-plane' }, this.symmetric, ' X-symmetry')),
      row('Radius ', this.radius, 'Strength ', this.strength),
      row(btn('mask-clear', 'Clear mask', 'Remove the mask', () => a.clearMask()), btn('mask-invert', 'Invert mask', 'Protect what is free and free what is protected', () => a.invertMask())),
      this.sculptNote,
      el('h4', { textContent: 'Personalise from examples' }),
      el('p', { className: 'rig-line rig-muted', textContent: 'An example shows how the face should look at a mix of targets: pose it (sliders, drags or a take\'s frame), press New from mix and sculpt it. Personalise then changes the targets, as little as it can, so that they make the examples.' }),
      row(btn('example-mark', 'Use as example', 'Mark the selected targets as examples (★)', () => a.markExamples(sel(), true)),
        btn('example-unmark', 'Not an example', 'Make the selected targets ordinary targets again', () => a.markExamples(sel(), false)),
        btn('examples-open', 'Examples from file…', 'Add examples from a GLB/glTF or OBJ of this rig\'s own meshes (same vertices)', () => this.examplesFile.click()), this.examplesFile),
      row('Weights ', this.exampleWeights, btn('example-set-weights', 'Set', 'Set the selected example\'s approximate weights', need((n) => a.setExampleWeights(n, this.exampleWeights.value))),
        btn('example-pose', 'Pose', 'Dial in the selected example\'s weights: what the rig makes of it (the example itself at 0)', need((n) => a.poseExample(n)))),
      row((this.personaliseGo = btn('personalise-go', 'Personalise', 'Personalise the targets from the examples (Li et al. 2010); undoable', () => a.personalise(this.mirrorExamples.checked, this.removeExamples.checked))),
        el('label', { title: 'On a symmetric rig, each example with weights counts again as its mirror image' }, this.mirrorExamples, ' mirror images'),
        el('label', { title: 'Delete the examples once they are used' }, this.removeExamples, ' remove examples')),
      this.personaliseNote,
      el('h4', { textContent: 'PCA' }),
      row('K ', this.k, btn('pca-analyse', 'Analyse', 'Principal components of the targets: variance explained and each target\'s rebuild error', () => a.analyse(Number(this.k.value))),
        btn('pca-rebuild', 'Rebuild as K', 'Replace the targets by the first K components (undoable)', () => a.rebuildPca(Number(this.k.value)))),
      this.chart, this.pcaNote,
      row(btn('save-glb', 'Save rig (GLB)', 'Save the rig with its edited targets as .glb', () => a.save('glb')), btn('save-gltf', 'Save .gltf', 'Save as one self-contained .gltf', () => a.save('gltf'))),
    );
    const rig = container.querySelector('#rig-panel');
    if (rig) rig.after(this.root); else container.prepend(this.root);
    this.chart.hidden = true;
    this.list.addEventListener('change', () => this.selected());
    this.transferFile.addEventListener('change', () => { if (this.transferFile.files?.length) a.transferFrom([...this.transferFile.files]); this.transferFile.value = ''; });
    this.examplesFile.addEventListener('change', () => { if (this.examplesFile.files?.length) a.examplesFromFile([...this.examplesFile.files]); this.examplesFile.value = ''; });
    this.sculptOn.addEventListener('change', () => a.sculpt(this.sculptOn.checked));
    const preview = () => a.previewSplit(this.preview.checked ? Number(this.width.value) || 0 : null);
    this.preview.addEventListener('change', preview);
    this.width.addEventListener('input', () => { if (this.preview.checked) preview(); });
    const sync = () => {
      settings.brush = this.brush.value as BrushKind;
      settings.radiusPx = Number(this.radius.value);
      settings.strength = Number(this.strength.value);
      settings.symmetric = this.symmetric.checked;
      this.note();
    };
    for (const c of [this.brush, this.radius, this.strength, this.symmetric]) c.addEventListener('input', sync);
    this.brush.addEventListener('change', sync);
    sync();
  }

  /** Shows the rig's targets, keeping the selection by name where it still exists. */
  show(rows: EditTargetRow[], select?: string[]) {
    const keep = new Set(select ?? [...this.list.selectedOptions].map((o) => o.value));
    this.rows = rows;
    this.list.replaceChildren(...rows.map((r) => {
      const extra = r.drivers ? ` = ${r.drivers.join(' × ')}` : r.knots.length > 1 ? ` (${r.knots.length} shapes)` : '';
      const range = r.lo !== 0 || r.hi !== 1 ? ` [${r.lo}, ${r.hi}]` : '';
      return el('option', { value: r.name, textContent: `${r.example ? '★ ' : ''}${r.name}${extra}${range}${r.group ? ` · ${r.group}` : ''}`, selected: keep.has(r.name) });
    }));
    this.selected();
  }

  /** Updates the weight shown for the sculpted target (the pose changed). */
  poseChanged() { this.note(); }

  setSculpting(on: boolean) { this.sculptOn.checked = on; this.note(); }
  /** Unticks the split preview (it was turned off). */
  previewOff() { this.preview.checked = false; }

  private selected() {
    const names = [...this.list.selectedOptions].map((o) => o.value);
    const r = this.rows.find((x) => x.name === names[0]);
    if (r) {
      this.name.value = r.name;
      this.lo.value = String(r.lo);
      this.hi.value = String(r.hi);
      this.group.value = r.group ?? '';
      this.knots.replaceChildren(...r.knots.map((k) => el('option', { value: String(k), textContent: `at ${k}` })));
      this.exampleWeights.value = r.example ? formatWeights(r.example) : '';
      this.exampleWeights.disabled = !r.example;
      this.exampleWeights.placeholder = r.example ? 'not known: found from the targets' : 'pick an example (★) to see its weights';
    }
    this.settings.target = names[0] ?? null;
    this.a.select(names);
    this.note();
  }

  private note() {
    const r = this.rows.find((x) => x.name === this.settings.target);
    const brush = this.settings.brush;
    this.sculptNote.textContent = !this.sculptOn.checked ? 'Tick Sculpt, pick a target in the list, then stroke the face.'
      : brush === 'mask' ? 'Mask: paint to protect vertices (negative strength erases).'
      : !r ? 'Pick the target to sculpt in the list.'
      : `Sculpting ${r.name} at weight ${r.weight.toFixed(2)}${Math.abs(r.weight) < 1e-3 ? ' — dial it in first (edits are divided by its weight)' : ''}.`;
  }

  /** Updates the weights shown (for the sculpt note). */
  setWeights(weight: (name: string) => number) {
    for (const r of this.rows) r.weight = weight(r.name);
    this.note();
  }

  /** While a personalisation runs, its button cancels it. */
  setPersonalising(on: boolean) {
    this.personaliseGo.textContent = on ? 'Cancel' : 'Personalise';
    this.personaliseGo.title = on ? 'Stop the personalisation (the rig stays as it is)' : 'Personalise the targets from the examples (Li et al. 2010); undoable';
    this.personaliseGo.classList.toggle('busy', on);
  }

  /** Says how well the rig reproduces each example, before and after personalising. */
  showPersonalised(text: string) { this.personaliseNote.textContent = text; }

  /** Shows the other rig's targets for a transfer. */
  showTransfer(label: string, names: string[]) {
    this.transferList.replaceChildren(...names.map((n) => el('option', { value: n, textContent: n })));
    this.transferList.hidden = false;
    this.transferGo.hidden = false;
    this.transferGo.textContent = `Copy selected from ${label.length > 24 ? label.slice(0, 22) + '…' : label}`;
  }

  /** Draws the PCA: variance per component (bars) and the cumulative share explained (line). */
  showPca(p: TargetPca, k: number) {
    const c = this.chart;
    c.hidden = false;
    const g = c.getContext('2d');
    const n = Math.min(p.variance.length, 40);
    const worst = p.error.reduce((best, e, i) => (e > p.error[best] ? i : best), 0);
    const kk = Math.min(k, p.variance.length);
    this.pcaNote.textContent = `${p.variance.length} targets: ${kk} components explain ${(100 * (p.explained[kk - 1] ?? 1)).toFixed(1)}% of the variance; largest rebuild error ${p.error[worst].toExponential(2)} rig units (${p.names[worst]}).`;
    this.pcaNote.title = p.names.map((nm, i) => `${nm}: ${p.error[i].toExponential(2)}`).join('\n');
    if (!g) return;
    const W = c.width, H = c.height, pad = 18;
    g.fillStyle = '#15171b';
    g.fillRect(0, 0, W, H);
    // bars on a log scale (the first components dwarf the rest), four decades shown
    const top = Math.log10(p.variance[0] || 1), decades = 4, bw = (W - 2 * pad) / n;
    for (let i = 0; i < n; i++) {
      const h = Math.max(0, (H - 2 * pad) * (1 - (top - Math.log10(Math.max(p.variance[i], 1e-30))) / decades));
      g.fillStyle = i < kk ? '#ffb13b' : '#555b66';
      g.fillRect(pad + i * bw + 1, H - pad - h, Math.max(1, bw - 2), h);
    }
    g.strokeStyle = '#52d1ff';
    g.lineWidth = 2;
    g.beginPath();
    for (let i = 0; i < n; i++) {
      const x = pad + (i + 0.5) * bw, y = H - pad - (H - 2 * pad) * p.explained[i];
      if (i) g.lineTo(x, y); else g.moveTo(x, y);
    }
    g.stroke();
    g.fillStyle = '#9aa0a8';
    g.font = '10px system-ui';
    g.fillText('variance per component (log, 4 decades)', pad, 11);
    g.fillStyle = '#52d1ff';
    g.fillText('cumulative %', W - pad - 62, 11);
    g.fillStyle = '#9aa0a8';
    g.fillText(`components 1 … ${n}; the first ${kk} kept`, pad, H - 4);
  }
}

/** Weights as the Weights field shows them: "mouthSmileLeft 0.7, jawOpen 0.3" (largest first; with `most`, that many and a count of the rest). */
export function formatWeights(w: Record<string, number>, most = Infinity): string {
  const all = Object.entries(w).filter(([, x]) => Math.abs(x) >= 5e-4).sort((a, b) => Math.abs(b[1]) - Math.abs(a[1]));
  const shown = all.slice(0, most).map(([n, x]) => `${n} ${+x.toFixed(3)}`).join(', ');
  return all.length > most ? `${shown} and ${all.length - most} more` : shown;
}

/** The Weights field's text as weights by name ("name value" pairs, split by commas, semicolons or new lines; "=" or ":" may sit between); throws saying which part it cannot read. */
export function parseWeights(text: string): Record<string, number> {
  const out: Record<string, number> = {};
  for (const part of text.split(/[,;\n]/)) {
    const p = part.trim();
    if (!p) continue;
    const m = /^(.+?)\s*[=:\s]\s*(-?\d*\.?\d+(?:e-?\d+)?)$/i.exec(p);
    if (!m) throw new Error(`"${p}" is not a target name and a weight`);
    out[m[1].trim()] = Number(m[2]);
  }
  return out;
}
