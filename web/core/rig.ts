import { RigCore } from './pkg/blendface_core.js';
import { HeapView, coreMemory, guard } from './memory';

/** One shape of a target: the delta reached at `knot`, dense (xyz per vertex) or sparse. */
export interface CoreShape {
  knot: number;
  /** x y z per vertex (dense), or per listed vertex when `indices` is given. */
  delta: Float32Array;
  indices?: Uint32Array;
}
export interface CoreTarget {
  name: string;
  shapes: CoreShape[];
  /** Weight range (default [0, 1]). */
  lo?: number;
  hi?: number;
  /** A combination (corrective) target: the indices of the targets whose weights' product drives it. */
  drivers?: number[];
}
/** A pinned surface point for direct manipulation. */
export interface CorePin {
  vertices: [number, number, number];
  bary: [number, number, number];
  target: [number, number, number];
  /** View-plane axes for the dragged pin (only the in-plane miss counts); omit to hold in 3D. */
  plane?: { u: [number, number, number]; v: [number, number, number] };
}

/**
 * A rig in the Wasm core: neutral + sparse delta targets with in-betweens (survey Eq 2.3), evaluated
 * by Eq 2.4 into a heap view; direct manipulation solves on the same weights.
 *
 * @example
 * const rig = CoreRig.create(neutral, targets);
 * rig.weights.set(w); rig.updateCoefficients(); mesh.morphTargetInfluences = [...rig.coefficients];
 */
export class CoreRig {
  private raw: RigCore;
  private w: HeapView<Float32Array>;
  private c: HeapView<Float32Array>;
  private out: HeapView<Float32Array>;
  private info: HeapView<Float64Array>;
  readonly names: string[];

  private constructor(raw: RigCore, names: string[]) {
    this.raw = raw;
    this.names = names;
    this.w = new HeapView(Float32Array, () => raw.weights_ptr(), () => raw.target_count());
    this.c = new HeapView(Float32Array, () => raw.coeffs_ptr(), () => raw.shape_count());
    this.out = new HeapView(Float32Array, () => raw.out_ptr(), () => raw.vertex_count() * 3);
    this.info = new HeapView(Float64Array, () => raw.info_ptr(), () => 3);
    this.m = new HeapView(Float32Array, () => raw.morphed_ptr(), () => raw.vertex_count() * 3);
    this.coeffsFor = new Float32Array(raw.target_count()).fill(NaN);
  }

  /** Builds a rig; throws with the core's message on bad input (non-finite data, bad knots...). */
  static create(neutral: Float32Array, targets: CoreTarget[]): CoreRig {
    return guard(() => CoreRig.build(neutral, targets));
  }

  private static build(neutral: Float32Array, targets: CoreTarget[]): CoreRig {
    const raw = new RigCore(neutral);
    try {
      const nv = neutral.length / 3;
      for (const t of targets) {
        const counts: number[] = [];
        const idx: number[] = [];
        const xyz: number[] = [];
        for (const s of t.shapes) {
          if (s.indices) {
            counts.push(s.indices.length);
            for (let j = 0; j < s.indices.length; j++) {
              idx.push(s.indices[j]);
              xyz.push(s.delta[j * 3], s.delta[j * 3 + 1], s.delta[j * 3 + 2]);
            }
          } else {
            let c = 0;
            for (let i = 0; i < nv; i++) {
              const x = s.delta[i * 3], y = s.delta[i * 3 + 1], z = s.delta[i * 3 + 2];
              if (x !== 0 || y !== 0 || z !== 0) { idx.push(i); xyz.push(x, y, z); c++; }
            }
            counts.push(c);
          }
        }
        raw.add_target(t.name, t.lo ?? 0, t.hi ?? 1, Float32Array.from(t.shapes.map((s) => s.knot)), Uint32Array.from(counts), Uint32Array.from(idx), Float32Array.from(xyz));
      }
      targets.forEach((t, k) => { if (t.drivers?.length) raw.set_drivers(k, Uint32Array.from(t.drivers)); });
    } catch (e) {
      raw.free();
      throw e;
    }
    return new CoreRig(raw, targets.map((t) => t.name));
  }

  /**
   * Skins the rig (linear blend skinning after the morph, as three.js draws skinned meshes): 4
   * joints and 4 weights per vertex into a table of `boneCount` bone matrices, which start as the
   * identity. Write them with `bones` (12 floats per bone: a row-major 3×4 map into root space),
   * then call `bonesChanged()`.
   */
  setSkin(joints: Uint32Array, weights: Float32Array, boneCount: number) {
    guard(() => this.raw.set_skin(joints, weights, boneCount));
    this.b = new HeapView(Float32Array, () => this.raw.bones_ptr(), () => this.raw.bone_count() * 12);
    this.stale = true;
  }
  private b: HeapView<Float32Array> | null = null;
  /** The bone matrices (empty without a skin). */
  get bones(): Float32Array { return this.b?.get() ?? new Float32Array(0); }
  /** Call after writing `bones`: the positions and the drag's skinned pins follow. */
  bonesChanged() { guard(() => this.raw.bones_changed()); this.stale = true; }
  /** Which targets a drag may move (one flag per target; the others keep their weights). */
  setDragFree(free: ArrayLike<boolean>) {
    this.raw.set_drag_free(Uint8Array.from(Array.from(free, (f) => (f ? 1 : 0))));
  }

