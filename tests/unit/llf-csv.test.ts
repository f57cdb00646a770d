import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { CsvError, parseLiveLinkCsv, writeLiveLinkCsv } from '../../web/io/llf-csv';
import { ARKIT_NAMES } from '../../web/rig/arkit';

const DATA = process.env.BLENDFACE_DATA ?? join(__dirname, '../../../shared/data');
const read = (f: string) => readFileSync(join(DATA, 'mocap', f), 'utf8');

describe('Live Link Face CSV', () => {
  it.each(['alex_rom_3.csv', 'MySlate_3_Jason_Millers_iPhone.csv'])('reads the real take %s whole', (file) => {
    const text = read(file);
    const rows = text.trim().split('\n').length - 1;
    const { take, report } = parseLiveLinkCsv(text, file);
    expect(report.rows + report.skippedRows).toBeLessThanOrEqual(rows);
    expect(report.rows).toBeGreaterThan(rows * 0.95);
    expect(report.fps).toBe(60);
    expect([...take.names].sort()).toEqual([...ARKIT_NAMES].sort());
    expect(report.missingTargets).toEqual([]);
    expect(report.head).toBe(true);
    expect(report.notApplied.length).toBe(6);
    for (let i = 1; i < take.times.length; i++) expect(take.times[i]).toBeGreaterThan(take.times[i - 1]);
    expect(take.times[0]).toBe(0);
    // the first row's values, checked against the file's own text
    const header = text.split('\n')[0].split(',');
    const first = text.split('\n')[1].split(',');
    const jaw = header.indexOf('JawOpen');
    expect(take.weights[take.names.indexOf('jawOpen')]).toBeCloseTo(Number(first[jaw]), 6);
  });

  it('turns HH:MM:SS:FF.fff into seconds at the timecode rate', () => {
    const { take } = parseLiveLinkCsv('Timecode,BlendShapeCount,JawOpen\n00:00:01:00.000,61,0\n00:00:01:30.000,61,0.5\n00:00:02:00.500,61,1\n', 'x.csv');
    // max FF is 30 → 60 fps timecode
    expect(Array.from(take.times)).toEqual([0, 0.5, 1 + 0.5 / 60]);
  });

  it('tolerates header variants, missing and extra columns, and bad rows, and reports them', () => {
    const text = '\uFEFFtimecode;EyeBlink_L;jaw_open;Mood;HeadYaw\n00:00:00:01.0;0.5;0.25;happy;0.1\n00:00:00:02.0;oops;0.3;x;0\n00:00:00:03.0;0.7;0.2;y;0\n';
    const { take, report } = parseLiveLinkCsv(text, 'v.csv');
    expect(take.names).toEqual(['eyeBlinkLeft', 'jawOpen']);
    expect(report.rows).toBe(2);
    expect(report.skippedRows).toBe(1);
    expect(report.ignored).toEqual(['Mood']);
    expect(report.head).toBe(false);
    expect(report.summary).toMatch(/missing \(held at 0\): .*eyeBlinkRight/);
    expect(report.summary).toMatch(/HeadYaw, HeadPitch and HeadRoll/);
  });

  it('refuses files with nothing usable, saying why', () => {
    expect(() => parseLiveLinkCsv('', 'e.csv')).toThrow(CsvError);
    expect(() => parseLiveLinkCsv('a,b,c\n1,2,3\n', 'n.csv')).toThrow(/no ARKit blendshape columns/);
    expect(() => parseLiveLinkCsv('Timecode,JawOpen\nxx,yy\n', 'b.csv')).toThrow(/none of its 1 rows/);
  });

  it.each(['alex_rom_3.csv', 'MySlate_3_Jason_Millers_iPhone.csv'])('round-trips %s: import → export → import keeps every value, the timecodes and the eye angles', (file) => {
    const text = read(file);
    const { take } = parseLiveLinkCsv(text, file);
    const written = writeLiveLinkCsv(take);
    const again = parseLiveLinkCsv(written, 'again.csv').take;
    expect(again.names).toEqual(take.names);
    expect(again.times.length).toBe(take.times.length);
    expect(again.timecode).toEqual(take.timecode);
    let worst = 0, worstHead = 0, worstEye = 0;
    for (let f = 0; f < take.times.length; f++) {
      worst = Math.max(worst, Math.abs(again.times[f] - take.times[f]));
      for (let k = 0; k < 52; k++) worst = Math.max(worst, Math.abs(again.weights[f * 52 + k] - take.weights[f * 52 + k]));
      const d = Math.abs(again.rotation[f * 4] * take.rotation[f * 4] + again.rotation[f * 4 + 1] * take.rotation[f * 4 + 1] + again.rotation[f * 4 + 2] * take.rotation[f * 4 + 2] + again.rotation[f * 4 + 3] * take.rotation[f * 4 + 3]);
      worstHead = Math.max(worstHead, 2 * Math.acos(Math.min(1, d)));
      for (let k = 0; k < 6; k++) worstEye = Math.max(worstEye, Math.abs(again.eyes![f * 6 + k] - take.eyes![f * 6 + k]));
    }
    expect(worst).toBeLessThanOrEqual(1e-6);
    expect(worstHead).toBeLessThan(1e-5);
    expect(worstEye).toBeLessThanOrEqual(1e-6);
    // the original file's eye angles come back (not zeros), and the same timecode strings for every kept row
    const src = text.trim().split('\n');
    const header = src[0].split(',');
    const eyeCol = header.indexOf('LeftEyeYaw');
    const kept = new Map(src.slice(1).map((l) => [l.split(',')[0], l.split(',')]));
    const out = written.trim().split('\n').slice(1).map((l) => l.split(','));
    expect(out.length).toBe(take.times.length);
    let eyesNonZero = 0;
    for (const row of out) {
      const orig = kept.get(row[0]);
      expect(orig, `timecode ${row[0]} is one of the file's`).toBeDefined();
      expect(Math.abs(Number(row[eyeCol]) - Number(orig![eyeCol]))).toBeLessThanOrEqual(1e-6);
      if (Number(row[eyeCol]) !== 0) eyesNonZero++;
    }
    expect(eyesNonZero).toBeGreaterThan(out.length / 2);
    expect(out[0][0]).toBe(src[1].split(',')[0]);
    // Live Link Face's own layout: 10 decimals
    expect(out[0][2]).toMatch(/^\d\.\d{10}$/);
  });

  it('writes weights clamped to [0, 1] (key reduction can overshoot by a hair)', () => {
    const { take } = parseLiveLinkCsv('Timecode,BlendShapeCount,JawOpen,EyeBlinkLeft\n00:00:01:00.000,61,0,1\n00:00:01:01.000,61,0.5,0.5\n', 'c.csv');
    take.weights[0] = -1e-5;
    take.weights[1] = 1.00002;
    const row = writeLiveLinkCsv(take).split('\n')[1].split(',');
    expect(row[0]).toBe('00:00:01:00.000');
    expect(row[2]).toBe('1.0000000000'); // EyeBlinkLeft comes first in Live Link Face's order
    expect(row[19]).toBe('0.0000000000'); // JawOpen
  });
});
