/**
 * Sculpts the 52 ARKit targets on MediaPipe's canonical face the way a rigger would: region masks
 * and soft handles (harmonic interpolation on the mesh), jawOpen as a rotation about the jaw hinge
 * baked into in-betweens so the chin travels on an arc (the hybrid rig of survey §3.2), lids that
 * close onto the lower-lid line riding over the eyeball, eyeballs that rotate for eyeLook*, and
 * Right targets made as exact mirrors of the Left ones (Left = the subject's own left, x > 0).
 *
 * @example
 * const face = sculptDefaultFace(canonicalFaceFromPackage(loaderJs, packedData));
 * face.targets.length === 52;
 */
import { ARKIT_NAMES, type ArkitName } from '../arkit';
import type { CanonicalFace } from '../canonical-face';
import * as L from './landmarks';
import {
  adjacency, centroid, distanceXY, falloff, harmonic, insideXY, len, lerp3, mirrorDelta, mirrorTwins, rotateAbout, smoothstep,
  sub, vertexNormals, vget, type Vec3,
} from './mesh-tools';
import { buildParts, Part, type EyeSocket, type PartsMesh } from './parts';

export interface TargetShape { knot: number; face: Float32Array; parts: Float32Array }
export interface SculptedTarget { name: ArkitName; shapes: TargetShape[] }
export interface DefaultFace {
  face: { positions: Float32Array; uvs: Float32Array; colors: Float32Array; indices: Uint32Array };
  parts: { positions: Float32Array; colors: Float32Array; indices: Uint32Array; part: Uint8Array };
  targets: SculptedTarget[];
  /** The jaw hinge (rotation axis along x through this point), cm. */
  hinge: Vec3;
  eyes: { left: EyeSocket; right: EyeSocket };
}

/** Maximum jaw rotation at jawOpen = 1 (radians). */
export const JAW_ANGLE = (24 * Math.PI) / 180;
export const JAW_KNOTS = [0.25, 0.5, 0.75, 1];
export const BLINK_KNOTS = [0.25, 0.5, 0.75, 1];

/** Triangles spanning a hole (all three corners on one contour): the eye openings and the mouth. */
function openHoles(indices: Uint32Array): Uint32Array {
  const holes = [
    new Set([...L.LIPS_INNER_UPPER, ...L.LIPS_INNER_LOWER]),
    new Set([...L.LEFT_EYE_UPPER, ...L.LEFT_EYE_LOWER]),
    new Set([...L.RIGHT_EYE_UPPER, ...L.RIGHT_EYE_LOWER]),
  ];
  const out: number[] = [];
  for (let t = 0; t < indices.length; t += 3) {
    const tri = [indices[t], indices[t + 1], indices[t + 2]];
    if (holes.some((h) => tri.every((v) => h.has(v)))) continue;
    out.push(...tri);
  }
  return Uint32Array.from(out);
}

/** Places an eyeball behind an eye opening: as far forward as it can sit without poking through the lids. */
function fitEyeSocket(p: Float32Array, contour: number[]): EyeSocket {
  const c = centroid(p, contour);
  let best: EyeSocket = { center: [c[0], c[1], c[2] - 1.2], radius: 1.1 };
  let bestFront = -Infinity;
  for (let dz = 0.4; dz < 2.5; dz += 0.01) {
    const center: Vec3 = [c[0], c[1] - 0.05, c[2] - dz];
    const r = Math.min(...contour.map((i) => len(sub(vget(p, i), center)))) - 0.06;
    if (r < 1.0 || r > 1.35) continue;
    const front = center[2] + r;
    if (front > bestFront) { bestFront = front; best = { center, radius: r }; }
  }
  return best;
}

