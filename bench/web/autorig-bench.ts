/**
 * The auto-rig benchmark (issue 19 §7) in the bench page: the Ready Player Me avatar with its
 * targets stripped goes through the studio's own steps (landmarks on a render by the studio's
 * network, registration, transfer, the shapes written on the file's meshes) and is judged against
 * the artist's targets (bench/judges/autorig-judge.ts); the same head tessellated to 10k vertices
 * is timed end to end.
 *
 * @example
 * const { lines, judge } = await autoRigBench(bareGlb, artistGlb);
 */
import * as THREE from 'three';
import { TessellateModifier } from 'three/examples/jsm/modifiers/TessellateModifier.js';
import { mergeVertices } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import { loadGltfUrl } from '../../web/io/load-gltf';
import { loadHeadFiles } from '../../web/io/load-head';
import { headChoices, headMesh, innerMeshes, sceneDeltas, type HeadMesh } from '../../web/rigging/head-mesh';
import { personaliseRig } from '../../web/rigging/personalise-rig';
import { findLandmarks } from '../../web/rigging/find-landmarks';
import { autoRig, type AutoRig } from '../../web/rigging/auto-rig';
import { applyShapes } from '../../web/rigging/apply-shapes';
import { templateFrom, type Template } from '../../web/rigging/template';
import { artistDeltas, heldOutLandmarkError, judgeAutoRig, judgeEditorPersonalise, judgePersonalise, type AutoRigJudge, type PersonaliseJudge } from '../judges/autorig-judge';
import { benchTracker } from './bench-tracker';
import type { PersonaliseOptions } from '../../web/core';
import { median, type Line } from './timing';

let template: Promise<Template> | null = null;
const loadTemplate = () => (template ??= loadGltfUrl(`${import.meta.env.BASE_URL}generated/canonical-face.glb`).then(({ gltf }) => templateFrom(gltf.scene)));

async function detector() {
  const { tracker } = await benchTracker();
  return async (image: HTMLCanvasElement) => {
    const r = await tracker.landmarksOf(image, null, false);
    return r.found ? r.landmarks : null;
  };
}

/** One auto-rig of the file's likeliest head, as the studio's dialog runs it; seconds per step. */
async function rigFile(scene: THREE.Object3D, head: HeadMesh, detect: Awaited<ReturnType<typeof detector>>, naive: boolean) {
  const t0 = performance.now();
  const inner = innerMeshes(scene, head);
  const found = await findLandmarks(head, { draw: [...inner.eyes, ...inner.teeth], detect });
  if (!found) throw new Error('no face found on the render of the head');
  const t1 = performance.now();
  const rig = await autoRig(await loadTemplate(), head, inner, found.points, { naive });
  applyShapes(rig);
  const t2 = performance.now();
  return { rig, points: found.points, landmarksS: (t1 - t0) / 1000, rigS: (t2 - t1) / 1000, totalS: (t2 - t0) / 1000 };
}

/** The head as one plain mesh tessellated until it has at least `vertices` (UVs and material kept, skin dropped). */
function denseCopy(head: HeadMesh, vertices: number): { scene: THREE.Object3D; head: HeadMesh } {
  const src = head.primitives[0].mesh;
  let g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(head.positions.slice(), 3));
  if (src.geometry.attributes.uv && head.primitives.length === 1) g.setAttribute('uv', src.geometry.attributes.uv.clone());
  g.setIndex(new THREE.BufferAttribute(head.triangles.slice(), 1));
  g = g.toNonIndexed();
  let edge = 0;
  const p = g.attributes.position;
  for (let i = 0; i < p.count; i += 3) edge += new THREE.Vector3().fromBufferAttribute(p, i).distanceTo(new THREE.Vector3().fromBufferAttribute(p, i + 1));
  edge /= p.count / 3;
  let out = g;
  // edges shorter by about √(the vertex ratio) first, then 10% shorter until there are enough
  let f = Math.max(1.1, 0.55 * Math.sqrt(vertices / (head.positions.length / 3)));
  for (let k = 0; k < 40; k++, f *= 1.1) {
    out = mergeVertices(new TessellateModifier(edge / f, 12).modify(g.clone()).deleteAttribute('normal'), 1e-7);
    if (out.attributes.position.count >= vertices) break;
  }
  out.computeVertexNormals();
  const mesh = new THREE.Mesh(out, src.material);
  mesh.name = 'DenseHead';
  const scene = new THREE.Group().add(mesh);
  scene.updateMatrixWorld(true);
  return { scene, head: headMesh(scene, [mesh]) };
}

