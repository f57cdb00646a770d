/**
 * A personalisation's solve (`PersonaliseJob`) in a worker, so a large rig does not freeze the
 * studio: the job's inputs are copied to the worker, its weights refined in place from the reply,
 * and aborting `signal` ends the worker (the promise rejects with an AbortError).
 *
 * @example
 * const job = personaliseJob(set, examples, sym);
 * const p = job.finish(await personaliseInWorker(job, controller.signal));
 */
import type { PersonaliseJob } from './personalise-rig';

export function personaliseInWorker(job: PersonaliseJob, signal?: AbortSignal): Promise<Float32Array[]> {
  if (!job.prior.length) return Promise.resolve([]);
  const worker = new Worker(new URL('./personalise-worker.ts', import.meta.url), { type: 'module' });
  return new Promise<Float32Array[]>((resolve, reject) => {
    const abort = () => { worker.terminate(); reject(new DOMException('personalisation cancelled', 'AbortError')); };
    if (signal?.aborted) return abort();
    signal?.addEventListener('abort', abort, { once: true });
    worker.onmessage = (e: MessageEvent<{ type: 'done'; targets: Float32Array[]; weights: Float64Array[] } | { type: 'error'; message: string }>) => {
      signal?.removeEventListener('abort', abort);
      worker.terminate();
      const d = e.data;
      if (d.type === 'error') { reject(new Error(d.message)); return; }
      d.weights.forEach((w, j) => job.weights[j].set(w));
      resolve(d.targets);
    };
    worker.onerror = (e) => { signal?.removeEventListener('abort', abort); worker.terminate(); reject(new Error(e.message || 'the personalisation worker failed')); };
    worker.postMessage({ prior: job.prior, examples: job.examples, weights: job.weights, options: job.options });
  });
}
