/**
 * Long computations written once as generators that yield their progress (0 … 1) and return their
 * result: run them straight through (`runSteps`), or with the page kept responsive and a progress
 * bar fed (`runStepsAsync`: it gives the event loop a turn every `sliceMs`).
 *
 * @example
 * function* work(): Generator<number, number> { for (let i = 0; i < 10; i++) { heavy(i); yield (i + 1) / 10; } return 42; }
 * runSteps(work());                                      // 42
 * await runStepsAsync(work(), (p) => (bar.value = p));   // 42, the bar moving
 */
export type Steps<T> = Generator<number, T, void>;

/** Runs `steps` to the end and returns its result. */
export function runSteps<T>(steps: Steps<T>): T {
  let r = steps.next();
  while (!r.done) r = steps.next();
  return r.value;
}

/** Runs `steps`, reporting progress and yielding to the event loop about every `sliceMs` (default 30). */
export async function runStepsAsync<T>(steps: Steps<T>, onProgress: (fraction: number) => void = () => {}, sliceMs = 30): Promise<T> {
  let last = performance.now();
  let r = steps.next();
  while (!r.done) {
    if (performance.now() - last > sliceMs) {
      onProgress(r.value);
      await new Promise((resolve) => setTimeout(resolve, 0));
      last = performance.now();
    }
    r = steps.next();
  }
  onProgress(1);
  return r.value;
}

/** `steps`' progress mapped into [from, to] (a part of a longer computation), its result passed on. */
export function* within<T>(steps: Steps<T>, from: number, to: number): Steps<T> {
  let r = steps.next();
  while (!r.done) { yield from + (to - from) * r.value; r = steps.next(); }
  return r.value;
}
