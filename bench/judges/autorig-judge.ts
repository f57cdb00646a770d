/**
 * The auto-rig judge with truth (issue 19 §5–§6): a head whose artist targets are known (the Ready
 * Player Me avatar) is auto-rigged with its targets stripped, and every transferred target is
 * compared with the artist's over the face — beside the naive baseline (each head vertex copies
 * the nearest registered template vertex's delta) measured on the same rig. Functional checks:
 * the lids close and stay out of the eyeballs, the jaw opens about as far as the artist's, smiles
 * raise the corners, nothing behind the face moves. Then Li et al. 2010's personalisation from 20
 * poses of the artist rig at approximate weights, judged on the targets and on 10 held-out poses.
 *
 * @example
 * const j = judgeAutoRig(rig, artistDeltas(artistScene, rig.head));
 * j.transferMedian, j.naiveMedian, j.blinkGapFrac;
 */
import * as THREE from 'three';
import { Registration, type PersonaliseOptions } from '../../web/core';
import { registrationInput, toTemplateFrame, type AutoRig } from '../../web/rigging/auto-rig';
import type { HeadMesh } from '../../web/rigging/head-mesh';
import { bindDeltas, headMesh, sceneDeltas } from '../../web/rigging/head-mesh';
import { RigModel } from '../../web/rig/rig-model';
import { readTargets, shapeDelta, type EditTarget } from '../../web/edit/rig-targets';
import { personaliseFromExamples } from '../../web/edit/ops/personalise-from-examples';
import { personaliseRig } from '../../web/rigging/personalise-rig';
import { seededRandom } from '../../tests/support/random.mjs';
import { median } from '../../tests/support/stats.mjs';

/** MediaPipe vertices of the lip midlines (outer: a closed mouth's inner lips may share vertices) and the mouth corners. */
const LIPS = [0, 17] as const;
const CORNERS = { mouthSmileLeft: 291, mouthSmileRight: 61 } as const;

/** The artist's targets on the same head as a rig's, as scene-space displacements per head vertex (by target name). */
export function artistDeltas(artistScene: THREE.Object3D, like: HeadMesh): Map<string, Float32Array> {
  const names = like.primitives.map((p) => p.mesh.name);
  const meshes: THREE.Mesh[] = [];
  artistScene.traverse((o) => { if ((o as THREE.Mesh).isMesh && names.includes(o.name)) meshes.push(o as THREE.Mesh); });
  meshes.sort((a, b) => names.indexOf(a.name) - names.indexOf(b.name));
  const head = headMesh(artistScene, meshes);
  if (head.positions.length !== like.positions.length) throw new Error(`the artist's head has ${head.positions.length / 3} vertices, the rig's ${like.positions.length / 3}`);
  return sceneDeltas(head);
}

export interface TargetScore {
  name: string; transfer: number; naive: number; personalised?: number;
  /** The same errors after each target's best uniform scale (how much is amplitude, how much is shape). */
  transferScaled: number; naiveScaled: number;
}

export interface AutoRigJudge {
  /** Per target (the 52 with artist motion on the face): ‖Δ_auto − Δ_artist‖ / ‖Δ_artist‖ over the face. */
  targets: TargetScore[];
  transferMedian: number;
  naiveMedian: number;
  transferScaledMedian: number;
  naiveScaledMedian: number;
  /** Face vertices (those some artist target moves by 0.5% of the face's size). */
  faceVertices: number;
  /** Those vertices (head vertex indices): the personalisation is scored on the same. */
  face: number[];
  /** RMS distance of the registered template to the head, fraction of the face's size (recomputed, not the solver's figure). */
  fitRmsFrac: number;
  /** Lid gap at eyeBlink = 1 over the open gap (worse eye), and the artist's. */
  blinkGapFrac: number;
  artistBlinkGapFrac: number;
  /** Head vertices a blink carries into an eyeball (outside it at rest, inside at eyeBlink = 1; either eye). */
  lidInsideEye: number;
  /** Lip opening (upper to lower lip midline) at jawOpen = 1 over the artist's. */
  jawRatio: number;
  /** At jawOpen = mouthClose = 1, the share of jawOpen's lip opening left (0: the lips meet), and the artist's. */
  lipsLeftOpen: number;
  artistLipsLeftOpen: number;
  templateLipsLeftOpen: number;
  /** Lip opening at jawOpen = 1 over the face's size: the template's own, and the artist's on the head. */
  templateJawFrac: number;
  artistJawFrac: number;
  /** Each corner's rise along the face's up axis at its smile (fraction of the face's size), and the artist's. */
  smileLift: number[];
  artistSmileLift: number[];
  /** The most any target moves a vertex of the back of the head (behind the midpoint of the template's and the head's rearmost), fraction of the size. */
  backMoveFrac: number;
}

