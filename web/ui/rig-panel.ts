/**
 * The rig panel (above the sliders): what the loaded rig is (targets, meshes, skinned, where the
 * head is), how much of ARKit it has (present, empty, missing), what the camera and ARKit takes
 * cannot drive, stand-ins to accept for missing or empty targets, which targets drags and the
 * camera may use, and the head settings (neck share, translation). It only calls its callbacks.
 */
import { REGIONS } from '../rig/arkit';
import type { Coverage, StandIn } from '../rig/coverage';

import type { TargetSet } from '../rig/target-sets';
import { el } from './el';

export interface RigPanelActions {
  acceptStandIn(s: StandIn): void;
  setDragSet(s: TargetSet): void;
  setCameraSet(s: TargetSet): void;
  setNeckShare(share: number): void;
  setTranslate(on: boolean): void;
}

export interface RigSummary {
  label: string;
  targets: string[];
  meshes: number;
  vertices: number;
  skinned: boolean;
  head: string;
  hasNeck: boolean;
  coverage: Coverage;
  /** Stand-ins accepted so far (rig target → ARKit name). */
  accepted: ReadonlyMap<string, string>;
  /** Targets the camera and takes do not drive, after stand-ins. */
  notDriven: string[];
}


const list = (names: string[], max = 12) => names.length <= max ? names.join(', ') : `${names.slice(0, max).join(', ')} and ${names.length - max} more`;

export class RigPanel {
  readonly root = el('details', { className: 'rig-panel', id: 'rig-panel', open: true });
  private body = el('div', { className: 'rig-body' });
  private dragSel = el('select', { id: 'drag-set', title: 'Which targets a drag may move' });
  private camSel = el('select', { id: 'camera-set', title: 'Which targets the camera drives' });
  private dragPick = el('select', { id: 'drag-pick', multiple: true, size: 6, hidden: true, title: 'Ctrl-click to pick the targets drags may move' });
  private camPick = el('select', { id: 'camera-pick', multiple: true, size: 6, hidden: true, title: 'Ctrl-click to pick the targets the camera drives' });
  private neck = el('input', { id: 'neck-share', type: 'range', min: '0', max: '0.6', step: '0.05', value: '0' });
  private neckValue = el('span', { className: 'rig-muted' });
  private translate = el('input', { id: 'head-translate', type: 'checkbox' });
  private neckRow = el('label', { className: 'rig-row', title: 'How much of the head rotation the neck bone takes' }, 'Neck share ', this.neck, this.neckValue);

  constructor(container: HTMLElement, private a: RigPanelActions) {
    this.root.append(el('summary', { textContent: 'Rig' }), this.body,
      el('div', { className: 'rig-row' }, el('label', { htmlFor: 'drag-set', textContent: 'Drags move ' }), this.dragSel), this.dragPick,
      el('div', { className: 'rig-row' }, el('label', { htmlFor: 'camera-set', textContent: 'Camera drives ' }), this.camSel), this.camPick,
      this.neckRow,
      el('label', { className: 'rig-row', title: 'Move the head with the tracked or recorded translation too (off: it only turns)' }, this.translate, ' Head follows translation'));
    container.prepend(this.root);
    const set = (sel: HTMLSelectElement, pick: HTMLSelectElement, fn: (s: TargetSet) => void) => () => {
      pick.hidden = sel.value !== 'picked';
      const v = sel.value;
      if (v.startsWith('region:')) fn({ kind: 'region', region: v.slice(7) });
      else if (v === 'picked') fn({ kind: 'picked', names: [...pick.selectedOptions].map((o) => o.value) });
      else fn({ kind: v as 'default' });
    };
    this.dragSel.addEventListener('change', set(this.dragSel, this.dragPick, (s) => a.setDragSet(s)));
    this.dragPick.addEventListener('change', set(this.dragSel, this.dragPick, (s) => a.setDragSet(s)));
    this.camSel.addEventListener('change', set(this.camSel, this.camPick, (s) => a.setCameraSet(s)));
    this.camPick.addEventListener('change', set(this.camSel, this.camPick, (s) => a.setCameraSet(s)));
    this.neck.addEventListener('input', () => { this.neckValue.textContent = ` ${Math.round(Number(this.neck.value) * 100)}%`; a.setNeckShare(Number(this.neck.value)); });
    this.translate.addEventListener('change', () => a.setTranslate(this.translate.checked));
    this.neckValue.textContent = ' 0%';
  }

