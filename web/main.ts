/**
 * Wires the studio together and nothing else: core, pose, view, panels, file loading.
 */
import { initCore } from './core';
import { loadGltfFiles, loadGltfUrl, RigFileError, type RigSource } from './io/load-gltf';
import { AutoRigPanel } from './rigging/auto-rig-panel';
import { templateFrom, type Template } from './rigging/template';
import { TakeStore } from './io/take-store';
import { CsvError, writeLiveLinkCsv } from './io/llf-csv';
import { importCsvFile } from './io/import-csv';
import { exportTakes } from './io/export-gltf';
import { Recorder } from './record/recorder';
import { Player } from './record/player';
import { reduceKeys } from './record/reduce-keys';
import { maxKeyError, bakeKeys } from './record/bake-keys';
import { duration, type Take } from './record/take';
import { TakeLibrary } from './state/takes';
import { TakesPanel } from './ui/takes-panel';
import { Timeline } from './ui/timeline';
import { CameraPanel } from './ui/camera-panel';
import { CameraError, GUIDED_EXPRESSIONS, Tracker } from './track/tracker';
import { DEFAULT_FIELD_OF_VIEW_DEG, FIELD_OF_VIEW_RANGE, isFieldOfView } from './track/observations';
import { DEFAULT_LANDMARK_MODEL, type LandmarkModel } from './track/landmark-client';
import { faceBasisFromGltf } from './track/face-basis';
import { RigModel } from './rig/rig-model';
import { Pose } from './state/pose';
import { History } from './state/history';
import { Viewport } from './view/viewport';
import { PinTool } from './view/pins';
import { SlidersPanel } from './ui/sliders';
import { Messages } from './ui/messages';
import { RigPanel } from './ui/rig-panel';
import { arkitCoverage } from './rig/coverage';
import { inTargetSet, notDriven, type TargetSet } from './rig/target-sets';
import { takesFromClips } from './io/import-animations';
import { exposeTestApi } from './test-api';
import { RigEditor } from './edit/rig-editor';
import { SculptTool } from './edit/sculpt-tool';
import { EditError, readTargets, targetNamed, type EditTarget } from './edit/rig-targets';
import { renameTarget, removeTargets, duplicateTarget, moveTargets, setRange, setGroup } from './edit/ops/target-list';
import { newTargetFromMix } from './edit/ops/new-from-mix';
import { splitTarget } from './edit/ops/split-target';
import { mirrorTarget } from './edit/ops/mirror-target';
import { addInbetween, moveInbetween, deleteInbetween } from './edit/ops/inbetweens';
import { addCombination } from './edit/ops/combination';
import { analyseTargets, rebuildAsComponents } from './edit/ops/pca-rebuild';
import { transferTargets } from './edit/ops/transfer-targets';
import { planPersonalise, type ExampleFit } from './edit/ops/personalise-from-examples';
import { markExamples, setExampleWeights } from './edit/ops/example-weights';
import { personaliseInWorker } from './rigging/personalise-in-worker';
import { examplesFromObj, examplesFromScene } from './edit/ops/examples-from-file';
import { EditPanel, formatWeights, parseWeights } from './ui/edit-panel';
import { SplitPreview } from './edit/split-preview';
import { saveRig } from './io/save-rig';
import { RigEditStore, rigKey, sparseShape, denseShape } from './io/rig-edit-store';
import { isMarkerCsv, isMarkerFile, readMarkerFile } from './io/import-markers';
import { MarkerFileError, type MarkerTake } from './mocap/marker-take';
import { canonicalRig, type CanonicalRig } from './mocap/marker-rig';
import { markerMotion, retargetSteps, type RetargetResult } from './mocap/retarget-markers';
import { runStepsAsync } from './math/steps';
import { fitCrossMap } from './mocap/cross-map';
import { cleanWithDatabase, motionDatabase } from './record/clean-with-database';
import { MocapPanel, type MocapMethod } from './ui/mocap-panel';
import { CorrespondenceError } from './mocap/correspond';
import { bindingOf, loadPlacement, savePlacement, type SurfacePoint } from './mocap/marker-placement';
import { createTake, frameAt } from './record/take';
import { WebIO } from '@gltf-transform/core';
import { MarkerPoints } from './view/marker-points';
import { MarkerPlacer } from './view/marker-placer';
import { SourcePreview } from './view/source-preview';
import * as THREE from 'three';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';

export const DEFAULT_RIG_URL = `${import.meta.env.BASE_URL}generated/canonical-face.glb`;
const BUILTIN_LABEL = 'Canonical face (built-in)';

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const messages = new Messages($('message'));
const pose = new Pose();
// the rig editor's state token is part of every undo step (undoing a rig edit puts the rig back)
let editor: RigEditor;
const history = new History(200, () => editor?.token ?? null);
const view = new Viewport($<HTMLCanvasElement>('canvas'));
const sliders = new SlidersPanel($('panel'), pose, history);
let model: RigModel | null = null;
let source: RigSource | null = null;
const pins = new PinTool(view, () => model, pose, history);
const status = $('status');

function showStatus(extra = '') {
  if (!model) return;
  status.textContent = `${model.label}: ${model.targets.length} targets, ${model.core.shapeCount} shapes, ${model.core.vertexCount} vertices${extra ? ' · ' + extra : ''}`;
}
/** The loaded face's size (its box diagonal, rig units), measured when it loads. */
let faceSize = 1;
/** A length in the rig's own units, with enough digits for the face's size. */
function rigLength(v: number): string {
  const size = faceSize;
  const digits = Math.max(0, Math.min(8, 3 - Math.floor(Math.log10(size || 1))));
  return `${v.toFixed(digits)} rig units`;
}
pins.onSolve = (st, miss) => showStatus(`dragged pin is ${rigLength(miss)} from the pointer${st ? ` (solver status ${st})` : ''}`);

// the head pose goes on the rig's head node (bone, common ancestor or face node), only when it changed
const lastHead = [NaN, NaN, NaN, NaN, NaN, NaN, NaN];
function applyHead(force = false) {
  if (!model) return;
  const r = pose.rotation, t = pose.translation;
  const now = [...r, ...t];
  if (!force && now.every((v, i) => v === lastHead[i])) return;
  now.forEach((v, i) => { lastHead[i] = v; });
  model.setHeadPose(r, t);
}
pose.on(() => {
  if (model) { model.apply(pose.weights); applyHead(); }
  view.requestRender();
  updateButtons();
});

/** Glues the loaded rig's node objects to their glTF node indices (for export channels). */
let nodeIndex = new Map<THREE.Object3D, number>();
/** The glTF mesh and primitive each three.js mesh was loaded from (for saving edited targets). */
let primitiveIndex = new Map<THREE.Object3D, { mesh: number; primitive: number }>();
let wholeBody = false;

/** Frames the face (the morph meshes as drawn), or the whole rig with *Whole body* on. */
function frameRig() {
  if (!model) return;
  const face = model.faceBox();
  faceSize = face.getSize(new THREE.Vector3()).length() || 1;
  if (wholeBody) view.frame();
  else view.frame(face);
  view.rigRadius = face.getBoundingSphere(new THREE.Sphere()).radius || view.rigRadius;
}

/** What a refusal adds: the rig that stays. */
const stillLoaded = () => (model ? ` "${model.label}" is still loaded.` : '');
/** Up to three names or URIs, quoted and shortened, for a message. */
const quoted = (items: string[]) => `${items.slice(0, 3).map((u) => `"${u.length > 60 ? u.slice(0, 57) + '…' : u}"`).join(', ')}${items.length > 3 ? ', …' : ''}`;

/** Switches for tests: draw every rig loaded from now on by CPU morphing (to compare it with the GPU's). */
const studioOptions = { morphOnCpu: false };