/**
 * Personalisation settings tried on draws of the artist poses (a dev sweep, tools/dev/personalise-sweep.mjs):
 * per setting, the personalised/transferred ratio and the held-out pose error on each seed. Seeds
 * 19, 29, 37 and 41 are the reported ones; choose on others.
 */
export async function personaliseSweep(bare: File, artist: File, settings: PersonaliseOptions[], seeds: number[]): Promise<{ ratio: number[]; heldOut: number[] }[]> {
  const loaded = await loadHeadFiles([bare]);
  const head = headMesh(loaded.scene, headChoices(loaded.scene)[0].meshes);
  const { rig } = await rigFile(loaded.scene, head, await detector(), false);
  const truth = artistDeltas((await loadHeadFiles([artist])).scene, head);
  const judge = judgeAutoRig(rig, truth);
  return settings.map((options) => {
    const runs = seeds.map((seed) => judgePersonalise(rig, truth, judge, { seed, options }));
    return { ratio: runs.map((d) => d.personalisedMedian / d.transferMedian), heldOut: runs.map((d) => d.heldOutPersonalised) };
  });
}

/** The bare head and the artist's file both stretched by `k` along the face's width (the scene's x), rigged and judged the same way. */
async function stretchedJudge(bare: File, artist: File, detect: Awaited<ReturnType<typeof detector>>, k: number): Promise<AutoRigJudge> {
  const stretch = (scene: THREE.Object3D) => { scene.scale.set(k, 1, 1); scene.updateMatrixWorld(true); return scene; };
  const loaded = await loadHeadFiles([bare]);
  stretch(loaded.scene);
  const head = headMesh(loaded.scene, headChoices(loaded.scene)[0].meshes);
  const { rig } = await rigFile(loaded.scene, head, detect, true);
  return judgeAutoRig(rig, artistDeltas(stretch((await loadHeadFiles([artist])).scene), head));
}

export interface AutoRigBench { lines: Line[]; judge: AutoRigJudge; personalise: PersonaliseJudge; editorRoute: ReturnType<typeof judgeEditorPersonalise>; rig: AutoRig; visemes?: { judge: AutoRigJudge; personalised: AutoRigJudge; shapes: number; used: string[]; usedTransfer: number; usedPersonalised: number } }

/**
 * `timing: false` skips the 10k-vertex timing runs (the e2e test judges quality only; `vertices`
 * sets their size); `visemes`,
 * the avatar with only its viseme shapes left, is rigged and personalised from those as the
 * dialog does (weights unknown) and judged the same way.
 */
