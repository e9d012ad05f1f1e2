//! Compare two runs on one map: A with the parameters panel's values, B with the changes made
//! in this panel (another method, seed or parameter set), planned in their own worker, each
//! drawn finished on its own small map, their numbers in one table.

import { PARAMS, METHODS, method, describeChange, requestFrom, vehicleKind, readingsText } from './methods.js';
import { Renderer } from './renderer.js';
import { PlannerClient } from './planner-client.js';
import { humanize } from './words.js';

/** The parameters run B may change (the method list and the parameters are data: methods.js). */
export const COMPARE_KEYS = ['mode', 'seed', 'samples', 'step', 'degree', 'criterion', 'readings', 'subarea_samples', 'margin', 'vehicle'];

const $ = (id) => document.getElementById(id);
const fmt = (v, d) => (Number.isFinite(v) ? Number(v).toFixed(d) : '–');
const SPEC = Object.fromEntries(PARAMS.map((p) => [p.key, p]));

/** The table's rows: a heading and how to read it from a run `{request, result}`. */
const ROWS = [
  ['Method', (r) => method(r.request.mode).short],
  ['Seed', (r) => r.request.seed],
  ['L · Δ', (r) => `${r.request.samples} · ${r.request.step} m`],
  ['Readings', (r) => (r.request.mode === 'paper' ? readingsText(r.request.readings) : '–')],
  ['Status', (r) => r.result.status.replace('_', ' ')],
  ['Length', (r) => (r.result.status === 'found' ? `${fmt(r.result.stats.length, 1)} m` : '–')],
  ['Max curvature', (r) => (r.result.status === 'found' ? `${fmt(r.result.stats.max_curvature, 4)} 1/m` : '–')],
  ['Clear between checks', (r) => (r.result.status === 'found' ? (r.result.stats.continuous_clear ? 'yes' : 'no, cuts a corner') : '–')],
  ['Positions used', (r) => r.result.stats.positions_used],
  ['Control points removed', (r) => r.result.stats.removed],
  ['Vehicle', (r) => vehicleKind(r.params?.vehicle).label],
  ['Flight time (planned)', (r) => (Number.isFinite(r.result.stats.flight_time_s) ? `${fmt(r.result.stats.flight_time_s, 1)} s` : '–')],
  ['Plan time', (r) => `${fmt(r.result.stats.plan_ms, 1)} ms`],
];

export class ComparePanel {
  constructor({ wasm, getMap, getImage, getParams }) {
    Object.assign(this, { wasm, getMap, getImage, getParams });
    this.client = new PlannerClient();
    this.renderers = [new Renderer($('compare-a')), new Renderer($('compare-b'))];
    /** What B changes from A, by key: only these; every other field follows A as A changes. */
    this.changes = {};
    this.buildFields();
    $('compare-form').addEventListener('submit', (e) => { e.preventDefault(); this.run(); });
    $('compare-fields').addEventListener('change', (e) => this.edited(e.target));
    $('compare-fields').addEventListener('input', (e) => this.edited(e.target));
  }

  buildFields() {
    $('compare-fields').innerHTML = COMPARE_KEYS.map((key) => {
      const p = SPEC[key];
      const id = `cmp-${key}`;
      const main = document.getElementById(p.id);
      const control = main.tagName === 'SELECT'
        ? `<select id="${id}">${[...main.options].map((o) => `<option value="${o.value}">${o.textContent}</option>`).join('')}</select>`
        : `<input id="${id}" type="number" step="any" inputmode="decimal">`;
      const name = key === 'mode' ? 'Method' : key === 'criterion' ? 'Selection' : key === 'vehicle' ? 'Vehicle' : `${p.label}${p.unit ? ` (${p.unit})` : ''}`;
      return `<div class="field"><label for="${id}">B: ${name}</label>${control}</div>`;
    }).join('');
  }

  /**
   * Shows B as A with B's changes. B starts as A with the other method (the lesson's first
   * question); the page calls this on every change of A, so B never compares stale settings.
   */
  sync() {
    const a = this.getParams();
    if (!a) return;
    const b = this.paramsB(a);
    for (const key of COMPARE_KEYS) {
      const el = $(`cmp-${key}`);
      if (document.activeElement !== el) el.value = String(b[key]);
    }
  }

