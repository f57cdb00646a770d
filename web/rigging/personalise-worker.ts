/**
 * Runs `personaliseTargets` off the main thread (see personalise-in-worker.ts): posts the targets
 * and the refined weights (the client cancels by ending the worker).
 */
import { initCore, personaliseTargets, type PersonaliseOptions } from '../core';

const post = (m: unknown, transfer: Transferable[] = []) => (self as unknown as Worker).postMessage(m, transfer);

self.onmessage = async (e: MessageEvent<{ prior: Float32Array[]; examples: Float32Array[]; weights: Float64Array[]; options: PersonaliseOptions }>) => {
  try {
    await initCore();
    const { prior, examples, weights, options } = e.data;
    const targets = personaliseTargets(prior, examples, weights, options);
    post({ type: 'done', targets, weights }, [...targets.map((t) => t.buffer), ...weights.map((w) => w.buffer)] as Transferable[]);
  } catch (err) {
    post({ type: 'error', message: (err as Error).message ?? String(err) });
  }
};