export async function autoRigBench(bare: File, artist: File, o: { timing?: boolean; visemes?: File; vertices?: number; large?: number } = {}): Promise<AutoRigBench> {
  const detect = await detector();
  const loaded = await loadHeadFiles([bare]);
  const choice = headChoices(loaded.scene)[0];
  const head = headMesh(loaded.scene, choice.meshes);
  const done = await rigFile(loaded.scene, head, detect, true);
  const rig = done.rig;
  const truth = artistDeltas((await loadHeadFiles([artist])).scene, head);
  const judge = judgeAutoRig(rig, truth);
  const landmarkErr = heldOutLandmarkError(rig, done.points);
  const personalise = judgePersonalise(rig, truth, judge);
  const more = judgePersonalise(rig, truth, judge, { examples: 40 });
  const unmirrored = judgePersonalise(rig, truth, judge, { mirror: false });
  const fixedAmplitude = judgePersonalise(rig, truth, judge, { options: { amplitude: false } });
  const scaledAmplitude = judgePersonalise(rig, truth, judge, { options: { linear: false } });
  // other draws of the 20 poses (the figure's spread over the examples chosen)
  const draws = [29, 37, 41].map((seed) => { const d = judgePersonalise(rig, truth, judge, { seed }); return d.personalisedMedian / d.transferMedian; });
  // the ablation: step 1 in deformation-gradient space (Li et al.) and per vertex, same poses
  const inGradients = judgePersonalise(rig, truth, judge, { options: { mesh: rig.head } });
  const perVertex = judgePersonalise(rig, truth, judge, { options: { mesh: undefined } });
  // the same poses as example targets in the rig editor (Personalise from examples)
  const editorRoute = judgeEditorPersonalise(rig, loaded.scene, truth, judge);
  // the same head and artist targets stretched 1.3× across the face (another head's proportions,
  // truth known): where the template's proportions are not the head's, the naive copy is not adapted
  const stretched = o.timing === false ? null : await stretchedJudge(bare, artist, detect, 1.3);
  let visemes: AutoRigBench['visemes'];
  if (o.visemes) {
    const vl = await loadHeadFiles([o.visemes]);
    const vh = headMesh(vl.scene, headChoices(vl.scene)[0].meshes);
    const examples = [...sceneDeltas(vh)].map(([name, delta]) => ({ name, delta }));
    const vr = (await rigFile(vl.scene, vh, detect, true)).rig;
    const p = personaliseRig(vr, examples);
    const used = new Set(p.weights.flatMap((w) => Object.entries(w).filter(([, x]) => x > 0.05).map(([n]) => n)));
    const j0 = judgeAutoRig(vr, truth), j1 = judgeAutoRig({ ...vr, deltas: p.deltas }, truth);
    const over = (j: AutoRigJudge) => median(j.targets.filter((t) => used.has(t.name)).map((t) => t.transfer));
    visemes = { judge: j0, personalised: j1, shapes: examples.length, used: [...used], usedTransfer: over(j0), usedPersonalised: over(j1) };
  }
  // timing on a 10k-vertex head: the same surface tessellated (the landmarks found on it again)
  const dense = o.timing === false ? { scene: loaded.scene, head } : denseCopy(head, o.vertices ?? 10_000);
  const runs: Awaited<ReturnType<typeof rigFile>>[] = [];
  for (let i = 0; i < (o.timing === false ? 0 : 3); i++) runs.push(await rigFile(dense.scene, dense.head, detect, false));
  if (!runs.length) runs.push(done);
  runs.sort((a, b) => a.totalS - b.totalS);
  const mid = runs[Math.floor(runs.length / 2)];
  const n = dense.head.positions.length / 3;
  // and once on a scan-sized head (the upper end, 200k vertices)
  const large = o.timing === false ? null : denseCopy(head, o.large ?? 200_000);
  const largeRun = large ? await rigFile(large.scene, large.head, detect, false) : null;
  return {
    rig, judge, personalise, editorRoute, visemes,
    lines: [
      ...(visemes ? [
        ['autorig.viseme_transfer_err_median', visemes.judge.transferMedian, 'the transfer\'s error on the avatar that kept its 15 visemes (its own rig run)'] as Line,
        ['autorig.viseme_personalised_err_median', visemes.personalised.transferMedian, `the same after personalising from its ${visemes.shapes} viseme shapes (weights unknown, found by the optimiser)`] as Line,
        ['autorig.viseme_personalised_vs_transfer', visemes.personalised.transferMedian / visemes.judge.transferMedian, 'ratio (lower is better)'] as Line,
        ['autorig.viseme_used_transfer_err_median', visemes.usedTransfer, `the transfer's error over the ${visemes.used.length} targets the visemes were found to use (weight > 0.05)`] as Line,
        ['autorig.viseme_used_personalised_err_median', visemes.usedPersonalised, 'the same after personalising from the visemes'] as Line,
        ['autorig.viseme_used_personalised_vs_transfer', visemes.usedPersonalised / visemes.usedTransfer, 'ratio (lower is better)'] as Line,
      ] : []),
      ['autorig.total_s', mid.totalS, `s (the bare avatar head tessellated to ${n} vertices: landmarks on a render, registration, transfer of ${rig.template.shapes.length} shapes, written as morph targets; median of 3)`],
      ...(largeRun && large ? [['autorig.total_s_large', largeRun.totalS, `s (the same head tessellated to ${large.head.positions.length / 3} vertices; one run: landmarks ${largeRun.landmarksS.toFixed(2)} s, NICP ${(largeRun.rig.timings.nicpMs / 1000).toFixed(2)} s, transfer ${(largeRun.rig.timings.transferMs / 1000).toFixed(2)} s)`] as Line] : []),
      ['autorig.nicp_s', mid.rig.timings.nicpMs / 1000, `s (non-rigid ICP of the 468-vertex template onto the ${n}-vertex head, in the worker; same run)`],
      ['autorig.transfer_s', mid.rig.timings.transferMs / 1000, `s (deformation transfer of ${rig.template.shapes.length} shapes and the binding onto the head; same run)`],
      ['autorig.landmarks_s', mid.landmarksS, 's (rendering the head and finding the 468 landmarks; same run)'],
      ['autorig.rpm_total_s', done.totalS, `s (the bare avatar head as shipped, ${head.positions.length / 3} vertices; one run)`],
      ['autorig.fit_rms_frac', judge.fitRmsFrac, 'of the face\'s size (RMS distance of the registered template to the avatar head, measured afresh)'],
      ['autorig.solver_fit_rms_frac', rig.report.fitRms / rig.report.size, 'of the face\'s size (the registration\'s own last-round figure)'],
      ['autorig.landmark_err_frac', landmarkErr, 'of the face\'s size (RMS, every fifth landmark held out of the registration vs where the network put it)'],
      ['autorig.transfer_err_median', judge.transferMedian, `‖Δ_auto − Δ_artist‖/‖Δ_artist‖ over ${judge.faceVertices} face vertices, median of ${judge.targets.length} targets`],
      ['autorig.naive_err_median', judge.naiveMedian, 'the same for the naive baseline (nearest registered template vertex\'s delta), same rig'],
      ['autorig.transfer_vs_naive', judge.transferMedian / judge.naiveMedian, 'ratio (lower is better)'],
      ...(stretched ? [
        ['autorig.stretched_transfer_err_median', stretched.transferMedian, `the same head and its artist's targets stretched 1.3× across the face (naive ${stretched.naiveMedian.toFixed(4)}, do nothing 1)`] as Line,
        ['autorig.stretched_transfer_vs_naive', stretched.transferMedian / stretched.naiveMedian, 'ratio on the stretched head (lower is better)'] as Line,
      ] : []),
      ['autorig.transfer_err_scaled_median', judge.transferScaledMedian, 'the transfer\'s error after each target\'s best uniform scale (what is left is shape, not amplitude)'],
      ['autorig.naive_err_scaled_median', judge.naiveScaledMedian, 'the same for the naive baseline'],
      ['autorig.zero_err_median', 1, 'the do-nothing baseline (no motion: error 1 on every target)'],
      ['autorig.personalised_err_median', personalise.personalisedMedian, `the same after personalisation from ${personalise.examples} artist poses (weights ±0.1), median`],
      ['autorig.personalised_vs_transfer', personalise.personalisedMedian / personalise.transferMedian, 'ratio (lower is better)'],
      ['autorig.editor_personalised_vs_transfer', editorRoute.personalisedMedian / editorRoute.transferMedian, `ratio, the same 20 poses as example targets in the rig editor (Personalise from examples on the rigged file as a studio rig; mirror images: ${editorRoute.mirrored}; ${editorRoute.ms.toFixed(0)} ms)`],
      ['autorig.personalised_vs_transfer_40', more.personalisedMedian / more.transferMedian, 'ratio with 40 artist poses instead of 20 (how the figure moves with the examples)'],
      ['autorig.personalised_unmirrored_vs_transfer', unmirrored.personalisedMedian / unmirrored.transferMedian, `ratio without the examples' mirror images (the head found symmetric: ${personalise.mirrored}, ${(100 * personalise.paired).toFixed(1)}% of its vertices paired)`],
      ['autorig.personalised_vs_transfer_draws', median(draws), `ratio, median over three other draws of the 20 poses (${draws.map((x) => x.toFixed(3)).join(', ')})`],
      ['autorig.personalised_fixed_amplitude_vs_transfer', fixedAmplitude.personalisedMedian / fixedAmplitude.transferMedian, 'ratio with the prior pulled towards the transferred targets at their own amplitude'],
      ['autorig.personalised_scaled_amplitude_vs_transfer', scaledAmplitude.personalisedMedian / scaledAmplitude.transferMedian, `ratio with each target's amplitude a scale rather than a 3 × 3 map (held-out poses ${scaledAmplitude.heldOutPersonalised.toFixed(3)})`],
      ['autorig.personalised_gradients_vs_transfer', inGradients.personalisedMedian / inGradients.transferMedian, `ratio, step 1 in deformation-gradient space (held-out poses ${inGradients.heldOutPersonalised.toFixed(3)})`],
      ['autorig.personalised_vertices_vs_transfer', perVertex.personalisedMedian / perVertex.transferMedian, `ratio, step 1 per vertex (held-out poses ${perVertex.heldOutPersonalised.toFixed(3)})`],
      ['autorig.heldout_pose_err_transfer', personalise.heldOutTransfer, '‖Bw − e‖/‖e‖ on 10 held-out artist poses, transferred targets'],
      ['autorig.heldout_pose_err_personalised', personalise.heldOutPersonalised, 'the same, personalised targets'],
      ['autorig.personalise_ms', personalise.ms, `ms (${personalise.examples} examples × ${personalise.targets.length} targets)`],
      ['autorig.blink_gap_frac', judge.blinkGapFrac, 'lid margin gap over the eye\'s centre at eyeBlink = 1, over the open gap (worse eye)'],
      ['autorig.artist_blink_gap_frac', judge.artistBlinkGapFrac, 'the same for the artist\'s targets'],
      ['autorig.lid_inside_eye', judge.lidInsideEye, 'head vertices a blink carries into an eyeball'],
      ['autorig.jaw_open_ratio', judge.jawRatio, 'lip opening (midlines) at jawOpen = 1 over the artist\'s'],
      ['autorig.lips_left_open_frac', judge.lipsLeftOpen, `of jawOpen's lip opening left at jawOpen = mouthClose = 1 (0: the lips meet; artist ${judge.artistLipsLeftOpen.toFixed(3)}, the template itself ${judge.templateLipsLeftOpen.toFixed(3)})`],
      ['autorig.template_jaw_open_frac', judge.templateJawFrac, 'of the template\'s size (the built-in face\'s own lip opening at jawOpen = 1)'],
      ['autorig.artist_jaw_open_frac', judge.artistJawFrac, 'of the head\'s size (the artist\'s lip opening at jawOpen = 1)'],
      ['autorig.smile_lift_frac', Math.min(...judge.smileLift), `of the face's size (corner rise at its smile, lower corner; artist ${Math.min(...judge.artistSmileLift).toFixed(4)})`],
      ['autorig.back_move_frac', judge.backMoveFrac, 'of the face\'s size (most any target moves a vertex of the back of the head)'],
    ],
  };
}
