/**
 * The Mocap panel: for the selected marker take, solve it again by another method (joint, direct,
 * or on the actor's own blendshapes, Ribera et al.), and Deng et al.'s reference pairs — a frame of
 * the take paired with the pose the user made for it with sliders and drags — mapped onto every
 * frame as a new take of the loaded rig's own targets, with the map's leave-one-out error shown;
 * and *Clean with database* for any take, the other takes as the database (Chai et al. 2003).
 * It only calls the callbacks it is given; main.ts wires them to the takes and the pose.
 */
import { el } from './el';

export type MocapMethod = 'joint' | 'direct' | 'ribera';

export interface MocapActions {
  /** Solve the selected marker take again by `method`, as a new take. */
  resolve(method: MocapMethod): void;
  /** Pair the selected marker take's current frame with the pose as it is now. */
  addPair(): void;
  clearPairs(): void;
  /** Map the selected marker take through the pairs, as a new take. */
  applyPairs(): void;
  /** Show the selected marker take's markers on the face to drag them to other places (on), or stop (off); false: refused (the reason said). */
  placeMarkers(on: boolean): boolean;
  /** Forget the places dragged by hand for this marker set. */
  resetPlacement(): void;
  /** Clean the selected take (any take) against the other takes as the motion database (Chai et al.), as a new take. */
  clean(k: number, windowS: number): void;
}

const METHODS: [MocapMethod, string, string][] = [
  ['joint', 'Joint', 'Head pose and weights fitted together on the raw markers (the default)'],
  ['direct', 'Direct', 'The head taken out first, then the weights of each frame'],
  ['ribera', 'Actor blendshapes', 'The actor\'s own blendshapes learnt from this take as a range of motion (Ribera et al. 2017), then solved on them'],
];

export class MocapPanel {
  readonly root = el('details', { className: 'rig-panel mocap-panel', id: 'mocap-panel' });
  readonly method = el('select', { id: 'mocap-method', title: 'How the markers become weights' }, ...METHODS.map(([v, t, title]) => el('option', { value: v, textContent: t, title })));
  /** The markers the head's motion is taken from (the skull's, or the take's stillest; the user may pick others). */
  readonly head = el('select', { id: 'mocap-head', className: 'mocap-head-markers', multiple: true, size: 4, title: 'The markers the head\'s rigid motion is fitted on (Ctrl-click to pick several; at least 3)' });
  private headLabel = el('label', { className: 'mocap-label', textContent: 'Head markers (the head\'s motion is fitted on these)' });
  readonly status = el('div', { id: 'mocap-status', className: 'mocap-status' });
  /** The solve's progress (shown while a take is solved). */
  readonly progress = el('progress', { id: 'mocap-progress', className: 'mocap-progress', max: 1, value: 0, hidden: true });
  readonly pairs = el('span', { id: 'mocap-pairs', textContent: 'no pairs' });
  readonly k = el('input', { id: 'clean-k', type: 'number', min: '2', max: '200', step: '1', value: '24', title: 'Nearest database windows per frame' });
  readonly windowS = el('input', { id: 'clean-window', type: 'number', min: '0', max: '2', step: '0.05', value: '0.2', title: 'Half-width of the window compared, seconds' });
  /** Buttons that need a marker take selected, and those that need any take. */
  private markerButtons: HTMLButtonElement[] = [];
  private takeButtons: HTMLButtonElement[] = [];
  private cleanBtn: HTMLButtonElement;
  private placeBtn: HTMLButtonElement;
  /** Whether the markers are shown for placing. */
  placing = false;