/** min over s of ‖s a − b‖² / ‖b‖², as a root. */
const scaledErr = (a: Float32Array, b: Float32Array, face: number[]) => {
  let ab = 0, aa = 0, bb = 0;
  for (const i of face) for (let c = 0; c < 3; c++) { ab += a[i * 3 + c] * b[i * 3 + c]; aa += a[i * 3 + c] ** 2; bb += b[i * 3 + c] ** 2; }
  return aa > 0 ? Math.sqrt(Math.max(0, 1 - (ab * ab) / (aa * bb))) : 1;
};
const norm2 = (d: Float32Array, face: number[]) => { let t = 0; for (const i of face) t += d[i * 3] ** 2 + d[i * 3 + 1] ** 2 + d[i * 3 + 2] ** 2; return t; };
const diff2 = (a: Float32Array, b: Float32Array, face: number[]) => { let t = 0; for (const i of face) for (let c = 0; c < 3; c++) t += (a[i * 3 + c] - b[i * 3 + c]) ** 2; return t; };

/** The head vertex nearest a scene-space point. */
function nearestVertex(head: HeadMesh, p: ArrayLike<number>, o = 0): number {
  let best = Infinity, at = 0;
  for (let i = 0; i < head.positions.length / 3; i++) {
    const d = (head.positions[i * 3] - p[o]) ** 2 + (head.positions[i * 3 + 1] - p[o + 1]) ** 2 + (head.positions[i * 3 + 2] - p[o + 2]) ** 2;
    if (d < best) { best = d; at = i; }
  }
  return at;
}
const at = (head: HeadMesh, d: Float32Array | null, i: number) => new THREE.Vector3(head.positions[i * 3] + (d ? d[i * 3] : 0), head.positions[i * 3 + 1] + (d ? d[i * 3 + 1] : 0), head.positions[i * 3 + 2] + (d ? d[i * 3 + 2] : 0));

/** The rig's head displacement for a target at weight 1 (its knot-1 shape). */
export function shapeOf(rig: AutoRig, name: string, deltas = rig.deltas): Float32Array | null {
  const k = rig.template.shapes.findIndex((s) => s.target === name && s.knot === 1);
  return k < 0 ? null : deltas[k];
}

