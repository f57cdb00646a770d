import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { readC3d } from '../../web/io/read-c3d';
import { readTrc, readMarkerCsv } from '../../web/io/read-trc';
import { MarkerFileError, type MarkerTake } from '../../web/mocap/marker-take';

const DATA = process.env.BLENDFACE_DATA ?? join(import.meta.dirname, '../../../shared/data');
const MARKERS = join(DATA, 'mocap/markers');
const bytes = (f: string) => new Uint8Array(readFileSync(join(MARKERS, f)));

/**
 * A C3D file of a take, written the way the format allows: float or integer storage (scale),
 * Intel, DEC or MIPS processor type; `invalid` samples get a negative residual.
 */
function writeC3d(t: MarkerTake, o: { proc: 'intel' | 'dec' | 'mips'; scale: number }): Uint8Array {
  const little = o.proc !== 'mips';
  const M = t.labels.length, F = t.frames, isFloat = o.scale < 0, word = isFloat ? 4 : 2;
  const params: number[] = [];
  const u8 = (v: number) => params.push(v & 255);
  const i16 = (v: number) => { const b = new DataView(new ArrayBuffer(2)); b.setInt16(0, v, little); params.push(b.getUint8(0), b.getUint8(1)); };
  const f32bytes = (v: number): number[] => {
    const b = new DataView(new ArrayBuffer(4));
    if (o.proc === 'dec') { b.setFloat32(0, v * 4, true); return [b.getUint8(2), b.getUint8(3), b.getUint8(0), b.getUint8(1)]; }
    b.setFloat32(0, v, little);
    return [0, 1, 2, 3].map((k) => b.getUint8(k));
  };
  const str = (s: string) => { for (const c of s) u8(c.charCodeAt(0)); };
  const entry = (id: number, pname: string, body: () => void) => {
    u8(pname.length); u8(id); str(pname);
    const at = params.length; i16(0);
    body();
    const next = params.length - at;
    const b = new DataView(new ArrayBuffer(2)); b.setInt16(0, next, little);
    params[at] = b.getUint8(0); params[at + 1] = b.getUint8(1);
  };
  entry(-1, 'POINT', () => { u8(0); });
  entry(1, 'USED', () => { u8(2); u8(0); i16(M); u8(0); });
  entry(1, 'SCALE', () => { u8(4); u8(0); params.push(...f32bytes(o.scale)); u8(0); });
  entry(1, 'RATE', () => { u8(4); u8(0); params.push(...f32bytes(t.rate)); u8(0); });
  entry(1, 'FRAMES', () => { u8(2); u8(0); i16(F); u8(0); });
  entry(1, 'UNITS', () => { u8(-1); u8(1); u8(2); str('mm'); u8(0); });
  entry(1, 'LABELS', () => { u8(-1); u8(2); u8(16); u8(M); for (const l of t.labels) str(l.padEnd(16, ' ').slice(0, 16)); u8(0); });
  u8(0); u8(0);
  const paramBlocks = Math.ceil((params.length + 4) / 512);
  const dataStart = 2 + paramBlocks;
  const frameBytes = M * 4 * word;
  const out = new Uint8Array((dataStart - 1) * 512 + F * frameBytes);
  const v = new DataView(out.buffer);
  out[0] = 2; out[1] = 0x50;
  v.setUint16(2, M, little); v.setUint16(4, 0, little); v.setUint16(6, 1, little); v.setUint16(8, F, little);
  out.set(f32bytes(o.scale), 12);
  v.setUint16(16, dataStart, little);
  out.set(f32bytes(t.rate), 20);
  out[512 + 2] = paramBlocks; out[512 + 3] = { intel: 84, dec: 85, mips: 86 }[o.proc];
  out.set(params, 516);
  let q = (dataStart - 1) * 512;
  for (let f = 0; f < F; f++) for (let m = 0; m < M; m++) {
    const i = f * M + m, ok = t.valid[i];
    const vals = [t.xyz[i * 3], t.xyz[i * 3 + 1], t.xyz[i * 3 + 2], ok ? 0 : -1];
    for (let k = 0; k < 4; k++) {
      if (isFloat) out.set(f32bytes(vals[k]), q);
      else v.setInt16(q, k < 3 ? Math.round(vals[k] / o.scale) : vals[k], little);
      q += word;
    }
  }
  return out;
}

