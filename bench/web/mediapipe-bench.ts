/**
 * Baseline for the tracker benchmark: MediaPipe's own runtime of the same landmark network (the
 * `@mediapipe/face_mesh` solution, its wasm and data served from our origin, CPU inference). Its
 * API times a whole `send()` (detection/tracking, crop, inference), so that one figure is used for
 * both its landmark and its step time.
 */
import { median, type Line } from './timing';

interface FaceMeshApi {
  setOptions(o: Record<string, unknown>): void;
  onResults(cb: (r: { multiFaceLandmarks?: unknown[] }) => void): void;
  initialize(): Promise<void>;
  send(i: { image: HTMLCanvasElement | ImageBitmap | HTMLImageElement }): Promise<void>;
  close(): Promise<void>;
}

let script: Promise<void> | null = null;

/** `refine`: run its attention model (refineLandmarks), the network the studio uses by default. */
export async function mediapipeBench(frames: ImageBitmap[], refine = true): Promise<Line[]> {
  const base = `${import.meta.env.BASE_URL}generated/mediapipe/`;
  script ??= new Promise<void>((resolve, reject) => {
    const s = document.createElement('script');
    s.src = `${base}face_mesh.js`;
    s.onload = () => resolve();
    s.onerror = () => reject(new Error('face_mesh.js did not load'));
    document.head.append(s);
  });
  await script;
  const FaceMesh = (window as unknown as { FaceMesh: new (o: { locateFile: (f: string) => string }) => FaceMeshApi }).FaceMesh;
  const fm = new FaceMesh({ locateFile: (f) => `${base}${f}` });
  fm.setOptions({ maxNumFaces: 1, refineLandmarks: refine, useCpuInference: true });
  let found = 0;
  fm.onResults((r) => { if (r.multiFaceLandmarks?.length) found++; });
  await fm.initialize();
  // draw each frame to a canvas (what a page would send)
  const canvas = document.createElement('canvas');
  canvas.width = frames[0].width; canvas.height = frames[0].height;
  const g = canvas.getContext('2d')!;
  for (const f of frames.slice(0, 10)) { g.drawImage(f, 0, 0); await fm.send({ image: canvas }); }
  const times: number[] = [];
  found = 0;
  for (const f of frames) {
    g.drawImage(f, 0, 0);
    const t0 = performance.now();
    await fm.send({ image: canvas });
    times.push(performance.now() - t0);
  }
  await fm.close();
  const m = median(times);
  return [
    ['track.mediapipe_landmarks_ms', m, 'ms (its send(): it cannot time inference alone)'],
    ['track.mediapipe_step_ms', m, 'ms'],
    ['track.mediapipe_found_fraction', found / frames.length, 'of frames'],
  ];
}
