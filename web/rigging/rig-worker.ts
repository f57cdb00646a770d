/**
 * Runs `registerAndTransfer` off the main thread: posts progress, then the result (the client
 * cancels by ending the worker).
 */
import { initCore } from '../core';
import { registerAndTransfer, type RigInput } from './register-transfer';

const post = (m: unknown, transfer: Transferable[] = []) => (self as unknown as Worker).postMessage(m, transfer);

self.onmessage = async (e: MessageEvent<{ input: RigInput }>) => {
  try {
    await initCore();
    let last = 0;
    const out = registerAndTransfer(e.data.input, (fraction, what) => {
      const now = performance.now();
      if (now - last > 50 || fraction >= 1) { last = now; post({ type: 'progress', fraction, what }); }
    }, () => false);
    post({ type: 'done', out }, [out.registered.buffer, ...out.deltas.map((d) => d.buffer), ...out.naive.map((d) => d.buffer)] as Transferable[]);
  } catch (err) {
    post({ type: 'error', message: (err as Error).message ?? String(err) });
  }
};
