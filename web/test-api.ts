/**
 * `window.blendface`: the handle headless tests (and curious users in the console) drive the
 * studio by. Everything here goes through the same objects the UI uses.
 */
import { loadPlacement } from './mocap/marker-placement';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MeshoptDecoder } from 'three/examples/jsm/libs/meshopt_decoder.module.js';
import { createTake, mapColumns } from './record/take';
import { IRIS_CENTRES } from './track/face-basis';
import { maxAbsDiff, threePositions } from './rig/three-positions';
import { lidGaps } from './track/lid-gap';
import type { RigModel } from './rig/rig-model';
import { rigMirrorMap } from './edit/mirror-maps';
import type { Pose } from './state/pose';
import type { History } from './state/history';
import type { Viewport } from './view/viewport';
import type { PinTool } from './view/pins';
import type { TakeLibrary } from './state/takes';
import type { Recorder } from './record/recorder';
import type { Player } from './record/player';
import type { Timeline } from './ui/timeline';

export interface EditorApi {
  readonly editor: import('./edit/rig-editor').RigEditor;
  sculpt: import('./edit/sculpt-tool').SculptTool;
  panel: import('./ui/edit-panel').EditPanel;
  /** Runs *Save rig* and returns what it wrote (null when it refused). */
  save(format: 'glb' | 'gltf'): Promise<Uint8Array | string | null>;
  preview: import('./edit/split-preview').SplitPreview;
  /** What *Save rig* would write, without downloading it. */
  bytes(format: 'glb' | 'gltf'): Promise<Uint8Array | string>;
  analyse(k: number): import('./edit/ops/pca-rebuild').TargetPca;
  targetNamed(name: string): import('./edit/rig-targets').EditTarget;
}

export interface Studio {
  /** The auto-rig dialog (`openFiles`, `run`, `last`). */
  autoRig: import('./rigging/auto-rig-panel').AutoRigPanel;
  /** A marker take's markers drawn over the built-in face. */
  markerPoints: import('./view/marker-points').MarkerPoints;
  /** Placing markers by hand on the built-in face. */
  placer: import('./view/marker-placer').MarkerPlacer;
  /** The Mocap panel's view of the selected take as performed. */
  sourcePreview: import('./view/source-preview').SourcePreview;
  /** The rig editor (targets, sculpting, save). */
  editor: EditorApi;
  /** Studio switches for tests (`morphOnCpu`: draw the next rigs loaded by CPU morphing). */
  options: { morphOnCpu: boolean };
  /** File opens and CSV imports finished so far. */
  readonly settled: number;
  importCsv(files: File[]): Promise<void>;
  ready: Promise<void>;
  pose: Pose;
  history: History;
  view: Viewport;
  pins: PinTool;
  readonly model: RigModel | null;
  openFiles(files: File[]): Promise<void>;
  undo(): void;
  redo(): void;
  messages: HTMLElement;
  library: TakeLibrary;
  recorder: Recorder;
  player: Player;
  timeline: Timeline;
  readonly tracker: import('./track/tracker').Tracker | null;
}

interface TrackedFrame { found: boolean; w: Record<string, number>; pose?: Record<string, number>; nose: number[] | null; bbox: number[] | null; width: number; height: number; n: number; irises: number[] | null; lids: { left: number; right: number } | null; lips: number | null; calibrated: boolean; autoNeutral: boolean }

/** What the tests read of a tracked frame: weights, the landmarks' box, nose tip, irises, lid gaps, the inner lips' gap (landmarks 13–14) over the box's height. */
function describeFrame(f: import('./track/tracker').TrackFrame, w: Record<string, number>): TrackedFrame {
  let bbox: number[] | null = null;
  const lm = f.landmarks;
  if (lm) {
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (let i = 0; i < 468; i++) { x0 = Math.min(x0, lm[i * 3]); x1 = Math.max(x1, lm[i * 3]); y0 = Math.min(y0, lm[i * 3 + 1]); y1 = Math.max(y1, lm[i * 3 + 1]); }
    bbox = [x0, y0, x1, y1];
  }
  // iris centres (attention model only)
  const irises = lm && lm.length > IRIS_CENTRES[1] * 3 ? IRIS_CENTRES.flatMap((i) => [lm[i * 3], lm[i * 3 + 1]]) : null;
  return { found: f.found, w, nose: lm ? [lm[3], lm[4]] : null, bbox, width: f.width, height: f.height, n: lm ? lm.length / 3 : 0, irises, lids: lm ? lidGaps(lm) : null, lips: lm && bbox ? Math.hypot(lm[13 * 3] - lm[14 * 3], lm[13 * 3 + 1] - lm[14 * 3 + 1]) / (bbox[3] - bbox[1]) : null, calibrated: f.calibrated, autoNeutral: f.autoNeutral };
}

