/**
 * Live Link Face CSV in and out: `Timecode` (HH:MM:SS:FF.fff), `BlendShapeCount`, the 52 ARKit
 * names in PascalCase, HeadYaw/HeadPitch/HeadRoll (radians) and the eye angles. Reading tolerates
 * header variants (case, spaces, `_L`/`_R` suffixes, a BOM, `;` or tab separators), missing and
 * extra columns, and bad rows, and says exactly what it used.
 *
 * @example
 * const { take, report } = parseLiveLinkCsv(text, 'alex_rom_3.csv');
 * report.summary; // "4030 rows at 60 fps timecode, 52 targets, head pose; skipped 0 rows"
 * const csv = writeLiveLinkCsv(take);
 */
import { Euler, Quaternion } from 'three';
import { ARKIT_NAMES, matchArkitName } from '../rig/arkit';
import { createTake, mapColumns, type Take } from '../record/take';

export class CsvError extends Error {}

/** Live Link Face's own column order for the 52 blendshapes. */
export const LLF_ORDER = [
  'EyeBlinkLeft', 'EyeLookDownLeft', 'EyeLookInLeft', 'EyeLookOutLeft', 'EyeLookUpLeft', 'EyeSquintLeft', 'EyeWideLeft',
  'EyeBlinkRight', 'EyeLookDownRight', 'EyeLookInRight', 'EyeLookOutRight', 'EyeLookUpRight', 'EyeSquintRight', 'EyeWideRight',
  'JawForward', 'JawRight', 'JawLeft', 'JawOpen', 'MouthClose', 'MouthFunnel', 'MouthPucker', 'MouthRight', 'MouthLeft',
  'MouthSmileLeft', 'MouthSmileRight', 'MouthFrownLeft', 'MouthFrownRight', 'MouthDimpleLeft', 'MouthDimpleRight',
  'MouthStretchLeft', 'MouthStretchRight', 'MouthRollLower', 'MouthRollUpper', 'MouthShrugLower', 'MouthShrugUpper',
  'MouthPressLeft', 'MouthPressRight', 'MouthLowerDownLeft', 'MouthLowerDownRight', 'MouthUpperUpLeft', 'MouthUpperUpRight',
  'BrowDownLeft', 'BrowDownRight', 'BrowInnerUp', 'BrowOuterUpLeft', 'BrowOuterUpRight', 'CheekPuff', 'CheekSquintLeft',
  'CheekSquintRight', 'NoseSneerLeft', 'NoseSneerRight', 'TongueOut',
];
const HEAD = ['HeadYaw', 'HeadPitch', 'HeadRoll'];
const EYES = ['LeftEyeYaw', 'LeftEyePitch', 'LeftEyeRoll', 'RightEyeYaw', 'RightEyePitch', 'RightEyeRoll'];
// timecode rates, smallest first; a frame field of 30 or more means 60 fps (Live Link Face's own rate)
const RATES = [24, 25, 30, 60, 120, 240];

export interface CsvReport {
  rows: number;
  skippedRows: number;
  /** Timecode frame rate used to turn FF.fff into seconds. */
  fps: number;
  targets: string[];
  missingTargets: string[];
  head: boolean;
  /** Columns that were recognised but not applied (eye angles: gaze comes from eyeLook*). */
  notApplied: string[];
  ignored: string[];
  notes: string[];
  summary: string;
}

const norm = (s: string) => s.replace(/^\uFEFF/, '').trim().replace(/^"|"$/g, '').replace(/[\s_-]/g, '').toLowerCase();

function parseTimecode(s: string): [number, number] | null {
  // HH:MM:SS:FF(.fff) — or plain seconds
  const m = /^\s*(\d+):(\d+):(\d+)[:;.](\d+(?:\.\d+)?)\s*$/.exec(s);
  if (m) return [Number(m[1]) * 3600 + Number(m[2]) * 60 + Number(m[3]), Number(m[4])];
  const x = Number(s);
  return Number.isFinite(x) && s.trim() !== '' ? [x, -1] : null;
}