export function judgeAutoRig(rig: AutoRig, artist: Map<string, Float32Array>): AutoRigJudge {
  const head = rig.head, n = head.positions.length / 3, size = rig.report.size;
  // the face: vertices some artist target moves noticeably
  const moved = new Float32Array(n);
  for (const d of artist.values()) for (let i = 0; i < n; i++) moved[i] = Math.max(moved[i], Math.hypot(d[i * 3], d[i * 3 + 1], d[i * 3 + 2]));
  const face: number[] = [];
  for (let i = 0; i < n; i++) if (moved[i] > 0.005 * size) face.push(i);
  const targets: TargetScore[] = [];
  for (const t of rig.template.targets) {
    const a = artist.get(t.name), d = shapeOf(rig, t.name), nv = shapeOf(rig, t.name, rig.naive);
    if (!a || !d) continue;
    const ref = norm2(a, face);
    if (ref < (0.01 * size) ** 2) continue; // the artist's target does not move the face (tongueOut)
    targets.push({
      name: t.name, transfer: Math.sqrt(diff2(d, a, face) / ref), naive: nv ? Math.sqrt(diff2(nv, a, face) / ref) : NaN,
      transferScaled: scaledErr(d, a, face), naiveScaled: nv ? scaledErr(nv, a, face) : NaN,
    });
  }
  // the registration's fit, measured afresh against the head's surface
  const reg = new Registration(rig.template.surface, { positions: head.positions, triangles: head.triangles }, { vertex: new Uint32Array(0), point: new Float32Array(0), weight: new Float32Array(0) });
  let fitRmsFrac: number;
  try {
    const dist = reg.distances(rig.registered, 0.2 * size);
    let t = 0, c = 0;
    for (const x of dist) if (Number.isFinite(x)) { t += x * x; c++; }
    fitRmsFrac = c ? Math.sqrt(t / c) / size : NaN;
  } finally { reg.free(); }
  // lids: over each eyeball's centre, the lowest head vertex above it and the highest below it
  // (the lid margins, in a column in front of the eye), open and at eyeBlink = 1
  const up = new THREE.Vector3(rig.sim.r[1], rig.sim.r[4], rig.sim.r[7]).normalize();
  const fwd = new THREE.Vector3(rig.sim.r[2], rig.sim.r[5], rig.sim.r[8]).normalize();
  const side = new THREE.Vector3().crossVectors(up, fwd);
  const margins = (e: AutoRig['eyes'][number]) => {
    const c = new THREE.Vector3(...e.center);
    let hi = -1, lo = -1, hiY = Infinity, loY = -Infinity;
    for (let i = 0; i < n; i++) {
      const q = at(head, null, i).sub(c);
      if (Math.abs(q.dot(side)) > 0.3 * e.radius || q.dot(fwd) < 0.3 * e.radius || q.length() > 1.6 * e.radius) continue;
      const y = q.dot(up);
      if (y > 0 && y < hiY) { hiY = y; hi = i; }
      if (y < 0 && y > loY) { loY = y; lo = i; }
    }
    return { hi, lo };
  };
  // the eye on the face's left (+side) closes with eyeBlinkLeft
  const eyeOf = (name: string) => rig.eyes.find((e) => (name.endsWith('Left') ? 1 : -1) * new THREE.Vector3(...e.center).sub(new THREE.Vector3(...rig.sim.t)).dot(side) > 0);
  const blink = (name: string, d: Float32Array | null | undefined) => {
    const e = eyeOf(name);
    if (!e || !d) return NaN;
    const { hi, lo } = margins(e);
    if (hi < 0 || lo < 0) return NaN;
    const g0 = at(head, null, hi).sub(at(head, null, lo)).dot(up), g1 = at(head, d, hi).sub(at(head, d, lo)).dot(up);
    return Math.max(0, g1) / g0;
  };
  const blinkGapFrac = Math.max(blink('eyeBlinkLeft', shapeOf(rig, 'eyeBlinkLeft')), blink('eyeBlinkRight', shapeOf(rig, 'eyeBlinkRight')));
  const artistBlinkGapFrac = Math.max(blink('eyeBlinkLeft', artist.get('eyeBlinkLeft')), blink('eyeBlinkRight', artist.get('eyeBlinkRight')));
  // vertices a blink carries into an eyeball that were outside it at rest
  let lidInsideEye = 0;
  for (const name of ['eyeBlinkLeft', 'eyeBlinkRight']) {
    const d = shapeOf(rig, name)!;
    for (let i = 0; i < n; i++) {
      if (!d[i * 3] && !d[i * 3 + 1] && !d[i * 3 + 2]) continue;
      const p0 = at(head, null, i), p1 = at(head, d, i);
      if (rig.eyes.some((e) => { const c = new THREE.Vector3(...e.center); return p1.distanceTo(c) < e.radius && p0.distanceTo(c) >= e.radius; })) lidInsideEye++;
    }
  }
  const vertexOf = (m: number) => nearestVertex(head, rig.registered, m * 3);
  const opening = (d: Float32Array | null) => at(head, d, vertexOf(LIPS[0])).distanceTo(at(head, d, vertexOf(LIPS[1])));
  const jawRatio = (opening(shapeOf(rig, 'jawOpen')) - opening(null)) / (opening(artist.get('jawOpen') ?? null) - opening(null));
  // jawOpen + mouthClose: how much of jawOpen's opening is left (0: the lips are back together)
  const sum = (a: Float32Array | null | undefined, b: Float32Array | null | undefined) => (a && b ? a.map((v, i) => v + b[i]) : null);
  const leftOpen = (jaw: Float32Array | null | undefined, close: Float32Array | null | undefined) => (opening(sum(jaw, close)) - opening(null)) / (opening(jaw ?? null) - opening(null));
  const lipsLeftOpen = leftOpen(shapeOf(rig, 'jawOpen'), shapeOf(rig, 'mouthClose'));
  const artistLipsLeftOpen = leftOpen(artist.get('jawOpen'), artist.get('mouthClose'));
  // the template's own jaw opening, as a fraction of its size, beside the artist's (of the head's)
  const tj = rig.template.shapes.find((x) => x.target === 'jawOpen' && x.knot === 1);
  const tpos = rig.template.surface.positions;
  const tOpen = (d: Float32Array | null) => Math.hypot(...[0, 1, 2].map((c) => tpos[LIPS[0] * 3 + c] + (d ? d[LIPS[0] * 3 + c] : 0) - tpos[LIPS[1] * 3 + c] - (d ? d[LIPS[1] * 3 + c] : 0)));
  const templateJawFrac = tj ? (tOpen(tj.face) - tOpen(null)) / (size / rig.sim.s) : NaN;
  const tc = rig.template.shapes.find((x) => x.target === 'mouthClose' && x.knot === 1);
  const templateLipsLeftOpen = tj && tc ? (tOpen(tj.face.map((v, i) => v + tc.face[i])) - tOpen(null)) / (tOpen(tj.face) - tOpen(null)) : NaN;
  const artistJawFrac = (opening(artist.get('jawOpen') ?? null) - opening(null)) / size;
  const lift = (d: Float32Array | null | undefined, v: number) => (d ? new THREE.Vector3(d[v * 3], d[v * 3 + 1], d[v * 3 + 2]).dot(up) / size : NaN);
  const corners = Object.entries(CORNERS).map(([name, m]) => ({ name, v: vertexOf(m) }));
  // the back of the head: behind the midpoint of the template's rearmost vertex and the head's (template frame, +z forward)
  const tp = rig.template.surface.positions;
  const depth = (i: number) => toTemplateFrame(rig.sim, head.positions, i * 3)[2];
  let tBack = Infinity, hBack = Infinity;
  for (let i = 2; i < tp.length; i += 3) tBack = Math.min(tBack, tp[i]);
  for (let i = 0; i < n; i++) hBack = Math.min(hBack, depth(i));
  let backMove = 0;
  for (let i = 0; i < n; i++) {
    if (depth(i) > (tBack + hBack) / 2) continue;
    for (const d of rig.deltas) backMove = Math.max(backMove, Math.hypot(d[i * 3], d[i * 3 + 1], d[i * 3 + 2]));
  }
  return {
    targets,
    transferMedian: median(targets.map((t) => t.transfer)),
    naiveMedian: median(targets.map((t) => t.naive)),
    transferScaledMedian: median(targets.map((t) => t.transferScaled)),
    naiveScaledMedian: median(targets.map((t) => t.naiveScaled)),
    faceVertices: face.length, face,
    fitRmsFrac,
    blinkGapFrac, artistBlinkGapFrac, lidInsideEye,
    jawRatio, templateJawFrac, artistJawFrac, lipsLeftOpen, artistLipsLeftOpen, templateLipsLeftOpen,
    smileLift: corners.map((c) => lift(shapeOf(rig, c.name), c.v)),
    artistSmileLift: corners.map((c) => lift(artist.get(c.name), c.v)),
    backMoveFrac: backMove / size,
  };
}