export function exposeTestApi(s: Studio) {
  const api = {
    ready: s.ready.then(() => true),
    /** The names the Mocap panel's take preview drove at its last draw. */
    sourcePreviewDriven: () => [...s.sourcePreview.driven],
    /** Where marker `label` is drawn while placing markers (client px; null: not shown). */
    placedMarkerAt: (label: string) => s.placer.screenPosition(label),
    /** The places dragged by hand for the selected marker take's marker set. */
    markerPlacement: () => { const m = s.library.selected?.markers; return m ? loadPlacement(m.labels) : null; },
    /** The selected take's markers at frame `f`, by label (rig root space; null when not seen there). */
    takeMarkers: (f = 0) => {
      const m = s.library.selected?.markers;
      if (!m) return null;
      const M = m.labels.length;
      return Object.fromEntries(m.labels.map((l, k) => [l, m.valid[f * M + k] ? Array.from(m.xyz.subarray((f * M + k) * 3, (f * M + k) * 3 + 3)) : null]));
    },
    names: () => [...s.pose.names],
    /** Draw the rigs loaded from now on by CPU morphing (true) or GPU morph targets (false, the default unless a rig needs it). */
    setMorphOnCpu: (on: boolean) => { s.options.morphOnCpu = on; },
    morphOnCpu: () => s.model?.morphOnCpu ?? false,
    weights: () => Object.fromEntries(s.pose.names.map((n, i) => [n, s.pose.weights[i]])),
    weightArray: () => Array.from(s.pose.weights),
    set: (name: string, v: number) => s.pose.set(name, v, 'api'),
    /** The rig editor (operations, sculpt tool, panel, save). */
    edit: s.editor,
    /** The auto-rig dialog: `openFiles(files)`, `run()`, and `last` (the finished rig's measures). */
    autoRig: s.autoRig,
    /** The viewport (camera, controls) and the loaded rig's scene, for screenshots that frame a part of the face. */
    view: s.view,
    scene: () => s.model?.root ?? null,
    /** Target `name`'s shape at `knot` (default: its last) as the core holds it (dense x y z per vertex). */
    shapeDelta: (name: string, knot?: number) => {
      const m = s.model!;
      let k = 0;
      for (const t of m.targets) {
        if (t.name === name) { const j = knot === undefined ? t.knots.length - 1 : t.knots.indexOf(knot); return j < 0 ? null : Array.from(m.core.shapeDelta(k + j)); }
        k += t.knots.length;
      }
      return null;
    },
    /** Laplacian energy of target `name`'s last shape over every vertex (after a stroke set the core up for sculpting). */
    laplacian: (name: string) => {
      const m = s.model!;
      let k = 0;
      for (const t of m.targets) { if (t.name === name) return m.core.laplacianEnergy(k + t.knots.length - 1, 0, m.core.vertexCount); k += t.knots.length; }
      return NaN;
    },
    /** The rig's X-symmetry twins (core vertex indices, -1 for none) and the unmatched vertices per mesh. */
    mirrorMap: () => { const r = rigMirrorMap(s.model!); return { twin: Array.from(r.twin), unmatched: r.unmatched, worst: r.worst, tolerance: r.tolerance }; },
    /** While the split preview shows: how many vertices it colours mostly left and mostly right (0, 0 when it is off). */
    previewColours: () => {
      const out = { left: 0, right: 0 };
      if (!s.editor.preview.on) return out;
      for (const b of s.model!.bindings) {
        const c = b.mesh.geometry.attributes.color;
        if (!c) continue;
        for (let i = 0; i < c.count; i++) { if (c.getX(i) > c.getZ(i)) out.left++; else out.right++; }
      }
      return out;
    },
    /** The sculpt mask (one per core vertex) or null. */
    mask: () => { const k = s.model!.core.mask; return k.length ? Array.from(k) : null; },
    /** Root-space positions of every core vertex at the current pose (Eq 2.4, skinned). */
    evaluated: () => Array.from(s.model!.core.evaluated()),
    /** The morph alone (bind-pose space) at the current weights. */
    morphed: () => Array.from(s.model!.core.morphed()),
    neutral: () => Array.from(s.model!.neutral),
    setAll: (w: number[]) => s.pose.setAll(w, 'api'),
    rig: () => s.model && {
      label: s.model.label,
      targets: s.model.targets.map((t) => ({ ...t })),
      vertices: s.model.core.vertexCount,
      shapes: s.model.core.shapeCount,
      meshes: s.model.bindings.length,
      meshNames: s.model.bindings.map((b) => b.mesh.name),
    },
    message: () => (s.messages.hidden ? '' : s.messages.textContent ?? ''),
    clearMessage: () => { s.messages.hidden = true; s.messages.textContent = ''; delete s.messages.dataset.kind; },
    messageKind: () => (s.messages.hidden ? '' : s.messages.dataset.kind ?? ''),
    settled: () => s.settled,
    /** Imports a CSV made in the page through the studio's own import path; resolves with the milliseconds it took. */
    importCsvText: async (text: string, name = 'take.csv') => { const t0 = performance.now(); await s.importCsv([new File([text], name, { type: 'text/csv' })]); return performance.now() - t0; },
    /** Whether the loaded rig evaluates to finite positions at its current weights (what is drawn). */
    finite: () => { const p = s.model?.core.evaluated(); if (!p) return null; for (let i = 0; i < p.length; i++) if (!Number.isFinite(p[i])) return false; return true; },
    /** Every take: id, frames, and whether its numbers are all finite with increasing times. */
    takeHealth: () => s.library.takes.map((t) => ({ id: t.id, frames: t.times.length, ok: t.weights.every(Number.isFinite) && t.rotation.every(Number.isFinite) && t.times.every((x, i) => Number.isFinite(x) && (i === 0 || x > t.times[i - 1])) })),
    pinCount: () => s.pins.pins.length,
    /** Page coordinates of a rig vertex (core index) at the current weights. */
    vertexScreen: (i: number) => {
      const m = s.model!;
      const p = m.core.evaluated();
      return api.rootToScreen([p[i * 3], p[i * 3 + 1], p[i * 3 + 2]]);
    },
    rootToScreen: (p: number[]) => {
      const m = s.model!;
      const w = m.root.localToWorld(new THREE.Vector3(p[0], p[1], p[2])).project(s.view.camera);
      const r = s.view.canvas.getBoundingClientRect();
      return { x: r.left + ((w.x + 1) / 2) * r.width, y: r.top + ((1 - w.y) / 2) * r.height };
    },
    /** Root-space position of pin k at the current weights. */
    pinPosition: (k: number) => {
      return s.pins.pinPosition(s.pins.pins[k]).toArray();
    },
    /** Pixel size of one rig unit at vertex i's depth (for converting mouse moves to rig units). */
    unitsPerPixel: (i: number) => {
      const a = api.vertexScreen(i);
      const m = s.model!;
      const p = m.core.evaluated();
      const b = api.rootToScreen([p[i * 3] + 1, p[i * 3 + 1], p[i * 3 + 2]]);
      return 1 / Math.hypot(b.x - a.x, b.y - a.y);
    },
    /** Max |Wasm evaluation − three.js's own morph + skinning (Mesh.getVertexPosition)| over every morph mesh, at the current pose. */
    compareWithThree: () => maxAbsDiff(threePositions(s.model!), s.model!.core.evaluated()),
    /** Root-space positions of every vertex of the mesh named `name` (any mesh of the scene, with or without targets) as three.js draws it. */
    drawn: (name: string) => {
      const m = s.model!;
      const mesh = m.root.getObjectByName(name) as THREE.Mesh | undefined;
      if (!mesh?.isMesh) return null;
      m.root.updateMatrixWorld(true);
      const toRoot = new THREE.Matrix4().copy(m.root.matrixWorld).invert().multiply(mesh.matrixWorld);
      const v = new THREE.Vector3();
      const out: number[] = [];
      for (let i = 0; i < mesh.geometry.attributes.position.count; i++) { mesh.getVertexPosition(i, v).applyMatrix4(toRoot); out.push(v.x, v.y, v.z); }
      return out;
    },
    /** Sets the head pose (rotation x y z w, translation) as a tracker or a take would. */
    setHead: (q: number[], t: number[] = [0, 0, 0]) => {
      s.pose.rotation.splice(0, 4, ...q);
      s.pose.translation.splice(0, 3, ...t);
      s.pose.setAll(s.pose.weights, 'api');
    },
    /** The pose's head rotation (x y z w) now. */
    headPose: () => [...s.pose.rotation],
    /** Where the head is: how it was found, the node names, the pivot. */
    headInfo: () => {
      const h = s.model!.head.info;
      return { kind: h.kind, nodes: h.nodes.map((n) => n.name), neck: h.neck?.name ?? null, pivot: h.pivot.toArray() };
    },
    emptyTargets: () => [...(s.model?.empty ?? [])],
    /** Root-space box of what the camera sees framed (its sphere's centre and radius) and of the face. */
    framing: () => {
      const f = s.model!.faceBox();
      return { face: [...f.min.toArray(), ...f.max.toArray()], target: s.view.controls.target.toArray(), distance: s.view.camera.position.distanceTo(s.view.controls.target) };
    },
    renderNow: () => s.view.renderNow(),
    /** The markers drawn over the face now (world positions), and the drawn face's vertices (world) to measure them against. */
    markersDrawn: () => {
      s.view.renderNow();
      const m = s.model!;
      const pts = s.markerPoints.worldPositions();
      const mesh = m.bindings[0].mesh;
      const p = m.core.evaluated(), v = new THREE.Vector3(), face: number[][] = [];
      for (let i = 0; i < mesh.geometry.attributes.position.count; i++) face.push(m.root.localToWorld(v.set(p[i * 3], p[i * 3 + 1], p[i * 3 + 2])).toArray());
      return { points: pts, fit: s.markerPoints.worldPositions(true), face };
    },
    /** One take's data (names, frames, weights frame-major, head rotations). */
    takeData: (id: string) => { const t = s.library.takes.find((x) => x.id === id)!; return { names: [...t.names], frames: t.times.length, weights: Array.from(t.weights), rotation: Array.from(t.rotation) }; },
    takes: () => s.library.takes.map((t) => ({ id: t.id, name: t.name, frames: t.times.length, duration: t.times[t.times.length - 1] ?? 0, names: [...t.names], keys: t.keys?.times.length ?? 0, source: t.source })),
    selectedTake: () => s.library.selectedId,
    /** Adds a take made of rows of weights (and head rotations and translations), as a recording would; returns its id. */
    addTake: (t: { name: string; names: string[]; times: number[]; rows: number[][]; rotation?: number[][]; translation?: number[][] }) => {
      const take = createTake(t.name, t.names, t.times, t.rows, t.rotation || t.translation ? { rotation: t.rotation, translation: t.translation } : undefined);
      s.library.add(take);
      return take.id;
    },
    /** A take's head rotation at frame f. */
    takeHead: (id: string, f: number) => Array.from(s.library.takes.find((x) => x.id === id)!.rotation.subarray(f * 4, f * 4 + 4)),
    /** First core vertex of the morph mesh named `name`. */
    meshOffset: (name: string) => s.model!.bindings.find((b) => b.mesh.name === name)?.offset ?? -1,
    /** Screen position of pin k (page pixels). */
    pinScreen: (k: number) => api.rootToScreen(s.pins.pinPosition(s.pins.pins[k]).toArray()),
    /** A take's frames: times and the weight column of `name`. */
    takeCurve: (id: string, name: string) => {
      const t = s.library.takes.find((x) => x.id === id)!;
      const k = t.names.indexOf(name);
      return { times: Array.from(t.times), values: Array.from(t.times, (_, f) => t.weights[f * t.names.length + k]) };
    },
    recording: () => s.recorder.recording,
    playerTime: () => s.player.time,
    seek: (t: number) => s.player.seek(t),
    /**
     * Loads exported bytes with three.js's GLTFLoader, plays the take's animation with an
     * AnimationMixer and returns the largest |influence − expected| over every recorded frame
     * (expected: the current rig's own coefficients for the take's weights at that frame).
     */
    reimportCheck: async (bytes: number[] | string, takeId: string) => {
      const m = s.model!;
      const take = s.library.takes.find((t) => t.id === takeId)!;
      const buf = typeof bytes === 'string' ? new TextEncoder().encode(bytes).buffer : new Uint8Array(bytes).buffer;
      const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
      const gltf = await new Promise<import('three/examples/jsm/loaders/GLTFLoader.js').GLTF>((res, rej) => loader.parse(buf as ArrayBuffer, '', res, rej));
      const clip = gltf.animations.find((a) => a.name === take.name);
      if (!clip) return { error: `no animation named ${take.name}`, animations: gltf.animations.map((a) => a.name) };
      const mixer = new THREE.AnimationMixer(gltf.scene);
      // play once and hold the end: a looping action wraps the last frame's time back to 0
      const action = mixer.clipAction(clip).setLoop(THREE.LoopOnce, 1);
      action.clampWhenFinished = true;
      action.play();
      const meshes: THREE.Mesh[] = [];
      gltf.scene.traverse((o) => { const x = o as THREE.Mesh; if (x.isMesh && x.morphTargetInfluences?.length) meshes.push(x); });
      const cols = mapColumns(take.names, m.names);
      const n = take.names.length;
      let worst = 0;
      let at: number[] = [];
      const w = new Float32Array(m.names.length);
      for (let f = 0; f < take.times.length; f++) {
        mixer.setTime(take.times[f]);
        for (let i = 0; i < w.length; i++) w[i] = cols[i] >= 0 ? take.weights[f * n + cols[i]] : 0;
        m.core.weights.set(w);
        m.core.updateCoefficients();
        const c = m.core.coefficients;
        meshes.forEach((mesh, mi) => {
          const b = m.bindings[mi];
          for (let sIdx = 0; sIdx < c.length; sIdx++) {
            const j = b.influence[sIdx];
            const d = j >= 0 ? Math.abs(mesh.morphTargetInfluences![j] - c[sIdx]) : 0;
            if (d > worst) { worst = d; at = [f, take.times[f], mi, sIdx, mesh.morphTargetInfluences![j], c[sIdx]]; }
          }
        });
      }
      m.apply(s.pose.weights);
      return { worst, at, animations: gltf.animations.map((a) => a.name), frames: take.times.length, meshes: meshes.length, clipDuration: clip.duration, tracks: clip.tracks.map((t) => `${t.name}:${t.times.length}`) };
    },
    /**
     * Plays an exported take in three.js's AnimationMixer (a fresh GLTFLoader copy of the file) and
     * compares, at `frames` of the take, every morph mesh's drawn vertices (morph + skinning + node
     * animation) with what the studio draws for the same frame. Returns the worst distance over the
     * face box's diagonal.
     */
    playbackCheck: async (bytes: number[], takeId: string, frames: number[]) => {
      const m = s.model!;
      const take = s.library.takes.find((t) => t.id === takeId)!;
      const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
      const gltf = await new Promise<import('three/examples/jsm/loaders/GLTFLoader.js').GLTF>((res, rej) => loader.parse(new Uint8Array(bytes).buffer as ArrayBuffer, '', res, rej));
      const clip = gltf.animations.find((a) => a.name === take.name);
      if (!clip) return { error: `no animation named ${take.name}` };
      const mixer = new THREE.AnimationMixer(gltf.scene);
      const action = mixer.clipAction(clip).setLoop(THREE.LoopOnce, 1);
      action.clampWhenFinished = true;
      action.play();
      const size = m.faceBox().getSize(new THREE.Vector3()).length();
      const v = new THREE.Vector3();
      let worst = 0, moved = 0;
      s.player.load(take);
      const rest = new Map(m.bindings.map((b) => [b.mesh.name, api.drawn(b.mesh.name)!]));
      for (const f of frames) {
        const t = take.times[f];
        s.player.seek(t);
        mixer.setTime(t);
        gltf.scene.updateMatrixWorld(true);
        const rootInv = new THREE.Matrix4().copy(gltf.scene.matrixWorld).invert();
        for (const b of m.bindings) {
          const theirs = gltf.scene.getObjectByName(b.mesh.name) as THREE.Mesh;
          const ours = api.drawn(b.mesh.name)!;
          const r0 = rest.get(b.mesh.name)!;
          const toRoot = new THREE.Matrix4().multiplyMatrices(rootInv, theirs.matrixWorld);
          for (let i = 0; i < theirs.geometry.attributes.position.count; i++) {
            theirs.getVertexPosition(i, v).applyMatrix4(toRoot);
            worst = Math.max(worst, Math.hypot(v.x - ours[i * 3], v.y - ours[i * 3 + 1], v.z - ours[i * 3 + 2]));
            moved = Math.max(moved, Math.hypot(r0[i * 3] - ours[i * 3], r0[i * 3 + 1] - ours[i * 3 + 1], r0[i * 3 + 2] - ours[i * 3 + 2]));
          }
        }
      }
      return { worst: worst / size, moved: moved / size, channels: clip.tracks.map((t) => t.name) };
    },
    /** Tracks one image (an <img>, canvas or bitmap) and returns the fit. */
    trackImage: async (src: string) => {
      const img = new Image();
      img.src = src;
      await img.decode();
      const f = await s.tracker!.trackImage(img);
      return { found: f.found, presence: f.presence, stepMs: f.stepMs, fitMs: f.fitMs, weights: s.tracker!.weightsByName(), landmarks: f.landmarks ? Array.from(f.landmarks) : null };
    },
    trackerActive: () => !!s.tracker?.active,
    /** Resolves once the face models have loaded in the worker (they preload while the studio is idle). */
    trackerReady: () => s.tracker!.warmUp(),
    trackerStats: () => ({ ...s.tracker!.stats, now: performance.now() }),
    /**
     * Collects the tracker's frames for `ms` milliseconds of the live camera, and on until at least
     * `minFrames` were processed (a slow machine processes fewer), for at most a minute.
     */
    collectTracking: (ms: number, minFrames = 0) => new Promise((resolve) => {
      const t = s.tracker!;
      const frames: TrackedFrame[] = [];
      const prev = t.onFrame;
      const t0 = performance.now();
      const timers: ReturnType<typeof setTimeout>[] = [];
      let done = false;
      // once only: a later call may have wrapped onFrame again by the time a timer fires
      const finish = () => {
        if (done) return;
        done = true;
        timers.forEach(clearTimeout);
        t.onFrame = prev;
        resolve(frames);
      };
      const collect = (f: import('./track/tracker').TrackFrame) => {
        prev(f);
        frames.push(describeFrame(f, t.weightsByName()));
        if (performance.now() - t0 >= ms && frames.length >= minFrames) finish();
      };
      t.onFrame = collect;
      timers.push(setTimeout(() => { if (frames.length >= minFrames) finish(); }, ms));
      timers.push(setTimeout(finish, Math.max(ms, 60_000)));
    }),
    /**
     * Tracks decoded frames one after another (`Tracker.trackSequence`, each frame's time at `fps`),
     * with the live camera paused: every frame is processed, whatever the machine's speed.
     */
    trackFrames: async (urls: string[], fps: number) => {
      const t = s.tracker!;
      const bitmaps = await Promise.all(urls.map(async (u) => { const i = new Image(); i.src = u; await i.decode(); return createImageBitmap(i); }));
      const wasPaused = t.paused;
      t.paused = true;
      // let a live frame still in flight land first (one that lands later is left out below)
      await new Promise((r) => setTimeout(r, 300));
      const t0 = performance.now();
      try {
        // a live frame already in flight when pausing also arrives here: keep only this sequence's
        const seen = new Map<object, Record<string, number>>();
        const posed = new Map<object, Record<string, number>>();
        const prev = t.onFrame;
        t.onFrame = (f) => { prev(f); seen.set(f, t.weightsByName()); posed.set(f, api.weights()); };
        let frames: import('./track/tracker').TrackFrame[];
        try { frames = await t.trackSequence(bitmaps, bitmaps.map((_, i) => t0 + (i * 1000) / fps)); } finally { t.onFrame = prev; }
        return frames.map((f) => ({ ...describeFrame(f, seen.get(f)!), pose: posed.get(f)! }));
      } finally { t.paused = wasPaused; }
    },
    trackerWeights: () => s.tracker?.weightsByName() ?? null,
    trackerPersonal: () => s.tracker?.personalTargets ?? [],
    trackerShapeGains: () => Object.fromEntries(s.tracker?.shapeGains ?? []),
    trackerModel: () => s.tracker?.model ?? null,
    trackerFieldOfView: () => s.tracker?.fieldOfViewDeg ?? null,
    trackerScores: () => ({ ...(s.tracker?.scores ?? {}) }),
    timelineInsert: (t: number) => s.timeline.insertAt(t),
    timelineDelete: () => s.timeline.deleteSelected(),
    timelineSelectKey: (i: number) => { s.timeline.selectedKey = i; },
    openFiles: s.openFiles,
    undo: s.undo,
    redo: s.redo,
  };
  (window as unknown as { blendface: typeof api }).blendface = api;
  return api;
}
