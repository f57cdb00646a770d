/**
 * Facial marker roles: what a marker's label says it is on (nose tip, chin, mouth corners, eye
 * corners, lip middles, nose bridge, forehead), for marker sets named as AnimFace's
 * (`NoseHead`, `Mouth_Lend`, `Leye_Outside`…) and in other common spellings, and where each role
 * sits on the built-in face (its MediaPipe landmark number). Left is the subject's own left.
 *
 * @example
 * markerRole('Mouth_Lend');   // 'mouthCornerLeft'
 * CANONICAL_ROLE_VERTEX.chin; // 152
 */
export type MarkerRole = 'noseTip' | 'chin' | 'mouthCornerLeft' | 'mouthCornerRight' | 'eyeOuterLeft' | 'eyeOuterRight' | 'eyeInnerLeft' | 'eyeInnerRight' | 'upperLip' | 'lowerLip' | 'noseBridge' | 'forehead';

const key = (s: string) => s.toLowerCase().replace(/[^a-z0-9]/g, '');
const PATTERNS: [MarkerRole, RegExp][] = [
  ['noseTip', /^(nosehead|nosetip|nose)$/],
  ['chin', /^(chin|chinm|chinmid|chinmiddle)$/],
  ['mouthCornerLeft', /^(mouthlend|lmouthcorner|mouthcornerl|mouthcornerleft|lmouth|lipcornerl|llipcorner)$/],
  ['mouthCornerRight', /^(mouthrend|rmouthcorner|mouthcornerr|mouthcornerright|rmouth|lipcornerr|rlipcorner)$/],
  ['eyeOuterLeft', /^(leyeoutside|leyeouter|lefteyeouter|eyeouterl)$/],
  ['eyeOuterRight', /^(reyeoutside|reyeouter|righteyeouter|eyeouterr)$/],
  ['eyeInnerLeft', /^(leyeinside|leyeinner|lefteyeinner|eyeinnerl)$/],
  ['eyeInnerRight', /^(reyeinside|reyeinner|righteyeinner|eyeinnerr)$/],
  ['upperLip', /^(mouthup|upperlip|lipupper|ulip|uppermouth)$/],
  ['lowerLip', /^(mouthdown|lowerlip|liplower|llip|lowermouth)$/],
  ['noseBridge', /^(nosetop|nosebridge|bridge)$/],
  ['forehead', /^(foreheadm|forehead|foreheadmid|foreheadcenter)$/],
];

/** The role a marker label names, or null. */
export function markerRole(label: string): MarkerRole | null {
  const k = key(label);
  for (const [role, re] of PATTERNS) if (re.test(k)) return role;
  return null;
}

/** Where each role sits on the built-in face (MediaPipe canonical face landmark numbers). */
export const CANONICAL_ROLE_VERTEX: Record<MarkerRole, number> = {
  noseTip: 1, chin: 152, mouthCornerLeft: 291, mouthCornerRight: 61, eyeOuterLeft: 263, eyeOuterRight: 33,
  eyeInnerLeft: 362, eyeInnerRight: 133, upperLip: 0, lowerLip: 17, noseBridge: 168, forehead: 151,
};
