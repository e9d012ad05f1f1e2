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

/** Most obstacles an edit carries; past it the whole map is sent. */
const MAX_EDITED = 64;

/** Whether two JSON-like values are equal (plain objects, arrays, strings, numbers...). */
function same(a, b) {
  if (a === b) return true;
  if (typeof a !== 'object' || typeof b !== 'object' || a === null || b === null) return false;
  if (Array.isArray(a) !== Array.isArray(b)) return false;
  const ka = Object.keys(a);
  if (ka.length !== Object.keys(b).length) return false;
  return ka.every((k) => Object.hasOwn(b, k) && same(a[k], b[k]));
}

/**
 * What turns map `from` into map `to`, as the core's `editMap` takes it (`{obstacles: [[i, o]],
 * start, goal}`), or null when more changed than an edit carries (the obstacle count, any
 * other field, more than MAX_EDITED obstacles): then the whole map is sent.
 */
export function mapEdit(from, to) {
  const { obstacles: a = [], start: s0, goal: g0, ...restFrom } = from;
  const { obstacles: b = [], start: s1, goal: g1, ...restTo } = to;
  if (a.length !== b.length || !same(restFrom, restTo)) return null;
  const edit = {};
  const changed = [];
  for (let i = 0; i < b.length; i++) {
    if (same(a[i], b[i])) continue;
    if (changed.length === MAX_EDITED) return null;
    changed.push([i, b[i]]);
  }
  if (changed.length) edit.obstacles = changed;
  if (!same(s0, s1)) edit.start = s1;
  if (!same(g0, g1)) edit.goal = g1;
  return edit;
}

export class PlannerClient {
  constructor() {
    this.worker = null;
    this.pending = null;
    this.nextId = 1;
    /** The map the worker holds (the last one it was sent), or null: send it whole. */
    this.sent = null;
  }

  spawn() {
    this.sent = null;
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
    else {
      // The worker kept the map it had before the one refused: send the next one whole.
      this.sent = null;
      // A trapped core closed its worker: the next request starts a new one.
      if (msg.fatal) { this.worker?.terminate(); this.worker = null; }
      p.reject(new Error(msg.error));
    }
  }

  fail(err) {
    const p = this.pending;
    this.pending = null;
    p?.reject(err);
  }

  /**
   * Plans `request` on `map`; resolves to `{result, trajectory?, flyError?}`. The worker keeps
   * the map: after the first, only what changed is sent (a drag moves one building of
   * thousands). `map` must not be changed afterwards (pass a copy).
   */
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

  /** Converts a file (`name` says its kind: .json, .geojson, .map, .png) into a validated map
   *  in the worker; resolves to `{map}`. `bytes` (a Uint8Array) moves to the worker. */
  importFile(name, bytes) {
    return this.send({ kind: 'import', name, bytes }, null, [bytes.buffer]);
  }

  send(message, onProgress = null, transfer = []) {
    this.cancel();
    if (!this.worker) this.spawn();
    const id = this.nextId++;
    if (message.kind === 'plan') {
      const edit = this.sent && mapEdit(this.sent, message.map);
      this.sent = message.map;
      if (edit) message = { ...message, map: undefined, edit };
    }
    return new Promise((resolve, reject) => {
      this.pending = { id, resolve, reject, onProgress };
      this.worker.postMessage({ id, ...message }, transfer);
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
