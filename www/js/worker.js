//! The planning worker: runs the wasm core off the main thread so the page never freezes.
//! Messages in: `{id, kind: 'plan', map | edit, request, flight: {speed, max_turn_rate, model} | null}`
//! (`map`: the whole map, which the core keeps; `edit`: what changed since the last one, as the
//! core's `editMap` takes it) or `{id, kind: 'batch', map, request, first, count}` (one plan per
//! seed, no trace).
//! Messages out: `{id, ok: true, result, trajectory?, flyError?}`, for a batch
//! `{id, progress: {done, runs}}` slices then `{id, ok: true, done}`, for an import
//! `{id, ok: true, map}`; or `{id, ok: false, error}` (with `fatal: true` when the core trapped,
//! out of its capped memory: the worker then closes).

import init, * as wasm from '../pkg/bppt.js';

const ready = init();

/** The wasm memory's cap, MB (`--max-memory` in .cargo/config.toml). */
const MEMORY_CAP_MB = 1024;

/** Every typed array of a result, so they move to the page without a copy. */
function buffers(result) {
  const out = [];
  const walk = (v) => {
    if (ArrayBuffer.isView(v)) out.push(v.buffer);
    else if (Array.isArray(v)) v.forEach(walk);
    else if (v && typeof v === 'object') Object.values(v).forEach(walk);
  };
  walk(result);
  return [...new Set(out)];
}

function runFly(result, flight) {
  if (!flight || result.status !== 'found' || typeof wasm.flyLoaded !== 'function') return {};
  try {
    return { trajectory: wasm.flyLoaded(result.spline, { speed: flight.speed, max_turn_rate: flight.max_turn_rate, model: flight.model }) };
  } catch (e) {
    return { flyError: String(e?.message ?? e) };
  }
}

/** Runs of a batch reported per progress message (fewer messages, a smooth bar). */
const BATCH_SLICE = 5;

/** What the many-seeds panel needs of one run. */
function summary(seed, r) {
  const s = r.stats;
  return { seed, status: r.status, length: s.length ?? null, plan_ms: s.plan_ms, clear: r.status === 'found' ? s.continuous_clear : null };
}

function runBatch({ id, map, request, first, count }) {
  let runs = [];
  for (let i = 0; i < count; i++) {
    const seed = first + i;
    runs.push(summary(seed, wasm.plan(map, { ...request, seed, trace: false })));
    if (runs.length === BATCH_SLICE || i === count - 1) {
      self.postMessage({ id, progress: { done: i + 1, runs } });
      runs = [];
    }
  }
  self.postMessage({ id, ok: true, done: count });
}

self.onmessage = async (event) => {
  const { id, kind, map, edit, request, flight } = event.data;
  try {
    await ready;
    if (kind === 'batch') { runBatch(event.data); return; }
    if (kind === 'import') {
      // A large occupancy PNG takes seconds to convert, a large map file to read: here, not
      // on the page's thread. A .json file is a bppt map unless it is GeoJSON.
      const { name, bytes } = event.data;
      let imported;
      const text = /\.json$/i.test(name) ? new TextDecoder().decode(bytes) : null;
      if (text !== null && !/"type"\s*:\s*"(FeatureCollection|Feature)"/.test(text.slice(0, 4096))) {
        // The core reads the text itself: JSON.parse would keep the last of two keys silently.
        imported = wasm.parseMap(text);
      } else {
        imported = wasm.validateMap(wasm.importFile(text !== null ? name.replace(/\.json$/i, '.geojson') : name, bytes, {}));
      }
      self.postMessage({ id, ok: true, map: imported });
      return;
    }
    if (map) wasm.loadMap(map);
    else wasm.editMap(edit);
    const result = wasm.planLoaded(request);
    const extra = runFly(result, flight);
    const reply = { id, ok: true, result, ...extra };
    self.postMessage(reply, buffers(reply));
  } catch (e) {
    // A trap (out of the core's capped memory, or a bug) leaves the core in no state to go
    // on: say so, and the page starts a new worker for the next request.
    if (e instanceof WebAssembly.RuntimeError) {
      self.postMessage({ id, ok: false, fatal: true, error: `the planner ran out of its memory (at most ${MEMORY_CAP_MB} MB) or stopped (${e.message}); it starts anew for the next request` });
      self.close();
      return;
    }
    self.postMessage({ id, ok: false, error: String(e?.message ?? e) });
  }
};