export function sculptDefaultFace(canon: CanonicalFace): DefaultFace {
  const P = canon.positions;
  const n = P.length / 3;
  const indices = openHoles(canon.indices);
  const mesh = { positions: P, indices };
  const adj = adjacency(mesh);
  const normals = vertexNormals(P, indices);
  const twin = mirrorTwins(P);
  const pos = (i: number) => vget(P, i);

  // --- eye sockets and inner parts
  const left = fitEyeSocket(P, [...L.LEFT_EYE_UPPER, ...L.LEFT_EYE_LOWER]);
  const right: EyeSocket = { center: [-left.center[0], left.center[1], left.center[2]], radius: left.radius };
  const mouthCenter = centroid(P, [...L.LIPS_INNER_UPPER, ...L.LIPS_INNER_LOWER]);
  mouthCenter[2] = pos(13)[2] - 0.6;
  const mouthWidth = pos(308)[0];
  const parts: PartsMesh = buildParts({ left, right }, { center: mouthCenter, width: mouthWidth });
  const Q = Float32Array.from(parts.positions);
  const m = Q.length / 3;
  const ptwin = mirrorTwins(Q, 1e-3);
  const qpos = (i: number) => vget(Q, i);

  // --- the jaw's weight field: 1 on the lower lip and jaw line, 0 on the upper face
  const fixed = new Map<number, number[]>();
  for (const i of L.LIPS_INNER_LOWER.slice(1, -1)) fixed.set(i, [1]);
  for (const i of L.JAW_LINE) fixed.set(i, [1]);
  for (const i of L.LIPS_INNER_UPPER.slice(1, -1)) fixed.set(i, [0]);
  for (const i of L.UPPER_OVAL) fixed.set(i, [0]);
  for (let i = 0; i < n; i++) if (P[i * 3 + 1] > -1.6) fixed.set(i, [0]);
  const jaw = harmonic(adj, fixed, 1, 3000);
  const partJaw = new Float32Array(m);
  for (let i = 0; i < m; i++) {
    const part = parts.part[i];
    partJaw[i] = part === Part.LowerTeeth || part === Part.Tongue ? 1 : part === Part.Cavity ? smoothstep(mouthCenter[1] + 0.4, mouthCenter[1] - 0.8, Q[i * 3 + 1]) : 0;
  }
  const hinge: Vec3 = [0, 0.5, -5.0];

  // --- region masks
  const band = (outer: number[], inner: number[]) => [...outer.map(pos), ...inner.slice().reverse().map(pos)];
  const upperBand = band(L.LIPS_OUTER_UPPER, L.LIPS_INNER_UPPER);
  const lowerBand = band(L.LIPS_OUTER_LOWER, L.LIPS_INNER_LOWER);
  const soft = (poly: Vec3[], radius: number) => (i: number) => {
    const [x, y] = pos(i);
    return insideXY(x, y, poly) ? 1 : falloff(distanceXY(x, y, poly) / radius);
  };
  const upperLipIn = soft(upperBand, 0.45), lowerLipIn = soft(lowerBand, 0.45);
  const upperLip = (i: number) => upperLipIn(i) * (1 - jaw[i]);
  const lowerLip = (i: number) => lowerLipIn(i) * jaw[i];
  const mouthPoly = [...L.LIPS_OUTER_UPPER.map(pos), ...L.LIPS_OUTER_LOWER.slice(1, -1).reverse().map(pos)];
  const mouthArea = soft(mouthPoly, 1.6);
  const radial = (c: Vec3, r: Vec3) => (i: number) => {
    const p = pos(i);
    return falloff(Math.hypot((p[0] - c[0]) / r[0], (p[1] - c[1]) / r[1], (p[2] - c[2]) / r[2]));
  };
  const sideL = (i: number) => smoothstep(-0.5, 0.5, P[i * 3]);
  const taper = (i: number) => Math.max(0, 1 - (P[i * 3] / (mouthWidth * 1.1)) ** 4);

  const F = () => new Float32Array(n * 3);
  const Pz = () => new Float32Array(m * 3);
  /** A delta field from a per-vertex function. */
  const field = (f: (i: number) => Vec3 | null) => {
    const d = F();
    for (let i = 0; i < n; i++) {
      const v = f(i);
      if (v) { d[i * 3] = v[0]; d[i * 3 + 1] = v[1]; d[i * 3 + 2] = v[2]; }
    }
    return d;
  };
  const mul = (v: Vec3, s: number): Vec3 | null => (s === 0 ? null : [v[0] * s, v[1] * s, v[2] * s]);
  const sum = (...ds: Float32Array[]) => { const o = new Float32Array(ds[0].length); for (const d of ds) for (let k = 0; k < o.length; k++) o[k] += d[k]; return o; };
  /** Soft handles: move `handles` by their displacements; vertices farther than `radius` from `center` stay put. */
  const handles = (hs: Map<number, Vec3>, center: Vec3, radius: number, pinned: number[] = []) => {
    const fx = new Map<number, number[]>();
    for (let i = 0; i < n; i++) if (len(sub(pos(i), center)) > radius) fx.set(i, [0, 0, 0]);
    for (const i of pinned) fx.set(i, [0, 0, 0]);
    for (const [i, d] of hs) fx.set(i, d);
    return harmonic(adj, fx, 3, 1500);
  };

  // --- jaw
  const jawShape = (k: number) => {
    const face = field((i) => (jaw[i] > 0 ? sub(rotateAbout(pos(i), hinge, [1, 0, 0], JAW_ANGLE * k * jaw[i]), pos(i)) : null));
    const pd = Pz();
    for (let i = 0; i < m; i++) {
      if (partJaw[i] === 0) continue;
      const d = sub(rotateAbout(qpos(i), hinge, [1, 0, 0], JAW_ANGLE * k * partJaw[i]), qpos(i));
      pd.set(d, i * 3);
    }
    return { knot: k, face, parts: pd };
  };
  const jawTranslate = (d: Vec3) => {
    const pd = Pz();
    for (let i = 0; i < m; i++) if (partJaw[i]) pd.set([d[0] * partJaw[i], d[1] * partJaw[i], d[2] * partJaw[i]], i * 3);
    return { knot: 1, face: field((i) => mul(d, jaw[i])), parts: pd };
  };

  // --- eyes (left: x > 0)
  const eyeU = L.LEFT_EYE_UPPER, eyeLo = L.LEFT_EYE_LOWER;
  const eyeC = left.center;
  const meet = (k: number) => lerp3(pos(eyeU[k]), pos(eyeLo[k]), 0.82);
  const pushOut = (d: Float32Array, radius: number) => {
    // keep lid vertices outside the eyeball
    for (let i = 0; i < n; i++) {
      const p = pos(i);
      if (len(sub(p, eyeC)) > left.radius + 1.2 || p[2] < eyeC[2]) continue;
      const q: Vec3 = [p[0] + d[i * 3], p[1] + d[i * 3 + 1], p[2] + d[i * 3 + 2]];
      const v = sub(q, eyeC), l = len(v);
      if (l < radius) {
        const s = radius / l;
        d[i * 3] = eyeC[0] + v[0] * s - p[0];
        d[i * 3 + 1] = eyeC[1] + v[1] * s - p[1];
        d[i * 3 + 2] = eyeC[2] + v[2] * s - p[2];
      }
    }
    return d;
  };
  const browZero = [...L.LEFT_BROW_LOWER, ...L.LEFT_BROW_UPPER];
  const lid = (upperFrac: (k: number) => Vec3 | null, lowerFrac: (k: number) => Vec3 | null, radius = 2.6) => {
    const hs = new Map<number, Vec3>();
    for (let k = 1; k < eyeU.length - 1; k++) {
      const u = upperFrac(k), l = lowerFrac(k);
      if (u) hs.set(eyeU[k], u);
      if (l) hs.set(eyeLo[k], l);
    }
    return handles(hs, eyeC, radius, [eyeU[0], eyeU[eyeU.length - 1], ...browZero]);
  };
  const blinkShape = (s: number) => {
    const d = lid(
      (k) => sub(lerp3(pos(eyeU[k]), meet(k), s), pos(eyeU[k])),
      (k) => sub(lerp3(pos(eyeLo[k]), meet(k), s), pos(eyeLo[k])),
    );
    return { knot: s, face: pushOut(d, left.radius + 0.07), parts: Pz() };
  };
  const gap = (k: number) => sub(pos(eyeLo[k]), pos(eyeU[k]));
  const eyeRotate = (axis: Vec3, angle: number) => {
    const pd = Pz();
    for (let i = 0; i < m; i++) {
      if (parts.part[i] !== Part.EyeLeft) continue;
      pd.set(sub(rotateAbout(qpos(i), left.center, axis, angle), qpos(i)), i * 3);
    }
    return pd;
  };
  const lidFollow = (s: number) => lid((k) => [gap(k)[0] * s, gap(k)[1] * s, gap(k)[2] * s], () => null);

  // --- brows
  const browPoly = [...L.LEFT_BROW_UPPER.map(pos), ...L.LEFT_BROW_LOWER.slice().reverse().map(pos)];
  const aboveEye = (i: number) => smoothstep(pos(386)[1] + 0.2, pos(386)[1] + 1.0, P[i * 3 + 1]);
  const browArea = (i: number) => {
    const [x, y] = pos(i);
    return (insideXY(x, y, browPoly) ? 1 : falloff(distanceXY(x, y, browPoly) / 1.6)) * aboveEye(i);
  };
  const browInner = pos(285), browOuter = pos(300);

  const targets = new Map<ArkitName, TargetShape[]>();
  const one = (face: Float32Array, partsDelta = Pz()) => [{ knot: 1, face, parts: partsDelta }];
  const corner = L.LEFT_MOUTH_CORNER;
  const cornerHandles = (d: Vec3, inner = 0.85) => new Map<number, Vec3>([[corner, d], [308, [d[0] * inner, d[1] * inner, d[2] * inner]]]);
  const cornerZero = [...L.LIPS_INNER_UPPER.slice(0, 5), ...L.LIPS_INNER_LOWER.slice(0, 5), ...L.LIPS_OUTER_UPPER.slice(0, 5), ...L.LIPS_OUTER_LOWER.slice(0, 5)];

  // eyes
  targets.set('eyeBlinkLeft', BLINK_KNOTS.map(blinkShape));
  targets.set('eyeSquintLeft', one(sum(
    lid(() => null, (k) => { const g = gap(k); return [-g[0] * 0.3, -g[1] * 0.32, -g[2] * 0.3]; }),
    field((i) => mul([0, 0.18, 0.05], radial([3.4, 0.9, 4.0], [1.8, 1.1, 3])(i))),
  )));
  targets.set('eyeWideLeft', one(lid((k) => [0, 0.33 * Math.sin((Math.PI * k) / (eyeU.length - 1)), 0.04], (k) => [0, -0.08 * Math.sin((Math.PI * k) / (eyeLo.length - 1)), 0])));
  targets.set('eyeLookUpLeft', one(lid((k) => [0, 0.12 * Math.sin((Math.PI * k) / 8), 0], () => null), eyeRotate([1, 0, 0], -0.38)));
  targets.set('eyeLookDownLeft', one(pushOut(lidFollow(0.3), left.radius + 0.07), eyeRotate([1, 0, 0], 0.38)));
  targets.set('eyeLookInLeft', one(F(), eyeRotate([0, 1, 0], -0.5)));
  targets.set('eyeLookOutLeft', one(F(), eyeRotate([0, 1, 0], 0.5)));

  // jaw
  targets.set('jawOpen', JAW_KNOTS.map(jawShape));
  targets.set('jawForward', [jawTranslate([0, 0, 0.55])]);
  targets.set('jawLeft', [jawTranslate([0.65, 0, 0])]);

  // mouth
  const jawFull = jawShape(1).face;
  targets.set('mouthClose', one(field((i) => { const s = lowerLip(i) * taper(i) ** 2; return s ? [-jawFull[i * 3] * s, -jawFull[i * 3 + 1] * s, -jawFull[i * 3 + 2] * s] : null; })));
  targets.set('mouthFunnel', one(field((i) => {
    const u = upperLip(i), l = lowerLip(i), a = mouthArea(i);
    if (!u && !l && !a) return null;
    const x = P[i * 3], t = taper(i);
    return [-0.22 * x * a, (0.32 * u - 0.38 * l) * t, 0.45 * a * t + 0.1 * (u + l)];
  })));
  targets.set('mouthPucker', one(field((i) => {
    const a = mouthArea(i), u = upperLip(i), l = lowerLip(i);
    if (!a) return null;
    const x = P[i * 3];
    return [-0.38 * x * a, -0.06 * u + 0.1 * l, 0.65 * a * taper(i) + 0.1 * (u + l)];
  })));
  targets.set('mouthLeft', one(field((i) => mul([0.75, 0, -0.08], soft(mouthPoly, 2.4)(i) * (1 - 0.4 * aboveEye(i))))));
  targets.set('mouthSmileLeft', one(sum(
    handles(cornerHandles([0.62, 0.85, -0.45]), pos(corner), 3.8, cornerZero),
    field((i) => mul([0.08, 0.4, 0.3], radial([3.5, -2.3, 4.2], [1.9, 1.5, 3])(i))),
  )));
  targets.set('mouthFrownLeft', one(handles(cornerHandles([0.15, -0.8, -0.05]), pos(corner), 3.4, cornerZero)));
  targets.set('mouthDimpleLeft', one(handles(cornerHandles([0.4, 0.05, -0.6]), pos(corner), 3.0, cornerZero)));
  targets.set('mouthStretchLeft', one(sum(
    handles(cornerHandles([0.7, -0.4, -0.25]), pos(corner), 3.6, cornerZero),
    field((i) => mul([0.05, -0.18, 0], lowerLip(i) * sideL(i))),
  )));
  const outerLower = new Set(L.LIPS_OUTER_LOWER), outerUpper = new Set(L.LIPS_OUTER_UPPER);
  targets.set('mouthRollLower', one(field((i) => {
    const l = lowerLipIn(i) * jaw[i] * taper(i);
    if (!l) return null;
    const o = outerLower.has(i) ? 1 : 0.6;
    return [0, 0.32 * l * o, -0.45 * l * o];
  })));
  targets.set('mouthRollUpper', one(field((i) => {
    const u = upperLipIn(i) * (1 - jaw[i]) * taper(i);
    if (!u) return null;
    const o = outerUpper.has(i) ? 1 : 0.6;
    return [0, -0.3 * u * o, -0.42 * u * o];
  })));
  targets.set('mouthShrugLower', one(field((i) => {
    const l = lowerLip(i) * taper(i), c = radial([0, -7.3, 4.9], [2.6, 1.9, 3])(i);
    return l || c ? [0, 0.3 * l + 0.35 * c, 0.18 * l + 0.12 * c] : null;
  })));
  targets.set('mouthShrugUpper', one(field((i) => mul([0, 0.26, 0.12], upperLip(i) * taper(i)))));
  targets.set('mouthPressLeft', one(field((i) => {
    const u = upperLip(i), l = lowerLip(i), s = sideL(i);
    return u || l ? [0, (-0.12 * u + 0.16 * l) * s, -0.14 * (u + l) * s] : null;
  })));
  targets.set('mouthLowerDownLeft', one(field((i) => mul([0.03, -0.48, 0.06], lowerLip(i) * sideL(i) * taper(i)))));
  targets.set('mouthUpperUpLeft', one(field((i) => {
    const u = upperLip(i) * sideL(i) * taper(i), nl = radial([1.6, -2.6, 5.0], [1.0, 0.9, 3])(i);
    return u || nl ? [0, 0.45 * u + 0.15 * nl, 0.05 * u] : null;
  })));

  // brows
  targets.set('browDownLeft', one(field((i) => {
    const b = browArea(i);
    if (!b) return null;
    const inner = smoothstep(browOuter[0], browInner[0], P[i * 3]);
    return [-0.2 * inner * b, -0.62 * b, 0.12 * b];
  })));
  targets.set('browOuterUpLeft', one(field((i) => mul([0, 0.78, -0.02], browArea(i) * smoothstep(browInner[0] + 0.8, browOuter[0], P[i * 3])))));
  const browInnerUp = field((i) => {
    const x = Math.abs(P[i * 3]);
    const b = browArea(i) > 0 ? browArea(i) : browArea(twin[i]);
    const w = b * smoothstep(browOuter[0] - 0.8, browInner[0], x) + radial([0, 5.0, 5.0], [1.6, 1.6, 4])(i) * 0.5;
    return w ? [0, 0.8 * w, 0] : null;
  });
  targets.set('browInnerUp', one(browInnerUp));

  // cheeks and nose
  targets.set('cheekPuff', one(field((i) => {
    const x = P[i * 3];
    const c = radial([Math.sign(x || 1) * 4.6, -3.2, 3.2], [2.9, 2.9, 5])(i) * (1 - Math.max(upperLipIn(i), lowerLipIn(i)) * 0.85);
    if (!c) return null;
    const nn = vget(normals, i);
    return [nn[0] * 1.0 * c + Math.sign(x) * 0.35 * c, nn[1] * 1.0 * c, nn[2] * 1.0 * c];
  })));
  targets.set('cheekSquintLeft', one(sum(
    field((i) => mul([0.03, 0.45, 0.16], radial([3.6, 0.2, 4.0], [2.0, 1.4, 3])(i))),
    lid(() => null, (k) => { const g = gap(k); return [-g[0] * 0.15, -g[1] * 0.15, -g[2] * 0.15]; }),
  )));
  targets.set('noseSneerLeft', one(field((i) => {
    const w = radial(pos(327), [1.0, 1.1, 3])(i), s = radial([1.5, 0.6, 5.0], [1.0, 1.6, 3])(i), lipN = radial([1.0, -2.7, 5.4], [1.0, 0.6, 3])(i) * (1 - jaw[i]);
    const b = radial(pos(285), [1.2, 1.0, 3])(i);
    return w || s || lipN || b ? [0.06 * w, 0.5 * w + 0.3 * s + 0.2 * lipN - 0.18 * b, -0.08 * w] : null;
  })));

  // tongue
  const tongue = Pz();
  for (let i = 0; i < m; i++) if (parts.part[i] === Part.Tongue) {
    const q = qpos(i);
    const front = smoothstep(mouthCenter[2] - 3.3, mouthCenter[2] - 0.1, q[2]);
    tongue.set([0, 0.55 + 0.1 * front, 2.4 + 0.4 * front], i * 3);
  }
  const jawBit = jawShape(0.2);
  const tongueFace = field((i) => mul([0, -0.35, 0.1], lowerLip(i) * taper(i)));
  for (let k = 0; k < tongueFace.length; k++) tongueFace[k] += jawBit.face[k];
  for (let k = 0; k < tongue.length; k++) tongue[k] += jawBit.parts[k];
  targets.set('tongueOut', one(tongueFace, tongue));

  // --- mirrors: every *Left has its exact *Right
  for (const name of ARKIT_NAMES) {
    if (!name.endsWith('Right')) continue;
    const src = targets.get(name.replace(/Right$/, 'Left') as ArkitName);
    if (!src) throw new Error(`no Left target to mirror for ${name}`);
    targets.set(name, src.map((s) => ({ knot: s.knot, face: mirrorDelta(s.face, twin), parts: mirrorDelta(s.parts, ptwin) })));
  }
  const missing = ARKIT_NAMES.filter((k) => !targets.has(k));
  if (missing.length) throw new Error(`unsculpted targets: ${missing.join(', ')}`);

  // --- vertex colours: skin 1, lips and brows tinted
  const colors = new Float32Array(n * 3);
  for (let i = 0; i < n; i++) {
    const lip = Math.max(upperLipIn(i) * (1 - jaw[i]), lowerLipIn(i) * jaw[i], insideXY(P[i * 3], P[i * 3 + 1], upperBand) || insideXY(P[i * 3], P[i * 3 + 1], lowerBand) ? 1 : 0);
    const [x, y] = pos(i);
    const bp = x >= 0 ? browPoly : browPoly.map((p) => [-p[0], p[1], p[2]] as Vec3);
    const brow = insideXY(x, y, bp) ? 1 : falloff(distanceXY(x, y, bp) / 0.35);
    const c: Vec3 = [1, 1, 1];
    const lipC: Vec3 = [0.86, 0.55, 0.55], browC: Vec3 = [0.32, 0.22, 0.17];
    for (let k = 0; k < 3; k++) c[k] = c[k] * (1 - lip) + lipC[k] * lip;
    for (let k = 0; k < 3; k++) c[k] = c[k] * (1 - brow) + browC[k] * brow;
    colors.set(c, i * 3);
  }

  return {
    face: { positions: P, uvs: canon.uvs, colors, indices },
    parts: { positions: Q, colors: Float32Array.from(parts.colors), indices: Uint32Array.from(parts.indices), part: Uint8Array.from(parts.part) },
    targets: ARKIT_NAMES.map((name) => ({ name, shapes: targets.get(name)! })),
    hinge,
    eyes: { left, right },
  };
}
