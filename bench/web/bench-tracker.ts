/**
 * A tracker on its own pose (every tracked target 0–1), as the benchmarks and the closed loop use
 * it: the built-in rig's tracking basis and MediaPipe's rigid basis are loaded once per page.
 *
 * @example
 * const { tracker, pose } = await benchTracker({ model: 'mesh' });
 * await tracker.trackImage(frame); pose.weights;
 */
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { loadGltfUrl } from '../../web/io/load-gltf';
import { Pose } from '../../web/state/pose';
import { Tracker, type TrackerOptions } from '../../web/track/tracker';
import { faceBasisFromGltf } from '../../web/track/face-basis';
import type { FaceFitBasis } from '../../web/core';

const base = () => `${import.meta.env.BASE_URL}generated/`;
let procrustes: Promise<{ id: number; weight: number }[]> | null = null;
let basis: Promise<FaceFitBasis> | null = null;

/** `gltf`: the built-in rig already loaded (its basis is read from it, not fetched again). */
export async function benchTracker(options: TrackerOptions = {}, gltf?: GLTF): Promise<{ tracker: Tracker; pose: Pose }> {
  procrustes ??= fetch(`${base()}procrustes-basis.json`).then((r) => r.json());
  const b = gltf ? faceBasisFromGltf(gltf) : await (basis ??= loadGltfUrl(`${base()}canonical-face.glb`).then(({ gltf: g }) => faceBasisFromGltf(g)));
  const pose = new Pose();
  const tracker = new Tracker(pose, b, await procrustes, options);
  pose.reset(tracker.basis.names.map((name) => ({ name, lo: 0, hi: 1 })));
  tracker.remap();
  return { tracker, pose };
}
