import { median } from '../../tests/support/stats.mjs';

/** Median of `batches` timings of `reps` calls of `fn`, in ms per call (batched past the timer's resolution). */
export function timeMedian(fn: () => void, reps: number, batches = 15): number {
  for (let i = 0; i < reps * 3; i++) fn(); // warm-up (lets the Wasm tier up)
  const t: number[] = [];
  for (let b = 0; b < batches; b++) {
    const t0 = performance.now();
    for (let i = 0; i < reps; i++) fn();
    t.push((performance.now() - t0) / reps);
  }
  return median(t);
}

export { median };

export type Line = [id: string, value: number, unit: string];
