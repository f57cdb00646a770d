/**
 * The tracker's calibrations, recorded from the tracked frames themselves: *Calibrate neutral*
 * (the relaxed face becomes the fit's personal neutral and the head's rest) and the guided
 * *Calibrate expressions* (a held expression's captured motion becomes a target's tracking shape,
 * or scales it; personal-shape.ts).
 *
 * @example
 * const cal = new Calibration(t, head);                 // t: trackingFit(…), head: HeadFilter
 * const done = cal.neutral(60, 2000);                   // then, per tracked frame:
 * cal.frameStarted(ms); cal.beforeFit(obs, ms); const ok = fit.fit(obs) …; cal.fitted(ok); cal.frameEnded(ms);
 */
import { FIT_LANDMARKS } from './face-basis';
import type { HeadFilter } from './head-filter';
import { personalShapes, scaledShapes } from './personal-shape';
import type { TrackingFit } from './tracking-fit';

/**
 * The least share of the tracking shape's motion a captured expression must show to be used (a
 * fully made expression shows about all of it); below it the rig's shape is kept and the step is
 * reported as weak.
 */
export const MIN_SHAPE_GAIN = 0.25;

/**
 * The automatic neutral: until *Calibrate neutral* is pressed, the frames whose blendshape scores
 * all read a relaxed face (each expression score, gaze aside, at most AUTO_NEUTRAL_MAX_SCORE) make a
 * provisional personal neutral, as *Calibrate neutral* makes one: from the first such frame, made
 * again from all of them at each count of AUTO_NEUTRAL_STEPS, the last being final.
 */
export const AUTO_NEUTRAL_STEPS: readonly number[] = [1, 3, 8, 20];
export const AUTO_NEUTRAL_MAX_SCORE = 0.3;

/** The fewest frames a neutral calibration with a time limit records (`Calibration.neutral`). */
export const MIN_CALIBRATION_FRAMES = 8;

/**
 * How a guided expression is learnt: 'shape', the face's own captured motion replaces the rig's
 * shape (for motion the network reports in a shape of its own, such as the jaw's); 'gain', the
 * rig's shape is kept and scaled by how strongly the face showed it.
 */
export type ExpressionLearning = 'shape' | 'gain';

/**
 * The guided expression calibration (`Tracker.calibrateExpression`, one step each): what the studio
 * asks for, which targets learn from it, and how. Only the jaw is asked for; docs/tracking.md says
 * why the eyes, smiles, brows, pucker and puff are not.
 */
export const GUIDED_EXPRESSIONS: readonly { label: string; prompt: string; targets: string[]; learn: ExpressionLearning }[] = [
  { label: 'mouth open', prompt: 'Open your mouth as wide as you comfortably can, and hold it…', targets: ['jawOpen'], learn: 'shape' },
];

interface NeutralRecording { frames: number; durationMs: number; startMs: number; seen: number; scores: Float32Array[]; done: (r: { frames: number; recorded: number }) => void }
interface ExpressionRecording { ks: number[]; learn: ExpressionLearning; until: number; durationMs: number; frames: Float32Array[]; done: (r: { frames: number; learnt: string[]; weak: string[] }) => void }

export class Calibration {
  /** Per personal target: the capture's share of the rig's own motion (projection; 1 = as much). */
  readonly shapeGains = new Map<string, number>();
  private neutralRec: NeutralRecording | null = null;
  private capture: ExpressionRecording | null = null;
  /** The blendshape network's reading of the relaxed face (per score, the median over the neutral's frames), or null. */
  scoreNeutral: Float32Array | null = null;
  /** The automatic neutral's frames so far (null: not collecting: it is made, or a calibration took over, or it is off). */
  private auto: { obs: Float32Array[]; scores: Float32Array[]; relaxed: (s: Float32Array) => boolean } | null = null;
  /** Whether the neutral in use is the automatic one (no *Calibrate neutral* yet). */
  automatic = false;
  private made = false;

  /**
   * `expressionScores`: which of the blendshape network's scores are expressions (not gaze, not
   * '_neutral'), asked for when the first scores arrive; null: no automatic neutral.
   */
  constructor(private readonly t: TrackingFit, private readonly head: HeadFilter, expressionScores: (() => Int32Array) | null = null) {
    if (expressionScores) {
      let idx: Int32Array | null = null;
      this.auto = { obs: [], scores: [], relaxed: (s) => (idx ??= expressionScores()).length > 0 && idx.every((i) => s[i] <= AUTO_NEUTRAL_MAX_SCORE) };
    }
  }

  /**
   * Whether a neutral calibration (pressed, or the automatic one) is in use. Only a pressed one sets
   * the head's rest pose: the automatic one's frames may come with the head turned.
   */
  get calibrated(): boolean { return this.made; }
  /** Whether a calibration (neutral or an expression) is recording. */
  get recording(): boolean { return this.neutralRec !== null || this.capture !== null; }