/** Reads a Live Link Face CSV into a take. Throws `CsvError` with a reason when nothing usable is in it. */
export function parseLiveLinkCsv(text: string, fileName = 'take.csv', options: { fps?: number; onProgress?: (fraction: number) => void } = {}): { take: Take; report: CsvReport } {
  const lines = text.split(/\r?\n/).filter((l) => l.trim() !== '');
  if (lines.length < 2) throw new CsvError(`"${fileName}" has ${lines.length ? 'a header but no rows' : 'nothing in it'}`);
  const sep = [',', ';', '\t'].sort((a, b) => lines[0].split(b).length - lines[0].split(a).length)[0];
  const header = lines[0].split(sep).map((h) => h.replace(/^\uFEFF/, '').trim().replace(/^"|"$/g, ''));
  const col = (names: string[]) => header.findIndex((h) => names.some((n) => norm(h) === norm(n)));
  const tc = col(['Timecode', 'Time', 'Timestamp', 'TimeCode']);
  const targetCols: { col: number; name: string }[] = [];
  const headCols = HEAD.map((h) => col([h]));
  const eyeCols = EYES.map((h) => col([h]));
  const ignored: string[] = [];
  header.forEach((h, i) => {
    if (i === tc || headCols.includes(i) || eyeCols.includes(i) || norm(h) === 'blendshapecount') return;
    const a = matchArkitName(h);
    if (a && !targetCols.some((t) => t.name === a)) targetCols.push({ col: i, name: a });
    else ignored.push(h);
  });
  if (!targetCols.length) {
    // a header of mostly unprintable characters is not text at all
    const unprintable = (lines[0].slice(0, 400).match(/[^\x20-\x7e\u00a0-\u024f\t]/g) ?? []).length;
    if (unprintable > Math.min(20, lines[0].length * 0.1)) throw new CsvError(`"${fileName}" is not a text CSV file (it looks like binary data)`);
    const shown = header.slice(0, 8).map((h) => (h.length > 30 ? `${h.slice(0, 27)}…` : h));
    throw new CsvError(`"${fileName}" has no ARKit blendshape columns (expected names like EyeBlinkLeft, JawOpen); its header is: ${shown.join(', ')}${header.length > 8 ? ', …' : ''}`);
  }
  const notes: string[] = [];
  if (tc < 0) notes.push(`no Timecode column: rows are taken as ${options.fps ?? 60} fps`);
  const hasHead = headCols.every((c) => c >= 0);
  if (!hasHead && headCols.some((c) => c >= 0)) notes.push('head pose needs HeadYaw, HeadPitch and HeadRoll: only some are present, head pose ignored');

  // rows
  const hasEyes = eyeCols.every((c) => c >= 0);
  const raw: { sec: number; ff: number; w: number[]; head: number[]; eyes: number[] }[] = [];
  let skipped = 0;
  for (let r = 1; r < lines.length; r++) {
    if (options.onProgress && r % 100_000 === 0) options.onProgress(r / lines.length);
    const cells = lines[r].split(sep);
    const t = tc >= 0 ? parseTimecode(cells[tc] ?? '') : [r - 1, -2] as [number, number];
    const w = targetCols.map((t) => Number(cells[t.col]));
    const head = hasHead ? headCols.map((c) => Number(cells[c])) : [];
    if (!t || w.some((v) => !Number.isFinite(v)) || head.some((v) => !Number.isFinite(v))) { skipped++; continue; }
    const eyes = hasEyes ? eyeCols.map((c) => Number(cells[c])) : [];
    raw.push({ sec: t[0], ff: t[1], w, head, eyes: eyes.every(Number.isFinite) ? eyes : eyes.map(() => 0) });
  }
  if (!raw.length) throw new CsvError(`"${fileName}": none of its ${lines.length - 1} rows could be read (bad numbers or timecodes)`);
  // the timecode rate from the frame field (its 99th percentile: one damaged row must not set it)
  const ffs = raw.map((r) => r.ff).filter((f) => f >= 0).sort((a, b) => a - b);
  const typicalFF = ffs.length ? ffs[Math.min(ffs.length - 1, Math.floor(ffs.length * 0.99))] : -1;
  const fps = options.fps ?? (raw[0].ff === -2 ? 60 : raw[0].ff === -1 ? 0 : RATES.find((x) => x > typicalFF) ?? Math.ceil(typicalFF + 1));
  const toSec = (r: (typeof raw)[number]) => (r.ff === -2 ? r.sec / (options.fps ?? 60) : r.ff === -1 ? r.sec : r.sec + r.ff / fps);
  // rows whose frame field or time lies far outside the take's own (a damaged timecode) are dropped
  const secs = raw.map(toSec);
  const sorted = secs.filter(Number.isFinite).sort((a, b) => a - b);
  const mid = sorted[sorted.length >> 1] ?? 0;
  let step = 0;
  for (let i = 1; i < secs.length && !step; i++) if (secs[i] > secs[i - 1]) step = secs[i] - secs[i - 1];
  const reach = Math.max(600, 10 * raw.length * (step || 1 / 60));
  let outliers = 0;
  // strictly increasing times: drop rows that go back or repeat
  const times: number[] = [], rows: number[][] = [], rots: number[][] = [], eyeRows: number[][] = [];
  const q = new Quaternion(), e = new Euler();
  let dropped = 0;
  raw.forEach((r, i) => {
    const t = secs[i];
    if (!Number.isFinite(t) || Math.abs(t - mid) > reach || (fps > 0 && r.ff >= fps && r.ff >= 0)) { outliers++; return; }
    if (times.length && t <= times[times.length - 1]) { dropped++; return; }
    times.push(t);
    rows.push(r.w);
    eyeRows.push(r.eyes);
    if (hasHead) rots.push(q.setFromEuler(e.set(r.head[1], r.head[0], r.head[2], 'YXZ')).toArray());
  });
  if (!times.length) throw new CsvError(`"${fileName}": none of its ${lines.length - 1} rows has a usable timecode`);
  if (outliers) notes.push(`${outliers} row${outliers > 1 ? 's' : ''} with a timecode far outside the take's own ${outliers > 1 ? 'were' : 'was'} dropped`);
  if (dropped) notes.push(`${dropped} rows repeated or went back in time and were dropped`);
  // ARKit weights live in [0, 1]; Live Link Face overshoots by a hair now and then
  let clamped = 0;
  for (const r of rows) for (let k = 0; k < r.length; k++) if (r[k] < 0 || r[k] > 1) { r[k] = Math.min(1, Math.max(0, r[k])); clamped++; }
  if (clamped) notes.push(`${clamped} value${clamped > 1 ? 's' : ''} outside [0, 1] clamped`);
  const take = createTake(fileName.replace(/\.csv$/i, ''), targetCols.map((t) => t.name), times, rows, hasHead ? { rotation: rots } : undefined, `csv:${fileName}`);
  // the source's clock: written back on export so the timecodes line up with the shoot's
  if (tc >= 0 && fps > 0) take.timecode = { start: times[0], fps };
  if (hasEyes) take.eyes = Float32Array.from(eyeRows.flat());
  const missingTargets = ARKIT_NAMES.filter((n) => !targetCols.some((t) => t.name === n));
  const notApplied = eyeCols.filter((c) => c >= 0).map((c) => header[c]);
  const report: CsvReport = {
    rows: times.length, skippedRows: skipped, fps, targets: take.names, missingTargets, head: hasHead, notApplied, ignored, notes,
    summary: [
      `${times.length} row${times.length === 1 ? '' : 's'}${fps ? ` at ${fps} fps timecode` : ''}, ${targetCols.length} target${targetCols.length === 1 ? '' : 's'}${hasHead ? ', head pose' : ''}`,
      missingTargets.length ? `missing (held at 0): ${missingTargets.join(', ')}` : '',
      notApplied.length ? `kept but not applied: ${notApplied.join(', ')} (gaze comes from eyeLook*; they are written back on export)` : '',
      ignored.length ? `ignored columns: ${ignored.join(', ')}` : '',
      skipped ? `skipped ${skipped} unreadable rows` : '',
      ...notes,
    ].filter(Boolean).join('; '),
  };
  return { take, report };
}

