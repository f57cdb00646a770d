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
  readonly status = el('div', { id: 'mocap-status', className: 'mocap-status' });
  readonly pairs = el('span', { id: 'mocap-pairs', textContent: 'no pairs' });
  readonly k = el('input', { id: 'clean-k', type: 'number', min: '2', max: '200', step: '1', value: '24', title: 'Nearest database windows per frame' });
  readonly windowS = el('input', { id: 'clean-window', type: 'number', min: '0', max: '2', step: '0.05', value: '0.2', title: 'Half-width of the window compared, seconds' });
  private buttons: HTMLButtonElement[] = [];
  private cleanBtn: HTMLButtonElement;

  constructor(container: HTMLElement, a: MocapActions) {
    const btn = (id: string, text: string, title: string, on: () => void) => {
      const b = el('button', { id, textContent: text, title });
      b.addEventListener('click', on);
      this.buttons.push(b);
      return b;
    };
    const row = (...kids: (Node | string)[]) => el('div', { className: 'edit-row' }, ...kids);
    this.root.append(
      el('summary', { textContent: 'Mocap' }),
      el('p', { className: 'mocap-hint', textContent: 'Select a marker take (C3D, TRC or marker CSV) in the takes list.' }),
      row('Method ', this.method, btn('mocap-resolve', 'Solve again', 'Solve the selected marker take again by this method, as a new take', () => a.resolve(this.method.value as MocapMethod))),
      el('p', { className: 'mocap-hint', textContent: 'Reference pairs (Deng et al.): pause on a frame, pose the rig to match it, and pair them; a few spread over the take.' }),
      row(btn('mocap-add-pair', 'Pair frame ↔ pose', 'Pair the take\'s current frame with the pose as it is now', () => a.addPair()), this.pairs,
        btn('mocap-clear-pairs', 'Clear', 'Forget the pairs', () => a.clearPairs())),
      row(btn('mocap-apply-pairs', 'Map take from pairs', 'Map every frame of the take through the pairs onto this rig\'s targets, as a new take', () => a.applyPairs())),
      el('p', { className: 'mocap-hint', textContent: 'Clean with database (Chai et al.): any selected take, against the other takes as examples of real motion.' }),
      row('K ', this.k, ' window ±', this.windowS, ' s ', (this.cleanBtn = el('button', { id: 'clean-take', textContent: 'Clean', title: 'Clean the selected take against the other takes, as a new take' }))),
      this.status,
    );
    this.cleanBtn.addEventListener('click', () => a.clean(Number(this.k.value), Number(this.windowS.value)));
    container.append(this.root);
    this.setMarkerTake(null);
    this.setCleanable(false);
  }

  /** Whether a take is selected and there are others to clean it with. */
  setCleanable(on: boolean) {
    this.cleanBtn.disabled = !on;
    this.k.disabled = this.windowS.disabled = !on;
  }

  /** The selected take's marker name (null: not a marker take) enables the panel. */
  setMarkerTake(name: string | null) {
    for (const b of this.buttons) b.disabled = !name;
    this.method.disabled = !name;
    if (!name) this.status.textContent = 'No marker take selected.';
    else if (this.status.textContent === 'No marker take selected.') this.status.textContent = `Marker take "${name}".`;
  }

  setPairs(n: number) {
    this.pairs.textContent = n === 0 ? 'no pairs' : n === 1 ? '1 pair' : `${n} pairs`;
  }

  say(text: string) {
    this.status.textContent = text;
  }
}
