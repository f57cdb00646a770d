/**
 * Export benchmark (issue: takes/export): a 10-minute, 60 fps take of 52 targets exported with
 * the built-in ~3k-vertex rig, through the whole path (rig file + take → GLB bytes), against
 * three.js doing the same from the same input: GLTFLoader, one morph track per mesh, GLTFExporter.
 */
import * as THREE from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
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
  // baseline, from the same input (the rig file's bytes and the take): three.js's GLTFLoader
  // parses the file, one NumberKeyframeTrack per morph mesh is built from the take by
  // morphTargetDictionary (the fast way: one track per mesh, not one per target), and
  // GLTFExporter writes the GLB
  const bytes = (source as { bytes: Uint8Array }).bytes;
  const theirs: number[] = [];
  for (let r = 0; r < 3; r++) {
    const t0 = performance.now();
    const fresh = bytes.slice();
    const loaded = await new GLTFLoader().parseAsync(fresh.buffer, '');
    const tracks: THREE.KeyframeTrack[] = [];
    loaded.scene.traverse((o) => {
      const mesh = o as THREE.Mesh;
      const dict = mesh.morphTargetDictionary;
      if (!mesh.isMesh || !dict || !mesh.morphTargetInfluences) return;
      const M = mesh.morphTargetInfluences.length;
      const cols = names.map((n) => dict[n] ?? -1);
      const values = new Float32Array(frames * M);
      for (let f = 0; f < frames; f++) for (let k = 0; k < names.length; k++) if (cols[k] >= 0) values[f * M + cols[k]] = take.weights[f * names.length + k];
      tracks.push(new THREE.NumberKeyframeTrack(`${mesh.uuid}.morphTargetInfluences`, times, values));
    });
    await new GLTFExporter().parseAsync(loaded.scene, { binary: true, animations: [new THREE.AnimationClip('ten minutes', -1, tracks)] });
    theirs.push(performance.now() - t0);
  }
  model.dispose();
  const a = median(ours) / 1000, c = median(cold) / 1000, b = median(theirs) / 1000;
  return [
    ['export.take10min_s', a, 's (warm: the rig file already parsed by an earlier export)'],
    ['export.take10min_cold_s', c, 's (the first export after load: parsing the rig file included)'],
    ['export.exporter_merged_s', b, 's (three.js from the same input: GLTFLoader + one track per mesh + GLTFExporter)'],
    ['export.vs_exporter', c / b, 'x (ours cold vs three.js, both from the file\'s bytes and the take; lower is faster)'],
    ['export.size_mb', size / 1e6, 'MB'],
  ];
}
