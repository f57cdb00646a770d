/**
 * The 52 Apple ARKit blendshape names, their regions, and robust name matching across the
 * spellings real rigs use (eyeBlinkLeft, EyeBlinkLeft, eyeBlink_L, blendShape1.eyeBlink_L, ...).
 *
 * @example
 * matchArkitName('blendShape1.EyeBlink_L') === 'eyeBlinkLeft';
 * regionOf('jawOpen') === 'jaw';
 */
export const ARKIT_NAMES = [
  'eyeBlinkLeft', 'eyeLookDownLeft', 'eyeLookInLeft', 'eyeLookOutLeft', 'eyeLookUpLeft', 'eyeSquintLeft', 'eyeWideLeft',
  'eyeBlinkRight', 'eyeLookDownRight', 'eyeLookInRight', 'eyeLookOutRight', 'eyeLookUpRight', 'eyeSquintRight', 'eyeWideRight',
  'jawForward', 'jawLeft', 'jawRight', 'jawOpen',
  'mouthClose', 'mouthFunnel', 'mouthPucker', 'mouthLeft', 'mouthRight',
  'mouthSmileLeft', 'mouthSmileRight', 'mouthFrownLeft', 'mouthFrownRight', 'mouthDimpleLeft', 'mouthDimpleRight',
  'mouthStretchLeft', 'mouthStretchRight', 'mouthRollLower', 'mouthRollUpper', 'mouthShrugLower', 'mouthShrugUpper',
  'mouthPressLeft', 'mouthPressRight', 'mouthLowerDownLeft', 'mouthLowerDownRight', 'mouthUpperUpLeft', 'mouthUpperUpRight',
  'browDownLeft', 'browDownRight', 'browInnerUp', 'browOuterUpLeft', 'browOuterUpRight',
  'cheekPuff', 'cheekSquintLeft', 'cheekSquintRight', 'noseSneerLeft', 'noseSneerRight', 'tongueOut',
] as const;

export type ArkitName = (typeof ARKIT_NAMES)[number];

export const REGIONS = ['brows', 'eyes', 'cheeks', 'nose', 'jaw', 'mouth', 'tongue', 'other'] as const;
export type Region = (typeof REGIONS)[number];

const canonical = new Map<string, ArkitName>(ARKIT_NAMES.map((n) => [n.toLowerCase(), n]));

/** Normalises a target name to its ARKit spelling, or returns null when it is not an ARKit name. */
export function matchArkitName(name: string): ArkitName | null {
  // drop namespaces / prefixes such as "blendShape1." or "Face_Geo:" and surrounding spaces
  let s = name.trim().replace(/^.*[.:|]/, '');
  // side suffixes: "_L", "-R", " left", or a bare capital after a lowercase letter ("eyeBlinkL")
  s = s.replace(/(?:[_\s-]([LR])|(?<=[a-z])([LR])|[_\s-]?(left|right))$/i, (m, sep: string, bare: string, word: string) => {
    if (bare && !/^[LR]$/.test(bare)) return m; // a lowercase l/r ending a word is just a letter
    const side = (sep ?? bare ?? word)[0].toUpperCase();
    return side === 'L' ? 'Left' : 'Right';
  });
  s = s.replace(/[_\s-]/g, '');
  return canonical.get(s.toLowerCase()) ?? null;
}

/** The slider group of a target name (ARKit or not). */
export function regionOf(name: string): Region {
  const n = (matchArkitName(name) ?? name).toLowerCase();
  if (n.startsWith('brow')) return 'brows';
  if (n.startsWith('eye') || n.includes('blink') || n.includes('lid')) return 'eyes';
  if (n.startsWith('cheek')) return 'cheeks';
  if (n.startsWith('nose') || n.includes('sneer') || n.includes('nostril')) return 'nose';
  if (n.startsWith('jaw') || n.includes('chin')) return 'jaw';
  if (n.startsWith('mouth') || n.includes('lip') || n.includes('smile') || n.includes('frown')) return 'mouth';
  if (n.startsWith('tongue')) return 'tongue';
  return 'other';
}