/**
 * Landmark error with landmarks held out: the registration is run again without every fifth
 * kept landmark, and the held-out ones' registered vertices are compared with where the network
 * put them (RMS, fraction of the face's size).
 */
export function heldOutLandmarkError(rig: AutoRig, points: Float32Array): number {
  // every fifth landmark the alignment keeps (they are offered in order) is left out of the registration
  let c = 0;
  const { sim, kept, head, landmarks } = registrationInput(rig.template, rig.head, points, () => c++ % 5 !== 2);
  const used = new Set(landmarks.vertex), held: number[] = [];
  kept.forEach((k, i) => { if (k && !used.has(i)) held.push(i); });
  const reg = new Registration(rig.template.surface, head, landmarks);
  try {
    while (!reg.done) reg.step();
    const x = reg.positions();
    let t = 0;
    for (const i of held) { const p = toTemplateFrame(sim, points, i * 3); t += (x[i * 3] - p[0]) ** 2 + (x[i * 3 + 1] - p[1]) ** 2 + (x[i * 3 + 2] - p[2]) ** 2; }
    const templateSize = rig.report.size / sim.s;
    return Math.sqrt(t / held.length) / templateSize;
  } finally { reg.free(); }
}

export interface PersonaliseJudge {
  /** Per target (those scored by the judge), the personalised error beside the transferred one. */
  targets: TargetScore[];
  transferMedian: number;
  personalisedMedian: number;
  /** Held-out poses (other weights, same artist rig): ‖B w − e‖ / ‖e‖ over the face, prior vs personalised targets. */
  heldOutTransfer: number;
  heldOutPersonalised: number;
  examples: number;
  /** Whether the examples' mirror images were added (the head was found symmetric), and the share of its vertices paired. */
  mirrored: boolean;
  paired: number;
  ms: number;
}

