// npm run bench: every benchmark, one line per figure: `BENCH <id> <value> <unit>`.
// Browser figures run in headless Debian Chromium against `vite preview` of a fresh build; native
// figures come from `cargo bench`. Baselines are measured in the same run; quote medians and ratios.
import { execFileSync, spawnSync } from 'node:child_process';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { chromium } from 'playwright-core';
import { DATA, clipFrameUrls, photoDataUrl } from '../tests/support/fixtures.mjs';
import { buildDist, startPreview } from '../e2e/server.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');

/** Prints one figure; a figure that is not a finite number fails the run with its reason instead. */
function emit(id, v, unit) {
  if (typeof v !== 'number' || !Number.isFinite(v)) {
    console.error(`BENCH-FAILED ${id}: ${unit}`);
    process.exitCode = 1;
    return;
  }
  console.log(`BENCH ${id} ${Number(v.toPrecision(4))} ${unit}`);
}
/** Passes on the BENCH lines another process printed, through `emit`. */
function relay(text) {
  for (const l of text.split('\n')) {
    const m = /^BENCH (\S+) (\S+) ?(.*)$/.exec(l);
    if (m) emit(m[1], Number(m[2]), m[3]);
  }
}
const only = process.argv[2] ?? 'all';
execFileSync('bash', ['tools/setup.sh'], { cwd: root, stdio: ['ignore', 'ignore', 'inherit'] });
execFileSync(process.execPath, ['tools/build.mjs'], { cwd: root, stdio: ['ignore', 'ignore', 'inherit'] });
buildDist(root);

if (only === 'all' || only === 'native') {
  const r = spawnSync('cargo', ['bench', '--quiet', '--manifest-path', 'wasm-core/Cargo.toml', '--bench', 'solve'], { cwd: root, encoding: 'utf8' });
  relay(r.stdout);
  if (r.status !== 0) { process.stderr.write(r.stderr); process.exitCode = 1; }
}

if (only === 'all' || only === 'node') {
  for (const file of ['bench/node/takes.ts', 'bench/node/retarget.ts']) {
    const r = spawnSync(process.execPath, [join(root, 'node_modules/vite-node/vite-node.mjs'), file], { cwd: root, encoding: 'utf8' });
    relay(r.stdout);
    if (r.status !== 0) { process.stderr.write(r.stderr); process.exitCode = 1; }
  }
}

/** The Ready Player Me avatar: skinned evaluation in the core vs three.js, and opening it in the studio. */
async function rigFigures(ctx, page, server) {
    const rpm = join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb');
    for (const [id, v, unit] of await page.evaluate(([b, n]) => window.runRig(b, n), [readFileSync(rpm).toString('base64'), 'rpm.glb'])) emit(id, v, unit);
    const studio = await ctx.newPage();
    await studio.goto(server.url);
    await studio.waitForFunction(() => window.blendface?.ready);
    await studio.evaluate(() => window.blendface.ready);
    const loads = [];
    for (let i = 0; i < 3; i++) {
      const name = `rpm-${i}.glb`;
      const t0 = await studio.evaluate(() => performance.now());
      await studio.setInputFiles('#rig-file', { name, mimeType: 'model/gltf-binary', buffer: readFileSync(rpm) });
      await studio.waitForFunction((n) => window.blendface.rig()?.label === n && document.querySelector('[data-target="jawOpen"] input'), name, { polling: 'raf' });
      loads.push(((await studio.evaluate(() => performance.now())) - t0) / 1000);
    }
    await studio.close();
    emit('rig.load_rpm_s', loads.sort((a, b) => a - b)[1], 's (open the avatar until its sliders are live; median of 3)');
}

