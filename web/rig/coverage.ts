/**
 * What a rig offers the camera and ARKit takes: which of the 52 ARKit targets it has (with motion),
 * which it has but empty (all-zero deltas, as some VRoid exports ship them), which are missing, and
 * the rig's own targets that can obviously stand in for a missing or empty one (`Fcl_MTH_A` or
 * `mouthOpen` for jawOpen).
 *
 * @example
 * const c = arkitCoverage(model.names, model.empty);
 * c.present.length;            // 52 on a full ARKit rig
 * c.standIns;                  // [{ target: 'jawOpen', standIn: 'Fcl_MTH_A' }] on a VRoid face with an empty jawOpen
 */
import { ARKIT_NAMES, matchArkitName, type ArkitName } from './arkit';

export interface StandIn {
  /** The ARKit name the rig cannot show by itself. */
  target: ArkitName;
  /** The rig's own target that shows it instead. */
  standIn: string;
}

export interface Coverage {
  /** ARKit targets the rig has, with motion. */
  present: ArkitName[];
  /** ARKit targets the rig has whose deltas are all zero. */
  empty: ArkitName[];
  /** ARKit targets the rig does not have. */
  missing: ArkitName[];
  /** Offers for missing or empty ones. */
  standIns: StandIn[];
  /** The rig's targets that are not ARKit names (visemes, VRoid expressions...). */
  other: string[];
}

/**
 * The rig names that usually show an ARKit expression, best first (VRoid/VRM `Fcl_*`, Ready Player
 * Me and Oculus visemes, common hand-made names). Matched case-insensitively, ignoring `_`/`-`/spaces.
 */
export const STAND_INS: Partial<Record<ArkitName, string[]>> = {
  jawOpen: ['Fcl_MTH_A', 'mouthOpen', 'MTH_A', 'viseme_aa', 'vrc.v_aa', 'aa', 'A', 'mouth_open', 'JawOpen'],
  eyeBlinkLeft: ['Fcl_EYE_Close_L', 'blink_L', 'Blink_L', 'eye_close_L', 'EyeClose_L', 'blinkLeft', 'Fcl_EYE_Close'],
  eyeBlinkRight: ['Fcl_EYE_Close_R', 'blink_R', 'Blink_R', 'eye_close_R', 'EyeClose_R', 'blinkRight', 'Fcl_EYE_Close'],
  mouthSmileLeft: ['Fcl_MTH_Joy', 'mouthSmile', 'smile', 'Fcl_ALL_Joy', 'MTH_Joy'],
  mouthSmileRight: ['Fcl_MTH_Joy', 'mouthSmile', 'smile', 'Fcl_ALL_Joy', 'MTH_Joy'],
  mouthPucker: ['Fcl_MTH_U', 'viseme_U', 'vrc.v_ou', 'ou', 'U'],
  mouthFunnel: ['Fcl_MTH_O', 'viseme_O', 'vrc.v_oh', 'oh', 'O'],
  mouthStretchLeft: ['Fcl_MTH_E', 'viseme_E'],
  mouthStretchRight: ['Fcl_MTH_E', 'viseme_E'],
  browInnerUp: ['Fcl_BRW_Surprised', 'browUp', 'brows_up'],
  browDownLeft: ['Fcl_BRW_Angry', 'browDown'],
  browDownRight: ['Fcl_BRW_Angry', 'browDown'],
  mouthFrownLeft: ['Fcl_MTH_Sorrow', 'mouthFrown', 'Fcl_BRW_Sorrow'],
  mouthFrownRight: ['Fcl_MTH_Sorrow', 'mouthFrown', 'Fcl_BRW_Sorrow'],
  eyeWideLeft: ['Fcl_EYE_Surprised'],
  eyeWideRight: ['Fcl_EYE_Surprised'],
};

const loose = (s: string) => s.replace(/[\s_.-]/g, '').toLowerCase();

/** The coverage of ARKit by a rig with target `names`, `empty` holding the all-zero ones. */
export function arkitCoverage(names: string[], empty: ReadonlySet<string>): Coverage {
  const byArkit = new Map<ArkitName, string>();
  const other: string[] = [];
  for (const n of names) {
    const a = matchArkitName(n);
    if (a && !byArkit.has(a)) byArkit.set(a, n);
    else if (!a) other.push(n);
  }
  const present: ArkitName[] = [], emptyList: ArkitName[] = [], missing: ArkitName[] = [];
  for (const a of ARKIT_NAMES) {
    const n = byArkit.get(a);
    if (!n) missing.push(a);
    else if (empty.has(n)) emptyList.push(a);
    else present.push(a);
  }
  const byLoose = new Map<string, string>();
  for (const n of names) if (!empty.has(n) && !byLoose.has(loose(n))) byLoose.set(loose(n), n);
  const standIns: StandIn[] = [];
  for (const a of [...emptyList, ...missing]) {
    for (const c of STAND_INS[a] ?? []) {
      const n = byLoose.get(loose(c));
      if (n && !matchArkitName(n)) { standIns.push({ target: a, standIn: n }); break; }
    }
  }
  return { present, empty: emptyList, missing, standIns, other };
}

/** Whether a target is a viseme (lip-sync shape), which drags leave alone on rigs that have ARKit targets. */
export const isViseme = (name: string) => /viseme|^vrc\.v_|^v_[a-z]+$/i.test(name);
