/**
 * A glTF file's own animations as takes: every clip with `weights` channels on the rig's morph
 * meshes (and rotation channels on its head node) becomes a take named after the animation,
 * sampled with the file's own interpolation (STEP holds until the next key, LINEAR at the keys,
 * CUBICSPLINE densely at 60 frames/s between them), so exported files and files like three.js's
 * facecap head play in the studio.
 *
 * @example
 * const { takes, skipped } = takesFromClips(gltf.animations, model, 'face.glb');
 * for (const t of takes) library.add(t);
 */
import { InterpolateDiscrete, PropertyBinding, Quaternion, type AnimationClip, type KeyframeTrack, type Object3D } from 'three';
import { createTake, type Take } from '../record/take';
import type { RigModel } from '../rig/rig-model';

export interface ClipImport {
  takes: Take[];
  /** Clip names that animate nothing of this rig (other nodes, other properties). */
  skipped: string[];
}

/** How densely CUBICSPLINE curves are sampled between their keys (frames per second). */
export const CUBIC_RATE = 60;

type Interp = 'STEP' | 'LINEAR' | 'CUBICSPLINE';
/** The part of three's KeyframeTrack the types leave out: its interpolant factory (GLTFLoader swaps in a cubic one). */
type Sampled = KeyframeTrack & { createInterpolant: ((result: Float32Array) => { evaluate(t: number): ArrayLike<number> }) & { isInterpolantFactoryMethodGLTFCubicSpline?: boolean } };
const interpolant = (t: KeyframeTrack, size: number) => (t as Sampled).createInterpolant(new Float32Array(size));

function interpolationOf(track: KeyframeTrack): Interp {
  if ((track as Sampled).createInterpolant?.isInterpolantFactoryMethodGLTFCubicSpline) return 'CUBICSPLINE';
  return track.getInterpolation() === InterpolateDiscrete ? 'STEP' : 'LINEAR';
}

/** The frame times that reproduce `tracks` under linear playback, from 0 to `duration`. */
export function sampleTimes(tracks: { times: ArrayLike<number>; interpolation: Interp }[], duration: number): number[] {
  const t: number[] = [0];
  for (const tr of tracks) {
    const T = tr.times;
    for (let i = 0; i < T.length; i++) {
      t.push(T[i]);
      if (tr.interpolation === 'STEP' && i > 0) t.push(T[i] - 1e-4);
      if (tr.interpolation === 'CUBICSPLINE' && i > 0) {
        const n = Math.ceil((T[i] - T[i - 1]) * CUBIC_RATE);
        for (let k = 1; k < n; k++) t.push(T[i - 1] + ((T[i] - T[i - 1]) * k) / n);
      }
    }
  }
  t.push(duration);
  t.sort((a, b) => a - b);
  const out: number[] = [];
  for (const x of t) if (Number.isFinite(x) && x >= 0 && x <= duration + 1e-9 && (!out.length || x - out[out.length - 1] > 1e-6)) out.push(x);
  return out;
}

/** Turns `clips` into takes on `model`'s targets; clips that touch none of its meshes or its head are skipped. */
export function takesFromClips(clips: AnimationClip[], model: RigModel, fileName: string): ClipImport {
  const takes: Take[] = [];
  const skipped: string[] = [];
  const head = model.head.info.nodes.length === 1 ? model.head.info.nodes[0] : null;
  for (const clip of clips) {
    const weightTracks: { track: KeyframeTrack; binding: RigModel['bindings'][number] }[] = [];
    let rot: KeyframeTrack | null = null;
    for (const track of clip.tracks) {
      const parsed = PropertyBinding.parseTrackName(track.name);
      const node = PropertyBinding.findNode(model.root, parsed.nodeName) as Object3D | null;
      if (!node) continue;
      if (parsed.propertyName === 'morphTargetInfluences') {
        const binding = model.bindings.find((b) => b.mesh === node);
        if (binding) weightTracks.push({ track, binding });
      } else if (parsed.propertyName === 'quaternion' && node === head) rot = track;
    }
    if (!weightTracks.length && !rot) { skipped.push(clip.name); continue; }
    const used = [...weightTracks.map((w) => w.track), ...(rot ? [rot] : [])];
    const duration = Math.max(clip.duration, ...used.map((t) => t.times[t.times.length - 1] ?? 0));
    const times = sampleTimes(used.map((t) => ({ times: t.times, interpolation: interpolationOf(t) })), duration);
    if (times.length < 2) { skipped.push(clip.name); continue; }
    const interps = weightTracks.map(({ track }) => interpolant(track, track.getValueSize()));
    const rotInterp = rot ? interpolant(rot, 4) : null;
    // for each target, the mesh track that drives it (the first that has its shapes)
    let s0 = 0;
    const sources = model.targets.map((t) => {
      const shapes = t.knots.map((_, j) => s0 + j);
      s0 += t.knots.length;
      const k = weightTracks.findIndex(({ binding }) => shapes.every((s) => binding.influence[s] >= 0));
      return { k, shapes, knots: t.knots };
    });
    const rows: number[][] = [], rots: number[][] = [];
    const q = new Quaternion();
    for (const time of times) {
      const values = interps.map((ip) => ip.evaluate(time));
      rows.push(sources.map(({ k, shapes, knots }) => {
        if (k < 0) return 0;
        const v = values[k], b = weightTracks[k].binding;
        // Σ knot_j c_j inverts the in-between hat functions (and is c itself for a plain target)
        let w = 0;
        shapes.forEach((s, j) => { w += knots[j] * v[b.influence[s]]; });
        return Number.isFinite(w) ? w : 0;
      }));
      if (rotInterp) {
        const r = rotInterp.evaluate(time);
        q.set(r[0], r[1], r[2], r[3]).normalize();
        rots.push(model.head.rotationFromLocal(q).toArray());
      }
    }
    const take = createTake(clip.name || `Animation ${takes.length + 1}`, model.names, times, rows, rot ? { rotation: rots } : undefined, `gltf:${fileName}#${clip.name}`);
    takes.push(take);
  }
  return { takes, skipped };
}
