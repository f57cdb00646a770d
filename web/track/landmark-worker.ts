/**
 * The tracker's worker: face detection and the face-landmark network in onnxruntime-web (Wasm SIMD,
 * two threads when the page is cross-origin isolated, models and runtime from our own origin): by
 * default MediaPipe's attention model (468 mesh points with refined lips and eyes, plus 2 × 5 iris
 * points: 478), the Face Landmarker's v2 network ('v2': the same 478 points from a 256×256 crop), or
 * the plain 468-point mesh model. With `blendshapes`, the Face Landmarker's blendshape network reads
 * 146 of the 478 points and scores the 52 ARKit targets (MediaPipe's labels, '_neutral' first).
 * Per frame: track the ROI from the previous landmarks, or detect when no face is tracked; crop
 * (rotated, ×1.5) to the network's size; infer; map the landmarks back to image pixels; declare the
 * face lost when the presence score drops below 0.5.
 *
 * Messages in:  { type: 'init', base, threads?, model?: 'attention' | 'v2' | 'mesh', blendshapes?, mirror?, twins? (each landmark's mirror twin, irises included) } · { type: 'frame', id, bitmap, time } · { type: 'reset' }
 *               · { type: 'probe', id, bitmap, roi?, direct? } (one image on its own: detects unless given
 *               a ROI, never touches the tracked ROI; read both ways unless mirroring is off or `direct`)
 * Messages out: { type: 'ready', threads } · { type: 'result', id, time, found, presence,
 *               landmarks (Float32Array, image px), scores (Float32Array(52) or null), roi, timings } · { type: 'probe', id, found,
 *               landmarks, roi (from the landmarks) } · { type: 'error', message }
 */
import * as ort from 'onnxruntime-web/wasm';
import { decodeDetections } from './blazeface';
import { AlternateMirror, flipX, unflip } from './mirror-reading';
import { cropToImage, roiFromDetection, roiFromLandmarks, type Roi } from './roi';

let detector: ort.InferenceSession | null = null;
let landmarker: ort.InferenceSession | null = null;
let blendshaper: ort.InferenceSession | null = null;
/** The blendshape network's input: which landmarks it reads (from its .json). */
let blendshapePoints: number[] = [];
let v2 = false;
let roi: Roi | null = null;
/** The attention model's refined outputs (from its .json): which mesh landmarks each refines; null: the plain mesh model. */
let refinements: Record<string, { points: number; refines: number[] | null; eye: number[] | null }> | null = null;
/** 468 mesh landmarks + 2 × 5 iris points (MediaPipe's 478), or 468 with the plain model. */
const LANDMARKS = 478;
const DET = 128;
/** The landmark network's input side: 192 (v1 networks) or 256 (v2). */
let LM = 192;
let crop = new OffscreenCanvas(LM, LM);
let cropCtx = crop.getContext('2d', { willReadFrequently: true })!;
const det = new OffscreenCanvas(DET, DET);
const detCtx = det.getContext('2d', { willReadFrequently: true })!;
let lmInput = new Float32Array(LM * LM * 3);
const raw = new Float32Array(LANDMARKS * 3);
const mirroredRaw = new Float32Array(LANDMARKS * 3);
/** Reading the crop mirrored too (mirror-reading.ts): each landmark's twin, and how ('alternate': every other frame, averaged). */
let twins: Int32Array | null = null;
let mirror: 'off' | 'both' | 'alternate' = 'off';
const alternate = new AlternateMirror();

/** A usable result: a face present, every coordinate finite. */
function accepted(r: { presence: number; lm: Float32Array } | null): r is { presence: number; lm: Float32Array; inferMs: number } {
  return !!r && r.presence >= 0.5 && r.lm.every(Number.isFinite);
}
const detInput = new Float32Array(DET * DET * 3);

function toTensor(ctx: OffscreenCanvasRenderingContext2D, n: number, out: Float32Array, lo: number, hi: number) {
  const px = ctx.getImageData(0, 0, n, n).data;
  const k = (hi - lo) / 255;
  for (let i = 0, j = 0; i < px.length; i += 4, j += 3) {
    out[j] = px[i] * k + lo;
    out[j + 1] = px[i + 1] * k + lo;
    out[j + 2] = px[i + 2] * k + lo;
  }
}

async function detect(bitmap: ImageBitmap): Promise<Roi | null> {
  const { width: w, height: h } = bitmap;
  const s = DET / Math.max(w, h);
  const ox = (DET - w * s) / 2, oy = (DET - h * s) / 2;
  detCtx.fillStyle = '#000';
  detCtx.fillRect(0, 0, DET, DET);
  detCtx.drawImage(bitmap, ox, oy, w * s, h * s);
  toTensor(detCtx, DET, detInput, -1, 1);
  const out = await detector!.run({ input: new ort.Tensor('float32', detInput, [1, DET, DET, 3]) });
  const faces = decodeDetections(out.regressors.data as Float32Array, out.classificators.data as Float32Array, 0.5);
  if (!faces.length) return null;
  const f = faces[0];
  const px = (x: number, y: number): [number, number] => [(x * DET - ox) / s, (y * DET - oy) / s];
  const [cx, cy] = px(f.cx, f.cy);
  return roiFromDetection({ cx, cy, w: (f.w * DET) / s, h: (f.h * DET) / s }, px(...f.keypoints[0]), px(...f.keypoints[1]), 1.5);
}

