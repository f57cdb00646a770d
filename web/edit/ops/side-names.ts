/**
 * Left/right naming conventions of a rig: `browDownLeft`/`browDownRight` (ARKit), `Blink_L`/`Blink_R`,
 * `Blink.L`/`Blink.R` (Blender) or `left_blink`… whichever the rig's own names use most.
 *
 * @example
 * sideNames(['eyeBlinkLeft', 'eyeBlinkRight'], 'browDown'); // { left: 'browDownLeft', right: 'browDownRight' }
 * otherSide('eyeBlinkLeft');                                 // 'eyeBlinkRight'
 */
const SUFFIXES: [RegExp, string, string][] = [
  [/Left$|Right$/, 'Left', 'Right'],
  [/_L$|_R$/, '_L', '_R'],
  [/\.L$|\.R$/, '.L', '.R'],
  [/_l$|_r$/, '_l', '_r'],
  [/_left$|_right$/, '_left', '_right'],
];

/** The names the two halves of `base` get, in the convention most of `names` follow (ARKit's by default). */
export function sideNames(names: string[], base: string): { left: string; right: string } {
  let best = SUFFIXES[0], most = 0;
  for (const s of SUFFIXES) {
    const n = names.filter((x) => s[0].test(x)).length;
    if (n > most) { most = n; best = s; }
  }
  return { left: base + best[1], right: base + best[2] };
}

/** The other side's name of a one-sided target (`…Left` ↔ `…Right`, `_L` ↔ `_R`, …), or null when its name has no side. */
export function otherSide(name: string): string | null {
  const pairs: [RegExp, string][] = [[/Left$/, 'Right'], [/Right$/, 'Left'], [/_L$/, '_R'], [/_R$/, '_L'], [/\.L$/, '.R'], [/\.R$/, '.L'], [/_l$/, '_r'], [/_r$/, '_l'], [/_left$/, '_right'], [/_right$/, '_left']];
  for (const [re, to] of pairs) if (re.test(name)) return name.replace(re, to);
  return null;
}
