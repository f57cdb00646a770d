/**
 * MediaPipe's Face Landmarker (tasks-vision, face_landmarker.task: 478 landmarks, 52 ARKit
 * blendshape scores, the face's transformation matrix) as the judges' side-by-side peer: CPU, VIDEO
 * mode, blendshapes and matrices on, everything served from this origin (tools/build.mjs).
 *
 * @example
 * const peer = await faceLandmarker();
 * const r = peer.track(canvas, timeMs); // { found, weights: { jawOpen: 0.4, … }, rotation: [x, y, z, w] }
 */
import * as THREE from 'three';
import { FaceLandmarker, FilesetResolver } from '@mediapipe/tasks-vision';

export interface PeerFrame { found: boolean; weights: Record<string, number>; rotation: [number, number, number, number] }

export async function faceLandmarker(): Promise<{ track(image: HTMLCanvasElement | ImageBitmap, timeMs: number): PeerFrame; close(): void }> {
  const base = `${import.meta.env.BASE_URL}generated/mediapipe-tasks`;
  // the legacy face_mesh runtime (mediapipe-bench.ts) leaves an emscripten `Module` on the page,
  // which this runtime's loader would take as its own: hidden while it loads
  const g = globalThis as { Module?: unknown };
  const legacy = g.Module;
  delete g.Module;
  let lm: FaceLandmarker;
  try {
    const fileset = await FilesetResolver.forVisionTasks(`${base}/wasm`);
    lm = await FaceLandmarker.createFromOptions(fileset, {
      baseOptions: { modelAssetPath: `${base}/face_landmarker.task`, delegate: 'CPU' },
      runningMode: 'VIDEO', numFaces: 1, outputFaceBlendshapes: true, outputFacialTransformationMatrixes: true,
    });
  } finally {
    if (legacy !== undefined) g.Module = legacy;
  }
  const m = new THREE.Matrix4(), q = new THREE.Quaternion(), p = new THREE.Vector3(), s = new THREE.Vector3();
  let last = -Infinity;
  return {
    track(image, timeMs) {
      // VIDEO mode wants strictly increasing timestamps
      const t = Math.max(timeMs, last + 1);
      last = t;
      const r = lm.detectForVideo(image, t);
      const cats = r.faceBlendshapes?.[0]?.categories;
      const mat = r.facialTransformationMatrixes?.[0]?.data;
      if (!cats || !mat) return { found: false, weights: {}, rotation: [0, 0, 0, 1] };
      const weights: Record<string, number> = {};
      for (const c of cats) if (c.categoryName !== '_neutral') weights[c.categoryName] = c.score;
      m.fromArray(Array.from(mat)).decompose(p, q, s);
      return { found: true, weights, rotation: [q.x, q.y, q.z, q.w] };
    },
    close: () => lm.close(),
  };
}