  /** A B field was edited: it is one of B's changes, unless it now equals A's value (B's
   *  method, once chosen, stays chosen). */
  edited(el) {
    const key = el?.id?.replace(/^cmp-/, '');
    if (!COMPARE_KEYS.includes(key)) return;
    const a = this.getParams();
    const v = SPEC[key].kind === 'choice' ? el.value : el.value.trim() === '' ? el.value : Number(el.value);
    if (key !== 'mode' && a && String(a[key]) === String(v)) delete this.changes[key];
    else this.changes[key] = v;
  }

  /** The map changed to another one: B keeps its values, the old pictures go. */
  forget() {
    $('compare-out').hidden = true;
  }

  /** B's parameters: A's, with B's changes; until B's method is chosen, the other method than A's. */
  paramsB(a) {
    const other = METHODS.find((m) => m.id !== a.mode)?.id ?? a.mode;
    const b = { ...a, mode: other, ...this.changes };
    // Another vehicle is that vehicle with its own limits (the constant-speed one keeps A's
    // speed and turn rate, so B is A's curve flown as eq. (10) prints it).
    if (b.vehicle !== a.vehicle && b.vehicle !== 'constant') Object.assign(b, vehicleKind(b.vehicle).limits);
    return b;
  }

  async run() {
    this.sync();
    const err = $('compare-err');
    err.textContent = '';
    const a = this.getParams();
    if (!a) { err.textContent = 'Fix the parameters on the right first (run A uses them).'; return; }
    const b = this.paramsB(a);
    const map = JSON.parse(JSON.stringify(this.getMap()));
    try {
      const req = requestFrom(b);
      delete req.trace;
      this.wasm.validateRequest(map, req);
    } catch (e) {
      err.textContent = `Run B cannot plan: ${humanize(e.message)}.`;
      return;
    }
    $('btn-compare').disabled = true;
    try {
      const runs = [];
      for (const params of [a, b]) {
        const request = requestFrom(params);
        const reply = await this.client.plan(map, request, null);
        runs.push({ params, request, result: reply.result });
      }
      this.show(map, runs, a);
    } catch (e) {
      if (!e.cancelled) err.textContent = `Could not compare: ${humanize(e.message)}.`;
    } finally {
      $('btn-compare').disabled = false;
    }
  }

  show(map, runs, a) {
    const out = $('compare-out');
    out.hidden = false;
    const width = Math.max(120, Math.floor((out.clientWidth - 16) / 2));
    runs.forEach((run, i) => {
      const r = this.renderers[i];
      r.canvas.style.width = `${width}px`;
      r.resize(map, width);
      r.setMap(map, this.getImage());
      r.setTrace(run.result.trace || null, run.request.step);
      r.draw(finishedScene(run.result), null);
      const name = i === 0 ? 'A' : 'B';
      $(`compare-cap-${name.toLowerCase()}`).textContent = `${name}: ${i === 0 ? method(a.mode).short : describeChange(run.params, a)} · ${run.result.status === 'found' ? `${fmt(run.result.stats.length, 1)} m` : run.result.status.replace('_', ' ')}`;
    });
    $('compare-table').innerHTML = `<thead><tr><th scope="col"></th><th scope="col">A</th><th scope="col">B</th></tr></thead><tbody>${
      ROWS.map(([k, f]) => `<tr><th scope="row">${k}</th><td>${f(runs[0])}</td><td>${f(runs[1])}</td></tr>`).join('')}</tbody>`;
    out.dataset.done = String(Date.now());
  }
}

/** A run drawn finished: its positions faint, the curve, a corner cut ringed; without a path,
 *  the chain it tried. */
function finishedScene(result) {
  const t = result.trace;
  if (!t) return null;
  const samples = { count: t.samples.length / 2, classified: true, alpha: 0.3 };
  if (result.status === 'found' && t.curve.length >= 4) {
    return { samples, curve: { points: t.curve, progress: 1 }, cornerCut: result.stats.continuous_clear ? null : result.stats.corner_cut_at };
  }
  return { samples, chain: { points: t.chain, progress: 1 } };
}
