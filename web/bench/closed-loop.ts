/**
 * The closed-loop quality harness for webcam tracking: render the canonical face at known weights
 * and head poses, textured with a real photo (the photo's own landmarks, found by the tracker,
 * become the face's UVs), feed the frames to the tracker as a camera would (30 fps worth of
 * smooth motion), and compare what comes back with what went in.
 *
 * @example
 * const r = await runClosedLoop(photoUrl, { frames: 240 });
 * r.mae.jawOpen; r.maeMean; r.headDeg;
 */
import * as THREE from 'three';
import { loadGltfUrl } from '../io/load-gltf';
import { RigModel } from '../rig/rig-model';
import { Pose } from '../state/pose';
import { Tracker } from '../track/tracker';
import { faceBasisFromGltf } from '../track/face-basis';
import * as L from '../rig/default-face/landmarks';

export const QUALITY_TARGETS = ['jawOpen', 'eyeBlinkLeft', 'eyeBlinkRight', 'mouthSmileLeft', 'mouthSmileRight', 'browInnerUp', 'mouthPucker', 'cheekPuff'] as const;

export interface ClosedLoopOptions {
  /** Frames after calibration (default 240: 8 s at 30 fps). */
  frames?: number;
  /** Largest head yaw (default 30°), pitch and roll (default 10°). */
  yawDeg?: number;
  pitchRollDeg?: number;
  seed?: number;
  size?: [number, number];
  /** Diagnostics: also fit each quality target alone and publish what the fit read (window.probe). */
  probe?: boolean;
  /** Fit terms to try (defaults: the tracker's own). */
  fit?: { l2?: number; l1?: number; temporal?: number; contourWeight?: number };
}

export interface ClosedLoopResult {
  mae: Record<string, number>;
  maeMean: number;
  headDeg: number;
  tracked: number;
  frames: number;
}

const deg = Math.PI / 180;

/** Quads between matching upper and lower lid vertices: the closed eye, skinned with the photo's eyes. */
function eyeFill(): number[] {
  const out: number[] = [];
  for (const [u, l] of [[L.LEFT_EYE_UPPER, L.LEFT_EYE_LOWER], [L.RIGHT_EYE_UPPER, L.RIGHT_EYE_LOWER]]) {
    for (let k = 0; k + 1 < u.length; k++) out.push(u[k], l[k], u[k + 1], u[k + 1], l[k], l[k + 1]);
  }
  return out;
}

