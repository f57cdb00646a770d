/**
 * Reads C3D marker files (the biomechanics standard): the 512-byte header, the parameter section
 * (groups and parameters; POINT:LABELS (and LABELS2…), RATE, SCALE, UNITS, USED, FRAMES,
 * DATA_START), and the 3D point data in integer (scaled by POINT:SCALE) or float storage, for
 * Intel (little-endian), DEC (VAX floats) and MIPS (big-endian) processor types. A point whose
 * residual word is negative is invalid in that frame; analog samples are skipped. Problems come back
 * as a `MarkerFileError` that says what is wrong.
 *
 * @example
 * const take = readC3d(new Uint8Array(await file.arrayBuffer()), file.name);
 */
import { MarkerFileError, markerTake, type MarkerTake } from '../mocap/marker-take';

type Proc = 'intel' | 'dec' | 'mips';
interface Param { type: number; dims: number[]; offset: number }

class Reader {
  constructor(private v: DataView, private proc: Proc) {}
  get little() { return this.proc !== 'mips'; }
  i8(o: number) { return this.v.getInt8(o); }
  u8(o: number) { return this.v.getUint8(o); }
  i16(o: number) { return this.v.getInt16(o, this.little); }
  u16(o: number) { return this.v.getUint16(o, this.little); }
  f32(o: number) {
    if (this.proc !== 'dec') return this.v.getFloat32(o, this.little);
    // VAX F-float: the two 16-bit halves swapped against IEEE, exponent bias 128 (a factor of 4)
    const b = new DataView(new ArrayBuffer(4));
    b.setUint8(0, this.v.getUint8(o + 2)); b.setUint8(1, this.v.getUint8(o + 3)); b.setUint8(2, this.v.getUint8(o)); b.setUint8(3, this.v.getUint8(o + 1));
    const f = b.getFloat32(0, true);
    return f / 4;
  }
}

