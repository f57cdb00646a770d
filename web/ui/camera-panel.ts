/**
 * The camera panel: start/stop the webcam, pause, calibrate neutral and then expressions, the landmark model (the
 * Face Landmarker's v2, the v1 attention mesh, or the fast plain mesh without gaze), the camera's field of view, a mirrored preview with the landmarks (irises
 * in blue) drawn over it, fps and latency, and the loaded rig's targets the tracker cannot drive.
 */
import type { TrackFrame } from '../track/tracker';
import type { LandmarkModel } from '../track/landmark-client';
import { DEFAULT_FIELD_OF_VIEW_DEG, FIELD_OF_VIEW_RANGE } from '../track/observations';

export interface CameraActions {
  start(): Promise<void>;
  stop(): void;
  setPaused(p: boolean): void;
  calibrate(): void;
  /** The guided expression calibration (after neutral): mouth open, smile, pucker, brows up, blink, puff, sneer. */
  calibrateExpressions(): void;
  /** Skip the guided step being recorded (nothing is learnt from it). */
  skipExpression(): void;
  /** Switch the landmark model (the tracker restarts if it was running). */
  setModel(m: LandmarkModel): Promise<void>;
  /** Tell the tracker the camera's horizontal field of view (degrees); false when refused (the field goes back). */
  setFieldOfView(deg: number): boolean;
}

export class CameraPanel {
  readonly root = document.createElement('div');
  readonly preview = document.createElement('canvas');
  readonly readout = document.createElement('div');
  readonly unmatchedEl = document.createElement('div');
  private startBtn = document.createElement('button');
  private pauseBtn = document.createElement('button');
  private calibBtn = document.createElement('button');
  private exprBtn = document.createElement('button');
  private skipBtn = document.createElement('button');
  private guided = false;
  readonly modelSel = document.createElement('select');
  readonly fovInput = document.createElement('input');
  private on = false;
  private paused = false;

  constructor(container: HTMLElement, private video: HTMLVideoElement, private a: CameraActions, model: LandmarkModel = 'v2', fieldOfViewDeg = DEFAULT_FIELD_OF_VIEW_DEG) {
    this.root.className = 'camera-panel';
    this.root.id = 'camera-panel';
    this.preview.width = 240; this.preview.height = 180;
    this.preview.id = 'camera-preview';
    this.readout.id = 'camera-readout';
    this.readout.className = 'camera-readout';
    this.unmatchedEl.className = 'camera-unmatched';
    this.startBtn.id = 'camera-start';
    this.startBtn.textContent = 'Start camera';
    this.pauseBtn.id = 'camera-pause';
    this.pauseBtn.textContent = 'Pause';
    this.calibBtn.id = 'camera-calibrate';
    this.calibBtn.textContent = 'Calibrate neutral';
    this.calibBtn.title = 'Relax your face and look at the camera for two seconds';
    this.exprBtn.id = 'camera-expressions';
    this.exprBtn.textContent = 'Calibrate expressions';
    this.exprBtn.title = 'After Calibrate neutral: make seven expressions when asked (mouth open, smile, pucker, brows up, blink, puff, sneer; each can be skipped), so the rig follows how your own face makes them';
    this.skipBtn.id = 'camera-skip';
    this.skipBtn.textContent = 'Skip step';
    this.skipBtn.title = 'Skip this expression: nothing is learnt from it';
    this.skipBtn.hidden = true;
    this.skipBtn.addEventListener('click', () => a.skipExpression());
    this.startBtn.addEventListener('click', async () => {
      if (this.on) { a.stop(); this.setOn(false); return; }
      this.startBtn.disabled = true;
      this.readout.textContent = 'Opening the camera…';
      try { await a.start(); this.setOn(true); } catch { this.setOn(false); } finally { this.startBtn.disabled = false; }
    });
    this.pauseBtn.addEventListener('click', () => { this.paused = !this.paused; a.setPaused(this.paused); this.pauseBtn.textContent = this.paused ? 'Resume' : 'Pause'; });
    this.calibBtn.addEventListener('click', () => a.calibrate());
    this.exprBtn.addEventListener('click', () => a.calibrateExpressions());
    this.modelSel.id = 'camera-model';
    this.modelSel.title = 'Which face-landmark network tracks you';
    for (const [v, label] of [['v2', 'Detailed: Face Landmarker v2'], ['attention', 'Attention mesh (v1)'], ['mesh', 'Fast: no gaze']]) {
      const o = document.createElement('option');
      o.value = v; o.textContent = label;
      this.modelSel.append(o);
    }
    this.modelSel.value = model;
    this.modelSel.addEventListener('change', async () => {
      this.modelSel.disabled = true;
      try { await a.setModel(this.modelSel.value as LandmarkModel); } finally { this.modelSel.disabled = false; }
    });
    // the camera's field of view: perspective is undone with it (a laptop webcam's is about 60–70°)
    const fov = document.createElement('label');
    fov.className = 'camera-fov';
    fov.title = 'Your camera\'s horizontal field of view, from its spec sheet (laptop webcams: about 60–70°; 78° diagonal is about 70° across). Head turns read truer when it is right.';
    this.fovInput.id = 'camera-fov';
    this.fovInput.type = 'number';
    this.fovInput.min = String(FIELD_OF_VIEW_RANGE[0]); this.fovInput.max = String(FIELD_OF_VIEW_RANGE[1]); this.fovInput.step = '1';
    let fovValue = String(fieldOfViewDeg);
    this.fovInput.value = fovValue;
    this.fovInput.addEventListener('change', () => {
      if (a.setFieldOfView(Number(this.fovInput.value.trim() || NaN))) fovValue = this.fovInput.value;
      else this.fovInput.value = fovValue;
    });
    fov.append('Field of view ', this.fovInput, '°');
    const row = document.createElement('div');
    row.className = 'camera-buttons';
    const toggle = document.createElement('button');
    toggle.className = 'camera-toggle';
    toggle.id = 'camera-collapse';
    toggle.title = 'Show or hide the camera preview';
    toggle.textContent = 'Hide';
    toggle.addEventListener('click', () => { const c = this.root.classList.toggle('collapsed'); toggle.textContent = c ? 'Show' : 'Hide'; });
    row.append(this.startBtn, this.pauseBtn, this.calibBtn, this.exprBtn, this.skipBtn, this.modelSel, fov, toggle);
    this.root.append(row, this.preview, this.readout, this.unmatchedEl);
    container.append(this.root);
    this.setOn(false);
  }

