/**
 * Export benchmark (issue: takes/export): a 10-minute, 60 fps take of 52 targets exported with
 * the built-in ~3k-vertex rig, through the whole path (rig file + take → GLB bytes) against
 * three.js's GLTFExporter given one pre-merged morph track per mesh (the fast way to use it).
 */
import * as THREE from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { exportTakes } from '../../web/io/export-gltf';
import { loadGltfUrl } from '../../web/io/load-gltf';
import { RigModel } from '../../web/rig/rig-model';
import { createTake } from '../../web/record/take';
import { median, type Line } from './timing';

export async function exportBench(): Promise<Line[]> {
  const { gltf, source } = await loadGltfUrl(`${import.meta.env.BASE_URL}generated/canonical-face.glb`);
  const model = RigModel.fromObject(gltf.scene, 'bench');
  const names = model.names;
  const frames = 600 * 60;
  const times = new Float64Array(frames);
  const rows: Float32Array[] = [];
  for (let f = 0; f < frames; f++) {
    times[f] = f / 60;
    rows.push(Float32Array.from(names, (_, k) => 0.5 + 0.5 * Math.sin(f * 0.01 * (1 + (k % 7)) + k)));
  }
  const take = createTake('ten minutes', names, times, rows);
  // cold: the first export after a load parses the rig's file too (a fresh copy of the bytes, so no
  // cached document); warm: the studio's later exports reuse the parsed document
  const cold: number[] = [], ours: number[] = [];
  let size = 0;
  for (let r = 0; r < 3; r++) {
    const fresh = { kind: 'glb' as const, bytes: (source as { bytes: Uint8Array }).bytes.slice() };
    const t0 = performance.now();
    await exportTakes(fresh, [take], { format: 'glb', interpolation: 'LINEAR' });
    cold.push(performance.now() - t0);
  }
  for (let r = 0; r < 5; r++) {
    const t0 = performance.now();
    const bytes = (await exportTakes(source, [take], { format: 'glb', interpolation: 'LINEAR' })) as Uint8Array;
    if (r > 0) ours.push(performance.now() - t0);
    size = bytes.byteLength;
  }
  // baseline: GLTFExporter with one pre-merged NumberKeyframeTrack per mesh (coefficients per shape)
  const S = model.core.shapeCount;
  const coeffs = new Float32Array(frames * S);
  for (let f = 0; f < frames; f++) {
    model.core.weights.set(take.weights.subarray(f * names.length, (f + 1) * names.length));
    model.core.updateCoefficients();
    coeffs.set(model.core.coefficients, f * S);
  }
  const tracks = model.bindings.map((b) => {
    const values = new Float32Array(frames * S);
    for (let f = 0; f < frames; f++) for (let s = 0; s < S; s++) if (b.influence[s] >= 0) values[f * S + b.influence[s]] = coeffs[f * S + s];
    return new THREE.NumberKeyframeTrack(`${b.mesh.uuid}.morphTargetInfluences`, Float32Array.from(times), values);
  });
  const clip = new THREE.AnimationClip('ten minutes', -1, tracks);
  const exporter = new GLTFExporter();
  // GLTFExporter has nothing to cache: each of its runs is cold
  const theirs: number[] = [];
  for (let r = 0; r < 3; r++) {
    const t0 = performance.now();
    await exporter.parseAsync(gltf.scene, { binary: true, animations: [clip] });
    theirs.push(performance.now() - t0);
  }
  model.dispose();
  const a = median(ours) / 1000, c = median(cold) / 1000, b = median(theirs) / 1000;
  return [
    ['export.take10min_s', a, 's (warm: the rig file already parsed by an earlier export)'],
    ['export.take10min_cold_s', c, 's (the first export after load: parsing the rig file included)'],
    ['export.exporter_merged_s', b, 's'],
    ['export.vs_exporter', c / b, 'x (cold to cold; lower is faster)'],
    ['export.size_mb', size / 1e6, 'MB'],
  ];
}