/** Reads a C3D file's markers. */
export function readC3d(bytes: Uint8Array, name: string): MarkerTake {
  const len = bytes.byteLength;
  if (len < 512) throw new MarkerFileError(`"${name}" is ${len} bytes long: too short to be a C3D file (its header alone is 512 bytes)`);
  const v = new DataView(bytes.buffer, bytes.byteOffset, len);
  if (v.getUint8(1) !== 0x50) throw new MarkerFileError(`"${name}" is not a C3D file (its second byte is not the C3D key 0x50)`);
  const paramBlock = v.getUint8(0);
  const p0 = (paramBlock - 1) * 512;
  if (paramBlock < 2 || p0 + 4 > len) throw new MarkerFileError(`"${name}" is truncated or damaged: its parameter section (block ${paramBlock}) is not in the file`);
  const procByte = v.getUint8(p0 + 3);
  const proc: Proc | undefined = ({ 84: 'intel', 85: 'dec', 86: 'mips' } as Record<number, Proc>)[procByte];
  if (!proc) throw new MarkerFileError(`"${name}" names processor type ${procByte}; C3D files are written by Intel (84), DEC (85) or MIPS (86) machines`);
  const r = new Reader(v, proc);
  const nBlocks = v.getUint8(p0 + 2);

  // parameters: group id → name, then (group, name) → data
  const groups = new Map<number, string>();
  const params = new Map<string, Param>();
  let o = p0 + 4;
  const end = Math.min(len, p0 + Math.max(1, nBlocks) * 512);
  while (o + 2 <= end) {
    const nlen = Math.abs(r.i8(o));
    const id = r.i8(o + 1);
    if (nlen === 0 || id === 0) break;
    if (o + 2 + nlen + 2 > end) break;
    const pname = new TextDecoder('latin1').decode(bytes.subarray(o + 2, o + 2 + nlen)).trim().toUpperCase();
    const at = o + 2 + nlen;
    const next = r.i16(at);
    if (id < 0) groups.set(-id, pname);
    else {
      const type = r.i8(at + 2);
      const nd = r.u8(at + 3);
      const dims: number[] = [];
      for (let k = 0; k < nd; k++) dims.push(r.u8(at + 4 + k));
      params.set(`${id}:${pname}`, { type, dims, offset: at + 4 + nd });
    }
    if (next === 0) break;
    o = at + next;
  }
  const find = (group: string, pname: string): Param | undefined => {
    for (const [gid, g] of groups) if (g === group) { const p = params.get(`${gid}:${pname}`); if (p) return p; }
    return undefined;
  };
  const number = (p: Param | undefined): number | undefined => {
    if (!p || p.offset + 4 > len) return undefined;
    if (p.type === 4) return r.f32(p.offset);
    if (p.type === 2) return r.i16(p.offset);
    if (p.type === 1) return r.u8(p.offset);
    return undefined;
  };
  const strings = (p: Param | undefined): string[] => {
    if (!p || p.type !== -1) return [];
    const [w, n = 1] = p.dims.length ? p.dims : [0];
    const out: string[] = [];
    for (let k = 0; k < n; k++) {
      const s = p.offset + k * w;
      if (s + w > len) break;
      out.push(new TextDecoder('latin1').decode(bytes.subarray(s, s + w)).replace(/\0/g, '').trim());
    }
    return out;
  };

  // header words, parameters win where both say it
  const hPoints = r.u16(2), hAnalog = r.u16(4), hFirst = r.u16(6), hLast = r.u16(8), hScale = r.f32(12), hStart = r.u16(16), hRate = r.f32(20);
  const used = number(find('POINT', 'USED')) ?? hPoints;
  const points = used < 0 ? used + 65536 : used;
  const scale = number(find('POINT', 'SCALE')) ?? hScale;
  const rate = number(find('POINT', 'RATE')) ?? hRate;
  let frames = hLast >= hFirst ? hLast - hFirst + 1 : 0;
  const pf = find('POINT', 'FRAMES');
  const pfn = number(pf);
  if (pfn !== undefined && pf) frames = pf.type === 2 && pfn < 0 ? pfn + 65536 : Math.round(pfn);
  const startBlock = number(find('POINT', 'DATA_START')) ?? hStart;
  const units = strings(find('POINT', 'UNITS'))[0] ?? '';
  const labels = [...strings(find('POINT', 'LABELS'))];
  for (let k = 2; labels.length < points && k < 10; k++) labels.push(...strings(find('POINT', `LABELS${k}`)));
  if (!(points > 0)) throw new MarkerFileError(`"${name}" has no 3D points (POINT:USED is ${points})`);
  if (!(frames > 0)) throw new MarkerFileError(`"${name}" has zero frames`);
  if (!(rate > 0 && rate < 100000)) throw new MarkerFileError(`"${name}" gives a frame rate of ${rate}, which cannot be right`);
  for (let k = labels.length; k < points; k++) labels.push(`M${String(k + 1).padStart(3, '0')}`);
  labels.length = points;

  const isFloat = scale < 0;
  const word = isFloat ? 4 : 2;
  const analogPerFrame = hAnalog;
  const frameBytes = points * 4 * word + analogPerFrame * word;
  const d0 = (startBlock - 1) * 512;
  if (startBlock < 2) throw new MarkerFileError(`"${name}" is damaged: its point data is said to start at block ${startBlock}`);
  if (d0 >= len) throw new MarkerFileError(`"${name}" is truncated: its point data should start at byte ${d0}, but the file ends at ${len}`);
  const available = Math.floor((len - d0) / frameBytes);
  if (available < 1) throw new MarkerFileError(`"${name}" is truncated: it declares ${frames} frames but holds no complete frame of point data`);
  const truncated = available < frames;
  const F = Math.min(frames, available);
  const xyz = new Float32Array(F * points * 3);
  const valid = new Uint8Array(F * points);
  const s = Math.abs(scale) || 1;
  for (let f = 0; f < F; f++) {
    let q = d0 + f * frameBytes;
    for (let m = 0; m < points; m++, q += 4 * word) {
      const i = f * points + m;
      let x: number, y: number, z: number, res: number;
      if (isFloat) { x = r.f32(q); y = r.f32(q + 4); z = r.f32(q + 8); res = r.f32(q + 12); }
      else { x = r.i16(q) * s; y = r.i16(q + 2) * s; z = r.i16(q + 4) * s; res = r.i16(q + 6); }
      // a negative residual marks the point invalid in this frame (C3D's convention); so do all-zero coordinates
      const ok = res >= 0 && !(x === 0 && y === 0 && z === 0);
      valid[i] = ok ? 1 : 0;
      xyz[i * 3] = x; xyz[i * 3 + 1] = y; xyz[i * 3 + 2] = z;
    }
  }
  const take = markerTake(name.replace(/\.c3d$/i, ''), labels, rate, units, xyz, valid);
  if (truncated) take.warning = `"${name}" is truncated: ${F} of its ${frames} frames are there`;
  return take;
}