  /** `preview`: the take as performed, shown beside the rig while pairing (source-preview.ts). */
  constructor(container: HTMLElement, a: MocapActions, preview?: HTMLCanvasElement) {
    const btn = (list: HTMLButtonElement[], id: string, text: string, title: string, on: () => void) => {
      const b = el('button', { id, textContent: text, title });
      b.addEventListener('click', on);
      list.push(b);
      return b;
    };
    const row = (...kids: (Node | string)[]) => el('div', { className: 'edit-row' }, ...kids);
    const hint = (text: string) => el('p', { className: 'mocap-hint', textContent: text });
    const head = (text: string) => el('div', { className: 'mocap-head', textContent: text });
    this.placeBtn = btn(this.markerButtons, 'mocap-place', 'Place markers', 'Show the markers on the face and drag them to other places (kept in this browser for this marker set)', () => this.setPlacing(!this.placing, a));
    this.root.append(
      el('summary', { textContent: 'Mocap' }),
      head('Marker takes'),
      hint('Select a marker take (C3D, TRC or marker CSV) in the takes list. Place markers, then drag one to another point of the face; Solve again uses the new places.'),
      row(this.placeBtn, btn(this.markerButtons, 'mocap-place-reset', 'Reset places', 'Forget the places dragged by hand for this marker set', () => a.resetPlacement())),
      this.headLabel,
      this.head,
      row('Method ', this.method, btn(this.markerButtons, 'mocap-resolve', 'Solve again', 'Solve the selected marker take again by this method, as a new take', () => a.resolve(this.method.value as MocapMethod))),
      head('Reference pairs (Deng et al.)'),
      hint('Any take onto this rig, whatever its targets: pause on a frame, pose the rig to match the take (shown below as performed), and pair them; a few spread over the take.'),
      ...(preview ? [preview] : []),
      row(btn(this.takeButtons, 'mocap-add-pair', 'Pair frame ↔ pose', 'Pair the take\'s current frame with the pose as it is now', () => a.addPair()), this.pairs,
        btn(this.takeButtons, 'mocap-clear-pairs', 'Clear', 'Forget the pairs', () => a.clearPairs())),
      row(btn(this.takeButtons, 'mocap-apply-pairs', 'Map take from pairs', 'Map every frame of the take through the pairs onto this rig\'s targets, as a new take', () => a.applyPairs())),
      head('Clean with database (Chai et al.)'),
      hint('Any selected take, against the other takes as examples of real motion.'),
      row('K ', this.k, ' window ±', this.windowS, ' s ', (this.cleanBtn = el('button', { id: 'clean-take', textContent: 'Clean', title: 'Clean the selected take against the other takes, as a new take' }))),
      this.progress,
      this.status,
    );
    this.cleanBtn.addEventListener('click', () => a.clean(Number(this.k.value), Number(this.windowS.value)));
    container.append(this.root);
    this.setSelection(null, false, false);
    this.setHeadMarkers([], []);
  }

  /** Turns placing on or off (the button shows which) and tells `a`. */
  setPlacing(on: boolean, a?: MocapActions) {
    if (a && !a.placeMarkers(on)) on = false;
    this.placing = on;
    this.placeBtn.setAttribute('aria-pressed', String(on));
    this.placeBtn.textContent = on ? 'Done placing' : 'Place markers';
  }

  /**
   * The selected take (its name; null: none) enables the panel: `marker`, whether it is a marker
   * take (placing and solving again), `others`, whether other takes can be its database.
   */
  setSelection(name: string | null, marker: boolean, others: boolean) {
    for (const b of this.markerButtons) b.disabled = !name || !marker;
    this.method.disabled = this.head.disabled = !name || !marker;
    for (const b of this.takeButtons) b.disabled = !name;
    this.cleanBtn.disabled = this.k.disabled = this.windowS.disabled = !name || !others;
    if (!name) this.status.textContent = 'No take selected.';
    else if (name !== this.shown) this.status.textContent = `${marker ? 'Marker take' : 'Take'} "${name}".`;
    this.shown = name;
  }
  private shown: string | null = null;

  /** Lists a marker take's labels with `chosen` selected as its head markers (none: empty list). */
  setHeadMarkers(labels: string[], chosen: string[]) {
    const on = new Set(chosen);
    this.head.replaceChildren(...labels.map((l) => el('option', { value: l, textContent: l, selected: on.has(l) })));
    this.head.hidden = this.headLabel.hidden = !labels.length;
  }

  /** The head markers picked. */
  chosenHead(): string[] {
    return Array.from(this.head.selectedOptions, (o) => o.value);
  }

  /** Shows the solve's progress (0 … 1), or hides the bar (null). */
  setProgress(fraction: number | null) {
    this.progress.hidden = fraction === null;
    if (fraction !== null) this.progress.value = fraction;
  }

  setPairs(n: number) {
    this.pairs.textContent = n === 0 ? 'no pairs' : n === 1 ? '1 pair' : `${n} pairs`;
  }

  say(text: string) {
    this.status.textContent = text;
  }
}
