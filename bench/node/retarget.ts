// Node half of the retargeting benchmarks (issue 20 §5): C3D parsing, the marker solve per frame
// and over a whole take, and the same-face judge with truth (bench/judges/marker-judge.ts), its
// do-nothing baseline beside it. The judge's terms were tuned on the MySlate take; the figures
// quoted are on alex_rom_3, which no tuning read.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { initCore } from '../../web/core';
import { readC3d } from '../../web/io/read-c3d';
import { parseLiveLinkCsv } from '../../web/io/llf-csv';
import { retargetMarkers } from '../../web/mocap/retarget-markers';
import { canonicalRig, markerRebuildMm, otherActorJudge, sameFaceJudge } from '../judges/marker-judge';
import { median } from '../../tests/support/stats.mjs';

const ROOT = join(import.meta.dirname, '../..');
const DATA = process.env.BLENDFACE_DATA ?? join(ROOT, '../shared/data');
const line = (id: string, v: number, unit: string) => console.log(`BENCH ${id} ${Number(v.toPrecision(4))} ${unit}`);

await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm')));
const jawBytes = new Uint8Array(readFileSync(join(DATA, 'mocap/markers/animface_Jaw.c3d')));
const parse: number[] = [];
for (let i = 0; i < 9; i++) { const t0 = performance.now(); readC3d(jawBytes, 'animface_Jaw.c3d'); parse.push(performance.now() - t0); }
line('retarget.c3d_parse_ms', median(parse), 'ms (animface_Jaw.c3d: 41 markers × 1590 frames; median of 9)');

const rig = canonicalRig(await new NodeIO().read(join(ROOT, 'public/generated/canonical-face.glb')));
const jaw = readC3d(jawBytes, 'animface_Jaw.c3d');
const takeS: number[] = [], frameMs: number[] = [];
for (let i = 0; i < 3; i++) {
  const t0 = performance.now();
  const r = retargetMarkers(jaw, rig.core, rig.surface);
  takeS.push((performance.now() - t0) / 1000);
  frameMs.push(r.ms.solve / jaw.frames);
}
line('retarget.frame_ms', median(frameMs), `ms (one frame: ${jaw.labels.length} markers × ${rig.names.length} targets, head pose and weights fitted together; median of 3 takes)`);
line('retarget.take_s', median(takeS), `s (the Jaw take, ${jaw.frames} frames, onto the built-in face: stabilise, place, solve; median of 3)`);

const heldOut = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), 'alex_rom_3.csv').take;
const joint = sameFaceJudge(rig, jaw, heldOut, { frames: 600 });
const direct = sameFaceJudge(rig, jaw, heldOut, { frames: 600, method: 'direct' });
line('retarget.mae_same', joint.maeMean, `MAE (same face, held-out alex_rom_3, 600 frames, head motion + 0.5 mm noise; all 52 targets; all-zero scores ${joint.zeroMean.toFixed(4)})`);
line('retarget.mae_same_zero', joint.zeroMean, 'MAE (the do-nothing baseline: every weight 0)');
line('retarget.mae_same_seen', joint.maeSeen, `MAE (the ${joint.seen} targets the markers see; all-zero scores ${joint.zeroSeen.toFixed(4)})`);
line('retarget.mae_same_seen_zero', joint.zeroSeen, 'MAE (do-nothing baseline on the same targets)');
line('retarget.mae_same_direct', direct.maeMean, 'MAE (the same frames, stabilised first then solved: the alternative method)');
line('retarget.mae_same_vs_zero', joint.maeMean / joint.zeroMean, 'x (same-face MAE ÷ the do-nothing baseline)');
console.log(`  same face, per target (joint / direct): ${Object.keys(joint.mae).map((k) => `${k} ${joint.mae[k].toFixed(3)}/${direct.mae[k].toFixed(3)}`).join(', ')}`);

