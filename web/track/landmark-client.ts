/**
 * The main thread's side of the landmark worker (landmark-worker.ts): starts it, sends it frames
 * and probes, and hands back its results. Frames sent with `send` (the live loop) come back to
 * `onLive`; `frame` and `probe` resolve with their own result.
 *
 * @example
 * const client = new LandmarkClient({ model: 'v2', blendshapes: true, twins, mirror: 'alternate' });
 * await client.warmUp();
 * const r = await client.frame(await createImageBitmap(img), performance.now());
 */
import type { Roi } from './roi';

/** The landmark networks: MediaPipe's attention model (v1, 478 points with irises), the Face Landmarker's v2 network (478), the plain v1 mesh (468). */
export type LandmarkModel = 'attention' | 'v2' | 'mesh';

/** The tracker's landmark network unless told otherwise. */
export const DEFAULT_LANDMARK_MODEL: LandmarkModel = 'v2';

/** One frame's result from the worker. */
export interface LandmarkResult {
  type: string;
  id: number;
  found: boolean;
  presence: number;
  /** Image pixels, 3 per landmark (x right, y down, z relative depth), or null with no face. */
  landmarks: Float32Array | null;
  /** The blendshape network's 52 scores (in `LandmarkClient.labels` order), when it runs and a face was found. */
  scores?: Float32Array | null;
  width: number;
  height: number;
  /** When the frame was captured (ms, the page's clock). */
  time: number;
  timings: { stepMs: number; inferMs?: number; scoresMs?: number };
  message?: string;
}

export interface LandmarkClientOptions {
  model: LandmarkModel;
  /** Also run the blendshape network on each frame's landmarks (results' `scores`). */
  blendshapes?: boolean;
  /** Each landmark's mirror twin for the mirrored reading (mirror-reading.ts), or null. */
  twins: Int32Array | null;
  mirror: 'off' | 'both' | 'alternate';
}

export class LandmarkClient {
  /** Results of frames sent with `send` (an error frame arrives as a result of type 'error'). */
  onLive: (r: LandmarkResult) => void = () => {};
  private worker: Worker | null = null;
  private ready: Promise<number> | null = null;
  private nextId = 0;
  private pending = new Map<number, (d: unknown) => void>();
  /** The blendshape network's labels ('_neutral' and 51 ARKit names), once the worker is ready (empty without it). */
  labels: string[] = [];

  constructor(private readonly o: LandmarkClientOptions) {}

  /** Starts the worker (the models load in the background; call early). Resolves with its thread count. */
  warmUp(threads?: number): Promise<number> {
    if (this.ready) return this.ready;
    const worker = (this.worker = new Worker(new URL('./landmark-worker.ts', import.meta.url), { type: 'module' }));
    let loaded = false;
    this.ready = new Promise((resolve, reject) => {
      worker.onmessage = (e) => {
        const d = e.data;
        if (d.type === 'ready') { loaded = true; this.labels = d.labels ?? []; resolve(d.threads); }
        else if (d.type === 'error' && !loaded) reject(new Error(d.message));
        else if (this.pending.has(d.id)) { this.pending.get(d.id)!(d.type === 'error' ? null : d); this.pending.delete(d.id); }
        else this.onLive(d);
      };
    });
    worker.postMessage({ type: 'init', base: new URL(import.meta.env.BASE_URL, location.href).href, threads, model: this.o.model, blendshapes: this.o.blendshapes ?? false, twins: this.o.twins, mirror: this.o.mirror });
    return this.ready;
  }

  /** Sends a live frame; its result goes to `onLive`. */
  send(bitmap: ImageBitmap, time: number): void {
    this.worker!.postMessage({ type: 'frame', id: this.nextId++, bitmap, time }, [bitmap]);
  }

  /** Sends one frame; resolves with its result (null: the worker failed on it). */
  frame(bitmap: ImageBitmap, time = performance.now()): Promise<LandmarkResult | null> {
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.pending.set(id, resolve as (d: unknown) => void);
      this.worker!.postMessage({ type: 'frame', id, bitmap, time }, [bitmap]);
    });
  }

  /** The landmarks of one image on its own, without touching the tracked face (see Tracker.landmarksOf). */
  probe(bitmap: ImageBitmap, roi: Roi | null, direct: boolean): Promise<{ found: boolean; landmarks: Float32Array | null; roi: Roi | null } | null> {
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.pending.set(id, resolve as (d: unknown) => void);
      this.worker!.postMessage({ type: 'probe', id, bitmap, roi, direct }, [bitmap]);
    });
  }

  /** Forgets the tracked face (the next frame detects again). */
  reset(): void { this.worker?.postMessage({ type: 'reset' }); }

  /** Ends the worker. */
  terminate(): void {
    this.worker?.terminate();
    this.worker = null;
    this.ready = null;
  }
}