  /** Shows a newly loaded (or re-mapped) rig. Keeps the writers' choices only when `keepChoices`. */
  show(r: RigSummary, keepChoices = false) {
    const c = r.coverage;
    const lines: (Node | string)[] = [];
    const p = (cls: string, ...kids: (Node | string)[]) => el('p', { className: cls }, ...kids);
    lines.push(p('rig-line', el('strong', { textContent: r.label }), ` — ${r.targets.length} targets over ${r.meshes} mesh${r.meshes > 1 ? 'es' : ''}, ${r.vertices} vertices${r.skinned ? ', skinned' : ''}. Head: ${r.head}.`));
    const arkit = `${c.present.length} of the 52 ARKit targets`;
    if (c.present.length === 52) lines.push(p('rig-line', `${arkit}: the camera and ARKit takes drive all of them.`));
    else {
      lines.push(p('rig-line rig-warn', `${arkit}.` + (c.empty.length ? ` ${c.empty.length} ${c.empty.length > 1 ? 'are' : 'is'} empty (${c.empty.length > 1 ? 'they move' : 'it moves'} nothing): ${list(c.empty)}.` : '') + (c.missing.length ? ` Missing: ${list(c.missing, 60)}.` : '')));
    }
    if (r.notDriven.length) lines.push(p('rig-line', `The camera and ARKit takes cannot drive: ${list(r.notDriven, 60)}.`));
    const own = c.other.filter((n) => !r.accepted.has(n));
    if (own.length) lines.push(p('rig-line rig-muted', `${own.length} target${own.length > 1 ? 's' : ''} of the rig's own (sliders, drags and takes by name only): ${list(own, 60)}.`));
    const offers = c.standIns.filter((s) => r.accepted.get(s.standIn) !== s.target);
    for (const s of offers) {
      const b = el('button', { className: 'rig-standin', textContent: `Use ${s.standIn} for ${s.target}` });
      b.dataset.standIn = s.target;
      b.addEventListener('click', () => this.a.acceptStandIn(s));
      lines.push(p('rig-line', `${s.target} is ${c.empty.includes(s.target) ? 'empty' : 'missing'} in this rig; its own ${s.standIn} looks like it. `, b));
    }
    for (const [standIn, target] of r.accepted) lines.push(p('rig-line rig-muted', `${standIn} stands in for ${target}.`));
    this.body.replaceChildren(...lines);
    if (!keepChoices) {
      const regions = REGIONS.map((g) => [`region:${g}`, `${g} only`]);
      const opts = (sel: HTMLSelectElement, first: string[][]) => sel.replaceChildren(...[...first, ...regions, ['picked', 'Hand-picked…']].map(([v, t]) => el('option', { value: v, textContent: t })));
      opts(this.dragSel, [['default', c.present.length ? 'Default (no visemes)' : 'Default (all)'], ['arkit', 'ARKit only'], ['all', 'All targets']]);
      opts(this.camSel, [['default', 'ARKit (default)']]);
      for (const pick of [this.dragPick, this.camPick]) { pick.replaceChildren(...r.targets.map((n) => el('option', { value: n, textContent: n }))); pick.hidden = true; }
      this.neckRow.hidden = !r.hasNeck;
      this.neck.value = '0';
      this.neckValue.textContent = ' 0%';
      this.translate.checked = false;
    }
  }
}
