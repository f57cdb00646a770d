import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { initCore } from '../../../web/core';
import { readC3d } from '../../../web/io/read-c3d';
import { parseLiveLinkCsv } from '../../../web/io/llf-csv';
import { canonicalRig, otherActorJudge } from '../../../bench/judges/marker-judge';
const ROOT = join(import.meta.dirname, '../../..');
const DATA = join(ROOT, '../shared/data');
await initCore(readFileSync(join(ROOT, 'web/core/pkg/blendface_core_bg.wasm')));
const rig = canonicalRig(await new NodeIO().read(join(ROOT, 'public/generated/canonical-face.glb')));
const jaw = readC3d(new Uint8Array(readFileSync(join(DATA, 'mocap/markers/animface_Jaw.c3d'))), 'animface_Jaw.c3d');
const rom = parseLiveLinkCsv(readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8'), 'a.csv').take;
// a tuning actor, not the judged one
const tuneActor = { mouthWiden: -0.15, jawLonger: 0.1, jawMotion: 0.8, browLeft: 0.9, browRight: 1.2 };
const args = process.argv.slice(2).map(Number);
const ribera = { alpha: args[0] ?? 0.1, beta: args[1] ?? 0.1, rounds: args[2] ?? 3, minSimilarity: args[3] ?? 0.5 };
const r = otherActorJudge(rig, jaw, rom, { frames: 600, actor: tuneActor, ribera });
console.log(JSON.stringify(ribera), 'tune actor: direct', r.direct.toFixed(4), 'ribera', r.ribera.toFixed(4), 'zero', r.zero.toFixed(4), 'fit s', r.riberaFitS.toFixed(2), 'rebuild mm', r.rebuildMm.character.toFixed(3), r.rebuildMm.actor.toFixed(3));
