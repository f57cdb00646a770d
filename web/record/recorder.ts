/**
 * Records the pose, whoever writes it (sliders, drags, tracking, playback of another take), once
 * per display frame, into a take. Chunks of frames are handed to `onChunk` every `chunkSeconds`
 * so they can be saved while recording (at most that much is lost on a crash).
 *
 * @example
 * recorder.start(); …; const take = recorder.stop('Take 3');
 */
import type { Pose } from '../state/pose';
import { createTake, newTakeId, type Take } from './take';

export interface RecordingChunk {
  recordingId: string;
  seq: number;
  names: string[];
  times: Float64Array;
  weights: Float32Array;
  rotation: Float32Array;
  translation: Float32Array;
}

export class Recorder {
  recording = false;
  /** Called with each chunk of new frames while recording (default every 0.5 s). */
  onChunk: (chunk: RecordingChunk) => void = () => {};
  chunkSeconds = 0.5;
  private id = '';
  private t0 = 0;
  private times: number[] = [];
  private rows: Float32Array[] = [];
  private rots: number[][] = [];
  private trans: number[][] = [];
  private flushed = 0;
  private seq = 0;
  private raf = 0;
  private lastFlush = 0;
  private names: string[] = [];

  constructor(private pose: Pose, private now: () => number = () => performance.now() / 1000) {}

  get recordingId() { return this.id; }
  get frames() { return this.times.length; }
  get elapsed() { return this.recording ? this.now() - this.t0 : 0; }

  start() {
    if (this.recording) return;
    this.recording = true;
    this.id = newTakeId();
    this.names = [...this.pose.names];
    this.t0 = this.now();
    this.lastFlush = this.t0;
    this.times = []; this.rows = []; this.rots = []; this.trans = [];
    this.flushed = 0; this.seq = 0;
    this.capture();
    const loop = () => { if (!this.recording) return; this.capture(); this.raf = requestAnimationFrame(loop); };
    this.raf = requestAnimationFrame(loop);
  }

  /** Takes one frame now (called every display frame while recording). */
  capture() {
    if (!this.recording) return;
    const t = this.now() - this.t0;
    if (this.times.length && t <= this.times[this.times.length - 1]) return;
    this.times.push(t);
    this.rows.push(this.pose.weights.slice());
    this.rots.push([...this.pose.rotation]);
    this.trans.push([...this.pose.translation]);
    if (this.now() - this.lastFlush >= this.chunkSeconds) this.flush();
  }

  private flush() {
    this.lastFlush = this.now();
    const from = this.flushed, to = this.times.length;
    if (to <= from) return;
    const n = this.names.length;
    const w = new Float32Array((to - from) * n);
    for (let i = from; i < to; i++) w.set(this.rows[i], (i - from) * n);
    this.onChunk({
      recordingId: this.id, seq: this.seq++, names: this.names,
      times: Float64Array.from(this.times.slice(from, to)), weights: w,
      rotation: Float32Array.from(this.rots.slice(from, to).flat()), translation: Float32Array.from(this.trans.slice(from, to).flat()),
    });
    this.flushed = to;
  }

  /** Stops and returns the take (null if nothing was captured). */
  stop(name: string): Take | null {
    if (!this.recording) return null;
    this.capture();
    this.recording = false;
    cancelAnimationFrame(this.raf);
    if (this.times.length < 2) return null;
    const take = createTake(name, this.names, this.times, this.rows, { rotation: this.rots, translation: this.trans });
    take.id = this.id;
    return take;
  }
}

/** Reassembles a take from saved chunks (recovery after a crash or reload). */
export function takeFromChunks(chunks: RecordingChunk[], name: string): Take | null {
  if (!chunks.length) return null;
  chunks.sort((a, b) => a.seq - b.seq);
  const names = chunks[0].names;
  const times: number[] = [], rows: number[][] = [], rots: number[][] = [], trans: number[][] = [];
  const n = names.length;
  for (const c of chunks) {
    for (let i = 0; i < c.times.length; i++) {
      if (times.length && c.times[i] <= times[times.length - 1]) continue;
      times.push(c.times[i]);
      rows.push(Array.from(c.weights.subarray(i * n, i * n + n)));
      rots.push(Array.from(c.rotation.subarray(i * 4, i * 4 + 4)));
      trans.push(Array.from(c.translation.subarray(i * 3, i * 3 + 3)));
    }
  }
  if (times.length < 2) return null;
  const take = createTake(name, names, times, rows, { rotation: rots, translation: trans }, 'recovered');
  take.id = chunks[0].recordingId;
  return take;
}
