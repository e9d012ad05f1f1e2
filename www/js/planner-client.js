//! The page's side of the planning worker: one request at a time, a promise per request, and
//! cancel by terminating the worker (the core has no way to stop midway, by design).

export const WORKER_URL = new URL('./worker.js', import.meta.url);

/** The worker: the module beside this file, or, in the single-file build (dist/bppt.html,
 *  which works from file://), a classic worker made from the wasm glue, the page's copy of the
 *  wasm (base64) and the bundled worker code it embeds. */
function newWorker() {
  const single = globalThis.BPPT_SINGLE;
  if (single?.workerParts) {
    const [glue, code] = single.workerParts;
    const wasm = `\nself.BPPT_WASM_BASE64 = ${JSON.stringify(globalThis.BPPT_WASM_BASE64)};\n`;
    return new Worker(URL.createObjectURL(new Blob([glue, wasm, code], { type: 'text/javascript' })));
  }
  return new Worker(WORKER_URL, { type: 'module' });
}

export class PlannerClient {
  constructor() {
    this.worker = null;
    this.pending = null;
    this.nextId = 1;
  }

  spawn() {
    this.worker = newWorker();
    this.worker.onmessage = (e) => this.receive(e.data);
    this.worker.onerror = (e) => {
      e.preventDefault();
      this.fail(new Error(`the planning worker failed: ${e.message || 'could not load the planner'}`));
      this.worker?.terminate();
      this.worker = null;
    };
  }

  receive(msg) {
    const p = this.pending;
    if (!p || p.id !== msg.id) return;
    if (msg.progress) { p.onProgress?.(msg.progress); return; }
    this.pending = null;
    if (msg.ok) p.resolve(msg);
    else p.reject(new Error(msg.error));
  }

  fail(err) {
    const p = this.pending;
    this.pending = null;
    p?.reject(err);
  }

  /** Plans `request` on `map`; resolves to `{result, trajectory?, flyError?}`. */
  plan(map, request, flight) {
    return this.send({ kind: 'plan', map, request, flight });
  }

  /**
   * Plans `request` on `map` once per seed `first, first + 1, ...` (`count` runs, no trace);
   * `onProgress({done, runs})` gets each slice of run summaries; resolves when all are done.
   */
  batch(map, request, first, count, onProgress) {
    return this.send({ kind: 'batch', map, request, first, count }, onProgress);
  }

  send(message, onProgress = null) {
    this.cancel();
    if (!this.worker) this.spawn();
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending = { id, resolve, reject, onProgress };
      this.worker.postMessage({ id, ...message });
    });
  }

  /** Stops a running plan; its promise rejects with `{cancelled: true}`. */
  cancel() {
    if (!this.pending) return;
    const err = new Error('cancelled');
    err.cancelled = true;
    this.fail(err);
    this.worker?.terminate();
    this.worker = null;
  }

  get busy() {
    return this.pending !== null;
  }
}
