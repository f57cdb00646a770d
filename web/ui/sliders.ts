/**
 * The sliders panel (lil-gui): one slider with numeric entry per target, grouped by region
 * (brows, eyes, cheeks, nose, jaw, mouth, tongue, other), a search box, reset-all and per-group
 * reset, each target's range honoured. Slider gestures are undoable.
 *
 * @example
 * const panel = new SlidersPanel(container, pose, history);
 * panel.rebuild();   // after a rig loads
 */
import GUI, { type Controller } from 'lil-gui';
import { REGIONS, regionOf } from '../rig/arkit';
import type { Pose } from '../state/pose';
import type { History } from '../state/history';

export class SlidersPanel {
  private gui: GUI;
  private values: Record<string, number> = {};
  private controllers = new Map<string, Controller>();
  private folders: GUI[] = [];
  private search: HTMLInputElement;
  private activeOnly: HTMLInputElement;
  private syncing = false;
  /** A slider drag in progress: its undo snapshot was taken at the first change. */
  private gesture = false;

  constructor(private container: HTMLElement, private pose: Pose, private history: History) {
    const head = document.createElement('div');
    head.className = 'sliders-head';
    this.search = document.createElement('input');
    this.search.type = 'search';
    this.search.placeholder = 'Search targets…';
    this.search.setAttribute('aria-label', 'Search targets');
    this.search.addEventListener('input', () => this.filter());
    const resetAll = document.createElement('button');
    resetAll.textContent = 'Reset all';
    resetAll.className = 'reset-all';
    resetAll.addEventListener('click', () => this.reset(this.pose.names));
    const activeLabel = document.createElement('label');
    activeLabel.className = 'active-only';
    activeLabel.title = 'Show only targets whose weight is not zero';
    this.activeOnly = document.createElement('input');
    this.activeOnly.type = 'checkbox';
    this.activeOnly.addEventListener('change', () => this.filter());
    activeLabel.append(this.activeOnly, ' active');
    head.append(this.search, activeLabel, resetAll);
    container.append(head);
    this.gui = new GUI({ container, title: 'Targets', width: 320 });
    pose.on((source) => { if (source !== 'slider') this.sync(); });
  }

  /**
   * Rebuilds the panel for the pose's current targets; `empty` ones (all-zero deltas) are greyed
   * with a note. `groups` puts targets in a region of the user's choosing; `drivers` marks
   * combination targets, whose weight follows their drivers (shown, not set).
   */
  rebuild(empty: ReadonlySet<string> = new Set(), groups: ReadonlyMap<string, string> = new Map(), drivers: ReadonlyMap<string, string[]> = new Map()) {
    this.drivers = drivers;
    this.container.scrollTop = 0;
    this.search.value = '';
    for (const f of this.folders) f.destroy();
    this.folders = [];
    this.controllers.clear();
    this.values = {};
    const byRegion = new Map<string, string[]>();
    for (const name of this.pose.names) {
      const r = groups.get(name) ?? regionOf(name);
      if (!byRegion.has(r)) byRegion.set(r, []);
      byRegion.get(r)!.push(name);
    }
    const order = [...REGIONS.filter((r) => r !== 'other'), ...[...byRegion.keys()].filter((r) => !(REGIONS as readonly string[]).includes(r)), 'other'];
    for (const region of order) {
      const names = byRegion.get(region);
      if (!names) continue;
      const folder = this.gui.addFolder(`${region} (${names.length})`);
      folder.domElement.dataset.region = region;
      this.folders.push(folder);
      folder.add({ reset: () => this.reset(names) }, 'reset').name(`Reset ${region}`);
      for (const name of names) {
        const i = this.pose.indexOf(name);
        this.values[name] = this.pose.weights[i];
        const c = folder.add(this.values, name, this.pose.lo[i], this.pose.hi[i], 0.001).name(name).decimals(3);
        c.domElement.dataset.target = name;
        const d = drivers.get(name);
        if (d) {
          c.name(`${name} = ${d.join(' × ')}`).disable();
          c.domElement.dataset.combination = 'true';
          c.domElement.title = `${name} is a combination (corrective) target: its weight is the product of ${d.join(' and ')}.`;
        } else if (empty.has(name)) {
          c.name(`${name} (empty)`).disable();
          c.domElement.dataset.empty = 'true';
          c.domElement.title = `${name} is empty in this rig: its deltas are all zero, so it moves nothing. The camera and drags leave it out.`;
        }
        c.onChange((v: number) => {
          if (!this.gesture) { this.history.record(this.pose.weights); this.gesture = true; }
          // a value that is not a number (typed "abc", "Infinity") is refused: the field shows the weight again
          if (!this.pose.set(name, v, 'slider') || this.pose.get(name) !== v) { this.values[name] = this.pose.get(name); c.updateDisplay(); }
        });
        c.onFinishChange(() => { this.gesture = false; });
        this.controllers.set(name, c);
      }
    }
    this.filter();
  }

  private reset(names: string[]) {
    this.history.record(this.pose.weights);
    const w = this.pose.weights.slice();
    for (const n of names) {
      const i = this.pose.indexOf(n);
      w[i] = Math.min(this.pose.hi[i], Math.max(this.pose.lo[i], 0));
    }
    this.pose.setAll(w, 'reset');
  }

  private drivers: ReadonlyMap<string, string[]> = new Map();

  private sync() {
    if (this.syncing) return;
    this.syncing = true;
    for (const [name, c] of this.controllers) {
      const d = this.drivers.get(name);
      const v = d ? d.reduce((p, n) => p * (this.pose.get(n) || 0), 1) : this.pose.get(name);
      if (this.values[name] !== v) { this.values[name] = v; c.updateDisplay(); }
    }
    if (this.activeOnly.checked) this.filter();
    this.syncing = false;
  }

  private filter() {
    const q = this.search.value.trim().toLowerCase();
    const active = this.activeOnly.checked;
    for (const [name, c] of this.controllers) c.show((!q || name.toLowerCase().includes(q)) && (!active || this.pose.get(name) !== 0));
    for (const f of this.folders) {
      const any = f.controllers.some((c) => c.domElement.dataset.target && !c._hidden);
      f.show(any);
      if ((q || active) && any) f.open();
    }
  }
}
