// Node half of the take benchmarks: Live Link Face CSV import and key reduction on a real take.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseLiveLinkCsv } from '../../web/io/llf-csv';
import { reduceKeys } from '../../web/record/reduce-keys';
import { maxKeyError } from '../../web/record/bake-keys';
import { resample } from '@gltf-transform/functions';
import { Document } from '@gltf-transform/core';

const DATA = process.env.BLENDFACE_DATA ?? join(import.meta.dirname, '../../../shared/data');
const text = readFileSync(join(DATA, 'mocap/alex_rom_3.csv'), 'utf8');
const times: number[] = [];
for (let r = 0; r < 7; r++) { const t0 = performance.now(); parseLiveLinkCsv(text, 'alex_rom_3.csv'); times.push(performance.now() - t0); }
times.sort((a, b) => a - b);
const { take } = parseLiveLinkCsv(text, 'alex_rom_3.csv');
const t0 = performance.now();
const keys = reduceKeys(take, { tolerance: 0.01 });
const reduceMs = performance.now() - t0;

// baseline: glTF-Transform's lossless resample (drops only redundant keys) on the same sampler
const doc = new Document();
const buf = doc.createBuffer();
const input = doc.createAccessor().setType('SCALAR').setArray(Float32Array.from(take.times)).setBuffer(buf);
const output = doc.createAccessor().setType('SCALAR').setArray(take.weights.slice()).setBuffer(buf);
const node = doc.createNode('face').setMesh(doc.createMesh('face'));
const sampler = doc.createAnimationSampler().setInput(input).setOutput(output).setInterpolation('LINEAR');
doc.createAnimation('take').addSampler(sampler).addChannel(doc.createAnimationChannel().setTargetNode(node).setTargetPath('weights').setSampler(sampler));
await doc.transform(resample({ tolerance: 1e-4 }));
const kept = sampler.getInput()!.getCount();

console.log(`BENCH import.llf_csv_ms ${times[3].toFixed(1)} ms`);
console.log(`BENCH reduce.keys_fraction ${(keys.times.length / take.times.length).toFixed(4)} of frames`);
console.log(`BENCH reduce.max_err ${maxKeyError(take, keys).toFixed(5)} (resampled at every frame)`);
console.log(`BENCH reduce.ms ${reduceMs.toFixed(0)} ms`);
console.log(`BENCH reduce.dedup_keys_fraction ${(kept / take.times.length).toFixed(4)} of frames (glTF-Transform resample, lossless)`);