describe('marker files', () => {
  const c3d = readC3d(bytes('animface_Jaw.c3d'), 'animface_Jaw.c3d');
  it('reads the real C3D take: 41 labelled markers at 60 Hz in mm, the same as its TRC', () => {
    expect(c3d.labels.length).toBe(41);
    expect(c3d.labels.slice(0, 3)).toEqual(['ForeHead_M', 'ForeHead_L', 'ForeHead_R']);
    expect(c3d.labels).toContain('Mouth_Lend');
    expect(c3d.rate).toBe(60);
    expect(c3d.units).toBe('mm');
    expect(c3d.frames).toBe(1590);
    const trc = readTrc(readFileSync(join(MARKERS, 'animface_Jaw.trc'), 'utf8'), 'animface_Jaw.trc');
    expect(trc.labels).toEqual(c3d.labels);
    expect(trc.frames).toBe(c3d.frames);
    let worst = 0, both = 0;
    for (let i = 0; i < c3d.valid.length; i++) {
      expect(trc.valid[i]).toBe(c3d.valid[i]);
      if (!c3d.valid[i]) continue;
      both++;
      for (let a = 0; a < 3; a++) worst = Math.max(worst, Math.abs(trc.xyz[i * 3 + a] - c3d.xyz[i * 3 + a]));
    }
    expect(both).toBeGreaterThan(0.9 * c3d.valid.length);
    expect(worst).toBeLessThan(1e-3);
    // a face is some 10-25 cm across: the markers span that, in mm
    let lo = Infinity, hi = -Infinity;
    for (let m = 0; m < 41; m++) if (c3d.valid[m]) { lo = Math.min(lo, c3d.xyz[m * 3]); hi = Math.max(hi, c3d.xyz[m * 3]); }
    expect(hi - lo).toBeGreaterThan(80);
    expect(hi - lo).toBeLessThan(300);
  });
  it('reads integer and float storage from Intel, DEC and MIPS machines alike; invalid points by residual', () => {
    const t: MarkerTake = { ...c3d, frames: 20, xyz: c3d.xyz.slice(0, 20 * 41 * 3), valid: c3d.valid.slice(0, 20 * 41) };
    t.valid[5] = 0;
    for (const proc of ['intel', 'dec', 'mips'] as const) {
      for (const scale of [-1, 0.05]) {
        const back = readC3d(writeC3d(t, { proc, scale }), `x-${proc}.c3d`);
        expect(back.labels).toEqual(t.labels);
        expect(back.frames).toBe(20);
        expect(back.rate).toBe(60);
        expect(back.valid[5]).toBe(0);
        let worst = 0;
        for (let i = 0; i < t.valid.length; i++) if (t.valid[i]) for (let a = 0; a < 3; a++) worst = Math.max(worst, Math.abs(back.xyz[i * 3 + a] - t.xyz[i * 3 + a]));
        expect(worst).toBeLessThan(scale > 0 ? scale : 1e-3);
        expect(back.xyz.every(Number.isFinite)).toBe(true);
      }
    }
  });
  it('bad files get a message that says what is wrong', () => {
    const real = bytes('animface_Jaw.c3d');
    const err = (b: Uint8Array) => { try { readC3d(b, 'bad.c3d'); return ''; } catch (e) { expect(e).toBeInstanceOf(MarkerFileError); return (e as Error).message; } };
    expect(err(real.slice(0, 100))).toMatch(/too short/);
    expect(err(Uint8Array.from(real.subarray(0, 5000), (b, i) => (i === 1 ? 0 : b)))).toMatch(/not a C3D file/);
    const proc = real.slice(); proc[512 + 3] = 99;
    expect(err(proc)).toMatch(/processor type 99/);
    expect(err(real.slice(0, 5 * 512))).toMatch(/truncated/);
    const short = readC3d(real.slice(0, real.length - 100000), 'short.c3d');
    expect(short.warning).toMatch(/truncated: \d+ of its 1590 frames/);
    const zero = writeC3d({ ...c3d, frames: 0, xyz: new Float32Array(0), valid: new Uint8Array(0) }, { proc: 'intel', scale: -1 });
    expect(err(zero)).toMatch(/zero frames/);
    expect(() => readTrc('hello', 'x.trc')).toThrow(/not a TRC file/);
  });
  it('reads a marker CSV, missing cells as gaps', () => {
    const csv = 'frame,time,Chin_X,Chin_Y,Chin_Z,Nose_X,Nose_Y,Nose_Z\n1,0,1,2,3,4,5,6\n2,0.0166667,1.5,2,3,,,\n3,0.0333333,2,2,3,4,5,6\n';
    const t = readMarkerCsv(csv, 'm.csv');
    expect(t.labels).toEqual(['Chin', 'Nose']);
    expect(t.rate).toBeCloseTo(60, 1);
    expect(Array.from(t.valid)).toEqual([1, 1, 1, 0, 1, 1]);
    expect(t.xyz.every(Number.isFinite)).toBe(true);
    expect(() => readMarkerCsv('frame,time,Chin_X,Chin_Y\n1,0,1,2\n', 'm.csv')).toThrow(/no Z column/);
  });
});
