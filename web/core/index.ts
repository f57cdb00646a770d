/**
 * The TypeScript face of the Wasm core (as rapier.js wraps its raw bindings): classes that mirror
 * the Rust modules, own their Wasm memory and hide pointers. Call `initCore()` once first.
 *
 * @example
 * await initCore();
 * const rig = CoreRig.create(neutral, [{ name: 'jawOpen', shapes: [{ knot: 1, delta }] }]);
 * rig.weights[0] = 0.5; rig.evaluate(); rig.positions; // Eq 2.4 result, a view on the Wasm heap
 */
export { initCore, coreMemory } from './memory';
export { CoreRig, type CoreTarget, type CoreShape, type CorePin } from './rig';
export { CoreSolver, SolveStatus } from './solver';
export { FaceFit, type FaceFitBasis, type FaceFitOptions } from './face-fit';
export { mirrorMap, type MirrorMap } from './mirror';
export { splitLeftRight, flipped, pca, type PcaResult } from './edit';
export { Registration, TemplateTransfer, keepOutsideSphere, personaliseTargets, type Surface, type SurfaceLandmarks, type RegistrationOptions, type TransferOptions, type PersonaliseOptions } from './rigging';
export { stabiliseMarkers, similarityFit, type Stabilised, type StabiliseOptions, type SimilarityMap } from './retarget';
