//! Keeps the plan on screen current: every edit of the map and every parameter change asks for
//! a plan; requests are coalesced (the latest wins), a superseded result is dropped, and a
//! superseded plan that runs long is cancelled, so dragging a building never queues work.

/** A superseded plan still running after this long is cancelled (its worker restarted), ms. */
export const PATIENCE_MS = 250;

/**
 * Drives a `PlannerClient`. `snapshot()` returns `{map, request, flight}` for the current state,
 * or null when the parameters are invalid. Callbacks: `onStale(opts)` at once on every request
 * (the result shown no longer matches), `onStart(snap, opts)` when a plan is sent,
 * `onResult(reply, snap, opts)` only for the latest request, `onError(err, opts)`,
 * `onInvalid()` when the latest request cannot be planned.
 */
export class Replanner {
  constructor(client, { snapshot, onStale, onStart, onResult, onError, onInvalid }) {
    Object.assign(this, { client, snapshot, onStale, onStart, onResult, onError, onInvalid });
    this.generation = 0;
    this.wanted = null;
    this.running = null;
    this.timer = 0;
    this.waiters = [];
  }

  /**
   * Asks for a plan of the current state after `delay` ms (typing is debounced; a drag asks
   * with 0, and its frames coalesce while a plan runs). `now` sends it in this very task.
   */
  request(opts = {}, { delay = 0, now = false } = {}) {
    this.generation += 1;
    this.wanted = { generation: this.generation, opts };
    this.onStale(opts);
    clearTimeout(this.timer);
    if (now) this.pump();
    else this.timer = setTimeout(() => this.pump(), delay);
  }

  /** Stops the running plan and forgets the wanted one (the Cancel button). */
  cancel() {
    clearTimeout(this.timer);
    this.generation += 1;
    this.wanted = null;
    this.client.cancel();
    this.running = null;
    this.settle();
  }

  get busy() {
    return Boolean(this.wanted || this.running);
  }

  /** Resolves once nothing is wanted or running: what is shown is then the current plan. */
  settled() {
    if (!this.busy) return Promise.resolve();
    return new Promise((resolve) => this.waiters.push(resolve));
  }

  settle() {
    if (this.busy) return;
    const waiters = this.waiters;
    this.waiters = [];
    for (const w of waiters) w();
  }

  pump() {
    const want = this.wanted;
    if (!want) { this.settle(); return; }
    if (this.running) {
      const waited = performance.now() - this.running.started;
      if (waited < PATIENCE_MS) {
        clearTimeout(this.timer);
        this.timer = setTimeout(() => this.pump(), PATIENCE_MS - waited);
        return;
      }
      this.client.cancel();
      this.running = null;
    }
    this.wanted = null;
    const snap = this.snapshot();
    if (!snap) { this.onInvalid(want.opts); this.settle(); return; }
    this.start(snap, want);
  }

  start(snap, { generation, opts }) {
    const run = { generation, started: performance.now() };
    this.running = run;
    this.onStart(snap, opts);
    this.client.plan(snap.map, snap.request, snap.flight).then(
      (reply) => this.finish(run, () => this.onResult(reply, snap, opts)),
      (err) => this.finish(run, () => { if (!err.cancelled) this.onError(err, opts); }),
    );
  }

  finish(run, deliver) {
    if (this.running !== run) return;
    this.running = null;
    clearTimeout(this.timer);
    if (run.generation === this.generation) deliver();
    this.pump();
  }
}
