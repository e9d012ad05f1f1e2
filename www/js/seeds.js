//! Run many seeds: the same map and parameters planned once per seed in a worker of its own,
//! with a progress bar, the success and corner-cut rates, and the spread of path lengths and
//! plan times as small histograms (the README's many-seed table, live in front of a class).

import { PlannerClient } from './planner-client.js';
import { requestFrom, method } from './methods.js';
import { histogram } from './plots.js';

/** Most seeds one batch may run. */
export const MAX_SEEDS = 2000;

const $ = (id) => document.getElementById(id);
const pct = (n, d) => (d ? `${((100 * n) / d).toFixed(0)} %` : '–');

function quantile(sorted, q) {
  if (!sorted.length) return NaN;
  const i = (sorted.length - 1) * q, lo = Math.floor(i), hi = Math.ceil(i);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (i - lo);
}

/** The numbers of a batch so far, in words. */
export function summarise(runs, total, mode) {
  const found = runs.filter((r) => r.status === 'found');
  const cut = found.filter((r) => r.clear === false).length;
  const lengths = found.map((r) => r.length).sort((x, y) => x - y);
  const times = runs.map((r) => r.plan_ms).sort((x, y) => x - y);
  const left = runs.length < total ? `, ${total - runs.length} to go` : '';
  // The paper's "found" is clear at its check points only: beside it, found and clear everywhere.
  const clear = found.length - cut;
  const head = mode === 'paper'
    ? `${method(mode).short}: ${found.length} of ${runs.length} found at the check points (${pct(found.length, runs.length)}), ${clear} of ${runs.length} found and clear everywhere (${pct(clear, runs.length)})`
    : `${method(mode).short}: ${found.length} of ${runs.length} found a path (${pct(found.length, runs.length)})`;
  const parts = [
    `<strong>${head}</strong>${left}.`,
    `Corner cuts between check points: ${cut} (${pct(cut, found.length)} of the paths).`,
  ];
  if (lengths.length) parts.push(`Length: median ${quantile(lengths, 0.5).toFixed(1)} m, 10–90 % ${quantile(lengths, 0.1).toFixed(1)} to ${quantile(lengths, 0.9).toFixed(1)} m.`);
  if (times.length) parts.push(`Plan time: median ${quantile(times, 0.5).toFixed(1)} ms, slowest ${times[times.length - 1].toFixed(1)} ms.`);
  return { html: parts.join(' '), found: found.length, cut, lengths, times };
}

export class SeedsPanel {
  constructor({ getMap, getParams }) {
    Object.assign(this, { getMap, getParams });
    this.client = new PlannerClient();
    this.runs = [];
    this.drawQueued = false;
    $('seeds-form').addEventListener('submit', (e) => { e.preventDefault(); this.run(); });
    $('btn-seeds-cancel').onclick = () => this.stop();
  }

  read() {
    const n = Number($('seeds-n').value), first = Number($('seeds-first').value);
    if (!Number.isInteger(n) || n < 1 || n > MAX_SEEDS) return { error: `Seeds: a whole number from 1 to ${MAX_SEEDS}.` };
    if (!Number.isInteger(first) || first < 0 || first > Number.MAX_SAFE_INTEGER - n) return { error: 'First seed: a whole number, 0 or more.' };
    return { n, first };
  }

  async run() {
    const err = $('seeds-err');
    err.textContent = '';
    const params = this.getParams();
    const { n, first, error } = this.read();
    if (error) { err.textContent = error; return; }
    if (!params) { err.textContent = 'Fix the parameters on the right first (every run uses them).'; return; }
    this.runs = [];
    this.total = n;
    this.mode = params.mode;
    $('seeds-out').hidden = false;
    $('seeds-out').dataset.done = '';
    $('seeds-progress').max = n;
    $('seeds-progress').value = 0;
    this.busy(true);
    this.update();
    try {
      await this.client.batch(JSON.parse(JSON.stringify(this.getMap())), requestFrom(params, false), first, n, (p) => {
        this.runs.push(...p.runs);
        $('seeds-progress').value = p.done;
        this.queueUpdate();
      });
      this.update();
      $('seeds-out').dataset.done = 'true';
    } catch (e) {
      if (!e.cancelled) err.textContent = `The runs stopped: ${e.message}.`;
      this.update();
    } finally {
      this.busy(false);
    }
  }

  stop() {
    this.client.cancel();
  }

  busy(on) {
    $('btn-seeds').disabled = on;
    $('btn-seeds-cancel').hidden = !on;
  }

  queueUpdate() {
    if (this.drawQueued) return;
    this.drawQueued = true;
    requestAnimationFrame(() => { this.drawQueued = false; this.update(); });
  }

  update() {
    const s = summarise(this.runs, this.total, this.mode);
    $('seeds-summary').innerHTML = s.html;
    histogram($('seeds-length'), s.lengths, { colour: '#ff7a00' });
    histogram($('seeds-time'), s.times, { colour: '#1f5fbf' });
  }
}
