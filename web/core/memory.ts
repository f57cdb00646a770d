import init, { last_panic } from './pkg/blendface_core.js';

let memory: WebAssembly.Memory | null = null;
let loading: Promise<void> | null = null;

/** Loads and instantiates the Wasm core (once; later calls share the first): from its URL, or from its bytes (Node tests). */
export function initCore(wasm?: string | URL | BufferSource): Promise<void> {
  loading ??= init(wasm ? { module_or_path: wasm } : undefined).then((exports) => {
    memory = exports.memory;
  });
  return loading;
}

/**
 * Runs a core call, turning a trap (a panic in the core aborts with "unreachable") into an Error
 * with the panic's own message. Errors the core returns on purpose pass through unchanged.
 */
export function guard<T>(fn: () => T): T {
  try {
    return fn();
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      let why = '';
      try { why = last_panic(); } catch { /* the instance is gone */ }
      throw new Error(`The Blendface core failed (${why || e.message}); reload the page to start it afresh — your takes are saved`);
    }
    throw e;
  }
}

/** The core's linear memory (throws before `initCore` resolves). */
export function coreMemory(): WebAssembly.Memory {
  if (!memory) throw new Error('Blendface core not initialised: await initCore() first');
  return memory;
}

/** A typed-array view on the Wasm heap that re-creates itself when the memory grows. */
export class HeapView<T extends Float32Array | Float64Array> {
  private buffer: ArrayBuffer | null = null;
  private view: T | null = null;
  constructor(private readonly ctor: { new (b: ArrayBuffer, o: number, l: number): T }, private readonly ptr: () => number, private readonly length: () => number) {}
  get(): T {
    const buf = coreMemory().buffer as ArrayBuffer;
    if (this.buffer !== buf || !this.view) {
      this.buffer = buf;
      this.view = new this.ctor(buf, this.ptr(), this.length());
    }
    return this.view;
  }
}