/** Makes a loaded glTF the current rig; on failure the previous rig stays and the user is told why. */
function useRig(gltf: GLTF, label: string, from: RigSource): boolean {
  let next: RigModel;
  // three.js keeps one uniform per morph target of a mesh: beyond the GPU's count the shader fails
  const limit = Math.max(8, view.renderer.capabilities.maxVertexUniforms - 256);
  if (!gltf.scene) {
    messages.error(`"${label}" has no scene to show (its scene list is empty).${stillLoaded()}`);
    return false;
  }
  let most = 0;
  gltf.scene.traverse((o) => { const m = o as THREE.Mesh; if (m.isMesh) most = Math.max(most, m.geometry.morphAttributes.position?.length ?? 0); });
  // beyond it the rig is drawn by morphing on the CPU (slower, same result)
  const morphOnCpu = most > limit || studioOptions.morphOnCpu;
  try {
    next = RigModel.fromObject(gltf.scene, label, { morphOnCpu });
  } catch (e) {
    messages.error(`Could not use "${label}" as a rig: ${(e as Error).message}.${stillLoaded()}`);
    return false;
  }
  endPreview();
  pins.clear();
  stopPlacing();
  model?.dispose();
  model = next;
  source = from;
  nodeIndex = new Map();
  primitiveIndex = new Map();
  for (const [obj, a] of gltf.parser.associations) {
    const at = a as { nodes?: number; meshes?: number; primitives?: number } | undefined;
    if (at?.nodes !== undefined) nodeIndex.set(obj as THREE.Object3D, at.nodes);
    if (at?.meshes !== undefined && at.primitives !== undefined) primitiveIndex.set(obj as THREE.Object3D, { mesh: at.meshes, primitive: at.primitives });
  }
  view.setRig(gltf.scene);
  const initial = model.initialWeights();
  pose.reset(model.targets);
  for (const n of model.empty) pose.undriven.add(n);
  for (const t of model.targets) if (t.drivers) pose.undriven.add(t.name);
  lastHead.fill(NaN);
  applyHead(true);
  pose.setAll(initial, 'load');
  frameRig();
  editor.attach(model);
  sculpt.enabled = false;
  sculpt.clearMask();
  editPanel.setSculpting(false);
  history.clear();
  updateButtons();
  rebuildSliders();
  showEditPanel();
  restoreEdits(model);
  showUnsaved();
  dragSet = { kind: 'default' };
  cameraSet = { kind: 'default' };
  applyDragSet();
  player.remap();
  tracker?.remap();
  showRigPanel(false);
  showStatus(morphOnCpu ? 'morphed on the CPU' : '');
  if (morphOnCpu && most > limit) messages.info(`"${label}" has ${most} morph targets on one mesh, more than this browser's graphics can morph at once (${limit}): it is drawn by morphing on the CPU, which is slower but looks the same.`);
  importAnimations(gltf, label);
  return true;
}

/** The file's own animations become takes (asked first when it has more than one). */
async function importAnimations(gltf: GLTF, label: string) {
  if (!model || !gltf.animations.length) return;
  const m = model;
  const { takes, skipped } = takesFromClips(gltf.animations, m, label);
  if (!takes.length) return;
  if (takes.length > 1) {
    const names = takes.map((t) => `"${t.name}"`).join(', ');
    const choice = await messages.ask(`"${label}" has ${takes.length} animations (${names}). Import them as takes?`, ['Import', 'Skip']);
    if (choice !== 'Import' || model !== m) return;
  }
  for (const t of takes) library.add(t, true, false);
  messages.info(`Imported ${takes.length === 1 ? `the animation "${takes[0].name}"` : `${takes.length} animations`} of "${label}" as take${takes.length > 1 ? 's' : ''}${skipped.length ? ` (${skipped.length} animate nothing of this rig: ${skipped.join(', ')})` : ''}. Select one in the takes list and press Play.`);
}

// --- which targets drags and the camera may use
let dragSet: TargetSet = { kind: 'default' };
let cameraSet: TargetSet = { kind: 'default' };
const targetRig = () => ({ names: model!.names, empty: model!.empty, standIns: pose.standIns });
function applyDragSet() {
  if (!model) return;
  model.core.setDragFree(model.names.map((n) => inTargetSet(dragSet, n, targetRig(), 'drag')));
}
function applyCameraSet() {
  if (!model) return;
  pose.cameraOnly = cameraSet.kind === 'default' ? null : new Set(model.names.filter((n) => inTargetSet(cameraSet, n, targetRig(), 'camera')));
  tracker?.remap();
}
function showRigPanel(keep: boolean) {
  if (!model) return;
  const info = model.head.info;
  const headName = info.kind === 'bone' ? `bone "${info.nodes[0].name}"${info.neck ? ` (neck "${info.neck.name}")` : ''}` : info.nodes.length === 1 ? `node "${info.nodes[0].name || 'unnamed'}", turning about the face's centre` : `${info.nodes.length} nodes, turning about the face's centre`;
  rigPanel.show({
    label: model.label, targets: model.names, meshes: model.bindings.length, vertices: model.core.vertexCount, skinned: model.skinned, head: headName, hasNeck: !!info.neck,
    coverage: arkitCoverage(model.names, model.empty), accepted: pose.standIns, notDriven: notDriven(targetRig()),
  }, keep);
  camera?.setUnmatched(tracker?.unmatched() ?? []);
}
const rigPanel = new RigPanel($('panel'), {
  acceptStandIn: (s) => {
    pose.standIns.set(s.standIn, s.target);
    applyCameraSet();
    player.remap();
    showRigPanel(true);
    messages.info(`${s.standIn} now stands in for ${s.target}: the camera and ARKit takes drive it.`);
  },
  setDragSet: (s) => { dragSet = s; applyDragSet(); },
  setCameraSet: (s) => { cameraSet = s; applyCameraSet(); showRigPanel(true); },
  setNeckShare: (v) => { if (model) { model.head.options.neckShare = v; applyHead(true); view.requestRender(); } },
  setTranslate: (on) => { if (model) { model.head.options.translate = on; applyHead(true); view.requestRender(); } },
});

/** How many file opens and CSV imports have finished (loaded or refused): tests wait on it. */
let settled = 0;

async function openFiles(files: File[]) {
  try {
    const { gltf, label, source: from, ignored, failed } = await loadGltfFiles(files, view.renderer);
    messages.clear();
    const used = useRig(gltf, label, from);
    if (used && failed.length && !ignored.length) {
      const list = [...new Set(failed)];
      messages.info(`"${label}" loaded, but ${list.length} of its image${list.length > 1 ? 's' : ''} could not be read (${quoted(list)}): it is shown without ${list.length > 1 ? 'them' : 'it'}`);
    }
    if (used && ignored.length) {
      messages.info(`"${label}" refers to ${ignored.length} file${ignored.length > 1 ? 's' : ''} outside what you opened (${quoted(ignored)}); Blendface never fetches those, so it loaded without ${ignored.length > 1 ? 'them' : 'it'}`);
    }
  } catch (e) {
    const why = e instanceof RigFileError ? e.message : `Could not open the files: ${(e as Error).message}`;
    messages.error(`${Messages.sentence(why)}${stillLoaded()}`);
  } finally {
    settled++;
  }
}

/** Puts an undo step back: the rig as it was (when a rig edit is undone), then the weights. */
function restoreStep(s: { weights: Float32Array; rig: unknown } | null) {
  if (!s) return;
  if (sculpt.stroking) return;
  endPreview();
  if (s.rig && s.rig !== editor.token) {
    try { editor.restore(s.rig as NonNullable<typeof editor.token>); } catch (e) { messages.error(`Undo failed: ${(e as Error).message}`); return; }
  }
  pose.setAll(s.weights, 'undo');
}
function undo() { restoreStep(history.undo(pose.weights)); }
function redo() { restoreStep(history.redo(pose.weights)); }
function updateButtons() {
  $<HTMLButtonElement>('undo').disabled = !history.canUndo;
  $<HTMLButtonElement>('redo').disabled = !history.canRedo;
}

// --- toolbar, keys, drop
const fileInput = $<HTMLInputElement>('rig-file');
$('open-rig').addEventListener('click', () => fileInput.click());
$('auto-rig').addEventListener('click', () => autoRigPanel.show());
fileInput.addEventListener('change', () => { if (fileInput.files?.length) openFiles([...fileInput.files]); fileInput.value = ''; });
$('undo').addEventListener('click', undo);
$('redo').addEventListener('click', redo);
$('clear-pins').addEventListener('click', () => pins.clear());
$<HTMLInputElement>('mirror').addEventListener('change', (e) => { pins.mirror = (e.target as HTMLInputElement).checked; });
$('frame').addEventListener('click', () => frameRig());
$<HTMLInputElement>('whole-body').addEventListener('change', (e) => { wholeBody = (e.target as HTMLInputElement).checked; frameRig(); });
window.addEventListener('keydown', (e) => {
  if ((e.target as HTMLElement).tagName === 'INPUT' && (e.target as HTMLInputElement).type !== 'checkbox') return;
  const mod = e.ctrlKey || e.metaKey;
  if (mod && e.key.toLowerCase() === 'z') { e.preventDefault(); if (e.shiftKey) redo(); else undo(); }
  else if (mod && e.key.toLowerCase() === 'y') { e.preventDefault(); redo(); }
});
const drop = $('drop');
window.addEventListener('dragover', (e) => { e.preventDefault(); drop.hidden = false; });
window.addEventListener('dragleave', (e) => { if (!e.relatedTarget) drop.hidden = true; });
window.addEventListener('drop', (e) => {
  e.preventDefault();
  drop.hidden = true;
  const files = [...(e.dataTransfer?.files ?? [])];
  const csv = files.filter((f) => /\.(csv|c3d|trc)$/i.test(f.name));
  if (csv.length) importCsv(csv);
  const heads = files.filter((f) => /\.(obj|ply)$/i.test(f.name));
  if (heads.length) void autoRigPanel.openFiles(heads);
  const rest = files.filter((f) => !/\.(csv|c3d|trc|obj|ply)$/i.test(f.name));
  if (rest.length) openFiles(rest);
});

