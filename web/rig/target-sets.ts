/**
 * Which of a rig's targets a writer may use: drags (by default everything but the visemes of a rig
 * that has ARKit targets) and the camera (by default ARKit names and accepted stand-ins), or a
 * choice the user made (ARKit only, all, one region, a hand-picked list). Empty targets never.
 *
 * @example
 * const free = rig.names.map((n) => inTargetSet({ kind: 'default' }, n, rig, 'drag'));
 */
import { matchArkitName, regionOf } from './arkit';
import { arkitCoverage, isViseme } from './coverage';

/** A choice of targets. */
export type TargetSet = { kind: 'default' | 'arkit' | 'all' | 'picked'; names?: string[] } | { kind: 'region'; region: string };

/** What the choice is made over: the rig's target names, its empty ones, the accepted stand-ins (rig target → ARKit name). */
export interface TargetRig {
  names: string[];
  empty: ReadonlySet<string>;
  standIns: ReadonlyMap<string, string>;
}

/** Whether `name` is in `set` for `writer`. */
export function inTargetSet(set: TargetSet, name: string, rig: TargetRig, writer: 'drag' | 'camera'): boolean {
  if (rig.empty.has(name)) return false;
  const arkit = !!matchArkitName(name);
  switch (set.kind) {
    case 'all': return true;
    case 'arkit': return arkit;
    case 'region': return regionOf(name) === set.region;
    case 'picked': return (set.names ?? []).includes(name);
    default:
      if (writer === 'drag') return !(isViseme(name) && rig.names.some((n) => matchArkitName(n) && !rig.empty.has(n)));
      return arkit || rig.standIns.has(name);
  }
}

/** The ARKit names the rig cannot show (missing or empty, with no accepted stand-in). */
export function notDriven(rig: TargetRig): string[] {
  const c = arkitCoverage(rig.names, rig.empty);
  const covered = new Set(rig.standIns.values());
  return [...c.empty, ...c.missing].filter((n) => !covered.has(n));
}