const pad = (n: number, w = 2) => String(Math.floor(n)).padStart(w, '0');

/**
 * Writes a take as a Live Link Face CSV: the 52 targets (clamped to [0, 1], 10 decimals as Live
 * Link Face writes them), head yaw/pitch/roll and the eye angles (the take's own, else 0), with
 * timecodes on the take's own clock (its source's start and rate; else from 00:00:00:00 at `fps`).
 */
export function writeLiveLinkCsv(take: Take, fps = 60): string {
  const rate = take.timecode?.fps ?? fps;
  const start = take.timecode?.start ?? 0;
  const camel = LLF_ORDER.map((n) => n[0].toLowerCase() + n.slice(1));
  const cols = mapColumns(take.names, camel);
  const out = [['Timecode', 'BlendShapeCount', ...LLF_ORDER, ...HEAD, ...EYES].join(',')];
  const n = take.names.length;
  const q = new Quaternion(), e = new Euler();
  const eyes = take.eyes && take.eyes.length === take.times.length * 6 ? take.eyes : null;
  const num = (v: number) => (Number.isFinite(v) ? v : 0).toFixed(10);
  for (let f = 0; f < take.times.length; f++) {
    // timecode in thousandths of a frame, carried into seconds
    const milli = Math.round((start + take.times[f]) * rate * 1000);
    const whole = Math.floor(milli / (rate * 1000));
    const rem = milli - whole * rate * 1000;
    const tcode = `${pad(whole / 3600)}:${pad((whole / 60) % 60)}:${pad(whole % 60)}:${pad(rem / 1000)}.${pad(rem % 1000, 3)}`;
    const w = Array.from(cols, (c) => num(c >= 0 ? Math.min(1, Math.max(0, take.weights[f * n + c])) : 0));
    q.fromArray(take.rotation, f * 4);
    e.setFromQuaternion(q, 'YXZ');
    const eye = Array.from({ length: 6 }, (_, k) => num(eyes ? eyes[f * 6 + k] : 0));
    out.push([tcode, '61', ...w, num(e.y), num(e.x), num(e.z), ...eye].join(','));
  }
  return out.join('\n') + '\n';
}
