/**
 * The timeline: curves of a take's target weights over time (the selected target bright, the most
 * active others faint), a playhead, zoom (wheel) and pan (Shift-drag or middle-drag), scrubbing
 * (drag), and keyframe editing once a take has keys ("Reduce keys"): drag a key to move it in
 * time and value, double-click to insert one, Delete to remove the selected one, and a tangent
 * mode (auto, flat, linear, free) per key. Frames are re-baked from the curves after each edit.
 */
import { evalKeys } from '../record/key-curves';
import { applyTangentMode, deleteKey, insertKey, moveKey } from '../record/edit-keys';
import { bakeKeys } from '../record/bake-keys';
import { duration, type Take, type TangentMode } from '../record/take';

export interface TimelineEvents {
  seek(t: number): void;
  /** The take's keys (and so its frames) changed: save it. */
  edited(take: Take): void;
  /** A key is being dragged: the frames changed but the edit is not finished (refresh, don't save). */
  changing(take: Take): void;
}

const COLORS = ['#6aa9ff', '#7ee787', '#f2cc60', '#ff7b72', '#d2a8ff', '#56d4dd'];

export class Timeline {
  take: Take | null = null;
  target = 0;
  selectedKey = -1;
  t0 = 0;
  t1 = 1;
  private time = 0;
  private ctx: CanvasRenderingContext2D;
  private drag: { kind: 'scrub' | 'pan' | 'key'; x: number; t0: number; t1: number; moved?: boolean } | null = null;
  /** Target indices, most active first (by range of motion); computed per take and after edits, not per draw. */
  private activity: number[] = [];
  readonly targetSelect: HTMLSelectElement;
  readonly tangentSelect: HTMLSelectElement;

