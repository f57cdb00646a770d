/**
 * The tracker's calibrations, recorded from the tracked frames themselves: *Calibrate neutral*
 * (the relaxed face becomes the fit's personal neutral and the head's rest), the automatic neutral
 * before it, and the guided *Calibrate expressions* (per held expression, its captured landmark
 * motion becomes a target's tracking shape or scales it, personal-shape.ts; and the blendshape
 * network's reading of it scales that target's score, so this face's full expression reads 1).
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
 * The least rise of a target's blendshape score over its neutral reading that a captured
 * expression must show for the score to be rescaled (below it the score is left as the network
 * gives it).
 */
export const MIN_SCORE_RISE = 0.2;

/**
 * The automatic neutral: until *Calibrate neutral* is pressed, the frames whose blendshape scores
 * all read a relaxed face (each expression score, gaze aside, at most AUTO_NEUTRAL_MAX_SCORE) make a
 * provisional personal neutral, as *Calibrate neutral* makes one: from the first such frame, made
 * again from all of them at each count of AUTO_NEUTRAL_STEPS, the last being final. A face the
 * network does not read that relaxed (a resting mouth it takes for a shrug) gets one from the
 * quietest of its first frames (by their largest expression score) until a relaxed frame comes:
 * at each [frames seen, quietest kept] of AUTO_NEUTRAL_FALLBACK, the last being the quietest
 * AUTO_NEUTRAL_QUIETEST of AUTO_NEUTRAL_WINDOW frames.
 */
export const AUTO_NEUTRAL_STEPS: readonly number[] = [1, 3, 8, 20];
export const AUTO_NEUTRAL_MAX_SCORE = 0.3;
export const AUTO_NEUTRAL_WINDOW = 15;
export const AUTO_NEUTRAL_QUIETEST = 5;
export const AUTO_NEUTRAL_FALLBACK: readonly (readonly [number, number])[] = [[1, 1], [5, 2], [AUTO_NEUTRAL_WINDOW, AUTO_NEUTRAL_QUIETEST]];

/** The fewest frames a neutral calibration with a time limit records (`Calibration.neutral`). */
export const MIN_CALIBRATION_FRAMES = 8;

/**
 * How a guided expression is learnt from the landmarks: 'shape', the face's own captured motion
 * replaces the rig's shape (for motion the network reports in a shape of its own, such as the
 * jaw's); 'gain', the rig's shape is kept and scaled by how strongly the face showed it; 'score',
 * the landmarks learn nothing (only the blendshape score is rescaled).
 */
export type ExpressionLearning = 'shape' | 'gain' | 'score';

/** One step of the guided expression calibration. */
export interface GuidedExpression {
  label: string;
  /** What the studio asks the user to do. */
  prompt: string;
  /** The targets that learn from it (ARKit names), each made fully by the expression asked for. */
  targets: string[];
  learn: ExpressionLearning;
}

/**
 * The guided expression calibration (`Tracker.calibrateExpression`, one step each, each optional):
 * what the studio asks for, which targets learn from it, and how. Only the jaw learns a shape of
 * its own (docs/tracking.md says why); the rest learn gains.
 */
export const GUIDED_EXPRESSIONS: readonly GuidedExpression[] = [
  { label: 'mouth open', prompt: 'Open your mouth as wide as you comfortably can, and hold it…', targets: ['jawOpen'], learn: 'shape' },
  { label: 'smile', prompt: 'Smile as broadly as you can, and hold it…', targets: ['mouthSmileLeft', 'mouthSmileRight'], learn: 'gain' },
  { label: 'pucker', prompt: 'Pucker your lips as for a kiss, and hold it…', targets: ['mouthPucker'], learn: 'gain' },
  { label: 'brows up', prompt: 'Raise your eyebrows as high as they go, and hold them…', targets: ['browInnerUp', 'browOuterUpLeft', 'browOuterUpRight'], learn: 'gain' },
  { label: 'blink', prompt: 'Close your eyes gently and keep them closed until the next step…', targets: ['eyeBlinkLeft', 'eyeBlinkRight'], learn: 'gain' },
  { label: 'puff', prompt: 'Puff your cheeks out with air, and hold it…', targets: ['cheekPuff'], learn: 'gain' },
  { label: 'sneer', prompt: 'Wrinkle your nose in a sneer, and hold it…', targets: ['noseSneerLeft', 'noseSneerRight'], learn: 'gain' },
];