/** Serves the build, opens the bench page with `suite` in headless Chromium and hands both to `fn`. */
async function withBenchPage(suite, fn) {
  const server = await startPreview(root);
  const ctx = await chromium.launchPersistentContext(mkdtempSync(join(tmpdir(), 'blendface-bench-')), { executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox'] });
  try {
    const page = ctx.pages()[0] ?? (await ctx.newPage());
    await page.goto(`${server.url}bench.html?suite=${suite}`);
    await page.waitForFunction(() => window.benchResults || window.benchError, null, { timeout: 300_000 });
    const err = await page.evaluate(() => window.benchError);
    if (err) throw new Error(err);
    await fn(ctx, page, server);
  } finally {
    await ctx.close();
    server.stop();
  }
}

/** The bad-input corpus through the studio (the CI test's generator and checks), and a 1,000,000-row Live Link Face CSV import. */
async function corpusFigures(ctx, _page, server) {
  const { corpus } = await import('../tests/corpus/generate.mjs');
  const { runCase } = await import('../tests/corpus/check.mjs');
  const page = await ctx.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(server.url);
  await page.waitForFunction(() => window.blendface?.ready);
  await page.evaluate(() => window.blendface.ready);
  const cases = await corpus();
  let failures = 0;
  for (const c of cases) if (!(await runCase(page, errors, c)).ok) failures++;
  emit('corpus.cases', cases.length, 'cases (tests/corpus/generate.mjs)');
  emit('corpus.failures', failures, 'cases (a page error, a hang, raw error text, a lost take or rig, non-finite geometry)');
  const ms = [];
  for (let i = 0; i < 3; i++) {
    ms.push(await page.evaluate((k) => {
      const rows = Array.from({ length: 1_000_000 }, (_, f) => `${String(Math.floor(f / 216000)).padStart(2, '0')}:${String(Math.floor(f / 3600) % 60).padStart(2, '0')}:${String(Math.floor(f / 60) % 60).padStart(2, '0')}:${String(f % 60).padStart(2, '0')}.000,${(f % 100) / 100},${(f % 7) / 7}`);
      return window.blendface.importCsvText(`Timecode,JawOpen,EyeBlinkLeft\n${rows.join('\n')}\n`, `million-${k}.csv`);
    }, i));
  }
  const n = (await page.evaluate(() => window.blendface.takes().filter((t) => t.name.startsWith('million')).map((t) => t.frames)));
  if (n.length !== 3 || n.some((f) => f !== 1_000_000)) { console.error(`1e6-row import gave ${n}`); process.exitCode = 1; }
  emit('import.llf_csv_1e6_s', ms.sort((a, b) => a - b)[1] / 1000, 's (1,000,000 rows × 2 targets through the studio\'s import, in a worker; median of 3)');
  await page.close();
}

/** Save rig on the built-in face after edits (a rename, a split, a sculpt-sized delta change): median of 5 writes after one. */
async function editFigures(ctx, _page, server) {
  const page = await ctx.newPage();
  await page.goto(server.url);
  await page.waitForFunction(() => window.blendface?.ready);
  await page.evaluate(() => window.blendface.ready);
  const r = await page.evaluate(async () => {
    const b = window.blendface;
    document.getElementById('edit-panel').open = true;
    const sel = (n) => { const l = document.getElementById('edit-list'); for (const o of l.options) o.selected = o.value === n; l.dispatchEvent(new Event('change')); };
    sel('mouthSmileLeft');
    document.getElementById('edit-name').value = 'smileL';
    document.getElementById('edit-rename').click();
    sel('jawOpen');
    document.getElementById('edit-split-width').value = '0.3';
    document.getElementById('edit-split').click();
    const names = b.names();
    if (!names.includes('smileL') || !names.includes('jawOpenLeft')) return { error: `edits did not land: ${b.message()}` };
    await b.edit.bytes('glb');
    const ms = [];
    let size = 0;
    for (let i = 0; i < 5; i++) { const t0 = performance.now(); const bytes = await b.edit.bytes('glb'); ms.push(performance.now() - t0); size = bytes.length; }
    ms.sort((x, y) => x - y);
    return { ms: ms[2], size, targets: names.length, vertices: b.rig().vertices };
  });
  if (r.error) { console.error(r.error); process.exitCode = 1; }
  emit('edit.save_glb_ms', r.ms, `ms (Save rig: the built-in face after a rename and a split, ${r.targets} targets × ${r.vertices} vertices, ${(r.size / 1024).toFixed(0)} KiB; median of 5)`);
  await page.close();
}

/** The auto-rig of the avatar stripped of its targets, judged against its artist's targets, and timed on a 10k-vertex head. */
async function autoRigFigures(_ctx, page) {
  const { bareHead, RPM } = await import('../tests/support/bare-head.mjs');
  const bare = readFileSync(await bareHead()).toString('base64'), artist = readFileSync(RPM).toString('base64');
  const visemes = readFileSync(await bareHead(RPM, /^viseme_/)).toString('base64');
  const r = await page.evaluate(([b, a, v]) => window.runAutoRig(b, a, true, v), [bare, artist, visemes]);
  for (const [id, v, unit] of r.lines) emit(id, v, unit);
  for (const t of r.personalise.targets) console.log(`  autorig target ${t.name.padEnd(20)} transfer ${t.transfer.toFixed(3)}  naive ${t.naive.toFixed(3)}  personalised ${t.personalised.toFixed(3)}`);
}

if (only === 'rig') await withBenchPage('none', rigFigures);
/** The out-of-rig tracking judge: the avatar rendered at real Live Link Face curves into the tracker. */
async function avatarFigures(_ctx, page) {
  const glb = readFileSync(join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb')).toString('base64');
  const rom = readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), talk = readFileSync(join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv'), 'utf8');
  // AVATAR_SHOTS=<folder>: a few of the rendered frames as PNG, to look at
  const shots = process.env.AVATAR_SHOTS;
  // nothing may leave for any host but ours (tasks-vision would post usage logs to a Google host)
  const off = [];
  const origin = new URL(page.url()).origin;
  const watch = (req) => { const u = req.url(); if (!u.startsWith(origin) && !u.startsWith('blob:') && !u.startsWith('data:')) off.push(u); };
  page.on('request', watch);
  await page.route((url) => url.origin !== origin, (route) => route.abort());
  const r = await page.evaluate(([g, a, b, s]) => window.runAvatar(g, a, b, s ? { snapshots: [10, 120, 250, 380] } : {}), [glb, rom, talk, !!shots]);
  page.off('request', watch);
  emit('quality.avatar_off_origin_requests', off.length, `requests to other hosts during the judge, blocked (${[...new Set(off.map((u) => new URL(u).host))].join(', ') || 'none'})`);
  if (shots) r.snapshots.forEach((u, i) => writeFileSync(join(shots, `avatar-frame-${i}.png`), Buffer.from(u.slice(u.indexOf(',') + 1), 'base64')));
  for (const [id, v, unit] of r.lines) emit(id, v, unit);
  const rows = Object.entries(r.perTarget).sort((a, b) => b[1].mae - a[1].mae).slice(0, 10);
  console.log(`  avatar, worst targets (calibrated): ${rows.map(([n, v]) => `${n} ${v.mae.toFixed(3)} (slope ${v.slope.toFixed(2)}, r ${v.r.toFixed(2)}; MediaPipe ${r.mediapipe[n]?.mae.toFixed(3)})`).join(', ')}`);
}

if (only === 'autorig') await withBenchPage('none', autoRigFigures);
if (only === 'avatar') await withBenchPage('none', avatarFigures);
// the tracker's layers, each off in turn, on the out-of-rig judge (docs/tracking.md's ablation; not in `all`: five judge runs)
if (only === 'ablation') await withBenchPage('none', async (_ctx, page) => {
  const glb = readFileSync(join(DATA, 'rigs/readyplayerme/rpm_avatar_arkit52_visemes.glb')).toString('base64');
  const rom = readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), talk = readFileSync(join(DATA, 'mocap/MySlate_3_Jason_Millers_iPhone.csv'), 'utf8');
  await page.route((url) => url.origin !== new URL(page.url()).origin, (route) => route.abort());
  // BLENDFACE_ABLATION=layer,layer… runs only those (default every layer)
  const layers = (process.env.BLENDFACE_ABLATION ?? '').split(',').filter(Boolean);
  for (const r of await page.evaluate(([g, a, b, l]) => window.runAvatarAblation(g, a, b, l), [glb, rom, talk, layers])) {
    emit(`quality.ablation_${r.layer}_avatar_mae_mean`, r.cal, `weight MAE over 51 targets, calibrated (uncalibrated ${r.uncal.toFixed(3)}; headline 8 ${r.headline.toFixed(3)}; head ${r.head.toFixed(2)}°; uncalibrated neutral max ${r.neutralMax.toFixed(2)} (${r.neutralWorst}); the blendshape network's own scores ${r.network.toFixed(3)})`);
  }
});
if (only === 'edit') await withBenchPage('edit', async (ctx, page, server) => {
  for (const [id, v, unit] of await page.evaluate(() => window.benchResults)) emit(id, v, unit);
  await editFigures(ctx, page, server);
});
if (only === 'corpus') await withBenchPage('none', corpusFigures);
/** The real-footage judge: 20 s of the webcam clip (its talk and blinks), both trackers. */
async function clipFigures(_ctx, page) {
  // BLENDFACE_TRACKER='{"mirrorPass":"off"}': the tracker's options (an ablation; default the studio's)
  const tracker = process.env.BLENDFACE_TRACKER ? JSON.parse(process.env.BLENDFACE_TRACKER) : undefined;
  for (const [id, v, unit] of await page.evaluate(([u, fps, t]) => window.runClipJudge(u, fps, t), [clipFrameUrls({ start: 10, seconds: 20 }), 25, tracker])) emit(id, v, unit);
}
if (only === 'clip') await withBenchPage('none', clipFigures);
if (only === 'track') await withBenchPage('none', async (_ctx, page) => { for (const [id, v, unit] of await page.evaluate((u) => window.runTrack(u), clipFrameUrls({ seconds: 6 }))) emit(id, v, unit); });

if (only === 'all' || only === 'browser') {
  await withBenchPage('all', async (ctx, page, server) => {
    for (const [id, v, unit] of await page.evaluate(() => window.benchResults)) emit(id, v, unit);
    await rigFigures(ctx, page, server);
    await autoRigFigures(ctx, page, server);
    await avatarFigures(ctx, page, server);
    await clipFigures(ctx, page, server);
    await editFigures(ctx, page, server);
    await corpusFigures(ctx, page, server);
    // tracker: 150 decoded frames of the real webcam clip (ffmpeg → JPEG), and the closed-loop quality harness
    const urls = clipFrameUrls({ seconds: 6 });
    for (const [id, v, unit] of await page.evaluate((u) => window.runTrack(u), urls)) emit(id, v, unit);
    for (const [id, v, unit] of await page.evaluate((u) => window.runQuality(u, 240), photoDataUrl())) emit(id, v, unit);
  });
}
