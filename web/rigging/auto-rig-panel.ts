/**
 * *Auto-rig…*: a dialog over the view that takes a head without targets to a rig. Pick a file
 * (GLB/glTF, OBJ, PLY) and the mesh that is the head; the landmarks are found on a render and
 * shown on it (drag any dot to move that landmark); press Go to register and transfer with a
 * progress bar and Cancel; the rigged file then opens as the studio's rig. A head that has shapes
 * of its own (expressions, visemes) personalises the transferred targets from them. When the network finds
 * no face on the render it says so, with the manual route: click the named points on the render.
 *
 * @example
 * const panel = new AutoRigPanel(document.body, { detect, template: () => loadTemplate(), open, info, error });
 * panel.show();
 */
import { el } from '../ui/el';
import { loadHeadFiles, type LoadedHead } from '../io/load-head';
import { headChoices, headMesh, innerMeshes, sceneDeltas, type HeadChoice, type HeadMesh } from './head-mesh';
import { personaliseRigJob, type Example } from './personalise-rig';
import { personaliseInWorker } from './personalise-in-worker';
import { matchArkitName } from '../rig/arkit';
import { findLandmarks, type FoundLandmarks } from './find-landmarks';
import { autoRig, type AutoRig } from './auto-rig';
import { applyShapes, riggedMeshes } from './apply-shapes';
import { riggedGlb } from './rigged-file';
import type { Template } from './template';

export interface AutoRigDeps {
  detect: (image: HTMLCanvasElement) => Promise<Float32Array | null>;
  template: () => Promise<Template>;
  /** Opens the rigged file as the studio's rig. */
  open: (file: File) => Promise<void>;
}

/** The manual route's named points: template vertex (MediaPipe index) and what to click. */
export const MANUAL_POINTS: [number, string][] = [
  [33, 'right eye, outer corner'], [133, 'right eye, inner corner'], [362, 'left eye, inner corner'], [263, 'left eye, outer corner'],
  [1, 'nose tip'], [61, 'right mouth corner'], [291, 'left mouth corner'], [152, 'chin'],
];

export class AutoRigPanel {
  readonly root = el('div', { className: 'autorig', id: 'autorig', hidden: true });
  private fileInput = el('input', { type: 'file', multiple: true, accept: '.glb,.gltf,.bin,.png,.jpg,.jpeg,.webp,.obj,.ply', hidden: true, id: 'autorig-file' });
  private meshSel = el('select', { id: 'autorig-mesh', title: 'The mesh that is the head' });
  private status = el('div', { className: 'autorig-status', id: 'autorig-status' });
  private canvas = el('canvas', { className: 'autorig-view', id: 'autorig-view', width: 384, height: 384 });
  private progress = el('progress', { id: 'autorig-progress', max: 1, value: 0, hidden: true });
  private go = el('button', { id: 'autorig-go', textContent: 'Go', disabled: true });
  private personalise = el('input', { type: 'checkbox', id: 'autorig-personalise', checked: true });
  private personaliseRow = el('label', { className: 'autorig-row autorig-muted', htmlFor: 'autorig-personalise', hidden: true });
  /** The head's own shapes (scene space), read when the mesh is picked: the personalisation's examples. */
  private examples: Example[] = [];
  private cancel = el('button', { id: 'autorig-cancel', textContent: 'Cancel' });
  private loaded: LoadedHead | null = null;
  private head: HeadMesh | null = null;
  private found: FoundLandmarks | null = null;
  private image: HTMLImageElement | null = null;
  private manual: number[] | null = null;
  private abort: AbortController | null = null;
  private drag = -1;
  /** The last finished rig and the file written for it (for tests and benchmarks). */
  last: AutoRig | null = null;
  lastFile: Uint8Array | null = null;