interface NeutralRecording { frames: number; durationMs: number; startMs: number; seen: number; scores: Float32Array[]; done: (r: { frames: number; recorded: number }) => void }
/**
 * What an expression step learnt: `learnt` targets (by their landmarks, their score or both), the
 * `weak` ones (neither moved enough), and per target what was measured: `shape`, the landmarks'
 * motion as a share of the rig's own, `score`, the blendshape score's rise over its neutral reading.
 */
export interface ExpressionResult { frames: number; learnt: string[]; weak: string[]; measured?: Record<string, { shape: number; score: number }> }
interface ExpressionRecording { ks: number[]; learn: ExpressionLearning; until: number; durationMs: number; frames: Float32Array[]; scores: Float32Array[]; done: (r: ExpressionResult) => void }

export class Calibration {
  /** Per personal target: the capture's share of the rig's own motion (projection; 1 = as much). */
  readonly shapeGains = new Map<string, number>();
  /**
   * Per basis target: the factor its blendshape score is scaled by, above its neutral reading
   * (1 until an expression step measured this face's full reading of it).
   */
  readonly scoreGains: Float32Array;
  /** The targets an expression step learnt (by their landmarks, their score or both). */
  readonly personal = new Set<string>();
  private neutralRec: NeutralRecording | null = null;
  private capture: ExpressionRecording | null = null;
  /** The blendshape network's reading of the relaxed face (per score, the median over the neutral's frames), or null. */
  scoreNeutral: Float32Array | null = null;
  /** The automatic neutral's frames so far (null: not collecting: it is made, or a calibration took over, or it is off). */
  private auto: { obs: Float32Array[]; scores: Float32Array[]; seen: { obs: Float32Array; scores: Float32Array; level: number }[] } | null = null;
  /** Which of the network's scores are expressions (not gaze, not '_neutral'), and per basis target its score's index (−1: none); made when the labels are known. */
  private expressionIdx: Int32Array | null = null;
  private targetIdx: Int32Array | null = null;
  /** Whether the neutral in use is the automatic one (no *Calibrate neutral* yet). */
  automatic = false;
  private made = false;

  /**
   * `labels`: the blendshape network's score labels (asked for when the first scores arrive; empty
   * or null: it does not run); `autoNeutral`: make the automatic neutral; `personalScores`: the
   * expression steps rescale the scores.
   */
  constructor(private readonly t: TrackingFit, private readonly head: HeadFilter, private readonly labels: (() => readonly string[]) | null = null, private readonly makesAutomatic = true, private readonly personalScores = true) {
    this.scoreGains = new Float32Array(t.basis.names.length).fill(1);
    if (labels && makesAutomatic) this.auto = { obs: [], scores: [], seen: [] };
  }

  /**
   * Makes the automatic neutral again from the next frames, as from the first (the neutral in use
   * stays until then), when it is the one in use or none is made yet: after the way observations
   * are made changes (the camera's field of view). A pressed *Calibrate neutral* is left alone.
   */
  restartAutomatic(): void {
    if (this.labels && this.makesAutomatic && !this.neutralRec && (this.automatic || !this.made)) this.auto = { obs: [], scores: [], seen: [] };
  }

  /** Per basis target, the index of its score in the network's labels (−1: none); null until the labels are known. */
  scoreIndex(): Int32Array | null {
    if (!this.targetIdx) {
      const labels = this.labels?.() ?? [];
      if (!labels.length) return null;
      this.targetIdx = Int32Array.from(this.t.basis.names, (n) => labels.indexOf(n));
      this.expressionIdx = Int32Array.from(labels.flatMap((n, i) => (n === '_neutral' || n.startsWith('eyeLook') ? [] : [i])));
    }
    return this.targetIdx;
  }

