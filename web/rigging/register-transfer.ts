/**
 * The auto-rig's heavy part, in the template's frame (a worker runs it, see rig-worker.ts):
 * non-rigid ICP of the template onto the head with the landmarks, then each template shape's
 * deformation transfer onto the registered template and its binding onto the head's vertices.
 *
 * @example
 * const out = registerAndTransfer(input, (f, what) => post(f, what), () => cancelled);
 * out.deltas[k]; // the head's displacement for template shape k (template frame)
 */
import { Registration, TemplateTransfer, type RegistrationOptions, type Surface, type SurfaceLandmarks } from '../core';

export interface RigInput {
  template: Surface;
  /** Each template shape's skin delta. */
  shapes: Float32Array[];
  /**
   * Per shape, the shape it corrects (an index into `shapes`) or −1: a corrective is transferred
   * on top of its base, as (base + corrective) − base, since it is only ever seen with it
   * (ARKit's mouthClose closes the lips of a jaw that jawOpen opened). Default: none.
   */
  bases?: number[];
  /** The head in the template's frame. */
  head: Surface;
  landmarks: SurfaceLandmarks;
  registration?: RegistrationOptions;
  /** Head vertices within `near` of the registered template move fully, none beyond `far` (template units). */
  near: number;
  far: number;
  /** Also carry each shape the naive way (nearest template vertex, no transfer), for measuring. */
  naive?: boolean;
}

export interface RigOutput {
  registered: Float32Array;
  report: { fitRms: number; accepted: number; landmarkRms: number };
  /** Per shape, the head's displacement (template frame). */
  deltas: Float32Array[];
  naive: Float32Array[];
  /** Per head vertex, how much the template moves it. */
  reach: Float32Array;
  timings: { nicpMs: number; transferMs: number };
}

export class Cancelled extends Error {}

export function registerAndTransfer(input: RigInput, progress: (fraction: number, what: string) => void, cancelled: () => boolean = () => false): RigOutput {
  const t0 = performance.now();
  const reg = new Registration(input.template, input.head, input.landmarks, input.registration);
  let registered: Float32Array, report: RigOutput['report'];
  try {
    while (!reg.done) {
      if (cancelled()) throw new Cancelled('cancelled');
      progress(0.5 * reg.step(), 'fitting the template to the head');
    }
    registered = reg.positions();
    report = reg.report();
  } finally {
    reg.free();
  }
  const t1 = performance.now();
  const transfer = new TemplateTransfer(input.template, registered, input.head.positions, { near: input.near, far: input.far });
  const deltas: Float32Array[] = [], naive: Float32Array[] = [];
  try {
    const onRegistered: Float32Array[] = [];
    const shapeOnRegistered = (k: number): Float32Array => {
      if (onRegistered[k]) return onRegistered[k];
      const b = input.bases?.[k] ?? -1;
      const s = input.shapes[k];
      if (b < 0 || b === k) return (onRegistered[k] = transfer.templateShape(s));
      const base = shapeOnRegistered(b);
      const both = transfer.templateShape(s.map((v, i) => v + input.shapes[b][i]));
      return (onRegistered[k] = both.map((v, i) => v - base[i]));
    };
    input.shapes.forEach((s, k) => {
      if (cancelled()) throw new Cancelled('cancelled');
      deltas.push(transfer.carry(shapeOnRegistered(k)));
      if (input.naive) naive.push(transfer.carry(s, true));
      progress(0.5 + (0.5 * (k + 1)) / input.shapes.length, 'transferring the targets');
    });
    return { registered, report, deltas, naive, reach: transfer.weights(), timings: { nicpMs: t1 - t0, transferMs: performance.now() - t1 } };
  } finally {
    transfer.free();
  }
}
