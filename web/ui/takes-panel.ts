/**
 * The takes dock: record (button or R), play/pause (button or Space), scrub, loop, speed, the list
 * of takes (select, rename, duplicate, delete), Live Link Face CSV import/export and glTF export.
 * It only calls the callbacks it is given; main.ts wires them to the recorder, player and IO.
 */
import { duration, type Take } from '../record/take';
import { el } from './el';

export interface TakesActions {
  toggleRecord(): void;
  togglePlay(): void;
  seek(t: number): void;
  setLoop(on: boolean): void;
  setSpeed(s: number): void;
  select(id: string | null): void;
  rename(id: string, name: string): void;
  duplicate(id: string): void;
  remove(id: string): void;
  importCsv(files: File[]): void;
  exportCsv(): void;
  exportGltf(format: 'glb' | 'gltf', interpolation: 'LINEAR' | 'CUBICSPLINE', all: boolean): void;
  reduceKeys(tolerance: number): void;
}

const fmt = (t: number) => `${Math.floor(t / 60)}:${(t % 60).toFixed(2).padStart(5, '0')}`;

export class TakesPanel {
  readonly recordButton = el('button', { id: 'record', title: 'Record (R)', textContent: '● Record' });
  readonly playButton = el('button', { id: 'play', title: 'Play / pause (Space)', textContent: '▶ Play' });
  readonly scrub = el('input', { id: 'scrub', type: 'range', min: '0', max: '1', step: '0.001', value: '0', title: 'Scrub' });
  readonly timeLabel = el('span', { id: 'take-time', className: 'take-time', textContent: '0:00.00 / 0:00.00' });
  readonly list = el('ul', { id: 'take-list', className: 'take-list' });
  readonly report = el('div', { id: 'take-report', className: 'take-report' });
  private selected: string | null = null;
  private takes: Take[] = [];

  constructor(container: HTMLElement, readonly actions: TakesActions) {
    const a = actions;
    this.report.title = 'Click to show all of it';
    this.report.addEventListener('click', () => this.report.classList.toggle('open'));
    const loop = el('input', { id: 'loop', type: 'checkbox', checked: true });
    loop.addEventListener('change', () => a.setLoop(loop.checked));
    const speed = el('select', { id: 'speed', title: 'Playback speed' }, ...[0.25, 0.5, 1, 1.5, 2].map((s) => el('option', { value: String(s), textContent: `${s}×`, selected: s === 1 })));
    speed.addEventListener('change', () => a.setSpeed(Number(speed.value)));
    this.recordButton.addEventListener('click', () => a.toggleRecord());
    this.playButton.addEventListener('click', () => a.togglePlay());
    this.scrub.addEventListener('input', () => a.seek(Number(this.scrub.value)));
    const csvInput = el('input', { id: 'csv-file', type: 'file', accept: '.csv,text/csv,.c3d,.trc', multiple: true, hidden: true });
    csvInput.addEventListener('change', () => { if (csvInput.files?.length) a.importCsv([...csvInput.files]); csvInput.value = ''; });
    const importCsv = el('button', { id: 'import-csv', textContent: 'Import take…', title: 'Import Live Link Face CSV takes, or marker mocap (C3D, TRC, marker CSV) retargeted to ARKit weights' });
    importCsv.addEventListener('click', () => csvInput.click());
    const exportCsv = el('button', { id: 'export-csv', textContent: 'Export CSV', title: 'Export the selected take as Live Link Face CSV' });
    exportCsv.addEventListener('click', () => a.exportCsv());
    const interp = el('select', { id: 'interpolation', title: 'glTF interpolation' }, el('option', { value: 'LINEAR', textContent: 'LINEAR' }), el('option', { value: 'CUBICSPLINE', textContent: 'CUBICSPLINE' }));
    const all = el('input', { id: 'export-all', type: 'checkbox', title: 'Export every take as its own animation' });
    const exportGlb = el('button', { id: 'export-glb', textContent: 'Export GLB' });
    exportGlb.addEventListener('click', () => a.exportGltf('glb', interp.value as 'LINEAR', all.checked));
    const exportGltf = el('button', { id: 'export-gltf', textContent: 'Export .gltf' });
    exportGltf.addEventListener('click', () => a.exportGltf('gltf', interp.value as 'LINEAR', all.checked));
    const tol = el('input', { id: 'reduce-tolerance', type: 'number', value: '0.01', step: '0.001', min: '0', title: 'Largest allowed error of the reduced curves' });
    const reduce = el('button', { id: 'reduce-keys', textContent: 'Reduce keys', title: 'Fit one shared key set with CUBICSPLINE tangents within the tolerance' });
    reduce.addEventListener('click', () => a.reduceKeys(Number(tol.value)));
    container.append(
      el('div', { className: 'transport' }, this.recordButton, this.playButton, this.scrub, this.timeLabel,
        el('label', {}, loop, ' loop'), speed),
      el('div', { className: 'take-actions' }, importCsv, csvInput, exportCsv, el('span', { className: 'sep' }), interp, exportGlb, exportGltf, el('label', { title: 'Export every take' }, all, ' all takes'),
        el('span', { className: 'sep' }), el('label', {}, 'tolerance ', tol), reduce),
      this.list, this.report,
    );
  }

  setTakes(takes: Take[], selected: string | null) {
    this.takes = takes;
    this.selected = selected;
    this.list.replaceChildren(...takes.map((t) => {
      const name = el('input', { className: 'take-name', value: t.name, title: 'Rename' });
      name.addEventListener('change', () => this.actions.rename(t.id, name.value.trim() || t.name));
      name.addEventListener('keydown', (e) => e.stopPropagation());
      const dup = el('button', { className: 'take-duplicate', textContent: 'Copy', title: 'Duplicate' });
      dup.addEventListener('click', (e) => { e.stopPropagation(); this.actions.duplicate(t.id); });
      const del = el('button', { className: 'take-delete', textContent: '×', title: 'Delete' });
      del.addEventListener('click', (e) => { e.stopPropagation(); this.actions.remove(t.id); });
      const info = el('span', { className: 'take-info', textContent: `${fmt(duration(t))} · ${t.times.length} frames${t.keys ? ` · ${t.keys.times.length} keys` : ''}` });
      const li = el('li', { dataset: { takeId: t.id }, className: t.id === selected ? 'selected' : '' }, name, info, dup, del);
      li.addEventListener('click', () => this.actions.select(t.id));
      return li;
    }));
    const t = takes.find((x) => x.id === selected);
    this.scrub.max = String(t ? duration(t) : 1);
  }

  setTime(t: number, total: number) {
    this.scrub.value = String(t);
    this.timeLabel.textContent = `${fmt(t)} / ${fmt(total)}`;
  }

  setState(recording: boolean, playing: boolean, elapsed = 0) {
    this.recordButton.textContent = recording ? `■ Stop ${fmt(elapsed)}` : '● Record';
    this.recordButton.classList.toggle('active', recording);
    this.playButton.textContent = playing ? '❚❚ Pause' : '▶ Play';
  }
}
