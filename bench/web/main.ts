/** The browser half of `npm run bench`: runs each suite and publishes `BENCH` lines on window. */
import { initCore } from '../../web/core';
import { evalBench } from './eval-bench';
import { solveBench } from './solve-bench';
import { exportBench } from './export-bench';
import { editBench } from './edit-bench';
import { median, type Line } from './timing';
import { base64ToBytes, bytesToBase64 } from '../../web/io/base64';

/**
 * Closed-loop seeds held out: no learning (bench/web/learn/, which uses seeds 1–4 on other
 * textures) and no tuning reads them; quote these as the goal figures.
 */
const HELDOUT_SEEDS = [101, 102, 103, 104, 105, 106];

const out = document.getElementById('out')!;
const results: Line[] = [];
(async () => {
  await initCore();
  const want = new URLSearchParams(location.search).get('suite') ?? 'all';
  try {
    if (want === 'all' || want === 'eval') results.push(...evalBench());
    if (want === 'all' || want === 'solve') results.push(...(await solveBench()));
    if (want === 'all' || want === 'export') results.push(...(await exportBench()));
    if (want === 'all' || want === 'edit') results.push(...editBench());
    out.textContent = results.map(([id, v, u]) => `BENCH ${id} ${v.toPrecision(4)} ${u}`).join('\n');
    (window as unknown as { benchResults: Line[] }).benchResults = results;
  } catch (e) {
    out.textContent = `failed: ${(e as Error).stack}`;
    (window as unknown as { benchError: string }).benchError = String(e);
  }
})();