  get vertexCount() { return this.raw.vertex_count(); }
  get targetCount() { return this.raw.target_count(); }
  get shapeCount() { return this.raw.shape_count(); }
  /** The weights, one per target: write them, then `evaluate()` or `updateCoefficients()`. */
  get weights(): Float32Array { return this.w.get(); }
  /** One coefficient per shape: exactly what three.js wants in `morphTargetInfluences`. */
  get coefficients(): Float32Array { return this.c.get(); }
  /** The evaluated positions (x y z per vertex) after `evaluate()`. */
  get positions(): Float32Array { return this.out.get(); }
  /**
   * The morph alone at the current weights (no skin, no pose): each mesh's vertices in its own
   * bind-pose space, for drawing a rig without GPU morph targets. One call into the core; a heap view.
   */
  morphed(): Float32Array {
    guard(() => this.raw.evaluate_morph());
    this.coefficientsFollow();
    return this.m.get();
  }
  private m: HeapView<Float32Array>;

  /** The positions at the current weights and pose, evaluating only if something changed since the last evaluation. */
  evaluated(): Float32Array {
    if (this.stale) this.evaluate();
    return this.out.get();
  }
  private stale = true;

  /** Head pose R (row-major 3×3) and t for evaluation. */
  setPose(r: ArrayLike<number>, t: ArrayLike<number>) { guard(() => this.raw.set_pose(Float32Array.from(r as number[]), Float32Array.from(t as number[]))); this.stale = true; }
  /** Call after writing `weights`: updates the coefficients (and marks the positions stale). */
  updateCoefficients() { this.raw.update_coefficients(); this.coefficientsFollow(); this.stale = true; }
  evaluate() { guard(() => this.raw.evaluate()); this.coefficientsFollow(); this.stale = false; }
  /** The weights the coefficients were last computed from. */
  private coeffsFor: Float32Array;
  private version = 0;
  /** Bumped each time the coefficients are computed afresh: a drawer redraws when it changed. */
  get coefficientsVersion(): number { return this.version; }
  private coefficientsFollow() { this.coeffsFor.set(this.w.get()); this.version++; }

  /**
   * Sets the weights and updates the coefficients, crossing into the core only if the weights
   * differ from the ones the coefficients were computed from (after a drag they already match).
   * Returns whether anything changed.
   */
  setWeights(weights: ArrayLike<number>): boolean {
    const f = this.coeffsFor;
    let same = true;
    for (let i = 0; i < f.length; i++) if (f[i] !== Math.fround(weights[i])) { same = false; break; }
    if (same) return false;
    const w = this.w.get();
    for (let i = 0; i < w.length; i++) w[i] = weights[i];
    this.updateCoefficients();
    return true;
  }

  /** Remembers the current weights as the drag's anchor w0 (call on pointer down). */
  beginDrag() { this.raw.begin_drag(); }
  /**
   * One drag step, one call into the core: solves Eq 4.1 for the pins (the weights, updated in
   * place, that bring them to their targets with the smallest change from the anchor), updates the
   * coefficients, and leaves each pin's position as drawn at the new weights in `dragPoints`.
   * Returns the solver status bits.
   */
  drag(pins: CorePin[], options: { anchor?: number; l2?: number } = {}): number {
    if (this.pinVerts.length !== pins.length * 3) {
      this.pinVerts = new Uint32Array(pins.length * 3);
      this.pinData = new Float32Array(pins.length * 13);
    }
    pins.forEach((p, k) => {
      this.pinVerts.set(p.vertices, k * 3);
      const d = this.pinData;
      const o = k * 13;
      d.set(p.bary, o);
      d.set(p.target, o + 3);
      d[o + 6] = p.plane ? 1 : 0;
      if (p.plane) { d.set(p.plane.u, o + 7); d.set(p.plane.v, o + 10); }
    });
    this.stale = true;
    const status = guard(() => this.raw.drag_pins(this.pinVerts, this.pinData, options.anchor ?? 1e-5, options.l2 ?? 1e-7));
    this.coefficientsFollow();
    this.pointCount = pins.length;
    return status;
  }
  private pinVerts = new Uint32Array(0);
  private pinData = new Float32Array(0);

  /** The pins' positions as drawn after the last `drag` (x y z per pin, in its order); a heap view. */
  get dragPoints(): Float32Array { return this.pointsView(); }