/**
 * The judge's draw of artist poses (seeded): every judged target in two of the `m` poses at a weight
 * in [0.5, 1], each pose the artist's targets mixed at its weights, and the weights given to the
 * optimiser off by up to ±`noise` (clamped to [0, 1]).
 */
function drawPoses(names: string[], truth: Float32Array[], len: number, m: number, noise: number, rnd: () => number) {
  const k = names.length;
  const pose = (w: Float64Array) => { const e = new Float32Array(len); w.forEach((x, j) => { if (x) for (let i = 0; i < len; i++) e[i] += x * truth[j][i]; }); return e; };
  // each target in two of the poses: a shuffled deck of the targets dealt round the poses
  const deck = [...names.keys(), ...names.keys()];
  for (let i = deck.length - 1; i > 0; i--) { const j = Math.floor(rnd() * (i + 1)); [deck[i], deck[j]] = [deck[j], deck[i]]; }
  const trueW = Array.from({ length: m }, () => new Float64Array(k));
  deck.forEach((t, i) => { trueW[i % m][t] = 0.5 + 0.5 * rnd(); });
  const examples = trueW.map(pose);
  const given = trueW.map((w) => w.map((x) => (x ? Math.min(1, Math.max(0, x + noise * (2 * rnd() - 1))) : 0)));
  return { pose, examples, given };
}

/**
 * Personalisation with truth: `examples` poses of the artist rig, each a few targets at random
 * weights (every judged target in two poses), given to Li et al.'s optimiser with the weights off
 * by up to ±`noise`; the transferred targets are the prior. The studio's own `personaliseRig` runs
 * it: the examples' mirror images are added when the head is symmetric (`mirror: false`: not).
 */
export function judgePersonalise(rig: AutoRig, artist: Map<string, Float32Array>, judged: AutoRigJudge, o: { examples?: number; noise?: number; seed?: number; mirror?: boolean; options?: PersonaliseOptions } = {}): PersonaliseJudge {
  const m = o.examples ?? 20, noise = o.noise ?? 0.1, rnd = seededRandom(o.seed ?? 19);
  const names = judged.targets.map((t) => t.name), k = names.length, len = rig.head.positions.length;
  const prior = names.map((nm) => shapeOf(rig, nm)!), truth = names.map((nm) => artist.get(nm)!);
  const { pose, examples, given } = drawPoses(names, truth, len, m, noise, rnd);
  const t0 = performance.now();
  // exactly as the studio runs it (mirror images on a symmetric head, one round for given weights)
  const p = personaliseRig(rig, given.map((w, j) => ({ name: `pose ${j + 1}`, delta: examples[j], weights: Object.fromEntries(names.map((nm, a) => [nm, w[a]])) })), { mirror: o.mirror, ...o.options });
  const mine = names.map((nm) => shapeOf(rig, nm, p.deltas)!);
  const ms = performance.now() - t0;
  const face = judged.face;
  const targets = judged.targets.map((t, j) => ({ ...t, personalised: Math.sqrt(diff2(mine[j], truth[j], face) / norm2(truth[j], face)) }));
  // held-out poses: three to five targets each at other weights
  let eT = 0, eP = 0, ref = 0;
  for (let h = 0; h < 10; h++) {
    const w = new Float64Array(k);
    for (let c = 3 + Math.floor(rnd() * 3); c > 0; c--) w[Math.floor(rnd() * k)] = 0.3 + 0.7 * rnd();
    const e = pose(w), bt = new Float32Array(len), bp = new Float32Array(len);
    w.forEach((x, j) => { if (x) for (let i = 0; i < len; i++) { bt[i] += x * prior[j][i]; bp[i] += x * mine[j][i]; } });
    eT += diff2(bt, e, face); eP += diff2(bp, e, face); ref += norm2(e, face);
  }
  return {
    targets,
    transferMedian: median(targets.map((t) => t.transfer)),
    personalisedMedian: median(targets.map((t) => t.personalised!)),
    heldOutTransfer: Math.sqrt(eT / ref), heldOutPersonalised: Math.sqrt(eP / ref),
    examples: m, mirrored: p.mirrored, paired: p.paired, ms,
  };
}

