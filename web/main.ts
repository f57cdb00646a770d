/**
 * Wires the studio together and nothing else: core, pose, view, panels, file loading.
 */
import { initCore } from './core';
import { loadGltfFiles, loadGltfUrl, RigFileError } from './io/load-gltf';
import { RigModel } from './rig/rig-model';
import { Pose } from './state/pose';
import { History } from './state/history';
import { Viewport } from './view/viewport';
import { PinTool } from './view/pins';
import { SlidersPanel } from './ui/sliders';
import { Messages } from './ui/messages';
import { exposeTestApi } from './test-api';
import type { GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';

export const DEFAULT_RIG_URL = `${import.meta.env.BASE_URL}generated/canonical-face.glb`;

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const messages = new Messages($('message'));
const pose = new Pose();
const history = new History();
const view = new Viewport($<HTMLCanvasElement>('canvas'));
const sliders = new SlidersPanel($('panel'), pose, history);
let model: RigModel | null = null;
const pins = new PinTool(view, () => model, pose, history);
const status = $('status');

function showStatus(extra = '') {
  if (!model) return;
  status.textContent = `${model.label}: ${model.targets.length} targets, ${model.core.shapeCount} shapes, ${model.core.vertexCount} vertices${extra ? ' · ' + extra : ''}`;
}
// glTF rigs are in metres: report the dragged pin's in-plane miss in millimetres
pins.onSolve = (st, miss) => showStatus(`dragged pin is ${(miss * 1000).toFixed(2)} mm from the pointer${st ? ` (solver status ${st})` : ''}`);

pose.on(() => {
  if (model) model.apply(pose.weights);
  view.requestRender();
  updateButtons();
});

/** Makes a loaded glTF the current rig; on failure the previous rig stays and the user is told why. */
function useRig(gltf: GLTF, label: string): boolean {
  let next: RigModel;
  try {
    next = RigModel.fromObject(gltf.scene, label);
  } catch (e) {
    messages.error(`Could not use "${label}" as a rig: ${(e as Error).message}. ${model ? `"${model.label}" is still loaded.` : ''}`);
    return false;
  }
  pins.clear();
  model?.dispose();
  model = next;
  view.setRig(gltf.scene);
  const initial = model.initialWeights();
  pose.reset(model.targets);
  pose.setAll(initial, 'load');
  history.clear();
  sliders.rebuild();
  $('rig-label').textContent = label;
  showStatus();
  return true;
}

async function openFiles(files: File[]) {
  try {
    const { gltf, label } = await loadGltfFiles(files, view.renderer);
    if (useRig(gltf, label)) messages.clear();
  } catch (e) {
    const why = e instanceof RigFileError ? e.message : `Could not open the files: ${(e as Error).message}`;
    messages.error(`${why}${model ? ` "${model.label}" is still loaded.` : ''}`);
  }
}

function undo() {
  const s = history.undo(pose.weights);
  if (s) pose.setAll(s, 'undo');
}
function redo() {
  const s = history.redo(pose.weights);
  if (s) pose.setAll(s, 'undo');
}
function updateButtons() {
  $<HTMLButtonElement>('undo').disabled = !history.canUndo;
  $<HTMLButtonElement>('redo').disabled = !history.canRedo;
}

// --- toolbar, keys, drop
const fileInput = $<HTMLInputElement>('rig-file');
$('open-rig').addEventListener('click', () => fileInput.click());
fileInput.addEventListener('change', () => { if (fileInput.files?.length) openFiles([...fileInput.files]); fileInput.value = ''; });
$('undo').addEventListener('click', undo);
$('redo').addEventListener('click', redo);
$('clear-pins').addEventListener('click', () => pins.clear());
$<HTMLInputElement>('mirror').addEventListener('change', (e) => { pins.mirror = (e.target as HTMLInputElement).checked; });
$('frame').addEventListener('click', () => view.frame());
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
  if (files.length) openFiles(files);
});

// --- start on the built-in rig
const ready = (async () => {
  await initCore();
  try {
    const { gltf, label } = await loadGltfUrl(DEFAULT_RIG_URL, view.renderer);
    useRig(gltf, 'Canonical face (built-in)');
    void label;
  } catch (e) {
    messages.error(`The built-in rig did not load (${(e as Error).message}). Run "npm run build" to generate it, or open a rig.`);
  }
  updateButtons();
})();

exposeTestApi({ ready, pose, history, view, pins, get model() { return model; }, openFiles, undo, redo, messages: $('message') });
