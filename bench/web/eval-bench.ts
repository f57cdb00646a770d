/**
 * Eval benchmark (issue: foundation): Wasm evaluation of 52 dense targets on a 10k-vertex rig vs a
 * plain TypeScript loop over the same data, with a memory copy of the same bytes as the ceiling.
 */
import { CoreRig } from '../../web/core';
import { timeMedian, type Line } from './timing';
import { seededRandom } from '../../tests/support/random.mjs';

export function evalBench(): Line[] {
  const nv = 10_000, nt = 52;
  const uniform = seededRandom(1);
  const rnd = () => uniform() - 0.5;
  const neutral = Float32Array.from({ length: nv * 3 }, rnd);
  const deltas = Array.from({ length: nt }, () => Float32Array.from({ length: nv * 3 }, rnd));
  const rig = CoreRig.create(neutral, deltas.map((d, k) => ({ name: `t${k}`, shapes: [{ knot: 1, delta: d }] })));
  const w = Float32Array.from({ length: nt }, () => 0.5 + rnd());
  rig.weights.set(w);

  const wasm = timeMedian(() => rig.evaluate(), 20);

  // the same computation, written the way a TypeScript programmer would
  const out = new Float32Array(nv * 3);
  const ts = timeMedian(() => {
    out.set(neutral);
    for (let k = 0; k < nt; k++) {
      const d = deltas[k], c = w[k];
      if (c === 0) continue;
      for (let i = 0; i < d.length; i++) out[i] += c * d[i];
    }
  }, 10);

  // bandwidth ceiling: copying the bytes the evaluation streams (all deltas)
  const src = new Float32Array(nt * nv * 3);
  const dst = new Float32Array(nt * nv * 3);
  for (let k = 0; k < nt; k++) src.set(deltas[k], k * nv * 3);
  const copy = timeMedian(() => dst.set(src), 20);

  // correctness: the two evaluations agree
  const p = rig.positions;
  let worst = 0;
  for (let i = 0; i < out.length; i++) worst = Math.max(worst, Math.abs(out[i] - p[i]));
  rig.dispose();
  if (worst > 1e-3) throw new Error(`eval mismatch ${worst}`);
  // bytes moved, counted once each: the evaluation reads every delta and the neutral and writes the
  // output (the output itself stays in cache between targets); the copy reads and writes the deltas
  const evalBytes = 4 * (nt * nv * 3 + 2 * nv * 3);
  const copyBytes = 4 * 2 * nt * nv * 3;
  const gbps = evalBytes / (wasm * 1e6), copyGbps = copyBytes / (copy * 1e6);
  return [
    ['eval.wasm_ms', wasm, 'ms'],
    ['eval.ts_ms', ts, 'ms'],
    ['eval.copy_ms', copy, 'ms'],
    ['eval.speedup_vs_ts', ts / wasm, 'x'],
    ['eval.gbps', gbps, 'GB/s (deltas + neutral read, positions written, each byte once)'],
    ['eval.copy_gbps', copyGbps, 'GB/s (memcpy of the deltas: read + write)'],
    ['eval.bandwidth_fraction', gbps / copyGbps, 'of memcpy\'s GB/s (both sides counted in bytes moved)'],
  ];
}