// --- the rig editor: target operations, sculpting, PCA, save, unsaved edits kept
const groupOf = (mesh: THREE.Mesh) => { const at = primitiveIndex.get(mesh); return at ? `mesh ${at.mesh}` : mesh.uuid; };

/** Builds the rig again from the scene after an edit (same root; weights, head pose and choices kept). */
function rebuildRig() {
  const old = model!;
  old.head.reset();
  old.root.updateMatrixWorld(true);
  const next = RigModel.fromObject(old.root, old.label, {});
  pins.clear();
  stopPlacing();
  old.dispose();
  model = next;
  pose.retarget(next.targets);
  for (const n of next.empty) pose.undriven.add(n);
  for (const t of next.targets) if (t.drivers) pose.undriven.add(t.name);
  lastHead.fill(NaN);
  applyHead(true);
  next.apply(pose.weights);
  rebuildSliders();
  applyDragSet();
  player.remap();
  tracker?.remap();
  showRigPanel(true);
  showStatus();
  view.requestRender();
}

function rebuildSliders() {
  if (!model) return;
  const groups = new Map<string, string>(), drivers = new Map<string, string[]>();
  for (const t of model.targets) { if (t.group) groups.set(t.name, t.group); if (t.drivers) drivers.set(t.name, t.drivers); }
  sliders.rebuild(model.empty, groups, drivers);
}

function showEditPanel(select?: string[]) {
  if (!model) return;
  editPanel.show(model.targets.map((t) => ({ name: t.name, lo: t.lo, hi: t.hi, knots: t.knots, group: t.group, drivers: t.drivers, example: t.example, weight: pose.get(t.name) })), select);
}

let editStore: RigEditStore | null = null;
let persistTimer = 0;
/** The title shows an unsaved marker while the rig has edits not saved to a file. */
function showUnsaved() {
  const label = model?.label ?? '';
  document.title = `${editor.unsaved ? '● ' : ''}${label ? `${label} — ` : ''}Blendface`;
  $('rig-label').textContent = `${editor.unsaved ? '● ' : ''}${label}`;
  $('rig-label').title = editor.unsaved ? 'This rig has edits that are not saved to a file (they are kept in this browser)' : '';
}
/** Keeps the edited rig's targets in IndexedDB (or drops them once nothing is unsaved). */
function persistEdits() {
  clearTimeout(persistTimer);
  const m = model;
  if (!editStore || !m) return;
  persistTimer = window.setTimeout(() => {
    if (model !== m || !editStore) return;
    const key = rigKey(m);
    if (!editor.unsaved) { editStore.delete(key).catch(() => {}); return; }
    const targets = readTargets(m).map((t) => ({ name: t.name, lo: t.lo, hi: t.hi, group: t.group, drivers: t.drivers, example: t.example, shapes: t.shapes.map((s) => sparseShape(s.knot, m.core.shapeDelta(s.from!))) }));
    editStore.put({ key, label: m.label, savedAt: Date.now(), targets }).catch((e) => messages.error(`Your rig edits could not be kept in this browser (${(e as Error).message}); save the rig to keep them.`));
  }, 250);
}
/** Brings back the unsaved edits of this rig from an earlier visit, as one undoable step. */
async function restoreEdits(m: RigModel) {
  const stored = await editStore?.get(rigKey(m)).catch(() => undefined);
  if (!stored || model !== m) return;
  try {
    const nv = m.core.vertexCount;
    const targets: EditTarget[] = stored.targets.map((t) => ({ name: t.name, lo: t.lo, hi: t.hi, group: t.group, drivers: t.drivers, example: t.example, shapes: t.shapes.map((s) => ({ knot: s.knot, delta: denseShape(s, nv) })) }));
    editor.apply('Restore edits', () => targets);
    messages.info(`Restored your unsaved edits to "${m.label}" from ${new Date(stored.savedAt).toLocaleString()} (Ctrl+Z goes back to the file as it was; Save rig keeps them in a file).`);
  } catch (e) {
    messages.error(`Your earlier edits to "${m.label}" could not be restored (${(e as Error).message}); the file is shown as it is.`);
  }
}

editor = new RigEditor({
  model: () => model,
  record: () => history.record(pose.weights),
  rebuild: rebuildRig,
  groupOf,
  changed: () => { showEditPanel(); showUnsaved(); persistEdits(); updateButtons(); },
});

const splitPreview = new SplitPreview(() => model);
/** The split preview off (before any edit, stroke or rig change). */
function endPreview() {
  if (!splitPreview.on) return;
  splitPreview.hide();
  editPanel.previewOff();
  view.requestRender();
}

/** Runs an edit, reporting its refusal (nothing changed) or `done`'s summary. */
function edit<T>(what: string, op: Parameters<typeof editor.apply<T>>[1], done?: (r: T | undefined) => string, select?: (r: T | undefined) => string[]) {
  endPreview();
  try {
    const r = editor.apply<T>(what, op);
    if (select) showEditPanel(select(r));
    if (done) messages.info(done(r));
    return r;
  } catch (e) {
    if (e instanceof EditError) messages.error(`${what}: ${e.message}.`);
    else messages.error(`${what} failed: ${(e as Error).message}. The rig is unchanged.`);
    return undefined;
  }
}