/** Runs the landmark network on `lmInput` into `into` (crop px). Returns the presence logit. */
async function infer(into: Float32Array): Promise<number> {
  const out = await landmarker!.run({ input: new ort.Tensor('float32', lmInput, [1, LM, LM, 3]) });
  let logit: number;
  if (v2) {
    into.set(out.Identity.data as Float32Array);
    return (out.Identity_1.data as Float32Array)[0];
  }
  // crop pixels: the mesh (x, y, z), refined in place where the attention model refines it, then the irises
  if (refinements) {
    into.set(out.output_mesh_identity.data as Float32Array);
    logit = (out.conv_faceflag.data as Float32Array)[0];
    let next = 468;
    for (const [name, ref] of Object.entries(refinements)) {
      const pts = out[name].data as Float32Array;
      if (ref.refines) {
        ref.refines.forEach((i, k) => { into[i * 3] = pts[k * 2]; into[i * 3 + 1] = pts[k * 2 + 1]; });
      } else {
        // new points (an iris): depth from the eye around it
        const z = ref.eye!.reduce((s, i) => s + into[i * 3 + 2], 0) / ref.eye!.length;
        for (let k = 0; k < ref.points; k++, next++) into.set([pts[k * 2], pts[k * 2 + 1], z], next * 3);
      }
    }
  } else {
    into.set(out.conv2d_21.data as Float32Array);
    logit = (out.conv2d_31.data as Float32Array)[0];
  }
  return logit;
}

/**
 * The landmark network on the ROI's crop: landmarks in image px, presence, inference time.
 * `way`: the crop as it is, mirrored (each landmark from its twin's reading, flipped back), or both, averaged.
 */
async function landmarks(bitmap: ImageBitmap, r: Roi, way: 'direct' | 'mirrored' | 'both' = 'direct') {
  const [a, b, c, d, e, f] = cropToImage(r, LM);
  // image → crop is the inverse of crop → image
  const det2 = a * d - b * c;
  const ia = d / det2, ib = -b / det2, ic = -c / det2, id = a / det2;
  cropCtx.setTransform(ia, ib, ic, id, -(ia * e + ic * f), -(ib * e + id * f));
  cropCtx.fillStyle = '#000';
  cropCtx.fillRect(-1e4, -1e4, 2e4, 2e4);
  cropCtx.drawImage(bitmap, 0, 0);
  cropCtx.setTransform(1, 0, 0, 1, 0, 0);
  toTensor(cropCtx, LM, lmInput, 0, 1);
  const t0 = performance.now();
  let logit: number;
  if (!twins || way === 'direct') logit = await infer(raw);
  else {
    const direct = way === 'both' ? await infer(raw) : 0;
    flipX(lmInput, LM);
    logit = await infer(mirroredRaw);
    if (way === 'both') logit = 0.5 * (logit + direct);
    unflip(raw, mirroredRaw, twins, LM, way === 'both' ? 0.5 : 1);
  }
  const inferMs = performance.now() - t0;
  const presence = 1 / (1 + Math.exp(-logit));
  const n = refinements || v2 ? LANDMARKS : 468;
  const lm = new Float32Array(n * 3);
  const zs = r.size / LM;
  for (let i = 0; i < n; i++) {
    const x = raw[i * 3], y = raw[i * 3 + 1];
    lm[i * 3] = a * x + c * y + e;
    lm[i * 3 + 1] = b * x + d * y + f;
    lm[i * 3 + 2] = raw[i * 3 + 2] * zs;
  }
  return { lm, presence, inferMs };
}

const bsInput = new Float32Array(146 * 2);
/** The blendshape network's 52 scores for 478 landmarks (image px), or null without the network (or with fewer points). */
async function scoresOf(lm: Float32Array): Promise<Float32Array | null> {
  if (!blendshaper || lm.length < LANDMARKS * 3) return null;
  // the network normalises the points itself (centre and scale), so image pixels will do
  blendshapePoints.forEach((i, k) => { bsInput[k * 2] = lm[i * 3]; bsInput[k * 2 + 1] = lm[i * 3 + 1]; });
  const out = await blendshaper.run({ input: new ort.Tensor('float32', bsInput, [1, blendshapePoints.length, 2]) });
  const scores = Float32Array.from(Object.values(out)[0].data as Float32Array);
  return scores.every(Number.isFinite) ? scores : null;
}

