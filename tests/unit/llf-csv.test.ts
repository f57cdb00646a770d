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

  it('round-trips: write then read gives the same weights, head pose and times', () => {
    const { take } = parseLiveLinkCsv(read('MySlate_3_Jason_Millers_iPhone.csv'), 'm.csv');
    const again = parseLiveLinkCsv(writeLiveLinkCsv(take), 'm2.csv').take;
    expect(again.names.length).toBe(52);
    expect(again.times.length).toBe(take.times.length);
    for (let f = 0; f < take.times.length; f++) {
      expect(Math.abs(again.times[f] - take.times[f])).toBeLessThan(1e-4);
      for (const [k, name] of take.names.entries()) {
        expect(Math.abs(again.weights[f * 52 + again.names.indexOf(name)] - take.weights[f * 52 + k])).toBeLessThan(1e-6);
      }
      for (let a = 0; a < 4; a++) expect(Math.abs(Math.abs(again.rotation[f * 4 + a]) - Math.abs(take.rotation[f * 4 + a]))).toBeLessThan(1e-5);
    }
    const header = writeLiveLinkCsv(take).split('\n')[0].split(',');
    expect(header.slice(0, 3)).toEqual(['Timecode', 'BlendShapeCount', 'EyeBlinkLeft']);
    expect(header.length).toBe(63);
  });
});
