/**
 * Decoding MediaPipe's short-range face detector (BlazeFace, 128×128): 896 SSD anchors (strides
 * 8 and 16), box + 6 keypoints per anchor, sigmoid scores, weighted non-maximum suppression.
 *
 * @example
 * const faces = decodeDetections(regressors, scores, 0.5);
 * faces[0].keypoints[0]; // the subject's right eye, in 0..1 input coordinates
 */
export interface Detection {
  score: number;
  /** Box center and size, 0..1 of the detector input. */
  cx: number; cy: number; w: number; h: number;
  /** right eye, left eye, nose tip, mouth, right ear, left ear (0..1). */
  keypoints: [number, number][];
}

let anchors: Float32Array | null = null;
/** Anchor centers (x, y) in 0..1: a 16×16 grid ×2 then an 8×8 grid ×6. */
export function blazefaceAnchors(): Float32Array {
  if (anchors) return anchors;
  const out: number[] = [];
  for (const [grid, per] of [[16, 2], [8, 6]]) {
    for (let y = 0; y < grid; y++) for (let x = 0; x < grid; x++) for (let k = 0; k < per; k++) out.push((x + 0.5) / grid, (y + 0.5) / grid);
  }
  return (anchors = Float32Array.from(out));
}

const sigmoid = (x: number) => 1 / (1 + Math.exp(-Math.max(-100, Math.min(100, x))));

export function decodeDetections(reg: Float32Array, cls: Float32Array, threshold = 0.5, size = 128): Detection[] {
  const A = blazefaceAnchors();
  const cands: Detection[] = [];
  for (let i = 0; i < 896; i++) {
    const score = sigmoid(cls[i]);
    if (score < threshold) continue;
    const r = i * 16, ax = A[i * 2], ay = A[i * 2 + 1];
    const kp: [number, number][] = [];
    for (let k = 0; k < 6; k++) kp.push([reg[r + 4 + k * 2] / size + ax, reg[r + 5 + k * 2] / size + ay]);
    cands.push({ score, cx: reg[r] / size + ax, cy: reg[r + 1] / size + ay, w: reg[r + 2] / size, h: reg[r + 3] / size, keypoints: kp });
  }
  cands.sort((a, b) => b.score - a.score);
  // weighted NMS: average the overlapping candidates by score
  const out: Detection[] = [];
  const used = new Uint8Array(cands.length);
  const iou = (a: Detection, b: Detection) => {
    const x0 = Math.max(a.cx - a.w / 2, b.cx - b.w / 2), x1 = Math.min(a.cx + a.w / 2, b.cx + b.w / 2);
    const y0 = Math.max(a.cy - a.h / 2, b.cy - b.h / 2), y1 = Math.min(a.cy + a.h / 2, b.cy + b.h / 2);
    const inter = Math.max(0, x1 - x0) * Math.max(0, y1 - y0);
    return inter / (a.w * a.h + b.w * b.h - inter || 1);
  };
  for (let i = 0; i < cands.length; i++) {
    if (used[i]) continue;
    const group = [cands[i]];
    for (let j = i + 1; j < cands.length; j++) if (!used[j] && iou(cands[i], cands[j]) > 0.3) { used[j] = 1; group.push(cands[j]); }
    const total = group.reduce((s, d) => s + d.score, 0);
    const avg = (f: (d: Detection) => number) => group.reduce((s, d) => s + f(d) * d.score, 0) / total;
    out.push({
      score: cands[i].score, cx: avg((d) => d.cx), cy: avg((d) => d.cy), w: avg((d) => d.w), h: avg((d) => d.h),
      keypoints: cands[i].keypoints.map((_, k) => [avg((d) => d.keypoints[k][0]), avg((d) => d.keypoints[k][1])] as [number, number]),
    });
  }
  return out;
}