  constructor(container: HTMLElement, private d: AutoRigDeps) {
    const pick = el('button', { id: 'autorig-pick', textContent: 'Choose head…' });
    this.root.append(
      el('h3', { textContent: 'Auto-rig a head' }),
      el('p', { className: 'autorig-muted', textContent: 'A head without targets (GLB, glTF, OBJ or PLY) gets the 52 ARKit targets.' }),
      el('div', { className: 'autorig-row' }, pick, this.fileInput, el('label', { htmlFor: 'autorig-mesh', textContent: 'Head mesh ' }), this.meshSel),
      this.canvas, this.personaliseRow, this.status, this.progress,
      el('div', { className: 'autorig-row' }, this.go, this.cancel));
    container.append(this.root);
    pick.addEventListener('click', () => this.fileInput.click());
    this.fileInput.addEventListener('change', () => { if (this.fileInput.files?.length) void this.openFiles([...this.fileInput.files]); this.fileInput.value = ''; });
    this.meshSel.addEventListener('change', () => void this.pickMesh(Number(this.meshSel.value)));
    this.go.addEventListener('click', () => void this.run());
    this.cancel.addEventListener('click', () => { if (this.abort) this.abort.abort(); else this.hide(); });
    this.canvas.addEventListener('pointerdown', (e) => this.pointer(e, 'down'));
    this.canvas.addEventListener('pointermove', (e) => this.pointer(e, 'move'));
    window.addEventListener('pointerup', () => { this.drag = -1; });
  }

  show() { this.root.hidden = false; this.say('Choose a head to rig.'); }
  hide() { this.root.hidden = true; }

  private say(text: string, kind: 'info' | 'error' = 'info') {
    this.status.textContent = text;
    this.status.dataset.kind = kind;
  }

  /** Reads a head file and finds its landmarks on the likeliest head mesh. */
  async openFiles(files: File[]) {
    this.show();
    this.say(`Reading ${files.map((f) => f.name).join(', ')}…`);
    this.go.disabled = true;
    try {
      this.loaded = await loadHeadFiles(files);
    } catch (e) {
      this.say(`${(e as Error).message} Nothing else was changed.`, 'error');
      return;
    }
    const choices = headChoices(this.loaded.scene);
    this.meshSel.replaceChildren(...choices.map((c, i) => el('option', { value: String(i), textContent: `${c.name} (${c.vertices.toLocaleString()} vertices)` })));
    this.choices = choices;
    await this.pickMesh(0);
  }
  private choices: HeadChoice[] = [];

  private async pickMesh(i: number) {
    const c = this.choices[i];
    if (!c || !this.loaded) return;
    this.head = headMesh(this.loaded.scene, c.meshes);
    this.examples = [...sceneDeltas(this.head)].map(([name, delta]) => ({ name, delta }));
    this.personaliseRow.replaceChildren(this.personalise, ` Personalise the targets from the head's own ${this.examples.length} shape${this.examples.length === 1 ? '' : 's'} (Li et al. 2010; they are kept too)`);
    this.personaliseRow.hidden = !this.examples.length;
    // shapes named like the targets say their weights; others (visemes, expressions) have theirs estimated, which measured no better than the transfer (docs/autorig.md)
    this.personalise.checked = this.examples.some((e) => matchArkitName(e.name) === e.name);
    this.found = null;
    this.manual = null;
    this.go.disabled = true;
    if (this.head.triangles.length < 300) { this.say(`"${c.name}" has only ${this.head.triangles.length / 3} triangles: pick the head mesh.`, 'error'); return; }
    this.say('Looking for the face on a render of the head…');
    const inner = innerMeshes(this.loaded.scene, this.head);
    try {
      this.found = await findLandmarks(this.head, { draw: [...inner.eyes, ...inner.teeth], detect: this.d.detect });
    } catch (e) {
      this.say(`Finding the face failed: ${(e as Error).message}`, 'error');
      return;
    }
    if (!this.found) {
      await this.startManual(`No face was found on a render of "${c.name}" from any side (a stylised head the network does not see?): place the points by hand.`);
      return;
    }
    await this.showRender();
    const on = this.found.points.filter((v, k) => k % 3 === 0 && Number.isFinite(v)).length;
    this.say(`Found the face: ${on} of 468 landmarks on the head. Drag a dot to move a landmark, then press Go.`);
    this.go.disabled = false;
  }

  /** The manual route: a plain front render, and the named points clicked one after another. */
  private async startManual(why: string) {
    if (!this.head || !this.loaded) return;
    const inner = innerMeshes(this.loaded.scene, this.head);
    // render once more, accepting the first view, so there is something to click on
    this.found = await findLandmarks(this.head, { draw: [...inner.eyes, ...inner.teeth], detect: async () => new Float32Array(468 * 3).fill(NaN) });
    if (!this.found) return;
    this.found.points.fill(NaN);
    this.found.pixels.fill(NaN);
    this.manual = [];
    await this.showRender();
    this.say(`${why} Click: ${MANUAL_POINTS[0][1]}.`, 'error');
  }

  private async showRender() {
    const f = this.found!;
    this.image = new Image();
    this.image.src = f.image;
    await this.image.decode();
    this.draw();
  }

