/**
 * The core's auto-rig steps (`wasm-core/src/rigging/`): non-rigid ICP registration of the template
 * onto a head, deformation transfer of the template's targets onto the registered copy and from
 * there onto the head's own vertices, keeping lids out of eyeballs, and example-based
 * personalisation (Li et al. 2010). All positions are flat x y z arrays in the template's frame.
 *
 * @example
 * const reg = new Registration(template, head, landmarks);
 * while (!reg.done) reg.step();           // one correspondence + solve round per call
 * const t = new TemplateTransfer(template, reg.positions(), headPositions, { near, far });
 * const headDelta = t.carry(t.templateShape(targetDelta));
 * reg.free(); t.free();
 */
import { RegistrationCore, TransferCore, keep_outside_sphere, personalise_targets } from './pkg/blendface_core.js';
import { guard } from './memory';

export interface Surface { positions: Float32Array; triangles: Uint32Array }
export interface SurfaceLandmarks { vertex: Uint32Array; point: Float32Array; weight: Float32Array }

export interface RegistrationOptions {
  /** λ of each stage (default 1, 0.1, …, 1e-7). */
  stiffness?: number[];
  /** Correspondence/solve rounds per stage (default 3). */
  rounds?: number;
  /** Landmark weight β (default 1). */
  landmarkWeight?: number;
  /** Drop correspondences farther than this fraction of the template's size (default 0.06). */
  reject?: number;
  /** Drop correspondences whose normals' cosine is below this (default 0.3). */
  normalCos?: number;
  /** 0 point-to-point … 1 point-to-plane (default 0.5). */
  plane?: number;
}

/** A non-rigid ICP registration in progress (see `rigging/nicp.rs`). */
export class Registration {
  private raw: RegistrationCore;
  constructor(template: Surface, head: Surface, lm: SurfaceLandmarks, o: RegistrationOptions = {}) {
    this.raw = guard(() => new RegistrationCore(template.positions, template.triangles, head.positions, head.triangles, lm.vertex, lm.point, lm.weight,
      Float64Array.from(o.stiffness ?? []), o.rounds ?? 3, o.landmarkWeight ?? 1, o.reject ?? 0.06, o.normalCos ?? 0.3, o.plane ?? 0.5));
  }
  /** One round; returns the fraction done. */
  step(): number { return guard(() => this.raw.step()); }
  get done(): boolean { return this.raw.done(); }
  positions(): Float32Array { return this.raw.positions(); }
  /** The last round's RMS fit distance, accepted correspondences and landmark RMS. */
  report(): { fitRms: number; accepted: number; landmarkRms: number } {
    const r = this.raw.report();
    return { fitRms: r[0], accepted: r[1], landmarkRms: r[2] };
  }
  /** Distance from each point to the head's surface (Infinity beyond `reach`). */
  distances(points: Float32Array, reach: number): Float64Array { return this.raw.distances(points, reach); }
  free() { this.raw.free(); }
}

export interface TransferOptions {
  /** Head vertices within this distance of the registered template move fully (template units). */
  near: number;
  /** …fading to still at this distance. */
  far: number;
  /** Template vertices a target moves less than this are held in place (default 1e-4). */
  holdBelow?: number;
}

/** Deformation transfer to the registered template and the binding onto the head (see `rigging/transfer.rs`). */
export class TemplateTransfer {
  private raw: TransferCore;
  constructor(template: Surface, registered: Float32Array, head: Float32Array, o: TransferOptions) {
    this.raw = guard(() => new TransferCore(template.positions, template.triangles, registered, head, o.near, o.far, o.holdBelow ?? 1e-4));
  }
  /** The registered template's displacement for a template target's delta. */
  templateShape(delta: Float32Array): Float32Array { return guard(() => this.raw.template_shape(delta)); }
  /** The head's displacement for a registered-template displacement (`naive`: nearest vertex copy). */
  carry(templateDelta: Float32Array, naive = false): Float32Array { return guard(() => this.raw.carry(templateDelta, naive)); }
  /** Per head vertex, how much the template moves it (0…1). */
  weights(): Float32Array { return this.raw.weights(); }
  free() { this.raw.free(); }
}

/** Pushes vertices a delta carries into the sphere back out to radius + margin; returns how many. */
export function keepOutsideSphere(rest: Float32Array, delta: Float32Array, center: ArrayLike<number>, radius: number, margin: number): number {
  return guard(() => keep_outside_sphere(rest, delta, Float32Array.from(center), radius, margin));
}

export interface PersonaliseOptions {
  /** β, the pull towards the prior targets (default 0.05). */
  prior?: number;
  /** γ, the pull of each example's weights towards the ones given (default 0.05). */
  keepWeights?: number;
  /** Alternations of targets and weights (default 3). */
  rounds?: number;
  /** Li et al.'s locality weight ((1 + m) / (κ + m))^θ on the prior's pull, m the prior's motion at a vertex over its largest (default κ 0.1, θ 2). */
  kappa?: number;
  theta?: number;
  /** Fit each target's amplitude as well (the prior's shape at the scale the examples show; default true; per vertex only). */
  amplitude?: boolean;
  /** With `amplitude`, a 3 × 3 map per target instead of a scale (the prior's motion may turn and stretch along an axis as well as scale; default true). */
  linear?: boolean;
  /** The mesh the targets live on (its neutral and triangles): given, the targets are fitted in deformation-gradient space, as Li et al. do; without, per vertex (default: none). */
  mesh?: { positions: Float32Array; triangles: Uint32Array };
}

/**
 * Li et al. 2010: targets near `prior` (k deltas) that reproduce the `examples` (deltas from the
 * neutral) at their approximate `weights` (one row of k per example, refined in place).
 */
export function personaliseTargets(prior: Float32Array[], examples: Float32Array[], weights: Float64Array[], o: PersonaliseOptions = {}): Float32Array[] {
  const k = prior.length, len = prior[0]?.length ?? 0;
  const flatW = new Float64Array(examples.length * k);
  weights.forEach((w, j) => flatW.set(w, j * k));
  const cat = (xs: Float32Array[]) => { const out = new Float32Array(xs.length * len); xs.forEach((x, i) => out.set(x, i * len)); return out; };
  const out = guard(() => personalise_targets(cat(prior), k, cat(examples), examples.length, flatW, o.prior ?? 0.05, o.keepWeights ?? 0.05, o.rounds ?? 3, o.kappa ?? 0.1, o.theta ?? 2, o.amplitude ?? true, o.linear ?? true, o.mesh?.positions ?? new Float32Array(0), o.mesh?.triangles ?? new Uint32Array(0)));
  weights.forEach((w, j) => w.set(flatW.subarray(j * k, (j + 1) * k)));
  return prior.map((_, i) => out.slice(i * len, (i + 1) * len));
}