/**
 * The same judged poses through the rig editor's route: the rigged scene (its shapes applied) made a
 * studio rig, each pose an example target at its given weights, and *Personalise from examples*
 * (`personaliseFromExamples`, the rig's x = 0 mirror map for the images) run on it. The examples'
 * eyes and teeth are the rig's own at the given weights (the artist poses say nothing about them).
 * Errors are measured in the head's bind space, where the rig keeps its targets.
 */
export function judgeEditorPersonalise(rig: AutoRig, scene: THREE.Object3D, artist: Map<string, Float32Array>, judged: AutoRigJudge, o: { examples?: number; noise?: number; seed?: number } = {}): { transferMedian: number; personalisedMedian: number; mirrored: boolean; ms: number } {
  const m = o.examples ?? 20, rnd = seededRandom(o.seed ?? 19);
  const names = judged.targets.map((t) => t.name);
  const truth = names.map((nm) => artist.get(nm)!);
  const { examples, given } = drawPoses(names, truth, rig.head.positions.length, m, o.noise ?? 0.1, rnd);
  const model = RigModel.fromObject(scene, 'rigged head');
  try {
    const nv = model.core.vertexCount;
    const offsets = rig.head.primitives.map((p) => model.bindings.find((b) => b.mesh === p.mesh)!.offset);
    const onHead = new Uint8Array(nv);
    rig.head.primitives.forEach((p, i) => onHead.fill(1, offsets[i], offsets[i] + p.count));
    /** A scene-space head displacement in the core's numbering (bind space; 0 off the head). */
    const toCore = (d: Float32Array) => {
      const out = new Float32Array(nv * 3);
      bindDeltas(rig.head, d).forEach((b, i) => out.set(b, offsets[i] * 3));
      return out;
    };
    const targets = readTargets(model);
    const delta = (t: EditTarget) => shapeDelta(model, t.shapes.find((s) => s.knot === 1)!);
    const byName = new Map(targets.map((t) => [t.name, t]));
    // the judged targets' deltas before personalising (core numbering), read once
    const before = names.map((nm) => delta(byName.get(nm)!));
    const exampleTargets: EditTarget[] = examples.map((e, j) => {
      const d = toCore(e);
      // off the head, the rig's own motion at the given weights
      given[j].forEach((w, a) => {
        if (!w) return;
        const td = before[a];
        for (let v = 0; v < nv; v++) if (!onHead[v]) for (let c = 0; c < 3; c++) d[v * 3 + c] += w * td[v * 3 + c];
      });
      return { name: `pose ${j + 1}`, lo: 0, hi: 1, example: Object.fromEntries(names.flatMap((nm, a) => (given[j][a] ? [[nm, given[j][a]]] : []))), shapes: [{ knot: 1, delta: d }] };
    });
    const t0 = performance.now();
    const r = personaliseFromExamples(model, [...targets, ...exampleTargets]);
    const ms = performance.now() - t0;
    const after = new Map(r.targets.map((t) => [t.name, t]));
    // the judged face vertices in the core's numbering
    const face = judged.face.map((v) => { const i = rig.head.primitives.findIndex((p) => v >= p.offset && v < p.offset + p.count); return offsets[i] + v - rig.head.primitives[i].offset; });
    const scores = names.map((nm, a) => {
      const t = toCore(truth[a]), ref = norm2(t, face);
      return { transfer: Math.sqrt(diff2(before[a], t, face) / ref), personalised: Math.sqrt(diff2(delta(after.get(nm)!), t, face) / ref) };
    });
    return { transferMedian: median(scores.map((x) => x.transfer)), personalisedMedian: median(scores.map((x) => x.personalised)), mirrored: r.mirrored, ms };
  } finally { model.dispose(); }
}