const sculpt = new SculptTool(view, () => model, {
  before: () => history.record(pose.weights),
  committed: (r) => {
    if (r.inPlace) { editor.commit('Sculpt'); return; }
    edit('Sculpt', (targets) => {
      let s = 0;
      return targets.map((t) => ({ ...t, shapes: t.shapes.map((sh) => (s++ === r.shape ? { knot: sh.knot, delta: r.delta } : sh)) }));
    });
  },
  refuse: (m) => messages.error(m),
});
sculpt.onInfo = (m) => messages.info(m);
let transferRig: RigModel | null = null;
/** The personalisation running in its worker (Personalise pressed again cancels it). */
let personalising: AbortController | null = null;
const editPanel = new EditPanel($('panel'), {
  rename: (from, to) => edit('Rename', (t) => renameTarget(t, from, to), undefined, () => [to]),
  remove: (names) => edit('Delete', (t) => removeTargets(t, names), () => `Deleted ${names.length === 1 ? `"${names[0]}"` : `${names.length} targets`} (Ctrl+Z brings ${names.length === 1 ? 'it' : 'them'} back).`),
  duplicate: (name) => edit<{ name: string }>('Duplicate', (t) => duplicateTarget(t, name), undefined, (r) => (r ? [r.name] : [])),
  move: (names, by) => edit('Reorder', (t) => moveTargets(t, names, by), undefined, () => names),
  setRange: (names, lo, hi) => edit('Range', (t) => setRange(t, names, lo, hi), undefined, () => names),
  setGroup: (names, group) => edit('Group', (t) => setGroup(t, names, group), undefined, () => names),
  newFromMix: (zero) => {
    const weights = Object.fromEntries(pose.names.map((n, i) => [n, pose.weights[i]]));
    const r = edit<{ name: string }>('New from mix', (t, m) => newTargetFromMix(m, t, undefined, weights), (r) => `"${r!.name}" is the face as it was${zero ? '; the weights that made it are zeroed and it is dialled in' : ''}. It is also an example (★) at those weights: sculpt it and press Personalise, or press Not an example to keep it an ordinary target.`, (r) => (r ? [r.name] : []));
    if (r && zero) { const w = new Float32Array(pose.weights.length); w[pose.indexOf(r.name)] = 1; pose.setAll(w, 'api'); }
  },
  split: (name, width) => edit<{ left: string; right: string }>('Split', (t, m) => splitTarget(m, t, name, { width }), (r) => `Split "${name}" into "${r!.left}" and "${r!.right}" (they add back to it exactly).`, (r) => (r ? [r.left, r.right] : [])),
  mirror: (name) => edit<{ name: string; replaced: boolean; strays: number }>('Mirror', (t, m) => mirrorTarget(m, t, name), (r) => `${r!.replaced ? 'Replaced' : 'Made'} "${r!.name}" as "${name}" flipped to the other side${r!.strays ? ` (${r!.strays} vertices without an exact mirror twin took their nearest mirrored vertex's motion)` : ''}.`, (r) => (r ? [r.name] : [])),
  addInbetween: (name, knot, fromMix) => edit('In-between', (t, m) => {
    let d: Float32Array | undefined;
    if (fromMix) { const mo = m.core.morphed(); d = new Float32Array(mo.length); for (let i = 0; i < d.length; i++) d[i] = mo[i] - m.neutral[i]; }
    return addInbetween(m, t, name, knot, d);
  }, () => `Added an in-between to "${name}" at ${knot}: set ${name} to ${knot} and sculpt it.`, () => [name]),
  moveInbetween: (name, from, to) => edit('Move in-between', (t) => moveInbetween(t, name, from, to), undefined, () => [name]),
  deleteInbetween: (name, knot) => edit('Delete in-between', (t) => deleteInbetween(t, name, knot), undefined, () => [name]),
  combination: (drivers) => edit<{ name: string }>('Combination', (t) => addCombination(t, drivers), (r) => `"${r!.name}" switches on with ${drivers.join(' × ')}: dial them in, tick Sculpt and sculpt the fix on it.`, (r) => (r ? [r.name] : [])),
  analyse: (k) => {
    if (!model) return;
    try {
      const t0 = performance.now();
      const a = analyseTargets(model, readTargets(model), k);
      editPanel.showPca(a, k);
      messages.info(`PCA of ${a.names.length} targets in ${(performance.now() - t0).toFixed(0)} ms.`);
    } catch (e) { messages.error(`PCA: ${(e as Error).message}.`); }
  },
  rebuildPca: (k) => edit<{ analysis: ReturnType<typeof analyseTargets> }>('Rebuild as components', (t, m) => rebuildAsComponents(m, t, k), (r) => { editPanel.showPca(r!.analysis, k); return `The rig is now ${r!.analysis.components.length} orthonormal components (pc1…). Ctrl+Z restores its targets.`; }),
  transferFrom: async (files) => {
    try {
      const { gltf, label } = await loadGltfFiles(files, view.renderer);
      transferRig?.dispose();
      transferRig = RigModel.fromObject(gltf.scene, label);
      editPanel.showTransfer(label, transferRig.names);
      messages.info(`"${label}" is ready to copy targets from: pick them in the list under Transfer and press Copy.`);
    } catch (e) { messages.error(`Could not use that file to transfer from: ${(e as Error).message}.`); }
  },
  transfer: (names) => {
    const from = transferRig;
    if (!from || !names.length) { messages.info('Pick targets of the other rig first.'); return; }
    edit<{ added: string[]; replaced: string[] }>('Transfer', (t, m) => transferTargets(m, t, from, names), (r) => `Copied ${names.length} target${names.length > 1 ? 's' : ''} from "${from.label}"${r!.replaced.length ? ` (replaced: ${r!.replaced.join(', ')})` : ''}.`, () => names);
  },
  previewSplit: (width) => {
    if (width === null) { endPreview(); return; }
    if (sculpt.stroking) return;
    splitPreview.show(width);
    view.requestRender();
  },
  sculpt: (on) => {
    endPreview();
    const why = on ? editor.problem() : '';
    if (why) { messages.error(`Sculpt: ${why}.`); editPanel.setSculpting(false); return; }
    sculpt.enabled = on;
    editPanel.setSculpting(on);
  },
  markExamples: (names, on) => {
    if (!names.length) { messages.info('Pick the targets to mark in the list first.'); return; }
    edit('Example', (t) => markExamples(t, names, on), () => (on ? `${names.length === 1 ? `"${names[0]}" is` : `${names.length} targets are`} now an example (★): set its weights, or leave them empty to have them found.` : `${names.join(', ')}: ordinary target${names.length > 1 ? 's' : ''} again.`), () => names);
  },
  setExampleWeights: (name, text) => {
    let w: Record<string, number>;
    try { w = parseWeights(text); } catch (e) { messages.error(`Weights of "${name}": ${(e as Error).message}. Nothing was changed.`); return; }
    edit('Example weights', (t) => setExampleWeights(t, name, w), () => (Object.keys(w).length ? `"${name}" is the face at ${formatWeights(w)}.` : `"${name}"'s weights are not known: Personalise will find them.`), () => [name]);
  },
  poseExample: (name) => {
    const ex = model?.targets.find((t) => t.name === name)?.example;
    if (!ex) { messages.error(`"${name}" is not an example: press Use as example first.`); return; }
    if (!Object.keys(ex).length) { messages.info(`"${name}"'s weights are not known yet: Personalise finds them.`); return; }
    const w = new Float32Array(pose.weights.length);
    for (const [n, x] of Object.entries(ex)) { const i = pose.indexOf(n); if (i >= 0) w[i] = x; }
    pose.setAll(w, 'api');
    messages.info(`The rig at "${name}"'s weights (${formatWeights(ex, 4)}): its own version of the example. Set ${name} alone to 1 to see the example.`);
  },
  examplesFromFile: async (files) => {
    if (!model) { messages.info('Open a rig first.'); return; }
    try {
      const obj = files.length === 1 && /\.obj$/i.test(files[0].name);
      const label = files.find((f) => /\.(glb|gltf|obj)$/i.test(f.name))?.name ?? files[0].name;
      const read: { text: string } | { scene: THREE.Object3D } = obj ? { text: await files[0].text() } : { scene: (await loadGltfFiles(files, view.renderer)).gltf.scene };
      edit<{ added: string[]; skipped: string[] }>('Examples from file', (t, m) => ('text' in read ? examplesFromObj(m, t, read.text, label) : examplesFromScene(m, t, read.scene, label)),
        (r) => `Added ${r!.added.length} example${r!.added.length > 1 ? 's' : ''} from "${label}" (${r!.added.join(', ')})${r!.skipped.length ? `; left out ${r!.skipped.length} named like this rig's targets or not moving` : ''}. Set their weights, or press Personalise to have them found.`, (r) => r?.added ?? []);
    } catch (e) { messages.error(`Examples from file: ${(e as Error).message}. The rig is unchanged.`); }
  },
  personalise: async (mirror, removeExamples) => {
    // pressed again while it runs: Cancel
    if (personalising) { personalising.abort(); return; }
    const m = model;
    if (!m) { messages.info('Open a rig first.'); return; }
    const why = editor.problem();
    if (why) { messages.error(`Personalise: ${why}.`); return; }
    let plan: ReturnType<typeof planPersonalise>;
    try { plan = planPersonalise(m, readTargets(m), { mirror, removeExamples }); } catch (e) {
      messages.error(e instanceof EditError ? `Personalise: ${e.message}.` : `Personalise failed: ${(e as Error).message}. The rig is unchanged.`);
      return;
    }
    const token = editor.token, t0 = performance.now(), n = plan.examples.length;
    personalising = new AbortController();
    editPanel.setPersonalising(true);
    messages.info(`Personalising the targets from ${n} example${n > 1 ? 's' : ''}… (Cancel stops it; the rig stays as it is until it is done)`);
    try {
      const mine = await personaliseInWorker(plan.job, personalising.signal);
      if (model !== m || editor.token !== token) { messages.error('Personalise: the rig was changed while it ran, so its result was not used; press Personalise again.'); return; }
      const r = edit<{ report: ExampleFit[]; mirrored: boolean }>('Personalise', () => plan.finish(mine),
        (r) => `Personalised the targets from ${r!.report.length} example${r!.report.length > 1 ? 's' : ''}${r!.mirrored ? ' and their mirror images' : ''} in ${((performance.now() - t0) / 1000).toFixed(1)} s (Ctrl+Z undoes it).`);
      if (r) editPanel.showPersonalised(r.report.map((f) => `${f.name}: the rig's error ${(100 * f.before).toFixed(0)}% → ${(100 * f.after).toFixed(0)}% of the example at ${formatWeights(f.weights, 6) || 'no weights'}`).join('; '));
    } catch (e) {
      if ((e as Error).name === 'AbortError') messages.info('Personalise cancelled: the rig is as it was.');
      else messages.error(`Personalise failed: ${(e as Error).message}. The rig is unchanged.`);
    } finally {
      personalising = null;
      editPanel.setPersonalising(false);
    }
  },
  clearMask: () => sculpt.clearMask(),
  invertMask: () => { sculpt.invertMask(); messages.info('Mask inverted.'); },
  save: (format) => saveEditedRig(format),
  select: () => {},
}, sculpt.settings);
pose.on(() => editPanel.setWeights((n) => pose.get(n)));

/** The rig's file as it is now: the loaded one, or (after edits) as *Save rig* would write it. */
let editedSource: { token: unknown; source: RigSource } | null = null;
async function currentSource(): Promise<RigSource> {
  if (!editor.edited || !model || !source) return source!;
  if (editedSource?.token !== editor.token) {
    const bytes = await saveRig(source, model, (mesh) => primitiveIndex.get(mesh), { format: 'glb' });
    editedSource = { token: editor.token, source: { kind: 'glb', bytes: bytes as Uint8Array } };
  }
  return editedSource.source;
}

async function saveEditedRig(format: 'glb' | 'gltf') {
  if (!model || !source) { messages.info('Open a rig first.'); return; }
  if (sculpt.stroking || model.core.stroking) { messages.error('Save rig: a brush stroke is in progress; release it first. Nothing was saved and your edits are kept.'); return; }
  try {
    const t0 = performance.now();
    const data = await saveRig(source, model, (mesh) => primitiveIndex.get(mesh), { format });
    const name = `${safeName(model.label.replace(/\.(glb|gltf)$/i, '').replace(/\s*\(built-in\)$/, ''))}-edited.${format}`;
    download(name, data, format === 'glb' ? 'model/gltf-binary' : 'model/gltf+json');
    lastSaved = data;
    editor.markSaved();
    showUnsaved();
    persistEdits();
    messages.info(`Saved ${name} (${model.targets.length} targets) in ${(performance.now() - t0).toFixed(0)} ms.`);
  } catch (e) {
    messages.error(`Save rig failed: ${(e as Error).message}. Your edits are kept.`);
  }
}
/** The bytes of the last *Save rig* (for tests). */
let lastSaved: Uint8Array | string | null = null;

// --- takes: record, play, list, timeline, CSV and glTF in/out
const recorder = new Recorder(pose);
const player = new Player(pose);
const library = new TakeLibrary();
library.onError = (m) => messages.error(m);
let store: TakeStore | null = null;

function download(name: string, data: Uint8Array | string, type: string) {
  const url = URL.createObjectURL(new Blob([data as BlobPart], { type }));
  const a = Object.assign(document.createElement('a'), { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}
const safeName = (s: string) => s.replace(/[^\w.-]+/g, '_') || 'take';

function toggleRecord() {
  if (recorder.recording) {
    const take = recorder.stop(library.nextName());
    if (!take) { messages.info('Nothing recorded: the take was shorter than two frames.'); return; }
    library.add(take, false);
    store?.finishRecording(take).catch((e) => messages.error(`The take is kept in this session but could not be saved: ${(e as Error).message}`));
    messages.info(`Recorded "${take.name}": ${duration(take).toFixed(2)} s, ${take.times.length} frames.`);
  } else {
    recorder.start();
    const tick = () => { panel.setState(recorder.recording, player.playing, recorder.elapsed); if (recorder.recording) requestAnimationFrame(tick); };
    tick();
  }
  panel.setState(recorder.recording, player.playing);
}
recorder.onChunk = (c) => { store?.putChunk(c).catch(() => {}); };

function togglePlay() {
  const t = library.selected;
  if (!t) { messages.info('Select a take to play (record one with R, or import a CSV).'); return; }
  if (player.take !== t) player.load(t);
  if (player.playing) player.pause(); else player.play();
  panel.setState(recorder.recording, player.playing);
}

/** The built-in face, as marker takes are solved on (made on first use). */
let markerRig: Promise<CanonicalRig> | null = null;
let builtinBytes: Uint8Array | null = null;

/**
 * Marker takes as read, by the id of the take solved from them (for solving again and for pairs),
 * with where each marker sat on the face for that solve (`points`) and where the automatic
 * correspondence puts it (`auto`).
 */
const markerSources = new Map<string, { raw: MarkerTake; file: string; targets: Float32Array; points: SurfacePoint[]; binding: ReturnType<typeof bindingOf>; auto: SurfacePoint[]; headMarkers: string[] }>();

/** A marker take solved on the built-in face by `method`, as a take of the 52 ARKit weights. */
async function solveMarkerTake(raw: MarkerTake, file: string, method: MocapMethod, name = raw.name, headMarkers?: string[]) {
  if (!builtinBytes) throw new Error('the built-in face did not load, so there is nothing to solve the markers on');
  const bytes = builtinBytes;
  markerRig ??= new WebIO().readBinary(bytes).then(canonicalRig);
  const rig = await markerRig;
  const t0 = performance.now();
  const placed = loadPlacement(raw.labels, rig.surface.positions.length / 3);
  mocapPanel.setProgress(0);
  let r: RetargetResult;
  try {
    const head = headMarkers ? Uint8Array.from(raw.labels, (l) => (headMarkers.includes(l) ? 1 : 0)) : undefined;
    r = await runStepsAsync(retargetSteps(raw, rig.core, rig.surface, { method, placed, headMarkers: head }), (p) => mocapPanel.setProgress(p));
  } finally {
    mocapPanel.setProgress(null);
  }
  const F = raw.frames, n = rig.names.length;
  const rows = Array.from({ length: F }, (_, i) => r.weights.subarray(i * n, (i + 1) * n));
  const rotation = Array.from({ length: F }, (_, i) => r.rotation.subarray(i * 4, i * 4 + 4));
  const t = createTake(name, rig.names, r.times, rows, { rotation }, `mocap: ${file}`);
  t.markers = { labels: raw.labels, xyz: r.targets, valid: raw.valid };
  markerSources.set(t.id, { raw, file, targets: r.targets, points: r.correspondence.points, binding: bindingOf(r.correspondence.points), auto: r.autoPoints, headMarkers: r.headMarkers });
  return { take: t, r, ms: performance.now() - t0 };
}

/** Marker takes (C3D, TRC, marker CSV) → ARKit takes, solved on the built-in face; they play on any rig by name. */
async function importMarkers(files: File[]) {
  for (const f of files) {
    try {
      messages.info(`Reading "${f.name}"…`);
      const take = await readMarkerFile(f);
      const t0 = performance.now();
      const { take: t, r } = await solveMarkerTake(take, f.name, 'joint');
      const F = take.frames;
      library.add(t);
      let missing = 0;
      for (let i = 0; i < take.valid.length; i++) if (!take.valid[i]) missing++;
      const report = `${f.name}: ${take.labels.length} markers × ${F} frames at ${take.rate} Hz${missing ? `, ${missing} missing samples filled` : ''}; head from ${r.headMarkers.join(', ')}; placed on the face by ${r.correspondence.anchors.length} named markers (${r.correspondence.anchors.join(', ')}); solved in ${((performance.now() - t0) / 1000).toFixed(1)} s`;
      panel.report.textContent = report;
      messages.info(`Imported the marker take "${take.name}" as ARKit weights${take.warning ? ` (${take.warning})` : ''}. Select it and press Play. ${report}.`);
    } catch (e) {
      const why = e instanceof MarkerFileError || e instanceof CorrespondenceError ? e.message : `"${f.name}" could not be retargeted: ${(e as Error).message}`;
      messages.error(`${Messages.sentence(why)} Your takes are unchanged.`);
    }
  }
}

async function importCsv(files: File[]) {
  // marker files (and marker CSVs) go to the marker import
  const markers: File[] = [], rest: File[] = [];
  for (const f of files) {
    if (isMarkerFile(f.name)) { markers.push(f); continue; }
    const head = await f.slice(0, 4096).text();
    (isMarkerCsv(head.split('\n')[0] ?? '') ? markers : rest).push(f);
  }
  if (markers.length) await importMarkers(markers);
  if (!rest.length) { settled++; return; }
  files = rest;
  const reports: string[] = [];
  for (const f of files) {
    try {
      const { take, report } = await importCsvFile(f, (p) => messages.info(`Reading "${f.name}"… ${Math.round(p * 100)}%`));
      library.add(take);
      reports.push(`${f.name}: ${report.summary}`);
    } catch (e) {
      const why = e instanceof CsvError ? e.message : `"${f.name}" could not be read as a Live Link Face CSV`;
      messages.error(`${why}. Your takes are unchanged.`);
    }
  }
  if (reports.length) { panel.report.textContent = reports.join(' · '); messages.info(`Imported ${reports.length} take${reports.length > 1 ? 's' : ''}: ${reports.join(' · ')}`); }
  settled++;
}

async function exportGltf(format: 'glb' | 'gltf', interpolation: 'LINEAR' | 'CUBICSPLINE', all: boolean) {
  const takes = all ? library.takes : library.selected ? [library.selected] : [];
  if (!takes.length || !source || !model) { messages.info('Nothing to export: record or import a take first.'); return; }
  try {
    const t0 = performance.now();
    const m = model;
    // an edited rig exports with its edits (its file as *Save rig* would write it)
    const from = await currentSource();
    const data = await exportTakes(from, takes, { format, interpolation, nodeTracks: (take) => m.head.tracks(take, (o) => nodeIndex.get(o)) });
    const name = `${safeName(model.label.replace(/\.(glb|gltf)$/i, ''))}-${safeName(all ? 'takes' : takes[0].name)}.${format}`;
    download(name, data, format === 'glb' ? 'model/gltf-binary' : 'model/gltf+json');
    messages.info(`Exported ${name} (${takes.length} animation${takes.length > 1 ? 's' : ''}, ${interpolation}) in ${(performance.now() - t0).toFixed(0)} ms.`);
  } catch (e) {
    messages.error(`Export failed: ${(e as Error).message}. Your takes are unchanged.`);
  }
}

const panel = new TakesPanel($('takes'), {
  toggleRecord, togglePlay,
  seek: (t) => { const s = library.selected; if (s && player.take !== s) player.load(s); player.seek(t); },
  setLoop: (on) => { player.loop = on; },
  setSpeed: (v) => { player.speed = v; },
  select: (id) => library.select(id),
  rename: (id, name) => library.rename(id, name),
  duplicate: (id) => library.duplicate(id),
  remove: (id) => { if (player.take?.id === id) player.load(null); library.remove(id); },
  importCsv,
  exportCsv: () => {
    const t = library.selected;
    if (!t) { messages.info('Select a take to export.'); return; }
    download(`${safeName(t.name)}.csv`, writeLiveLinkCsv(t), 'text/csv');
  },
  exportGltf,
  reduceKeys: (tol) => {
    const t = library.selected;
    if (!t) { messages.info('Select a take to reduce.'); return; }
    const frames = t.times.length;
    const t0 = performance.now();
    t.keys = reduceKeys(t, { tolerance: tol });
    const err = maxKeyError(t, t.keys);
    bakeKeys(t);
    library.changed(t);
    timeline.setTake(t);
    messages.info(`"${t.name}": ${t.keys.times.length} keys for ${frames} frames (${((100 * t.keys.times.length) / frames).toFixed(1)}%), max error ${err.toFixed(4)}, in ${(performance.now() - t0).toFixed(0)} ms. Drag keys on the timeline to edit.`);
  },
});
const timeline = new Timeline($<HTMLCanvasElement>('timeline'), $('timeline-controls'), {
  seek: (t) => panel.actions.seek(t),
  changing: (t) => { if (player.take === t) player.seek(player.time); },
  edited: (t) => { library.changed(t); if (player.take === t) player.seek(player.time); },
});
// a marker take's markers over the built-in face (where they were solved) as it plays
const markerPoints = new MarkerPoints();
const showMarkers = (t: number) => {
  if (placing) { markerPoints.hide(); view.requestRender(); return; }
  const face = model && model.label === BUILTIN_LABEL ? model.bindings[0]?.mesh ?? null : null;
  markerPoints.show(face, player.take, t);
  view.requestRender();
};
// where the rig puts a playing marker take's markers at the pose drawn, beside the take's own
view.beforeRender(() => {
  const src = player.take && markerSources.get(player.take.id);
  if (!src || !model || model.label !== BUILTIN_LABEL || !markerPoints.shown) { markerPoints.showFit(null); return; }
  markerPoints.showFit(model.core.points(src.binding.vertices, src.binding.bary), model.root);
});
player.onTime = (t) => {
  showMarkers(t); showSource(); panel.setTime(t, player.take ? duration(player.take) : 0); timeline.setTime(t); if (!player.playing) panel.setState(recorder.recording, false); };
/**
 * Deng et al.'s reference pairs: a take's frame (`source`: a marker take's marker motion, or any
 * other take's weights; `kind` says which, and of which markers or names) and the pose made for it
 * (the rig's target order at the time).
 */
const mocapPairs: { kind: string; source: Float64Array; frame: number; names: string[]; weights: Float32Array }[] = [];
/** What a pair reads of take `t`: which markers or targets (`kind`, to match pairs with takes), and frame `f`'s vector. */
function pairSource(t: Take): { kind: string; at: (f: number) => Float64Array } {
  const src = markerSources.get(t.id);
  if (src) { const M = src.raw.labels.length; return { kind: `the markers ${src.raw.labels.join(', ')}`, at: (f) => markerMotion(src.targets, M, f) }; }
  const n = t.names.length;
  return { kind: `the targets ${t.names.join(', ')}`, at: (f) => Float64Array.from(t.weights.subarray(f * n, (f + 1) * n)) };
}
// the selected take as performed, on the built-in face, beside the rig being posed (drawn while the Mocap panel is open)
const sourcePreview = new SourcePreview(DEFAULT_RIG_URL);
function showSource() {
  if (!mocapPanel.root.open) return;
  sourcePreview.show(library.selected, player.time).catch((e) => mocapPanel.say(`The take's preview could not be drawn: ${(e as Error).message}.`));
}
/** The frame nearest `time` (`frameAt` gives the one at or before it). */
const nearestFrame = (t: Take, time: number) => { const i = frameAt(t, time); return i + 1 < t.times.length && t.times[i + 1] - time < time - t.times[i] ? i + 1 : i; };
// markers dragged to other places on the built-in face (Mocap panel, Place markers)
const placer = new MarkerPlacer(view, () => model);
let placing: { takeId: string; labels: string[]; points: SurfacePoint[] } | null = null;
function stopPlacing() {
  if (!placing) return;
  placer.hide();
  placing = null;
  mocapPanel.setPlacing(false);
  showMarkers(player.time);
}
placer.onPick = (label) => mocapPanel.say(`Moving "${label}": drop it on the face.`);
placer.onPlaced = (label, point) => {
  if (!placing) return;
  const stored = loadPlacement(placing.labels);
  stored[label] = point;
  savePlacement(placing.labels, stored);
  placing.points[placing.labels.indexOf(label)] = point;
  const n = Object.keys(stored).length;
  mocapPanel.say(`Placed "${label}" (${n} marker${n === 1 ? '' : 's'} placed by hand, kept in this browser for this marker set). Press Solve again to solve the take with the new places.`);
};
const mocapPanel = new MocapPanel($('panel'), {
  placeMarkers: (on) => {
    if (!on) { placer.hide(); placing = null; showMarkers(player.time); mocapPanel.say('Done placing markers.'); return true; }
    const sel = library.selected, src = sel && markerSources.get(sel.id);
    if (!sel || !src) { mocapPanel.say('Select a marker take first.'); return false; }
    if (model?.label !== BUILTIN_LABEL) { mocapPanel.say('Markers are placed on the built-in face, which marker takes are solved on, and another rig is open: reload the studio to open the built-in face, then place them.'); return false; }
    player.pause();
    markerPoints.hide();
    placing = { takeId: sel.id, labels: src.raw.labels, points: src.points.map((p) => ({ vertices: [...p.vertices], bary: [...p.bary] }) as SurfacePoint) };
    placer.show(placing.labels, placing.points, Object.keys(loadPlacement(placing.labels)));
    mocapPanel.say(`Drag a marker of "${src.raw.name}" to another point of the face (${placing.labels.length} markers; green: placed by hand).`);
    return true;
  },
  resetPlacement: () => {
    const sel = library.selected, src = sel && markerSources.get(sel.id);
    if (!sel || !src) { mocapPanel.say('Select a marker take first.'); return; }
    const n = Object.keys(loadPlacement(src.raw.labels)).length;
    savePlacement(src.raw.labels, {});
    if (placing) { placing.points = src.auto.map((p) => ({ vertices: [...p.vertices], bary: [...p.bary] }) as SurfacePoint); placer.show(placing.labels, placing.points); }
    mocapPanel.say(n ? `Forgot ${n} place${n === 1 ? '' : 's'} dragged by hand: the markers go where the automatic correspondence puts them on the next solve.` : 'No marker of this set was placed by hand.');
  },
  clean: (k, windowS) => {
    const sel = library.selected;
    const others = library.takes.filter((t) => t !== sel);
    if (!sel || !others.length) { mocapPanel.say('Clean with database needs a selected take and at least one other take as the database.'); return; }
    if (!(k >= 2) || !(windowS >= 0)) { mocapPanel.say('K must be 2 or more and the window 0 s or more.'); return; }
    try {
      const db = motionDatabase(others, sel.names, { k: Math.round(k), windowS });
      const { weights, ms } = cleanWithDatabase(sel, db);
      const n = sel.names.length;
      const rows = Array.from({ length: sel.times.length }, (_, f) => weights.subarray(f * n, (f + 1) * n));
      const take = createTake(`${sel.name} (cleaned)`, sel.names, sel.times, rows, { rotation: Array.from({ length: sel.times.length }, (_, f) => sel.rotation.subarray(f * 4, f * 4 + 4)), translation: Array.from({ length: sel.times.length }, (_, f) => sel.translation.subarray(f * 3, f * 3 + 3)) }, `cleaned: ${sel.source}`);
      take.markers = sel.markers;
      library.add(take);
      mocapPanel.say(`Cleaned "${sel.name}" against ${others.length} other take${others.length === 1 ? '' : 's'} (${db.frames} frames; K ${Math.round(k)}, window ±${windowS} s) in ${(ms / 1000).toFixed(1)} s, as a new take. A database of motion unlike this take's makes it worse: compare them on the timeline.`);
    } catch (e) {
      mocapPanel.say(`Could not clean "${sel.name}": ${(e as Error).message}. Your takes are unchanged.`);
    }
  },
  resolve: async (method) => {
    const sel = library.selected, src = sel && markerSources.get(sel.id);
    if (!sel || !src) { mocapPanel.say('Select a marker take first.'); return; }
    if (!mocapPanel.progress.hidden) { mocapPanel.say('A take is being solved: wait for it to finish.'); return; }
    const label = { joint: 'joint', direct: 'direct', ribera: 'actor blendshapes' }[method];
    const head = mocapPanel.chosenHead();
    if (head.length < 3) { mocapPanel.say(`Pick at least 3 head markers (${head.length} picked): the head's motion is a rigid fit on them.`); return; }
    mocapPanel.say(`Solving "${src.raw.name}" (${label})…`);
    try {
      const { take, r, ms } = await solveMarkerTake(src.raw, src.file, method, `${src.raw.name} (${label})`, head);
      library.add(take);
      const learnt = r.actor?.learnt, mm = r.correspondence.toRig.s;
      mocapPanel.say(`Solved "${src.raw.name}" (${label}; head from ${r.headMarkers.join(', ')}) in ${(ms / 1000).toFixed(1)} s as a new take${learnt ? `: the actor's blendshapes rebuild its markers to ${(learnt.rms.at(-1)! / mm).toFixed(2)} mm RMS (the character's own shapes: ${(learnt.characterRms / mm).toFixed(2)} mm)` : ''}.`);
    } catch (e) {
      mocapPanel.say(`Could not solve "${src.raw.name}": ${(e as Error).message}. Your takes are unchanged.`);
    }
  },
  addPair: () => {
    const sel = library.selected;
    if (!sel) { mocapPanel.say('Select a take first.'); return; }
    const frame = nearestFrame(sel, player.time);
    const { kind, at } = pairSource(sel);
    const source = at(frame);
    let note = '';
    if (mocapPairs.length && mocapPairs[0].names.join() !== pose.names.join()) { mocapPairs.length = 0; note = ' (the earlier pairs were posed on another rig and were cleared)'; }
    if (mocapPairs.length && mocapPairs[0].kind !== kind) { mocapPairs.length = 0; note = ' (the earlier pairs came from a take of other markers or targets and were cleared)'; }
    mocapPairs.push({ kind, source, frame, names: [...pose.names], weights: pose.weights.slice() });
    mocapPanel.setPairs(mocapPairs.length);
    mocapPanel.say(`Paired frame ${frame} of "${sel.name}" with the pose as it is now${note}.`);
  },
  clearPairs: () => { mocapPairs.length = 0; mocapPanel.setPairs(0); mocapPanel.say('Pairs cleared.'); },
  applyPairs: () => {
    const sel = library.selected;
    if (!sel) { mocapPanel.say('Select a take first.'); return; }
    if (mocapPairs.length && mocapPairs[0].names.join() !== pose.names.join()) { mocapPairs.length = 0; mocapPanel.setPairs(0); mocapPanel.say('The pairs were posed on another rig and were cleared: pair frames with poses of this rig.'); return; }
    if (mocapPairs.length < 3) { mocapPanel.say(`Map from pairs needs at least 3 pairs (there ${mocapPairs.length === 1 ? 'is 1' : `are ${mocapPairs.length}`}): pause on a frame, pose the rig to match it, press Pair.`); return; }
    const F = sel.times.length;
    const from = pairSource(sel);
    if (from.kind !== mocapPairs[0].kind) { mocapPanel.say(`The pairs come from a take of other ${markerSources.has(sel.id) ? 'markers' : 'targets'} than "${sel.name}": clear them and pair frames of this take.`); return; }
    try {
      const map = fitCrossMap(mocapPairs.map((p) => p.source), mocapPairs.map((p) => p.weights), { components: Math.min(4, mocapPairs.length - 1) });
      const rows = Array.from({ length: F }, (_, f) => Float32Array.from(map.apply(from.at(f))));
      const head = { rotation: Array.from({ length: F }, (_, f) => sel.rotation.subarray(f * 4, f * 4 + 4)), translation: Array.from({ length: F }, (_, f) => sel.translation.subarray(f * 3, f * 3 + 3)) };
      const src = markerSources.get(sel.id);
      const take = createTake(`${src?.raw.name ?? sel.name} (pairs)`, pose.names, sel.times, rows, head, `pairs: ${src?.file ?? sel.source}`);
      take.markers = sel.markers;
      library.add(take);
      mocapPanel.say(`Mapped "${src?.raw.name ?? sel.name}" onto this rig's ${pose.names.length} targets from ${mocapPairs.length} pairs: leave-one-out error ${map.looError.toFixed(3)} (λ ${map.lambda}, ${map.components} components).`);
    } catch (e) {
      mocapPanel.say(`Could not map from the pairs: ${(e as Error).message}. Your takes are unchanged.`);
    }
  },
}, sourcePreview.canvas);
mocapPanel.root.addEventListener('toggle', showSource);

let shownTake: Take | null = null;
library.on(() => {
  panel.setTakes(library.takes, library.selectedId);
  const sel = library.selected;
  mocapPanel.setSelection(sel?.name ?? null, !!sel && markerSources.has(sel.id), !!sel && library.takes.length > 1);
  const src = sel && markerSources.get(sel.id);
  if (sel !== shownTake) mocapPanel.setHeadMarkers(src?.raw.labels ?? [], src?.headMarkers ?? []);
  showSource();
  if (sel !== shownTake) {
    shownTake = sel;
    if (placing && placing.takeId !== sel?.id) stopPlacing();
    timeline.setTake(sel);
    player.load(sel);
    if (sel) player.seek(0);
    else showMarkers(0);
    const missing = sel ? player.unmatched() : [];
    panel.report.textContent = sel ? `${sel.source}${missing.length ? ` · rig targets without a column (held at 0): ${missing.slice(0, 8).join(', ')}${missing.length > 8 ? ` and ${missing.length - 8} more` : ''}` : ''}` : '';
  }
});
window.addEventListener('keydown', (e) => {
  const tag = (e.target as HTMLElement).tagName;
  if (tag === 'INPUT' || tag === 'SELECT' || tag === 'TEXTAREA' || e.ctrlKey || e.metaKey || e.altKey) return;
  if (e.key === 'r' || e.key === 'R') { e.preventDefault(); toggleRecord(); }
  else if (e.key === ' ') { e.preventDefault(); togglePlay(); }
});

// --- webcam puppeteering
let tracker: Tracker | null = null;
let camera: CameraPanel | null = null;
const MODEL_KEY = 'blendface.landmarkModel';
const MODELS: readonly LandmarkModel[] = ['v2', 'attention', 'mesh'];
const FOV_KEY = 'blendface.cameraFieldOfView';
/** The stored field of view, if it is one the tracker takes. */
function storedFieldOfView(): number {
  const v = Number(localStorage.getItem(FOV_KEY));
  return isFieldOfView(v) ? v : DEFAULT_FIELD_OF_VIEW_DEG;
}
async function setUpTracker(gltf: GLTF) {
  const procrustes = await (await fetch(`${import.meta.env.BASE_URL}generated/procrustes-basis.json`)).json();
  const basis = faceBasisFromGltf(gltf);
  const make = (model: LandmarkModel) => {
    const t = new Tracker(pose, basis, procrustes, { model });
    t.fieldOfViewDeg = storedFieldOfView();
    t.onFrame = (f) => camera?.draw(f);
    // the models load while the studio is idle, so the first face is found quickly
    t.warmUp().catch((e) => messages.error(`The face models did not load (${(e as Error).message}). Run "npm run build".`));
    return t;
  };
  const stored = localStorage.getItem(MODEL_KEY) as LandmarkModel | null;
  const saved: LandmarkModel = stored && MODELS.includes(stored) ? stored : DEFAULT_LANDMARK_MODEL;
  tracker = make(saved);
  const video = tracker.video;
  camera = new CameraPanel($('view'), video, {
    start: async () => {
      try {
        await tracker!.start();
        messages.clear();
      } catch (e) {
        messages.error(e instanceof CameraError ? e.message : `Tracking could not start: ${(e as Error).message}`);
        throw e;
      }
    },
    stop: () => tracker!.stop(),
    setPaused: (p) => { tracker!.paused = p; },
    calibrate: async () => {
      messages.info('Calibrating: relax your face and look at the camera…');
      const { frames, recorded } = await tracker!.calibrate(60, 2000);
      messages.info(`Neutral calibrated from ${frames} frames (the steadiest of ${recorded}: a blink or a word is left out).`);
    },
    calibrateExpressions: async () => {
      const t = tracker!;
      // by step: what was learnt, what moved too little (a step's weak targets named when only some were), what was skipped
      const learnt: string[] = [], weak: string[] = [], skipped: string[] = [];
      camera!.setGuided(true);
      try {
        for (const [i, step] of GUIDED_EXPRESSIONS.entries()) {
          if (!t.active) { messages.error('The camera stopped: Calibrate expressions did not finish (the rig\'s own shapes are kept for what was not captured).'); return; }
          messages.info(`Step ${i + 1} of ${GUIDED_EXPRESSIONS.length}, ${step.label}: ${step.prompt} Press Skip step to leave this one out`);
          const r = await t.calibrateExpression(step.targets, 3500, step.learn);
          if (!r.learnt.length && !r.weak.length) skipped.push(step.label);
          else if (!r.weak.length) learnt.push(step.label);
          else if (!r.learnt.length) weak.push(step.label);
          else { weak.push(`${step.label} (${r.weak.join(', ')})`); learnt.push(`${step.label} (${r.learnt.join(', ')})`); }
        }
      } finally {
        camera!.setGuided(false);
      }
      const skippedText = skipped.length ? ` Skipped: ${skipped.join(', ')}.` : '';
      if (weak.length) messages.error(`Too little movement for: ${weak.join('; ')}.${learnt.length ? ` Learnt: ${learnt.join('; ')}.` : ''}${skippedText} Press Calibrate expressions to try again, making each expression fully.`);
      else if (learnt.length) messages.info(`Expressions calibrated: ${learnt.join(', ')}.${skippedText} The rig now follows how your own face makes them.`);
      else messages.info(`Every step was skipped: nothing was learnt.`);
    },
    skipExpression: () => tracker!.skipExpression(),
    setFieldOfView: (deg) => {
      if (!isFieldOfView(deg)) {
        const [lo, hi] = FIELD_OF_VIEW_RANGE;
        messages.error(`The field of view is the camera's width in degrees, from ${lo} to ${hi} (a laptop webcam's is about 60–70°; a spec sheet's 78° diagonal is about 70° across). It stays at ${tracker!.fieldOfViewDeg}°.`);
        return false;
      }
      tracker!.fieldOfViewDeg = deg;
      localStorage.setItem(FOV_KEY, String(deg));
      messages.info(`Field of view ${deg}°: perspective is now undone for a camera this wide.${tracker!.neutralCalibrated ? ' Press Calibrate neutral again for a rest pose read the same way.' : ''}`);
      return true;
    },
    setModel: async (model) => {
      const wasOn = tracker!.active;
      tracker!.dispose();
      tracker = make(model);
      camera!.setVideo(tracker.video);
      localStorage.setItem(MODEL_KEY, model);
      camera!.setUnmatched(tracker.unmatched());
      if (wasOn) {
        try { await tracker.start(); } catch (e) { messages.error(e instanceof CameraError ? e.message : `Tracking could not start: ${(e as Error).message}`); camera!.setOn(false); }
      }
      messages.info({
        v2: 'Face Landmarker v2: 478 points with the irises, and its blendshape scores in the fit.',
        attention: 'Attention mesh (v1): refined lips and eyes, gaze from the irises, and the blendshape scores in the fit.',
        mesh: 'Fast landmark model: no gaze, plainer lips and eyes.',
      }[model]);
    },
  }, saved, storedFieldOfView());
  camera.setUnmatched(tracker.unmatched());
  // the character is framed in the part of the view the camera panel leaves free
  const panelEl = camera.root;
  new ResizeObserver(() => {
    const px = panelEl.offsetWidth + 20;
    view.setInsetRight(px);
    $('view').style.setProperty('--camera-inset', `${px}px`);
  }).observe(panelEl);
}

// --- auto-rig: a head without targets becomes a rig
let template: Promise<Template> | null = null;
const autoRigPanel = new AutoRigPanel($('view'), {
  detect: async (image) => {
    if (!tracker) throw new Error('the face models are not ready (the built-in rig did not load)');
    const r = await tracker.landmarksOf(image, null, false);
    return r.found ? r.landmarks : null;
  },
  template: () => (template ??= loadGltfUrl(DEFAULT_RIG_URL).then(({ gltf }) => templateFrom(gltf.scene)).catch((e) => { template = null; throw e; })),
  open: (file) => openFiles([file]),
});

// --- start on the built-in rig
const ready = (async () => {
  await initCore();
  editStore = await RigEditStore.open().catch(() => null);
  try {
    store = await TakeStore.open();
    library.attach(store);
    const { takes, recovered } = await store.loadAll();
    library.restore(takes);
    if (recovered.length) messages.info(`Recovered ${recovered.length} take${recovered.length > 1 ? 's' : ''} from a recording that was interrupted.`);
  } catch (e) {
    messages.error(`Takes cannot be saved in this browser (${(e as Error).message}); they will last until the page closes.`);
  }
  try {
    const { gltf, source: from } = await loadGltfUrl(DEFAULT_RIG_URL, view.renderer);
    if (from.kind === 'glb') builtinBytes = from.bytes;
    useRig(gltf, BUILTIN_LABEL, from);
    // the tracking model is the built-in face itself (its 468 vertices are the network's landmarks),
    // copied out of the same file (posing never changes the geometry)
    await setUpTracker(gltf);
  } catch (e) {
    messages.error(`The built-in rig did not load (${(e as Error).message}). Run "npm run build" to generate it, or open a rig.`);
  }
  updateButtons();
})();

exposeTestApi({ autoRig: autoRigPanel, markerPoints, placer, sourcePreview, editor: { get editor() { return editor; }, sculpt, panel: editPanel, preview: splitPreview, save: async (format: 'glb' | 'gltf') => { lastSaved = null; await saveEditedRig(format); return lastSaved; }, bytes: (format: 'glb' | 'gltf') => saveRig(source!, model!, (mesh) => primitiveIndex.get(mesh), { format }), analyse: (k: number) => analyseTargets(model!, readTargets(model!), k), targetNamed: (n: string) => targetNamed(readTargets(model!), n) }, options: studioOptions, get settled() { return settled; }, importCsv, ready, pose, history, view, pins, get model() { return model; }, openFiles, undo, redo, messages: $('message'), library, recorder, player, timeline, get tracker() { return tracker; } });