// the closed-loop quality harness needs a photo the bench page cannot fetch (test data is outside
// public/): the runner passes it in
(window as unknown as { runQuality: (url: string, frames: number, fit?: object) => Promise<Line[]> }).runQuality = async (url: string, frames: number, fit?: object) => {
  const { runClosedLoop, FAULT_TARGETS } = await import('./closed-loop');
  await initCore();
  const r = await runClosedLoop(url, { frames, fit });
  // one seed's motion is a noisy judge (0.10–0.15 from seed to seed): the same over five more
  const bySeed = async (list: number[], peer = false) => { const runs: (typeof r)[] = []; for (const seed of list) runs.push(await runClosedLoop(url, { frames, fit, seed, jitterFrames: 0, peer })); return runs; };
  const meanOf = (runs: (typeof r)[], f: (x: typeof r) => number) => runs.reduce((t, x) => t + f(x), 0) / runs.length;
  const seeds = [3, 5, 9, 11, 13], more = [r, ...(await bySeed(seeds))];
  const overSeeds = (f: (x: typeof r) => number) => meanOf(more, f);
  // held-out seeds: never used for learning or tuning (docs/benchmarks.md); the goal figures are these
  // (MediaPipe's Face Landmarker beside it on the same frames)
  const heldout = await bySeed(HELDOUT_SEEDS, true);
  const overHeldout = (f: (x: typeof r) => number) => meanOf(heldout, f);
  const g = await runClosedLoop(url, { frames, fit, gaze: true });
  // the fit alone: the true landmarks, and the same with 1 px of noise on every coordinate
  const o = await runClosedLoop(url, { frames, fit, oracle: true });
  const on = await runClosedLoop(url, { frames, fit, oracle: true, noisePx: 1 });
  // after the guided expression calibration too (the mouth wide open: the face's own jaw shape)
  const p = await runClosedLoop(url, { frames, fit, expressions: true });
  // MediaPipe's known faults (issue: cheekPuff ≈ 0, eyeWide and noseSneer ≤ 0.05): how much of
  // those targets' motion comes back
  const x = await runClosedLoop(url, { frames, fit, targets: [...FAULT_TARGETS] });
  // where the error comes from: the network's x, y with the true depth, and the true x, y with the network's depth
  const hxy = await runClosedLoop(url, { frames, fit, hybrid: 'xy' });
  const hz = await runClosedLoop(url, { frames, fit, hybrid: 'z' });
  // the baseline for the network's error modes (error-modes.ts): the same frames fitted without them
  const nm = await runClosedLoop(url, { frames, fit: { ...fit, errorModes: null } });
  // one eye at a time, each at the same levels and head turns: does the right eye read smaller?
  const probes: { weights: Record<string, number>; yaw: number }[] = [];
  for (const v of [0.25, 0.5, 0.75, 1]) for (const yaw of [-20, 0, 20]) for (const n of ['eyeBlinkLeft', 'eyeBlinkRight']) probes.push({ weights: { [n]: v }, yaw });
  const eyes = (await runClosedLoop(url, { frames: 0, jitterFrames: 0, fit, snapshots: probes, snapshotTop: 60 })).snapshots!;
  const read = (n: string) => eyes.reduce((t, sn, i) => t + (n in probes[i].weights ? sn.got[n] ?? 0 : 0), 0);
  return [
    ...Object.entries(r.mae).map(([k, v]) => [`quality.mae_${k}`, v, 'weight'] as Line),
    ...Object.entries(r.zero.mae).map(([k, v]) => [`quality.zero_mae_${k}`, v, 'weight (do-nothing baseline: every weight 0, same frames)'] as Line),
    ['quality.mae_mean', r.maeMean, 'weight (seed 7, tuned on)'],
    ['quality.zero_mae_mean', r.zero.maeMean, 'weight (do-nothing baseline: every weight 0, same frames)'],
    ['quality.neutral_only_mae_mean', r.neutral.maeMean, 'weight (baseline: the tracker\'s reading of the neutral face held on every frame)'],
    ['quality.head_deg', r.headDeg, 'degrees'],
    ['quality.zero_head_deg', r.zero.headDeg, 'degrees (do-nothing baseline: the head facing the camera)'],
    ['quality.mae_mean_6seeds', overSeeds((x) => x.maeMean), `weight (mean over seeds 7, ${seeds.join(', ')}: tuned on)`],
    ['quality.zero_mae_mean_6seeds', overSeeds((x) => x.zero.maeMean), `weight (do-nothing baseline, the same seeds)`],
    ['quality.head_deg_6seeds', overSeeds((x) => x.headDeg), `degrees (mean over seeds 7, ${seeds.join(', ')})`],
    ['quality.heldout_mae_mean', overHeldout((x) => x.maeMean), `weight (held-out seeds ${HELDOUT_SEEDS.join(', ')}: never tuned on)`],
    ['quality.heldout_mp_mae_mean', overHeldout((x) => x.peer!.maeMean), `weight (MediaPipe's Face Landmarker on the same frames, as shipped; its neutral reading subtracted: ${overHeldout((x) => x.peer!.neutralMaeMean).toFixed(3)})`],
    ['quality.heldout_zero_mae_mean', overHeldout((x) => x.zero.maeMean), 'weight (do-nothing baseline on the held-out seeds)'],
    ['quality.heldout_neutral_only_mae_mean', overHeldout((x) => x.neutral.maeMean), 'weight (neutral-only baseline on the held-out seeds)'],
    ...Object.keys(r.mae).map((k) => [`quality.heldout_mae_${k}`, overHeldout((x) => x.mae[k]), 'weight (held-out seeds)'] as Line),
    ...Object.keys(r.mae).map((k) => [`quality.heldout_zero_mae_${k}`, overHeldout((x) => x.zero.mae[k]), 'weight (do-nothing baseline on the held-out seeds)'] as Line),
    ['quality.heldout_vs_zero', overHeldout((x) => x.maeMean) / overHeldout((x) => x.zero.maeMean), 'ratio of the held-out error to the do-nothing one (lower is better)'],
    ['quality.heldout_head_deg', overHeldout((x) => x.headDeg), 'degrees (held-out seeds)'],
    ['quality.heldout_zero_head_deg', overHeldout((x) => x.zero.headDeg), 'degrees (do-nothing baseline on the held-out seeds)'],
    ['quality.tracked_fraction', r.tracked / r.frames, 'of frames'],
    ['quality.mae_frontal', r.maeFrontal, 'weight (|yaw| ≤ 15°)'],
    ['quality.mae_side', r.maeSide, 'weight (|yaw| > 15°)'],
    ['quality.jitter', r.jitter, 'weight (std. dev. over a held pose)'],
    ['quality.jitter_head_deg', r.jitterHeadDeg, 'degrees (largest wobble over a held pose)'],
    ['quality.spurious', r.spurious, 'summed weight of the targets the frames do not use'],
    ['quality.oracle_mae_mean', o.maeMean, 'weight (fit on the true landmarks)'],
    ['quality.oracle_head_deg', o.headDeg, 'degrees (fit on the true landmarks)'],
    ['quality.oracle_noise1px_mae_mean', on.maeMean, 'weight (true landmarks + 1 px noise)'],
    ['quality.oracle_noise1px_spurious', on.spurious, 'summed weight of unused targets (true landmarks + 1 px noise)'],
    ...Object.entries(p.mae).map(([k, v]) => [`quality.personal_mae_${k}`, v, 'weight (after Calibrate expressions)'] as Line),
    ['quality.personal_mae_mean', p.maeMean, `weight (after Calibrate expressions; refused: ${p.weak.join(', ') || 'none'})`],
    ['quality.personal_head_deg', p.headDeg, 'degrees (after Calibrate expressions)'],
    ...Object.entries(r.slope).map(([k, v]) => [`quality.slope_${k}`, v, 'fitted per true weight'] as Line),
    ...Object.entries(x.slope).map(([k, v]) => [`quality.fault_slope_${k}`, v, 'fitted per true weight (MediaPipe\'s own head reads these ≤ 0.05)'] as Line),
    ['quality.blink_right_vs_left', read('eyeBlinkRight') / read('eyeBlinkLeft'), 'ratio (one eye closing at a time, 0.25–1, head 0 and ±20°; 1: the eyes read alike)'],
    ['quality.network_xy_mae_mean', hxy.maeMean, 'weight (the network\'s x, y, true depth)'],
    ['quality.network_depth_mae_mean', hz.maeMean, 'weight (true x, y, the network\'s depth)'],
    ['quality.no_error_modes_mae_mean', nm.maeMean, 'weight (seed 7 fitted without the error modes)'],
    ['quality.no_error_modes_spurious', nm.spurious, 'summed weight of unused targets (without the error modes)'],
    ['quality.error_modes_vs_none', r.maeMean / nm.maeMean, 'ratio of mae_mean with the error modes to without (same frames)'],
    ['quality.gaze_mae', g.maeMean, 'weight (eyeLook*, the rig\'s eyes turning, head ±30°)'],
    ['quality.gaze_head_deg', g.headDeg, 'degrees'],
  ];
};
(window as unknown as { learnResponse: unknown }).learnResponse = async (urls: string[], opt: object) => {
  const { learnResponse } = await import('./learn/learn-response');
  await initCore();
  const r = await learnResponse(urls, opt);
  const { encodeErrorModes } = await import('./learn/error-modes');
  return { gains: Array.from(r.gains), columns: Object.fromEntries(Object.entries(r.columns).map(([n, c]) => [n, Array.from(c)])), errorModes: encodeErrorModes(r.errorModes), frames: r.frames };
};
/** Float32 data as base64, for results that leave the page (typed arrays would cross as objects of numbers). */
function b64(a: Float32Array | undefined) {
  if (!a) return undefined;
  return bytesToBase64(new Uint8Array(a.buffer, a.byteOffset, a.byteLength));
}
(window as unknown as { runClosedLoop: unknown }).runClosedLoop = async (url: string, opt: object) => {
  const { runClosedLoop } = await import('./closed-loop');
  await initCore();
  const r = await runClosedLoop(url, opt);
  return {
    ...r,
    trace: r.trace.map((t) => ({ ...t, delta: b64(t.delta) })),
    snapshots: r.snapshots?.map((sn) => ({ ...sn, delta: b64(sn.delta), lm: b64(sn.lm), truth: b64(sn.truth) })),
    rig: r.rig && { ...r.rig, basis: b64(r.rig.basis), rowWeights: b64(r.rig.rowWeights) },
  };
};
/** Frames of a clip the runner passes in as JPEG data URLs, decoded. */
const decodeFrames = (urls: string[]) => Promise.all(urls.map(async (u) => { const i = new Image(); i.src = u; await i.decode(); return createImageBitmap(i); }));
// tracker benchmark on frames of a real clip the runner passes in (as JPEG data URLs)
(window as unknown as { runTrack: (urls: string[], only?: 'attention' | 'mesh', threads?: number) => Promise<Line[]> }).runTrack = async (urls: string[], only?: 'attention' | 'mesh', threads?: number) => {
  const { trackBench } = await import('./track-bench');
  await initCore();
  const frames = await decodeFrames(urls);
  if (only) return trackBench(frames, threads, only); // one model alone (development)
  const { mediapipeBench } = await import('./mediapipe-bench');
  // ours and MediaPipe's alternate, ROUNDS times: each round's ratio compares runs made side by
  // side (this machine's speed drifts between minutes); each figure is the median over rounds
  const ROUNDS = 3;
  const rounds: Line[][] = [];
  for (let r = 0; r < ROUNDS; r++) {
    const ours = await trackBench(frames);
    // one ort thread, as MediaPipe's runtime has: the like-for-like ratio
    const single = await trackBench(frames.slice(0, 80), 1);
    ours.push(['track.landmarks_1thread_ms', single.find((l) => l[0] === 'track.landmarks_ms')![1], 'ms (same network, one ort thread)']);
    ours.push(['track.step_1thread_ms', single.find((l) => l[0] === 'track.step_ms')![1], 'ms (whole step, one ort thread)']);
    // the plain 468-point mesh model, for comparison (no irises, no refined lips/eyes)
    const mesh = await trackBench(frames, undefined, 'mesh');
    for (const id of ['track.landmarks_ms', 'track.step_ms', 'track.fps']) ours.push([id.replace('track.', 'track.mesh_'), mesh.find((l) => l[0] === id)![1], `${mesh.find((l) => l[0] === id)![2]} (plain mesh model)`]);
    // the same boundary for both (a frame in on the main thread → weights out there), one thread
    // each, and ours on two; the anchor is tasks-vision's FaceLandmarker with blendshapes
    const { blendfaceStep, landmarkerStep } = await import('./boundary-bench');
    const part = frames.slice(0, 80);
    const one = await blendfaceStep(part, 1), two = await blendfaceStep(part, 2), lmk = await landmarkerStep(part);
    ours.push(['track.step_1t_ms', one.stepMs, `ms (a frame in on the main thread → weights out there, one ort thread; of it the worker ${one.workerMs.toFixed(1)} ms, its landmark network ${one.inferMs.toFixed(1)} ms and blendshape network ${one.scoresMs.toFixed(1)} ms, the fit ${one.fitMs.toFixed(2)} ms)`],
      ['track.step_2t_ms', two.stepMs, `ms (the same, ${two.threads} ort threads)`],
      ['track.fps_2t', two.fps, `frames/s (streamed, ${two.threads} ort threads)`],
      ['track.landmarker_step_1t_ms', lmk.stepMs, `ms (MediaPipe's FaceLandmarker, tasks-vision, blendshapes and matrices on, CPU, VIDEO mode, the same boundary and frames; face on ${lmk.found}/${part.length})`],
      ['track.step_vs_landmarker', one.stepMs / lmk.stepMs, `x (one thread each; median of ${ROUNDS} side-by-side rounds; 2 threads: ${(two.stepMs / lmk.stepMs).toFixed(2)})`]);
    const theirs: Line[] = [];
    try {
      theirs.push(...(await mediapipeBench(frames, true)));
      const plain = await mediapipeBench(frames, false);
      theirs.push(['track.mediapipe_mesh_step_ms', plain.find((l) => l[0] === 'track.mediapipe_step_ms')![1], 'ms (refineLandmarks off)']);
    } catch (e) { return [...ours, ['track.mediapipe_error', NaN, String(e)]]; }
    const get = (l: Line[], id: string) => l.find((x) => x[0] === id)?.[1] ?? NaN;
    rounds.push([...ours, ...theirs,
      ['track.step_vs_mediapipe', get(ours, 'track.step_ms') / get(theirs, 'track.mediapipe_step_ms'), `x (attention model, both; ours on ${get(ours, 'track.threads')} ort threads, MediaPipe's runtime on one; median of ${ROUNDS} side-by-side rounds)`],
      ['track.step_vs_mediapipe_1t', get(ours, 'track.step_1thread_ms') / get(theirs, 'track.mediapipe_step_ms'), `x (attention model, one thread each; median of ${ROUNDS} rounds)`],
      ['track.mesh_step_vs_mediapipe', get(ours, 'track.mesh_step_ms') / get(theirs, 'track.mediapipe_mesh_step_ms'), `x (plain mesh model, both; median of ${ROUNDS} rounds)`]]);
  }
  const across = (id: string) => rounds.map((l) => l.find((x) => x[0] === id)?.[1]).filter((v): v is number => v !== undefined);
  const ratios = across('track.step_vs_mediapipe');
  return [...rounds[0].map(([id, , unit]) => [id, median(across(id)), unit] as Line),
    ['track.step_vs_mediapipe_lo', Math.min(...ratios), 'x (best round)'], ['track.step_vs_mediapipe_hi', Math.max(...ratios), 'x (worst round)']];
};
// the real-footage judge: the webcam clip through both trackers, jitter on still stretches and agreement
(window as unknown as { runClipJudge: unknown }).runClipJudge = async (urls: string[], fps: number, tracker?: import('../../web/track/tracker').TrackerOptions) => {
  const { clipJudge } = await import('./clip-judge');
  await initCore();
  const r = await clipJudge(await decodeFrames(urls), fps, { tracker });
  const top = Object.entries(r.agreement).sort((a, b) => b[1] - a[1]);
  const lines: Line[] = [
    ['quality.clip_jitter', r.jitter, `mean per-target standard deviation on ${r.runs} still stretches (${r.stillFrames} of ${r.frames} frames of the webcam clip, found from the pixels), after Calibrate neutral on the first second; MediaPipe's Face Landmarker on the same frames: ${r.peerJitter.toFixed(4)}`],
    ['quality.clip_mp_jitter', r.peerJitter, 'the same for MediaPipe (the peer, as shipped)'],
    ['quality.clip_agreement_mean', r.agreementMean, `Pearson r of each target's reading on MediaPipe's over the clip, mean over ${Object.keys(r.agreement).length} targets both move (headline 8: ${r.agreementHeadline.toFixed(3)}; best ${top.slice(0, 3).map(([n, v]) => `${n} ${v.toFixed(2)}`).join(', ')}; worst ${top.slice(-3).map(([n, v]) => `${n} ${v.toFixed(2)}`).join(', ')})`],
  ];
  return lines;
};
// the skinned avatar (bytes passed in by the runner: test data is outside public/)
(window as unknown as { runRig: unknown }).runRig = async (b64: string, name: string) => {
  const { rigBench } = await import('./rig-bench');
  await initCore();
  return rigBench(Uint8Array.from(atob(b64), (c) => c.charCodeAt(0)), name);
};
// e2e: the clip through the tracker one frame at a time and streamed, compared
(window as unknown as { runStreamCheck: unknown }).runStreamCheck = async (urls: string[]) => {
  const { streamCheck } = await import('./track-bench');
  await initCore();
  return streamCheck(await decodeFrames(urls));
};
// development: the webcam clip through the tracker (calibrated on its first second): each target's
// range (5th–95th percentile) and how much antagonist pairs are on together
(window as unknown as { runClip: unknown }).runClip = async (urls: string[], fit: object = {}) => {
  const { clipWeights } = await import('./clip-weights');
  await initCore();
  const frames = await decodeFrames(urls);
  return clipWeights(frames, fit);
};
// the auto-rig on the avatar stripped of its targets, judged against the artist's (bytes passed in by the runner)
(window as unknown as { runAutoRig: unknown }).runAutoRig = async (bare: string, artist: string, timing = true, visemes?: string) => {
  const { autoRigBench } = await import('./autorig-bench');
  await initCore();
  const file = (b64: string, name: string) => new File([base64ToBytes(b64) as BlobPart], name, { type: 'model/gltf-binary' });
  const r = await autoRigBench(file(bare, 'rpm-bare.glb'), file(artist, 'rpm.glb'), { timing, visemes: visemes ? file(visemes, 'rpm-visemes.glb') : undefined });
  return { lines: r.lines, judge: r.judge, personalise: r.personalise, editorRoute: r.editorRoute, visemes: r.visemes, report: r.rig.report, kept: r.rig.kept.reduce((a, b) => a + b, 0) };
};
// a dev sweep of the personalisation's settings on draws of the artist poses (tools/dev/personalise-sweep.mjs)
(window as unknown as { runPersonaliseSweep: unknown }).runPersonaliseSweep = async (bare: string, artist: string, settings: object[], seeds: number[]) => {
  const { personaliseSweep } = await import('./autorig-bench');
  await initCore();
  const file = (b64: string, name: string) => new File([base64ToBytes(b64) as BlobPart], name, { type: 'model/gltf-binary' });
  return personaliseSweep(file(bare, 'rpm-bare.glb'), file(artist, 'rpm.glb'), settings, seeds);
};
// the simplification ablation on the out-of-rig judge: each layer of the tracker off in turn, no peer
(window as unknown as { runAvatarAblation: unknown }).runAvatarAblation = async (glb: string, rom: string, talk: string, only: string[] = []) => {
  const { avatarJudge } = await import('./avatar-judge');
  const { parseLiveLinkCsv } = await import('../../web/io/llf-csv');
  await initCore();
  const takes = [{ take: parseLiveLinkCsv(rom, 'alex_rom_3.csv').take, light: 'studio' as const }, { take: parseLiveLinkCsv(talk, 'MySlate_3.csv').take, light: 'window' as const }];
  const layers: [string, import('../../web/track/tracker').TrackerOptions][] = [
    ['full', {}],
    ['no_blendshape_evidence', { blendshapeEvidence: 0 }],
    ['no_auto_neutral', { autoNeutral: false }],
    ['attention_landmarks', { model: 'attention' }],
    ['no_network_response', { networkResponse: null }],
    ['no_response_columns', { responseColumns: null }],
    ['no_error_modes', { errorModes: null }],
    ['no_mirrored_reading', { mirrorPass: 'off' }],
    ['no_gaze_evidence', { gazeEvidence: false }],
  ];
  const out: { layer: string; cal: number; uncal: number; headline: number; head: number; neutralMax: number; neutralWorst: string; network: number }[] = [];
  // the evidence's strength swept by name: evidence_<strength>
  for (const l of only) { const m = /^evidence_([\d.]+)$/.exec(l); if (m) layers.push([l, { blendshapeEvidence: Number(m[1]) }]); }
  for (const [layer, tracker] of layers.filter(([l]) => !only.length || only.includes(l))) {
    const r = await avatarJudge(base64ToBytes(glb), takes, { tracker, peer: false, expressions: false });
    out.push({ layer, cal: r.calibrated.maeMean, uncal: r.uncalibrated.maeMean, headline: r.calibrated.headlineMean, head: r.calibrated.headDeg, neutralMax: r.uncalibrated.neutralMax, neutralWorst: r.uncalibrated.neutralWorst, network: r.network.maeMean });
  }
  return out;
};
// the out-of-rig tracking judge: the avatar rendered at real Live Link Face curves (texts passed in by the runner)
(window as unknown as { runAvatar: unknown }).runAvatar = async (glb: string, rom: string, talk: string, o: import('./avatar-judge').AvatarJudgeOptions = {}) => {
  const { avatarJudge } = await import('./avatar-judge');
  const { parseLiveLinkCsv } = await import('../../web/io/llf-csv');
  await initCore();
  const r = await avatarJudge(base64ToBytes(glb), [
    { take: parseLiveLinkCsv(rom, 'alex_rom_3.csv').take, light: 'studio' },
    { take: parseLiveLinkCsv(talk, 'MySlate_3.csv').take, light: 'window' },
  ], o);
  const slope = (s: typeof r.uncalibrated, base: string) => ((s.perTarget[`${base}Left`]?.slope ?? NaN) + (s.perTarget[`${base}Right`]?.slope ?? NaN)) / 2;
  const lines: Line[] = [
    ['quality.avatar_mae_mean', r.calibrated.maeMean, `weight MAE over 51 targets, after Calibrate neutral (${r.calibrated.frames} frames of two real takes, two lights, head ±30°; uncalibrated ${r.uncalibrated.maeMean.toFixed(3)}, all-zero ${r.zero.maeMean.toFixed(3)}; tracked ${(100 * r.trackedFraction).toFixed(0)}%)`],
    ['quality.avatar_mp_mae_mean', r.mediapipe.maeMean, `MediaPipe's Face Landmarker (tasks-vision, CPU, VIDEO) on the same frames, as shipped (its neutral reading subtracted: ${r.mediapipeNeutral.maeMean.toFixed(3)}; headline 8: ${r.mediapipe.headlineMean.toFixed(3)} / ${r.mediapipeNeutral.headlineMean.toFixed(3)}; head ${r.mediapipe.headDeg.toFixed(2)}°)`],
    ['quality.avatar_vs_mediapipe', r.calibrated.maeMean / r.mediapipeNeutral.maeMean, 'x (Blendface calibrated ÷ MediaPipe with its neutral subtracted; lower is better)'],
    ['quality.avatar_uncalibrated_mae_mean', r.uncalibrated.maeMean, 'weight MAE over 51 targets, no calibration'],
    ['quality.avatar_zero_mae_mean', r.zero.maeMean, 'weight MAE of the all-zero tracker on the same frames'],
    ['quality.avatar_neutral_only_mae_mean', r.neutralOnly.maeMean, `weight MAE of the neutral-only tracker: Blendface's uncalibrated reading of the still neutral face held on every frame (headline 8: ${r.neutralOnly.headlineMean.toFixed(3)}; MediaPipe's the same way: ${r.mediapipeNeutralOnly.maeMean.toFixed(3)}, headline ${r.mediapipeNeutralOnly.headlineMean.toFixed(3)})`],
    ['quality.avatar_best_constant_mae_mean', r.bounds.bestConstant, 'each target read as its true curve\'s median on every frame (an oracle that sees nothing)'],
    ['quality.avatar_oracle_affine_mae_mean', r.bounds.affine.calibrated, `the calibrated readings through each target's best affine map fitted on these frames' truth (a bound on any per-target calibration; MediaPipe's the same way: ${r.bounds.affine.mediapipe.toFixed(3)})`],
    ['quality.avatar_zero_headline_mae_mean', r.zero.headlineMean, 'the eight headline targets, the all-zero tracker'],
    ['quality.avatar_uncalibrated_headline_mae_mean', r.uncalibrated.headlineMean, 'the eight headline targets, no calibration'],
    ['quality.avatar_headline_mae_mean', r.calibrated.headlineMean, `the eight headline targets, calibrated (uncalibrated ${r.uncalibrated.headlineMean.toFixed(3)}, all-zero ${r.zero.headlineMean.toFixed(3)})`],
    ['quality.avatar_head_deg', r.calibrated.headDeg, `degrees, rest-relative (uncalibrated ${r.uncalibrated.headDeg.toFixed(2)}; facing the camera ${r.zero.headDeg.toFixed(2)})`],
    ['quality.avatar_uncalibrated_neutral_max', r.uncalibrated.neutralMax, `the largest mean reading of any target on 30 neutral frames with the head moving between the takes, uncalibrated (${r.uncalibrated.neutralWorst}; on the 30 still neutral frames at the start ${r.uncalibrated.leadNeutralMax?.toFixed(2)}, ${r.uncalibrated.leadNeutralWorst}; the blendshape network's own scores: ${r.network.neutralMax.toFixed(2)}, ${r.network.neutralWorst}; MediaPipe with its neutral subtracted: ${r.mediapipeNeutral.neutralMax.toFixed(2)}, ${r.mediapipeNeutral.neutralWorst})`],
    ['quality.avatar_network_mae_mean', r.network.maeMean, `the blendshape network's scores alone as Blendface runs it (ONNX, its own crops; uncalibrated), median r with MediaPipe's scores on the same frames ${r.networkVsMediapipe.toFixed(2)}`],
    ['retarget.clean_mae', r.cleaned.maeMean, `weight MAE over 51 targets: the calibrated readings above after Clean with database (each take against the other's true curves; headline 8: ${r.cleaned.headlineMean.toFixed(3)}; all-zero ${r.zero.maeMean.toFixed(3)})`],
    ['retarget.clean_vs_raw', r.cleaned.maeMean / r.calibrated.maeMean, `x (cleaned ÷ the same readings uncleaned, ${r.calibrated.maeMean.toFixed(3)}; headline 8: ${(r.cleaned.headlineMean / r.calibrated.headlineMean).toFixed(2)})`],
    ['retarget.clean_smooth_mae', r.smoothed.maeMean, `the baseline without a database: the same readings averaged over the same ±0.2 s window (headline 8: ${r.smoothed.headlineMean.toFixed(3)})`],
    ['quality.avatar_slope_noseSneer', slope(r.calibrated, 'noseSneer'), 'slope of the reading on the truth, mean of Left/Right, calibrated'],
    ['quality.avatar_slope_cheekPuff', r.calibrated.perTarget.cheekPuff?.slope ?? NaN, 'slope, calibrated'],
    ['quality.avatar_slope_eyeWide', slope(r.calibrated, 'eyeWide'), 'slope, mean of Left/Right, calibrated'],
  ];
  if (r.personal) {
    const p = r.personal;
    const learnt = r.steps.map((s) => `${s.label} ${s.weak.length ? (s.learnt.length ? 'partly' : 'refused') : 'learnt'}`).join(', ');
    lines.push(
      ['quality.avatar_personal_mae_mean', p.maeMean, `weight MAE over 51 targets after Calibrate neutral and Calibrate expressions, the avatar performing the seven steps (${learnt}); neutral only ${r.calibrated.maeMean.toFixed(3)}, all-zero ${r.zero.maeMean.toFixed(3)}`],
      ['quality.avatar_personal_headline_mae_mean', p.headlineMean, `the eight headline targets, after both calibrations (neutral only ${r.calibrated.headlineMean.toFixed(3)}, all-zero ${r.zero.headlineMean.toFixed(3)})`],
      ['quality.avatar_personal_head_deg', p.headDeg, 'degrees, rest-relative, after both calibrations'],
      ['quality.avatar_personal_slope_noseSneer', slope(p, 'noseSneer'), `slope, mean of Left/Right, after both calibrations (neutral only ${slope(r.calibrated, 'noseSneer').toFixed(2)})`],
      ['quality.avatar_personal_slope_cheekPuff', p.perTarget.cheekPuff?.slope ?? NaN, `slope, after both calibrations (neutral only ${(r.calibrated.perTarget.cheekPuff?.slope ?? NaN).toFixed(2)})`],
      ['quality.avatar_personal_slope_eyeWide', slope(p, 'eyeWide'), `slope, mean of Left/Right, after both calibrations (not a step; neutral only ${slope(r.calibrated, 'eyeWide').toFixed(2)})`],
    );
    for (const t of ['mouthSmile', 'eyeBlink', 'browOuterUp']) lines.push([`quality.avatar_personal_slope_${t}`, slope(p, t), `slope, mean of Left/Right, after both calibrations (neutral only ${slope(r.calibrated, t).toFixed(2)})`]);
    for (const t of ['mouthPucker', 'browInnerUp', 'jawOpen']) lines.push([`quality.avatar_personal_slope_${t}`, p.perTarget[t]?.slope ?? NaN, `slope, after both calibrations (neutral only ${(r.calibrated.perTarget[t]?.slope ?? NaN).toFixed(2)})`]);
  }
  return { lines, perTarget: r.calibrated.perTarget, personal: r.personal?.perTarget ?? null, steps: r.steps, uncalibrated: r.uncalibrated.perTarget, mediapipe: r.mediapipeNeutral.perTarget, zero: r.zero.perTarget, readings: r.readings, snapshots: r.snapshots, headTrace: r.headTrace, focalPx: r.focalPx };
};
// a diagnostic: what the tracker reads of single poses of the avatar (tools/dev/avatar-poses.mjs)
(window as unknown as { runAvatarPoses: unknown }).runAvatarPoses = async (glb: string, poses: Parameters<typeof import('./avatar-judge').avatarPoses>[1], tracker?: import('../../web/track/tracker').TrackerOptions) => {
  const { avatarPoses } = await import('./avatar-judge');
  await initCore();
  return avatarPoses(base64ToBytes(glb), poses, { tracker });
};