  private draw() {
    const g = this.canvas.getContext('2d')!, f = this.found;
    g.clearRect(0, 0, this.canvas.width, this.canvas.height);
    if (!f || !this.image) return;
    g.drawImage(this.image, 0, 0, this.canvas.width, this.canvas.height);
    const k = this.canvas.width / f.size;
    for (let i = 0; i < f.pixels.length / 2; i++) {
      const x = f.pixels[i * 2] * k, y = f.pixels[i * 2 + 1] * k;
      if (!Number.isFinite(x)) continue;
      g.fillStyle = Number.isFinite(f.points[i * 3]) ? '#4fd1c5' : '#f56565';
      g.fillRect(x - 1.5, y - 1.5, 3, 3);
    }
  }

  private pointer(e: PointerEvent, kind: 'down' | 'move') {
    const f = this.found;
    if (!f || this.abort) return;
    const r = this.canvas.getBoundingClientRect(), k = f.size / r.width;
    const x = (e.clientX - r.left) * k, y = (e.clientY - r.top) * k;
    if (kind === 'down' && this.manual) {
      const [v, what] = MANUAL_POINTS[this.manual.length];
      const p = f.lift(x, y);
      if (!p) { this.say(`That is not on the head. Click: ${what}.`, 'error'); return; }
      f.points.set(p, v * 3);
      f.pixels.set([x, y], v * 2);
      this.manual.push(v);
      this.draw();
      const next = MANUAL_POINTS[this.manual.length];
      if (next) this.say(`Click: ${next[1]}.`);
      else { this.say('All points placed. Press Go.'); this.go.disabled = false; }
      return;
    }
    if (kind === 'down') {
      let best = 36;
      for (let i = 0; i < f.pixels.length / 2; i++) {
        const d = (f.pixels[i * 2] - x) ** 2 + (f.pixels[i * 2 + 1] - y) ** 2;
        if (d < best) { best = d; this.drag = i; }
      }
    } else if (this.drag >= 0 && e.buttons) {
      const p = f.lift(x, y);
      f.pixels.set([x, y], this.drag * 2);
      if (p) f.points.set(p, this.drag * 3); else f.points.fill(NaN, this.drag * 3, this.drag * 3 + 3);
      this.draw();
    }
  }

  /** Registers, transfers, writes the rigged file and opens it. */
  async run(): Promise<AutoRig | null> {
    if (!this.loaded || !this.head || !this.found) return null;
    this.abort = new AbortController();
    this.go.disabled = true;
    this.progress.hidden = false;
    this.progress.value = 0;
    try {
      const template = await this.d.template();
      const inner = innerMeshes(this.loaded.scene, this.head);
      const t0 = performance.now();
      const rig = await autoRig(template, this.head, inner, this.found.points, {
        signal: this.abort.signal,
        onProgress: (fr, what) => { this.progress.value = fr; this.say(`${what}… ${Math.round(fr * 100)}%`); },
      });
      const examples = this.personalise.checked ? this.examples : [];
      if (examples.length) {
        this.say(`personalising the targets from ${examples.length} shapes…`);
        const job = personaliseRigJob(rig, examples);
        rig.personalised = job.finish(await personaliseInWorker(job, this.abort.signal));
      }
      applyShapes(rig, rig.personalised?.deltas ?? rig.deltas);
      const bytes = await riggedGlb(this.loaded.source, this.loaded.scene, riggedMeshes(rig), this.loaded.primitiveOf);
      const name = `${this.loaded.label.replace(/\.(glb|gltf|obj|ply)$/i, '')}-rigged.glb`;
      this.last = rig;
      this.lastFile = bytes;
      await this.d.open(new File([bytes as BlobPart], name, { type: 'model/gltf-binary' }));
      this.say(`Rigged in ${((performance.now() - t0) / 1000).toFixed(1)} s: ${template.targets.length} targets${examples.length ? `, personalised from ${examples.length} shapes${rig.personalised?.mirrored ? ' and their mirror images' : ''}` : ''}. Fit ${(100 * rig.report.fitRms / rig.report.size).toFixed(2)}% of the face's size.`);
      this.hide();
      return rig;
    } catch (e) {
      if ((e as Error).name === 'AbortError') this.say('Cancelled. The head is as it was; press Go to start again.');
      else this.say(`Auto-rig failed: ${(e as Error).message}. Your current rig is unchanged.`, 'error');
      this.go.disabled = false;
      return null;
    } finally {
      this.abort = null;
      this.progress.hidden = true;
    }
  }
}