// the other actor (§4b): the rig warped (mouth wider, chin longer, jaw motion 1.3×, brows uneven)
// performs the same held-out curves; the character's own targets solve it directly, and Deng et
// al.'s cross-map learns from 20 of its frames paired with their weights
const actor = otherActorJudge(rig, jaw, heldOut, { frames: 600 });
line('retarget.mae_direct_actor', actor.direct, `MAE (other actor, held-out alex_rom_3, ${actor.scored} frames scored, all 52 targets, direct solve; all-zero scores ${actor.zero.toFixed(4)})`);
line('retarget.mae_ribera_actor', actor.ribera, `MAE (the same frames, the actor's blendshapes learnt from the take by Ribera et al.'s Eq 4.6/4.7, then the joint solve on them; the take's marker rebuild ${actor.rebuildMm.character.toFixed(2)} mm with the character's shapes, ${actor.rebuildMm.actor.toFixed(2)} mm with the actor's)`);
line('retarget.ribera_vs_direct', actor.ribera / actor.direct, 'x (lower is better)');
line('retarget.ribera_fit_s', actor.riberaFitS, 's (learning the actor\'s blendshapes from the 600-frame take)');
line('retarget.mae_deng_actor', actor.deng, `MAE (the same frames, Deng et al.'s RBF cross-map from ${actor.pairs} pairs, PCA 4, λ ${actor.lambda})`);
line('retarget.mae_deng_actor_raw', actor.dengRaw, 'MAE (the same map on the raw marker motion, no PCA: the ablation)');
line('retarget.mae_actor_zero', actor.zero, 'MAE (the do-nothing baseline on the same frames)');
line('retarget.rbf_loo_err', actor.looError, `RMS weight error, leave-one-out over the ${actor.pairs} pairs (what the user is shown)`);
const worst = Object.entries(actor.perTarget).sort((a, b) => b[1].direct - a[1].direct).slice(0, 6);
console.log(`  other actor, direct's worst targets: ${worst.map(([k, v]) => `${k} ${v.direct.toFixed(3)} (Deng ${v.deng.toFixed(3)})`).join(', ')}`);
// every target, each method (MAE, same frames): direct / Ribera / Deng
console.log(`  other actor, per target (direct / Ribera / Deng): ${Object.entries(actor.perTarget).map(([k, v]) => `${k} ${v.direct.toFixed(3)}/${v.ribera.toFixed(3)}/${v.deng.toFixed(3)}`).join(', ')}`);
const slate = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv'), 'utf8'), 'MySlate_3_Jason_Millers_iPhone.csv').take;
const across = otherActorJudge(rig, jaw, heldOut, { frames: 600, pairsFrom: slate });
line('retarget.mae_deng_actor_other_take', across.deng, `MAE (pairs from another take of the same actor, MySlate, all ${across.scored} frames of alex_rom_3 scored; direct ${across.direct.toFixed(4)}, zero ${across.zero.toFixed(4)}, LOO ${across.looError.toFixed(4)})`);

// the real AnimFace takes: how well each method's weights rebuild the actor's markers (mm)
for (const method of ['joint', 'ribera'] as const) {
  const per = ['Jaw', 'Cheeks', 'Eyebrows'].map((t) => markerRebuildMm(rig, readC3d(new Uint8Array(readFileSync(join(DATA, `mocap/markers/animface_${t}.c3d`))), `animface_${t}.c3d`), method));
  line(`retarget.animface_rms_mm_${method === 'joint' ? 'direct' : 'ribera'}`, median(per), `mm (marker rebuild RMS, median of the Jaw, Cheeks, Eyebrows takes: ${per.map((x) => x.toFixed(2)).join(', ')}; ${method === 'joint' ? "the character's shapes" : "each take's own learnt actor blendshapes"})`);
}

// Clean with database (Chai et al. 2003): not yet on tracker output (the issue's judge); here a real
// take with 0.08 of noise per weight, cleaned against the other take (never the judged one), and
// against a database that holds the motion (the same take's other frames), for contrast
{
  const { cleanWithDatabase, motionDatabase } = await import('../../web/record/clean-with-database');
  const { seededRandom } = await import('../../tests/support/random.mjs');
  const rnd = seededRandom(8);
  const gauss = () => Math.sqrt(-2 * Math.log(Math.max(1e-12, rnd()))) * Math.cos(2 * Math.PI * rnd());
  const noisy = (t: typeof heldOut) => ({ ...t, weights: t.weights.map((v) => Math.min(1, Math.max(0, v + 0.08 * gauss()))) });
  const mae = (w: Float32Array, truth: Float32Array) => w.reduce((s, v, i) => s + Math.abs(v - truth[i]), 0) / w.length;
  const judged = noisy(heldOut);
  const t0 = performance.now();
  const other = cleanWithDatabase(judged, motionDatabase([slate], heldOut.names));
  const s = (performance.now() - t0) / 1000;
  const raw = mae(judged.weights, heldOut.weights), cleaned = mae(other.weights, heldOut.weights);
  line('retarget.clean_noise_mae', cleaned, `MAE (alex_rom_3 with 0.08 noise per weight, ${heldOut.times.length} frames, cleaned against MySlate_3 as the database; raw ${raw.toFixed(4)}, all-zero ${mae(new Float32Array(judged.weights.length), heldOut.weights).toFixed(4)}; ${s.toFixed(1)} s)`);
  line('retarget.clean_noise_vs_raw', cleaned / raw, 'x (lower is better; goal of the tracker-output judge ≤ 0.85)');
  const n = heldOut.names.length, half = (odd: number) => { const idx = [...heldOut.times.keys()].filter((i) => i % 2 === odd); return { ...heldOut, times: Float64Array.from(idx, (i) => heldOut.times[i]), weights: Float32Array.from(idx.flatMap((i) => Array.from(heldOut.weights.subarray(i * n, (i + 1) * n)))) }; };
  const truthOdd = half(1), judgedOdd = noisy(truthOdd);
  const covered = cleanWithDatabase(judgedOdd, motionDatabase([half(0)], heldOut.names));
  line('retarget.clean_noise_covered_vs_raw', mae(covered.weights, truthOdd.weights) / mae(judgedOdd.weights, truthOdd.weights), 'x (the same, the database holding the motion: the take\'s other frames)');
}