export async function runClosedLoop(photoUrl: string, opt: ClosedLoopOptions = {}): Promise<ClosedLoopResult> {
  const frames = opt.frames ?? 240, yawMax = (opt.yawDeg ?? 30) * deg, prMax = (opt.pitchRollDeg ?? 10) * deg;
  const [W, H] = opt.size ?? [640, 480];
  let seed = opt.seed ?? 7;
  const rnd = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);

  // the tracker, on its own pose
  const base = `${import.meta.env.BASE_URL}generated/`;
  // one copy of the built-in rig: the tracker copies its basis out before the render below retextures it
  const { gltf } = await loadGltfUrl(`${base}canonical-face.glb`);
  const procrustes = await (await fetch(`${base}procrustes-basis.json`)).json();
  const trackPose = new Pose();
  const tracker = new Tracker(trackPose, faceBasisFromGltf(gltf), procrustes, opt.fit);
  trackPose.reset(tracker.basis.names.map((name) => ({ name, lo: 0, hi: 1 })));
  tracker.remap();

  // the photo's landmarks → UVs of the 468 skin vertices
  const img = new Image();
  img.src = photoUrl;
  await img.decode();
  const found = await tracker.trackImage(img);
  if (!found.found || !found.landmarks) throw new Error('no face found in the photo');
  tracker.resetWorker();
  const uvs = new Float32Array(468 * 2);
  for (let i = 0; i < 468; i++) { uvs[i * 2] = found.landmarks[i * 3] / img.width; uvs[i * 2 + 1] = found.landmarks[i * 3 + 1] / img.height; }

  // the rendered face: the built-in rig, skin textured with the photo, eyes closed over with the photo's
  // eyes; the inner parts (mouth cavity, teeth, tongue) stay as they are
  const model = RigModel.fromObject(gltf.scene, 'closed loop');
  const texture = new THREE.Texture(img);
  texture.flipY = false;
  texture.colorSpace = THREE.SRGBColorSpace;
  texture.needsUpdate = true;
  for (const b of model.bindings) {
    const g = b.mesh.geometry;
    if (g.attributes.position.count === 468) {
      g.setAttribute('uv', new THREE.BufferAttribute(uvs, 2));
      const idx = Array.from(g.index!.array);
      g.setIndex([...idx, ...eyeFill()]);
      g.deleteAttribute('color');
      b.mesh.material = new THREE.MeshStandardMaterial({ map: texture, roughness: 0.8, metalness: 0, side: THREE.DoubleSide });
    }
  }
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x404040);
  scene.add(new THREE.AmbientLight(0xffffff, 1.6));
  const key = new THREE.DirectionalLight(0xffffff, 1.2);
  key.position.set(0.3, 0.4, 1);
  scene.add(key);
  const head = new THREE.Group();
  head.add(gltf.scene);
  scene.add(head);
  const camera = new THREE.PerspectiveCamera(40, W / H, 0.01, 10);
  camera.position.set(0, 0, 0.42);
  const canvas = document.createElement('canvas');
  canvas.width = W; canvas.height = H;
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setSize(W, H, false);

  const names = model.names;
  const idx = QUALITY_TARGETS.map((n) => names.indexOf(n));
  const w = new Float32Array(names.length);
  const render = async (weights: Float32Array, yaw: number, pitch: number, roll: number) => {
    model.apply(weights);
    head.quaternion.setFromEuler(new THREE.Euler(pitch, yaw, roll, 'YXZ'));
    renderer.render(scene, camera);
    return tracker.trackImage(await createImageBitmap(canvas));
  };

  // neutral calibration: a second of the relaxed face, facing the camera
  const done = tracker.calibrate(20);
  for (let f = 0; f < 20; f++) await render(w, 0, 0, 0);
  await done;

  if (opt.probe) {
    // diagnostics: each quality target alone at 1, held for a few frames; what does the fit read?
    const out: Record<string, string> = {};
    for (const n of QUALITY_TARGETS) {
      w.fill(0);
      w[names.indexOf(n)] = 1;
      for (let f = 0; f < 6; f++) await render(w, 0, 0, 0);
      const got = tracker.weightsByName();
      out[n] = Object.entries(got).filter(([, v]) => v > 0.08).sort((x, y) => y[1] - x[1]).slice(0, 5).map(([k, v]) => `${k}=${v.toFixed(2)}`).join(' ');
      w.fill(0);
      for (let f = 0; f < 4; f++) await render(w, 0, 0, 0);
    }
    (window as unknown as { probe: unknown }).probe = out;
    const g = document.createElement('img');
    g.id = 'probe-frame';
    w.fill(0); w[names.indexOf('jawOpen')] = 0.7; w[names.indexOf('mouthSmileLeft')] = 0.8;
    model.apply(w); head.quaternion.setFromEuler(new THREE.Euler(0.1, 0.4, 0.05, 'YXZ')); renderer.render(scene, camera);
    g.src = canvas.toDataURL();
    document.body.append(g);
  }

  // smooth random motion: a new target pose every 12 frames, eased in between
  const keyPose = () => ({ w: idx.map(() => (rnd() < 0.5 ? 0 : rnd())), yaw: (rnd() * 2 - 1) * yawMax, pitch: (rnd() * 2 - 1) * prMax, roll: (rnd() * 2 - 1) * prMax });
  let a = { w: idx.map(() => 0), yaw: 0, pitch: 0, roll: 0 }, b = keyPose();
  const err: number[][] = QUALITY_TARGETS.map(() => []);
  const headErr: number[] = [];
  let tracked = 0;
  const qTrue = new THREE.Quaternion(), qEst = new THREE.Quaternion();
  for (let f = 0; f < frames; f++) {
    const u = (f % 12) / 12, e = u * u * (3 - 2 * u);
    if (f % 12 === 0 && f > 0) { a = b; b = keyPose(); }
    const lerp = (x: number, y: number) => x + (y - x) * e;
    w.fill(0);
    idx.forEach((i, k) => { w[i] = lerp(a.w[k], b.w[k]); });
    const yaw = lerp(a.yaw, b.yaw), pitch = lerp(a.pitch, b.pitch), roll = lerp(a.roll, b.roll);
    const r = await render(w, yaw, pitch, roll);
    if (!r.found) continue;
    tracked++;
    const got = tracker.weightsByName();
    QUALITY_TARGETS.forEach((n, k) => err[k].push(Math.abs(got[n] - w[idx[k]])));
    qTrue.setFromEuler(new THREE.Euler(pitch, yaw, roll, 'YXZ'));
    qEst.fromArray(trackPose.rotation);
    headErr.push(qTrue.angleTo(qEst) / deg);
  }
  const mean = (v: number[]) => (v.length ? v.reduce((s, x) => s + x, 0) / v.length : NaN);
  const mae = Object.fromEntries(QUALITY_TARGETS.map((n, k) => [n, mean(err[k])]));
  renderer.dispose();
  model.dispose();
  return { mae, maeMean: mean(Object.values(mae)), headDeg: mean(headErr), tracked, frames };
}