  /**
   * Surface points as drawn at the current coefficients and pose, without a full-mesh pass: 3
   * vertex indices and 3 barycentric weights per point. One call into the core; a heap view
   * (valid until the next `points` or `drag`).
   *
   * @example
   * const p = rig.points(Uint32Array.of(a, b, c), Float32Array.of(0.2, 0.3, 0.5)); // [x, y, z]
   */
  points(vertices: Uint32Array, bary: Float32Array): Float32Array {
    guard(() => this.raw.points(vertices, bary));
    this.pointCount = vertices.length / 3;
    return this.pointsView();
  }
  private pointCount = 0;
  private pts: { buffer: ArrayBuffer | null; n: number; view: Float32Array } = { buffer: null, n: -1, view: new Float32Array(0) };
  /** The points buffer's view: its address only changes when it grows, i.e. when the count changes. */
  private pointsView(): Float32Array {
    const buffer = coreMemory().buffer as ArrayBuffer, n = this.pointCount, p = this.pts;
    if (p.buffer !== buffer || p.n !== n) {
      p.buffer = buffer;
      p.n = n;
      p.view = new Float32Array(buffer, this.raw.points_ptr(), n * 3);
    }
    return p.view;
  }
  /** [objective, iterations, status] of the last drag solve. */
  get lastSolve(): Float64Array { return this.info.get(); }

  /**
   * Retargets a marker take (see `web/mocap/retarget-markers.ts`): per marker its surface point
   * (3 vertices, 3 barycentric weights), per frame every marker's target in rig space and whether
   * it is seen. Frames are solved in order, each pulled towards the one before by `temporal`.
   * Returns the weights, frames × targets; the rig's weights end at the last frame's.
   */
  retargetMarkers(vertices: Uint32Array, bary: Float32Array, targets: Float32Array, valid: Uint8Array, frames: number, o: { temporal?: number; l2?: number; l1?: number } = {}): Float32Array {
    const w = guard(() => this.raw.retarget_markers(vertices, bary, targets, valid, frames, o.temporal ?? 1e-4, o.l2 ?? 1e-5, o.l1 ?? 0));
    this.coefficientsFollow();
    this.stale = true;
    return w;
  }

  /** Shape `s`'s delta, dense (x y z per vertex; a copy). */
  shapeDelta(s: number): Float32Array { return guard(() => this.raw.shape_delta(s)); }

  /**
   * Sets the rig up for sculpting (see `Stroke`): its triangles (3 vertex indices each, in the
   * core's vertex numbering) and X-symmetry twins (one per vertex, -1 for none; empty: no symmetry).
   * Clears the mask.
   */
  sculptSetup(triangles: Uint32Array, twin: Int32Array) {
    guard(() => this.raw.sculpt_setup(triangles, twin));
    this.maskView = new HeapView(Float32Array, () => this.raw.mask_ptr(), () => this.raw.vertex_count());
  }
  private maskView: HeapView<Float32Array> | null = null;
  /** The sculpt mask (one per vertex, 1 = protected from brushes); empty before `sculptSetup`. */
  get mask(): Float32Array { return this.maskView?.get() ?? new Float32Array(0); }
  /** Bind-pose normals of the morphed surface, kept up to date by strokes (x y z per vertex). */
  get normals(): Float32Array { return this.nrm.get(); }
  private nrm = new HeapView(Float32Array, () => this.raw.normals_ptr(), () => this.raw.vertex_count() * 3);
  /** The morphed positions as the last stroke step left them (no evaluation; see `morphed()`). */
  get morphedView(): Float32Array { return this.m.get(); }

  /**
   * Starts a brush stroke on shape `shape` (see `edit/sculpt-tool.ts`). Throws with the core's
   * message when the shape's coefficient in the current mix is ~0 (nothing to edit in context).
   * Returns how many vertices a grab holds.
   */
  strokeBegin(o: { shape: number; brush: number; center: ArrayLike<number>; radius: number; first: number; end: number; strength: number; symmetric: boolean }): number {
    const held = guard(() => this.raw.stroke_begin(o.shape, o.brush, Float32Array.from(o.center as number[]), o.radius, o.first, o.end, o.strength, o.symmetric));
    this.coefficientsFollow();
    this.stale = false;
    return held;
  }
  /** One grab step: the held vertices follow `moved` (root space, from the stroke's start) by their falloff. */
  strokeGrab(x: number, y: number, z: number) { guard(() => this.raw.stroke_grab(x, y, z)); }
  /** One dab of a painting brush centred at (x, y, z) (root space); returns the vertices it touched. */
  strokeDab(x: number, y: number, z: number): number { return guard(() => this.raw.stroke_dab(x, y, z)); }
  strokeEnd() { this.raw.stroke_end(); this.coefficientsFollow(); this.stale = true; }
  get stroking(): boolean { return this.raw.stroking(); }
  /** The Laplacian energy of shape `s`'s delta over vertices `first..end` (what smoothing lowers). */
  laplacianEnergy(s: number, first: number, end: number): number { return guard(() => this.raw.laplacian_energy(s, first, end)); }

  dispose() { this.raw.free(); }
}