  constructor(readonly canvas: HTMLCanvasElement, controls: HTMLElement, private ev: TimelineEvents) {
    this.ctx = canvas.getContext('2d')!;
    this.targetSelect = document.createElement('select');
    this.targetSelect.id = 'timeline-target';
    this.targetSelect.title = 'Curve to edit';
    this.targetSelect.addEventListener('change', () => { this.target = Number(this.targetSelect.value); this.selectedKey = -1; this.draw(); });
    this.tangentSelect = document.createElement('select');
    this.tangentSelect.id = 'tangent-mode';
    this.tangentSelect.title = 'Tangents of the selected key';
    for (const m of ['auto', 'flat', 'linear', 'free']) this.tangentSelect.append(new Option(m, m));
    this.tangentSelect.addEventListener('change', () => this.setTangentMode(this.tangentSelect.value as TangentMode));
    controls.append('curve ', this.targetSelect, ' tangents ', this.tangentSelect);
    canvas.addEventListener('wheel', (e) => this.wheel(e), { passive: false });
    canvas.addEventListener('pointerdown', (e) => this.down(e));
    canvas.addEventListener('pointermove', (e) => this.move(e));
    canvas.addEventListener('pointerup', () => this.up());
    canvas.addEventListener('dblclick', (e) => this.insertAt(this.timeAt(e.offsetX)));
    canvas.tabIndex = 0;
    canvas.addEventListener('keydown', (e) => { if (e.key === 'Delete' || e.key === 'Backspace') { e.preventDefault(); this.deleteSelected(); } });
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  setTake(take: Take | null) {
    this.take = take;
    this.selectedKey = -1;
    this.t0 = 0;
    this.t1 = take ? Math.max(duration(take), 1e-3) : 1;
    this.activity = take ? this.byActivity() : [];
    this.targetSelect.replaceChildren(...(take ? this.activity.map((k) => new Option(take.names[k], String(k))) : []));
    this.target = take ? Number(this.targetSelect.value || 0) : 0;
    this.draw();
  }

  setTime(t: number) { this.time = t; this.draw(); }

  /** Target indices, most active first (by range of motion). */
  private byActivity(): number[] {
    const t = this.take!;
    const n = t.names.length;
    const range = t.names.map((_, k) => {
      let lo = Infinity, hi = -Infinity;
      for (let f = 0; f < t.times.length; f++) { const v = t.weights[f * n + k]; lo = Math.min(lo, v); hi = Math.max(hi, v); }
      return hi - lo;
    });
    return range.map((_, k) => k).sort((a, b) => range[b] - range[a]);
  }

  private x(t: number) { return ((t - this.t0) / (this.t1 - this.t0)) * this.canvas.clientWidth; }
  private y(v: number) { const h = this.canvas.clientHeight; return h - 8 - v * (h - 16); }
  private timeAt(px: number) { return this.t0 + (px / this.canvas.clientWidth) * (this.t1 - this.t0); }
  private valueAt(py: number) { const h = this.canvas.clientHeight; return (h - 8 - py) / (h - 16); }

  draw() {
    const c = this.canvas, g = this.ctx;
    const w = c.clientWidth, h = c.clientHeight;
    if (c.width !== w * devicePixelRatio || c.height !== h * devicePixelRatio) { c.width = w * devicePixelRatio; c.height = h * devicePixelRatio; }
    g.setTransform(devicePixelRatio, 0, 0, devicePixelRatio, 0, 0);
    g.fillStyle = '#15171b'; g.fillRect(0, 0, w, h);
    g.strokeStyle = '#2a2e36'; g.lineWidth = 1;
    for (const v of [0, 0.5, 1]) { g.beginPath(); g.moveTo(0, this.y(v)); g.lineTo(w, this.y(v)); g.stroke(); }
    const step = Math.pow(10, Math.floor(Math.log10(Math.max(1e-3, (this.t1 - this.t0) / 5))));
    g.fillStyle = '#6b7280'; g.font = '10px sans-serif';
    for (let t = Math.ceil(this.t0 / step) * step; t <= this.t1; t += step) {
      const x = this.x(t);
      g.beginPath(); g.moveTo(x, 0); g.lineTo(x, h); g.stroke();
      g.fillText(`${+t.toFixed(3)}s`, x + 2, 10);
    }
    const t = this.take;
    if (!t) { g.fillStyle = '#6b7280'; g.fillText('No take selected: record one (R) or import a CSV', 10, h / 2); return; }
    const n = t.names.length;
    const order = this.activity.filter((k) => k !== this.target).slice(0, 5);
    const curve = (k: number, color: string, width: number) => {
      g.strokeStyle = color; g.lineWidth = width; g.beginPath();
      let first = true;
      const f0 = Math.max(0, this.frameIndex(this.t0) - 1), f1 = Math.min(t.times.length - 1, this.frameIndex(this.t1) + 1);
      const stride = Math.max(1, Math.floor((f1 - f0) / (w * 2)));
      for (let f = f0; f <= f1; f += stride) {
        const x = this.x(t.times[f]), y = this.y(t.weights[f * n + k]);
        if (first) { g.moveTo(x, y); first = false; } else g.lineTo(x, y);
      }
      g.stroke();
    };
    order.forEach((k, i) => { g.globalAlpha = 0.35; curve(k, COLORS[(i + 1) % COLORS.length], 1); });
    g.globalAlpha = 1;
    curve(this.target, COLORS[0], 2);
    g.fillStyle = COLORS[0]; g.font = '11px sans-serif';
    g.fillText(t.names[this.target], 6, h - 12);
    if (t.keys) {
      const K = t.keys.times.length;
      for (let i = 0; i < K; i++) {
        const x = this.x(t.keys.times[i]);
        if (x < -5 || x > w + 5) continue;
        const y = this.y(t.keys.values[i * n + this.target]);
        g.fillStyle = i === this.selectedKey ? '#ffb13b' : '#e6e6e6';
        g.beginPath(); g.arc(x, y, i === this.selectedKey ? 4.5 : 3, 0, Math.PI * 2); g.fill();
      }
    }
    const px = this.x(this.time);
    g.strokeStyle = '#ffb13b'; g.lineWidth = 1.5; g.beginPath(); g.moveTo(px, 0); g.lineTo(px, h); g.stroke();
  }

  private frameIndex(time: number) {
    const T = this.take!.times;
    let lo = 0, hi = T.length - 1;
    while (lo < hi) { const m = (lo + hi) >> 1; if (T[m] < time) lo = m + 1; else hi = m; }
    return lo;
  }

  private wheel(e: WheelEvent) {
    e.preventDefault();
    if (!this.take) return;
    const at = this.timeAt(e.offsetX);
    const f = Math.exp(e.deltaY * 0.0015);
    const d = duration(this.take);
    this.t0 = Math.max(0, at - (at - this.t0) * f);
    this.t1 = Math.min(Math.max(d, 1e-3), at + (this.t1 - at) * f);
    if (this.t1 - this.t0 < 0.05) this.t1 = this.t0 + 0.05;
    this.draw();
  }

  private keyNear(px: number, py: number): number {
    const t = this.take;
    if (!t?.keys) return -1;
    const n = t.names.length;
    let best = -1, bd = 8;
    for (let i = 0; i < t.keys.times.length; i++) {
      const d = Math.hypot(this.x(t.keys.times[i]) - px, this.y(t.keys.values[i * n + this.target]) - py);
      if (d < bd) { bd = d; best = i; }
    }
    return best;
  }

  private down(e: PointerEvent) {
    if (!this.take) return;
    this.canvas.focus();
    this.canvas.setPointerCapture(e.pointerId);
    const key = this.keyNear(e.offsetX, e.offsetY);
    if (key >= 0 && !e.shiftKey) {
      this.selectedKey = key;
      this.tangentSelect.value = this.take.keys!.modes[key];
      this.drag = { kind: 'key', x: e.offsetX, t0: this.t0, t1: this.t1 };
      this.draw();
      return;
    }
    this.drag = { kind: e.shiftKey || e.button === 1 ? 'pan' : 'scrub', x: e.offsetX, t0: this.t0, t1: this.t1 };
    if (this.drag.kind === 'scrub') this.ev.seek(this.timeAt(e.offsetX));
  }

  private move(e: PointerEvent) {
    const d = this.drag, t = this.take;
    if (!d || !t) return;
    if (d.kind === 'scrub') this.ev.seek(this.timeAt(e.offsetX));
    else if (d.kind === 'pan') {
      const dt = ((d.x - e.offsetX) / this.canvas.clientWidth) * (d.t1 - d.t0);
      const span = d.t1 - d.t0, end = Math.max(duration(t), 1e-3);
      this.t0 = Math.min(Math.max(0, d.t0 + dt), Math.max(0, end - span));
      this.t1 = this.t0 + span;
      this.draw();
    } else if (d.kind === 'key' && t.keys && this.selectedKey >= 0) {
      moveKey(t.keys, t.names.length, this.selectedKey, this.timeAt(e.offsetX), this.target, this.valueAt(e.offsetY));
      bakeKeys(t);
      d.moved = true;
      this.ev.changing(t);
      this.draw();
    }
  }

  private up() {
    const d = this.drag;
    this.drag = null;
    if (d?.kind === 'key' && d.moved && this.take) this.finishEdit(this.take);
  }

  /** A finished edit: re-rank the curves and hand the take over to be saved. */
  private finishEdit(t: Take) {
    this.activity = this.byActivity();
    this.ev.edited(t);
  }

  /** Inserts a key at time `time` (when the take has keys); returns its index or -1. */
  insertAt(time: number): number {
    const t = this.take;
    if (!t?.keys) return -1;
    this.selectedKey = insertKey(t.keys, t.names.length, time);
    bakeKeys(t);
    this.finishEdit(t);
    this.draw();
    return this.selectedKey;
  }

  deleteSelected(): boolean {
    const t = this.take;
    if (!t?.keys || this.selectedKey < 0) return false;
    const ok = deleteKey(t.keys, t.names.length, this.selectedKey);
    if (ok) { this.selectedKey = -1; bakeKeys(t); this.finishEdit(t); this.draw(); }
    return ok;
  }

  setTangentMode(mode: TangentMode) {
    const t = this.take;
    if (!t?.keys || this.selectedKey < 0) return;
    t.keys.modes[this.selectedKey] = mode;
    applyTangentMode(t.keys, t.names.length, this.selectedKey);
    bakeKeys(t);
    this.finishEdit(t);
    this.draw();
  }

  /** Curve value of the selected target at time t (keys if any, else frames). */
  valueOf(time: number): number {
    const t = this.take!;
    return t.keys ? evalKeys(t.keys, t.names.length, this.target, time) : NaN;
  }
}