  /**
   * Makes the next tracked frames of a relaxed face the personal neutral: `frames` of them, or
   * fewer if `durationMs` of frame time passes first, with at least `MIN_CALIBRATION_FRAMES`. The
   * fit averages the half of the frames nearest the median face, so a blink or a word is left out.
   * Resolves with how many frames were averaged and how many were recorded.
   */
  neutral(frames: number, durationMs: number): Promise<{ frames: number; recorded: number }> {
    // a pressed calibration replaces the automatic one
    this.auto = null;
    return new Promise((done) => (this.neutralRec = { frames, durationMs, startMs: -1, seen: 0, scores: [], done }));
  }

  /**
   * Records `durationMs` of tracked frames (frame time) while the face holds the expression made of
   * `targets`; see Tracker.calibrateExpression.
   */
  expression(targets: string[], durationMs: number, learn: ExpressionLearning): Promise<{ frames: number; learnt: string[]; weak: string[] }> {
    const ks = targets.map((n) => this.t.basis.names.indexOf(n)).filter((k) => k >= 0);
    if (!ks.length) return Promise.resolve({ frames: 0, learnt: [], weak: [] });
    return new Promise((done) => { this.capture = { ks, learn, until: -1, durationMs, frames: [], done }; });
  }

  /** A frame arrived (with or without a face): an expression capture's clock starts at the first. */
  frameStarted(frameTimeMs: number): void {
    const c = this.capture;
    if (c && c.until < 0) c.until = frameTimeMs + c.durationMs;
  }

  /**
   * Before a face's observations are fitted: the neutral recording takes them (and the blendshape
   * network's scores, if it runs), and ends when it has enough.
   */
  beforeFit(obs: Float32Array, frameTimeMs: number, scores: Float32Array | null = null): void {
    const c = this.neutralRec;
    if (!c) { this.autoNeutral(obs, scores); return; }
    const fit = this.t.fit;
    fit.calibrate(obs);
    if (scores) c.scores.push(scores.slice());
    if (c.startMs < 0) c.startMs = frameTimeMs;
    c.seen++;
    if (c.seen >= c.frames || (c.seen >= MIN_CALIBRATION_FRAMES && frameTimeMs - c.startMs >= c.durationMs)) {
      this.neutralRec = null;
      const n = fit.finishCalibration();
      fit.fit(obs);
      this.head.rest = fit.rotation.slice();
      this.made = true;
      this.automatic = false;
      this.scoreNeutral = c.scores.length ? medians(c.scores) : null;
      c.done({ frames: n, recorded: c.seen });
    }
  }

  /** The automatic neutral: a relaxed frame (by its scores) is kept; at each step's count the kept frames make the neutral. */
  private autoNeutral(obs: Float32Array, scores: Float32Array | null): void {
    const a = this.auto;
    if (!a || !scores || !a.relaxed(scores)) return;
    a.obs.push(obs.slice());
    a.scores.push(scores.slice());
    if (!AUTO_NEUTRAL_STEPS.includes(a.obs.length)) return;
    if (a.obs.length === AUTO_NEUTRAL_STEPS[AUTO_NEUTRAL_STEPS.length - 1]) this.auto = null;
    const fit = this.t.fit;
    for (const o of a.obs) fit.calibrate(o);
    fit.finishCalibration();
    this.made = true;
    this.scoreNeutral = medians(a.scores);
    this.automatic = true;
  }

  /** After a successful fit: an expression capture (after a neutral) records the targets' motion. */
  fitted(): void {
    if (this.capture && this.calibrated) this.capture.frames.push(this.t.withoutErrors(this.t.fit.delta()));
  }

  /** A frame is done: an expression capture whose time is up is learnt. */
  frameEnded(frameTimeMs: number): void {
    if (this.capture && frameTimeMs >= this.capture.until) this.finishCapture();
  }

  /** Ends the expression capture with the frames it has (none: every target is weak). */
  finishCapture(): void {
    const c = this.capture;
    if (!c) return;
    this.capture = null;
    const { basis, fit } = this.t;
    const rows = FIT_LANDMARKS * 3;
    const captured = personalShapes(c.frames, basis.basis, rows, c.ks);
    const { gains, frames } = captured;
    const shapes = c.learn === 'gain' ? scaledShapes(basis.basis, rows, c.ks, gains) : captured.shapes;
    const learnt: string[] = [], weak: string[] = [];
    c.ks.forEach((k, j) => {
      const name = basis.names[k];
      if (!(gains[j] >= MIN_SHAPE_GAIN)) { weak.push(name); return; }
      this.shapeGains.set(name, gains[j]);
      fit.setTargetShape(k, shapes[j]);
      learnt.push(name);
    });
    c.done({ frames, learnt, weak });
  }
}

/** Per column, the median of the rows. */
function medians(rows: Float32Array[]): Float32Array {
  const out = new Float32Array(rows[0].length);
  const col = new Float32Array(rows.length);
  for (let k = 0; k < out.length; k++) {
    rows.forEach((r, f) => { col[f] = r[k]; });
    col.sort();
    out[k] = rows.length % 2 ? col[rows.length >> 1] : 0.5 * (col[rows.length / 2 - 1] + col[rows.length / 2]);
  }
  return out;
}
