//! One planning worker for every <bppt-planner> on a page: the page's own worker (js/worker.js,
//! the wasm core off the main thread), requests queued and run one at a time, each element
//! awaiting its own reply. A blob module worker imports it, so the element also works when its
//! script comes from another origin than the page (a course site embedding it), where
//! `new Worker(url)` would be refused.

const WORKER_URL = new URL('../js/worker.js', import.meta.url).href;

let worker = null;
let nextId = 1;
/** Requests not yet answered, in order; the first is the one the worker runs. */
const queue = [];

function spawn() {
  const code = `import ${JSON.stringify(WORKER_URL)};`;
  const url = URL.createObjectURL(new Blob([code], { type: 'text/javascript' }));
  worker = new Worker(url, { type: 'module' });
  worker.onmessage = (e) => {
    const head = queue[0];
    if (!head || head.id !== e.data.id) return;
    queue.shift();
    if (e.data.ok) head.resolve(e.data);
    else head.reject(new Error(e.data.error));
    sendNext();
  };
  worker.onerror = (e) => {
    e.preventDefault();
    const err = new Error(`the planning worker failed: ${e.message || 'could not load the planner'}`);
    worker.terminate();
    worker = null;
    for (const r of queue.splice(0)) r.reject(err);
  };
}

function sendNext() {
  const head = queue[0];
  if (!head || head.sent) return;
  head.sent = true;
  if (!worker) spawn();
  worker.postMessage({ id: head.id, kind: 'plan', map: head.map, request: head.request, flight: head.flight });
}

/**
 * Plans `request` on `map` and flies the result with `flight` (`{speed, max_turn_rate, model}`)
 * in the shared worker; resolves to `{result, trajectory?, flyError?}`.
 */
export function planShared(map, request, flight) {
  return new Promise((resolve, reject) => {
    queue.push({ id: nextId++, map, request, flight, resolve, reject, sent: false });
    sendNext();
  });
}
