/**
 * Plays a take onto the pose of whatever rig is loaded (columns matched by name), with scrub,
 * loop and speed. Writes the pose with source 'playback'.
 *
 * @example
 * player.load(take); player.play(); player.seek(1.5); player.speed = 0.5;
 */
import type { Pose } from '../state/pose';
import { duration, mapColumns, sampleHead, sampleTake, type Take } from './take';

export class Player {
  take: Take | null = null;
  time = 0;
  playing = false;
  loop = true;
  speed = 1;
  /** Called after every time change (for the transport and timeline). */
  onTime: (t: number) => void = () => {};
  private cols: Int32Array = new Int32Array(0);
  private sample = new Float32Array(0);
  private out = new Float32Array(0);
  private raf = 0;
  private last = 0;

  constructor(private pose: Pose) {}

  load(take: Take | null) {
    this.pause();
    this.take = take;
    this.time = 0;
    this.remap();
  }

  /** Re-matches columns (after a new rig loads). */
  remap() {
    if (!this.take) return;
    this.cols = mapColumns(this.take.names, this.pose.names, this.pose.standIns);
    this.pose.names.forEach((n, i) => { if (this.pose.undriven.has(n)) this.cols[i] = -1; });
    this.sample = new Float32Array(this.take.names.length);
    this.out = new Float32Array(this.pose.names.length);
  }

  /** Rig targets the take has no column for (or does not drive). */
  unmatched(): string[] {
    return this.pose.names.filter((_, i) => this.cols[i] < 0);
  }

  seek(t: number) {
    if (!this.take) return;
    this.time = Math.min(duration(this.take), Math.max(0, t));
    this.apply();
    this.onTime(this.time);
  }

  private apply() {
    const take = this.take!;
    sampleTake(take, this.time, this.sample);
    this.out.set(this.pose.weights);
    for (let i = 0; i < this.cols.length; i++) this.out[i] = this.cols[i] >= 0 ? this.sample[this.cols[i]] : this.pose.undriven.has(this.pose.names[i]) ? this.pose.weights[i] : 0;
    sampleHead(take, this.time, this.pose.rotation, this.pose.translation);
    this.pose.setAll(this.out, 'playback');
  }

  play() {
    if (!this.take || this.playing) return;
    if (this.time >= duration(this.take)) this.time = 0;
    this.playing = true;
    this.last = performance.now();
    const step = (now: number) => {
      if (!this.playing || !this.take) return;
      const dt = ((now - this.last) / 1000) * this.speed;
      this.last = now;
      let t = this.time + dt;
      const d = duration(this.take);
      if (t >= d) {
        if (this.loop && d > 0) t %= d;
        else { t = d; this.playing = false; }
      }
      this.seek(t);
      if (this.playing) this.raf = requestAnimationFrame(step);
    };
    this.raf = requestAnimationFrame(step);
  }

  pause() {
    this.playing = false;
    cancelAnimationFrame(this.raf);
  }
}
