import { describe, expect, it } from 'vitest';
import { ARKIT_NAMES, matchArkitName, regionOf } from '../../web/rig/arkit';

describe('ARKit names', () => {
  it('has the 52 names, all distinct', () => {
    expect(ARKIT_NAMES.length).toBe(52);
    expect(new Set(ARKIT_NAMES).size).toBe(52);
  });
  it.each([
    ['eyeBlinkLeft', 'eyeBlinkLeft'],
    ['EyeBlinkLeft', 'eyeBlinkLeft'],
    ['eyeBlink_L', 'eyeBlinkLeft'],
    ['blendShape1.eyeBlink_L', 'eyeBlinkLeft'],
    ['EYEBLINK_R', 'eyeBlinkRight'],
    ['Face:mouthSmile_Right', 'mouthSmileRight'],
    ['jaw_open', 'jawOpen'],
    ['JawOpen', 'jawOpen'],
    ['tongueOut', 'tongueOut'],
    ['browInnerUp', 'browInnerUp'],
  ])('matches %s → %s', (input, want) => {
    expect(matchArkitName(input)).toBe(want);
  });
  it('rejects names that are not ARKit', () => {
    expect(matchArkitName('Key 1')).toBeNull();
    expect(matchArkitName('smile')).toBeNull();
    expect(matchArkitName('eyeBlink')).toBeNull();
  });
  it('groups targets by region, unknown ones under other', () => {
    expect(regionOf('browDownLeft')).toBe('brows');
    expect(regionOf('eyeLookUpRight')).toBe('eyes');
    expect(regionOf('cheekPuff')).toBe('cheeks');
    expect(regionOf('noseSneerLeft')).toBe('nose');
    expect(regionOf('jawOpen')).toBe('jaw');
    expect(regionOf('mouthClose')).toBe('mouth');
    expect(regionOf('tongueOut')).toBe('tongue');
    expect(regionOf('Key 3')).toBe('other');
    const counts: Record<string, number> = {};
    for (const n of ARKIT_NAMES) counts[regionOf(n)] = (counts[regionOf(n)] ?? 0) + 1;
    expect(counts).toEqual({ eyes: 14, jaw: 4, mouth: 23, brows: 5, cheeks: 3, nose: 2, tongue: 1 });
  });
});
