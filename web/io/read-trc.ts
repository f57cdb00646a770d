/**
 * Reads marker text files: TRC (OpenSim / Motion Analysis: a `PathFileType` line, the
 * DataRate…Units header and its values, the `Frame# Time <label>…` line, the X1 Y1 Z1… line, then
 * tab-separated rows, empty cells for missing samples) and plain CSV
 * (`frame,time,<label>_X,<label>_Y,<label>_Z,…`, the rate from the time column). Problems come back
 * as a `MarkerFileError`.
 *
 * @example
 * const take = readTrc(await file.text(), file.name);
 * const other = readMarkerCsv(await file.text(), file.name);
 */
import { MarkerFileError, markerTake, type MarkerTake } from '../mocap/marker-take';

const cells = (line: string, sep: RegExp) => line.replace(/\r$/, '').split(sep);
const num = (s: string | undefined) => (s === undefined || s.trim() === '' ? NaN : Number(s));

export function readTrc(text: string, name: string): MarkerTake {
  const lines = text.split('\n');
  if (!/^PathFileType/i.test(lines[0] ?? '')) throw new MarkerFileError(`"${name}" is not a TRC file (it does not start with PathFileType)`);
  const keys = cells(lines[1] ?? '', /\t/), vals = cells(lines[2] ?? '', /\t/);
  const get = (k: string) => vals[keys.findIndex((x) => x.trim().toLowerCase() === k.toLowerCase())];
  const rate = num(get('DataRate'));
  const declared = num(get('NumMarkers'));
  const units = (get('Units') ?? '').trim();
  if (!(rate > 0)) throw new MarkerFileError(`"${name}": its DataRate (${get('DataRate') ?? 'missing'}) is not a frame rate`);
  const head = cells(lines[3] ?? '', /\t/);
  if (!/^Frame/i.test(head[0] ?? '')) throw new MarkerFileError(`"${name}": its fourth line should name the markers (Frame#, Time, then one label per marker)`);
  const labels = head.slice(2).map((x) => x.trim()).filter((x) => x);
  if (!labels.length) throw new MarkerFileError(`"${name}" names no markers`);
  if (declared > 0 && declared !== labels.length) throw new MarkerFileError(`"${name}" says NumMarkers ${declared} but names ${labels.length} markers`);
  const rows = lines.slice(5).filter((l) => l.trim());
  if (!rows.length) throw new MarkerFileError(`"${name}" has zero frames`);
  const M = labels.length;
  const xyz = new Float32Array(rows.length * M * 3);
  const valid = new Uint8Array(rows.length * M);
  rows.forEach((row, f) => {
    const c = cells(row, /\t/);
    for (let m = 0; m < M; m++) {
      const x = num(c[2 + m * 3]), y = num(c[3 + m * 3]), z = num(c[4 + m * 3]);
      const i = f * M + m;
      valid[i] = Number.isFinite(x) && Number.isFinite(y) && Number.isFinite(z) ? 1 : 0;
      xyz[i * 3] = x; xyz[i * 3 + 1] = y; xyz[i * 3 + 2] = z;
    }
  });
  return markerTake(name.replace(/\.trc$/i, ''), labels, rate, units, xyz, valid);
}

/** Reads `frame,time,<label>_X,<label>_Y,<label>_Z,…` (commas or semicolons; units from a `units` hint, default mm). */
export function readMarkerCsv(text: string, name: string, units = 'mm'): MarkerTake {
  const lines = text.split('\n').filter((l) => l.trim());
  if (lines.length < 2) throw new MarkerFileError(`"${name}" has zero frames`);
  const sep = lines[0].includes(';') && !lines[0].includes(',') ? /;/ : /,/;
  const head = cells(lines[0], sep).map((x) => x.trim());
  const ti = head.findIndex((h) => /^time$/i.test(h));
  if (ti < 0) throw new MarkerFileError(`"${name}" has no "time" column (expected frame,time,<label>_X,<label>_Y,<label>_Z,…)`);
  const labels: string[] = [], cols: number[][] = [];
  head.forEach((h, i) => {
    const m = /^(.*)[_ .]X$/i.exec(h);
    if (!m) return;
    const y = head.findIndex((x) => x.toLowerCase() === `${m[1]}${h.slice(m[1].length, -1)}Y`.toLowerCase());
    const z = head.findIndex((x) => x.toLowerCase() === `${m[1]}${h.slice(m[1].length, -1)}Z`.toLowerCase());
    if (y < 0 || z < 0) throw new MarkerFileError(`"${name}": marker "${m[1]}" has an X column but ${y < 0 ? 'no Y' : 'no Z'} column`);
    labels.push(m[1]);
    cols.push([i, y, z]);
  });
  if (!labels.length) throw new MarkerFileError(`"${name}" has no marker columns (expected <label>_X, <label>_Y, <label>_Z)`);
  const rows = lines.slice(1).map((l) => cells(l, sep));
  const times = rows.map((c) => num(c[ti]));
  const dt = times.slice(1).map((t, i) => t - times[i]).filter((d) => d > 0).sort((a, b) => a - b);
  const rate = dt.length ? 1 / dt[Math.floor(dt.length / 2)] : NaN;
  if (!(rate > 0)) throw new MarkerFileError(`"${name}": its time column does not increase, so it has no frame rate`);
  const M = labels.length;
  const xyz = new Float32Array(rows.length * M * 3);
  rows.forEach((c, f) => cols.forEach(([x, y, z], m) => { const i = (f * M + m) * 3; xyz[i] = num(c[x]); xyz[i + 1] = num(c[y]); xyz[i + 2] = num(c[z]); }));
  return markerTake(name.replace(/\.csv$/i, ''), labels, Math.round(rate * 1000) / 1000, units, xyz);
}