  setOn(on: boolean) {
    this.on = on;
    this.startBtn.textContent = on ? 'Stop camera' : 'Start camera';
    this.pauseBtn.disabled = !on;
    this.calibBtn.disabled = !on;
    this.exprBtn.disabled = true;
    this.preview.hidden = !on;
    if (!on) {
      this.readout.textContent = 'Webcam puppeteering: your face drives the rig. Nothing leaves this machine.';
      delete this.readout.dataset.found;
      this.preview.getContext('2d')?.clearRect(0, 0, this.preview.width, this.preview.height);
    }
  }

  /** While the guided expression calibration runs: Skip step shows, and Calibrate expressions waits. */
  setGuided(on: boolean) {
    this.guided = on;
    this.skipBtn.hidden = !on;
    this.exprBtn.disabled = on;
  }

  /** The video the preview shows (a new tracker has its own). */
  setVideo(v: HTMLVideoElement) { this.video = v; }

  setUnmatched(names: string[]) {
    this.unmatchedEl.textContent = names.length ? `${names.length} of the rig's targets are not driven by the camera (listed in the Rig panel).` : '';
    this.unmatchedEl.title = names.join(', ');
  }

  draw(f: TrackFrame) {
    // a frame that arrives after Stop shows nothing: the panel says only what is true now
    if (!this.on) return;
    const g = this.preview.getContext('2d')!;
    const w = this.preview.width, h = this.preview.height;
    g.save();
    g.translate(w, 0);
    g.scale(-1, 1); // a mirror, as people expect
    if (this.video.readyState >= 2) g.drawImage(this.video, 0, 0, w, h);
    if (f.landmarks) {
      const sx = w / f.width, sy = h / f.height;
      g.fillStyle = '#7ee787';
      for (let i = 0; i < 468; i++) g.fillRect(f.landmarks[i * 3] * sx - 0.75, f.landmarks[i * 3 + 1] * sy - 0.75, 1.5, 1.5);
      // the irises (attention model): centre and rim
      g.fillStyle = '#58a6ff';
      for (let i = 468; i < f.landmarks.length / 3; i++) g.fillRect(f.landmarks[i * 3] * sx - 1, f.landmarks[i * 3 + 1] * sy - 1, 2, 2);
    }
    g.restore();
    this.readout.textContent = f.found
      ? `${f.fps.toFixed(0)} fps · latency ${f.latencyMs.toFixed(0)} ms (step ${f.stepMs.toFixed(1)} ms, fit ${f.fitMs.toFixed(2)} ms)`
      : 'No face in view — look at the camera. The rig holds its last pose.';
    this.exprBtn.disabled = !f.calibrated || this.guided;
    const tip = !f.found || f.capturing ? '' : !f.calibrated ? 'Not calibrated: relax your face, look at the camera and press Calibrate neutral.'
      : f.autoNeutral ? 'Neutral found automatically from your first relaxed frames. For your own, relax, look at the camera and press Calibrate neutral.'
      : f.personal === 0 ? 'Tip: Calibrate expressions, so the rig follows how your own face smiles, blinks, puffs and opens its mouth.' : '';
    if (tip) {
      const hint = document.createElement('div');
      hint.className = 'camera-hint';
      hint.textContent = tip;
      this.readout.append(hint);
    }
    this.readout.dataset.found = String(f.found);
  }
}