self.onmessage = async (ev: MessageEvent) => {
  const msg = ev.data;
  try {
    if (msg.type === 'init') {
      ort.env.wasm.wasmPaths = `${msg.base}generated/ort/`;
      // two threads help the 192×192 network (see track.landmarks_1thread_ms in the benchmarks);
      // threads need cross-origin isolation, so one without it
      ort.env.wasm.numThreads = msg.threads ?? (self.crossOriginIsolated ? Math.min(2, navigator.hardwareConcurrency || 1) : 1);
      const opts: ort.InferenceSession.SessionOptions = { executionProviders: ['wasm'], graphOptimizationLevel: 'all' };
      // the attention model (refined lips and eyes, irises) unless asked for v2 or the plain mesh model
      const model = msg.model === 'mesh' ? 'face_landmark' : msg.model === 'v2' ? 'face_landmarks_detector' : 'face_landmark_with_attention';
      v2 = msg.model === 'v2';
      LM = v2 ? 256 : 192;
      crop = new OffscreenCanvas(LM, LM);
      cropCtx = crop.getContext('2d', { willReadFrequently: true })!;
      lmInput = new Float32Array(LM * LM * 3);
      const models = `${msg.base}generated/models/`;
      [detector, landmarker, blendshaper] = await Promise.all([
        ort.InferenceSession.create(`${models}face_detection_short_range.onnx`, opts),
        ort.InferenceSession.create(`${models}${model}.onnx`, opts),
        msg.blendshapes ? ort.InferenceSession.create(`${models}face_blendshapes.onnx`, opts) : null,
      ]);
      mirror = msg.mirror ?? 'off';
      twins = msg.twins ?? null;
      refinements = model === 'face_landmark_with_attention' ? (await (await fetch(`${models}${model}.json`)).json()).refinements : null;
      const meta = msg.blendshapes ? await (await fetch(`${models}face_blendshapes.json`)).json() : { points: [], labels: [] };
      blendshapePoints = meta.points;
      self.postMessage({ type: 'ready', threads: ort.env.wasm.numThreads, labels: meta.labels });
    } else if (msg.type === 'probe') {
      const bitmap: ImageBitmap = msg.bitmap;
      const r: Roi | null = msg.roi ?? (await detect(bitmap));
      const result = r ? await landmarks(bitmap, r, mirror === 'off' || msg.direct ? 'direct' : 'both') : null;
      bitmap.close();
      const found = accepted(result);
      (self as unknown as Worker).postMessage({ type: 'probe', id: msg.id, found, landmarks: found ? result.lm : null, roi: found ? roiFromLandmarks(result.lm, 1.5) : null }, found ? [result.lm.buffer] : []);
    } else if (msg.type === 'reset') {
      roi = null;
      alternate.reset();
    } else if (msg.type === 'frame') {
      const bitmap: ImageBitmap = msg.bitmap;
      const t0 = performance.now();
      let detected = false;
      if (!roi) { roi = await detect(bitmap); detected = true; }
      let result = null;
      let way: 'direct' | 'mirrored' | 'both' = 'direct';
      if (roi) {
        way = mirror === 'alternate' ? (alternate.next(msg.time) ? 'mirrored' : 'direct') : mirror === 'both' ? 'both' : 'direct';
        result = await landmarks(bitmap, roi, way);
        if (result.presence < 0.5) {
          // lost: one fresh detection this frame before giving up
          if (!detected) { roi = await detect(bitmap); detected = true; way = way === 'both' ? 'both' : 'direct'; result = roi ? await landmarks(bitmap, roi, way) : null; }
          if (!result || result.presence < 0.5) { roi = null; }
        }
      }
      const ok = accepted(result) ? result : null, found = ok !== null;
      if (mirror === 'alternate') { if (ok && !detected) alternate.push(ok.lm, way === 'mirrored'); else alternate.reset(); }
      // the blendshape network reads the landmarks the fit gets (averaged across the two ways of reading)
      const ts = performance.now();
      const scores = ok ? await scoresOf(ok.lm) : null;
      const scoresMs = performance.now() - ts;
      const usedRoi = roi;
      roi = ok ? roiFromLandmarks(ok.lm, 1.5) : null;
      const w = bitmap.width, h = bitmap.height;
      bitmap.close();
      const reply = { type: 'result', id: msg.id, time: msg.time, found, presence: result?.presence ?? 0, width: w, height: h,
        landmarks: ok?.lm ?? null, scores, roi: usedRoi, timings: { stepMs: performance.now() - t0, inferMs: result?.inferMs ?? 0, scoresMs, detected } };
      (self as unknown as Worker).postMessage(reply, ok ? [ok.lm.buffer] : []);
    }
  } catch (e) {
    self.postMessage({ type: 'error', message: (e as Error).message ?? String(e), id: msg.id });
  }
};
