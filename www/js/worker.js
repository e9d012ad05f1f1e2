//! The planning worker: runs the wasm core off the main thread so the page never freezes.
//! Messages in: `{id, map, request, flight: {speed, max_turn_rate} | null}`.
//! Messages out: `{id, ok: true, result, trajectory?, flyError?}` or `{id, ok: false, error}`.

import init, * as wasm from '../pkg/bppt.js';

const ready = init();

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

function runFly(result, map, flight) {
  if (!flight || result.status !== 'found' || typeof wasm.fly !== 'function') return {};
  try {
    return { trajectory: wasm.fly(result.spline, map, { speed: flight.speed, max_turn_rate: flight.max_turn_rate }) };
  } catch (e) {
    return { flyError: String(e?.message ?? e) };
  }
}

self.onmessage = async (event) => {
  const { id, map, request, flight } = event.data;
  try {
    await ready;
    const result = wasm.plan(map, request);
    const extra = runFly(result, map, flight);
    const reply = { id, ok: true, result, ...extra };
    self.postMessage(reply, buffers(reply));
  } catch (e) {
    self.postMessage({ id, ok: false, error: String(e?.message ?? e) });
  }
};