  /** The largest expression score of a frame (gaze and '_neutral' aside). */
  private level(s: Float32Array): number {
    let m = 0;
    for (const i of this.expressionIdx!) m = Math.max(m, s[i]);
    return m;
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
  expression(targets: string[], durationMs: number, learn: ExpressionLearning): Promise<ExpressionResult> {
    const ks = targets.map((n) => this.t.basis.names.indexOf(n)).filter((k) => k >= 0);
    if (!ks.length) return Promise.resolve({ frames: 0, learnt: [], weak: [] });
    return new Promise((done) => { this.capture = { ks, learn, until: -1, durationMs, frames: [], scores: [], done }; });
  }

  /** Ends an expression capture without learning anything from it (a skipped step): resolves it with no targets. */
  skipCapture(): void {
    const c = this.capture;
    if (!c) return;
    this.capture = null;
    c.done({ frames: 0, learnt: [], weak: [] });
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
    if (scores && this.capture && this.calibrated) this.capture.scores.push(scores.slice());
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

  /**
   * The automatic neutral: a relaxed frame (by its scores) is kept, and at each step's count the
   * kept frames make the neutral; until the first, the quietest of the first frames make one
   * (AUTO_NEUTRAL_FALLBACK).
   */
  private autoNeutral(obs: Float32Array, scores: Float32Array | null): void {
    const a = this.auto;
    if (!a || !scores || !this.scoreIndex() || !this.expressionIdx!.length) return;
    const level = this.level(scores);
    if (!a.obs.length && a.seen.length < AUTO_NEUTRAL_WINDOW) {
      a.seen.push({ obs: obs.slice(), scores: scores.slice(), level });
      const step = AUTO_NEUTRAL_FALLBACK.find(([seen]) => seen === a.seen.length);
      if (step && level > AUTO_NEUTRAL_MAX_SCORE) {
        const quiet = [...a.seen].sort((x, y) => x.level - y.level).slice(0, step[1]);
        this.makeAutoNeutral(quiet.map((q) => q.obs), quiet.map((q) => q.scores));
      }
    }
    if (level > AUTO_NEUTRAL_MAX_SCORE) return;
    a.obs.push(obs.slice());
    a.scores.push(scores.slice());
    a.seen = [];
    if (!AUTO_NEUTRAL_STEPS.includes(a.obs.length)) return;
    if (a.obs.length === AUTO_NEUTRAL_STEPS[AUTO_NEUTRAL_STEPS.length - 1]) this.auto = null;
    this.makeAutoNeutral(a.obs, a.scores);
  }

  private makeAutoNeutral(obs: Float32Array[], scores: Float32Array[]): void {
    const fit = this.t.fit;
    for (const o of obs) fit.calibrate(o);
    fit.finishCalibration();
    this.made = true;
    this.scoreNeutral = medians(scores);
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
    const measured: Record<string, { shape: number; score: number }> = {};
    const idx = this.scoreIndex();
    c.ks.forEach((k, j) => {
      const name = basis.names[k];
      // the network's reading of this face's full expression: the mean of the third of the frames that read it most
      const rise = idx && idx[k] >= 0 && c.scores.length ? topThirdMean(c.scores.map((s) => s[idx[k]] - (this.scoreNeutral ? this.scoreNeutral[idx[k]] : 0))) : 0;
      const byShape = c.learn !== 'score' && gains[j] >= MIN_SHAPE_GAIN, byScore = this.personalScores && rise >= MIN_SCORE_RISE;
      measured[name] = { shape: gains[j], score: rise };
      if (!byShape && !byScore) { weak.push(name); return; }
      if (byShape) {
        this.shapeGains.set(name, gains[j]);
        fit.setTargetShape(k, shapes[j]);
      }
      if (byScore) this.scoreGains[k] = 1 / rise;
      this.personal.add(name);
      learnt.push(name);
    });
    c.done({ frames: Math.max(frames, Math.ceil(c.scores.length / 3)), learnt, weak, measured });
  }
}

/** The mean of the largest third of the values. */
function topThirdMean(v: number[]): number {
  const top = [...v].sort((a, b) => b - a).slice(0, Math.max(1, Math.ceil(v.length / 3)));
  return top.reduce((a, b) => a + b, 0) / top.length;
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
