//! The parameters panel: reads and checks L, Δ, degree, criterion, seed, M, mode and the UAV's
//! limits; invalid values are refused at the input (message beside the field, Plan disabled).

/** Defaults of a new scenario (the core's own defaults, plus the UAV's). */
export const DEFAULT_PARAMS = { mode: 'paper', samples: 200, step: 5, degree: 3, subarea_samples: 0, criterion: 'nearest', margin: 2, seed: 1, speed: 10, max_turn_rate: 0.5 };
/** The request keys that go to the planner (the rest are for the flight). */
export const REQUEST_KEYS = ['mode', 'samples', 'step', 'degree', 'subarea_samples', 'criterion', 'margin', 'seed'];
/** Largest seed JavaScript holds exactly. */
export const MAX_SEED = Number.MAX_SAFE_INTEGER;

const MODE_HELP = {
  paper: 'The method as published: greedy chain, then fit, check at Δ and remove control points. Fast; can fail or cut a corner between check points.',
  certified: 'Shortest path over a roadmap of the same positions, then a fit proven clear everywhere, not only at the check points. Slower, more reliable.',
};

const FIELDS = {
  mode: { id: 'p-mode', kind: 'choice' },
  samples: { id: 'p-samples', kind: 'int', label: 'L' },
  step: { id: 'p-step', kind: 'number', label: 'Δ' },
  degree: { id: 'p-degree', kind: 'int', label: 'degree' },
  subarea_samples: { id: 'p-subarea', kind: 'int', label: 'M' },
  criterion: { id: 'p-criterion', kind: 'choice' },
  margin: { id: 'p-margin', kind: 'number', label: 'margin' },
  seed: { id: 'p-seed', kind: 'int', label: 'seed', max: MAX_SEED },
  speed: { id: 'p-speed', kind: 'positive', label: 'speed' },
  max_turn_rate: { id: 'p-turn', kind: 'positive', label: 'turn rate' },
};

function parseField(spec, raw) {
  if (spec.kind === 'choice') return { value: raw };
  const text = raw.trim();
  if (text === '') return { error: 'Enter a value.' };
  const v = Number(text);
  if (!Number.isFinite(v)) return { error: 'Enter a number.' };
  if (spec.kind === 'int' && (!Number.isInteger(v) || v < 0)) return { error: 'Enter a whole number, 0 or more.' };
  if (spec.max != null && v > spec.max) return { error: `At most ${spec.max}.` };
  if (spec.kind === 'positive' && !(v > 0)) return { error: 'Must be more than 0.' };
  return { value: v };
}

/** Turns the core's message ("samples must be at most 2000000, got 3000000") into a sentence for the field. */
function fieldMessage(message) {
  const m = /^([a-z_]+) (.*)$/.exec(message);
  if (!m || !FIELDS[m[1]]) return null;
  const text = m[2].charAt(0).toUpperCase() + m[2].slice(1);
  return { field: m[1], text: text.endsWith('.') ? text : `${text}.` };
}

export class ParamsPanel {
  constructor(form, { wasm, getMap, onChange, flyAvailable }) {
    this.form = form;
    this.wasm = wasm;
    this.getMap = getMap;
    this.onChange = onChange;
    this.flyAvailable = flyAvailable;
    this.valid = true;
    this.el = (key) => document.getElementById(FIELDS[key].id);
    document.getElementById('turn-field').hidden = !flyAvailable;
    form.addEventListener('input', () => this.changed());
    form.addEventListener('change', () => this.changed());
  }

  changed() {
    this.validate();
    this.onChange(this.values());
  }

  /** Fills the inputs from `params` (missing keys take the defaults). */
  set(params) {
    const p = { ...DEFAULT_PARAMS, ...params };
    for (const key of Object.keys(FIELDS)) this.el(key).value = String(p[key]);
    this.validate();
  }

  setSeed(seed) {
    this.el('seed').value = String(seed);
    this.changed();
  }

  /** The values as typed, parsed where they parse. */
  values() {
    const out = {};
    for (const [key, spec] of Object.entries(FIELDS)) {
      const r = parseField(spec, this.el(key).value);
      out[key] = 'value' in r ? r.value : this.el(key).value;
    }
    return out;
  }

  /** The planner request for the current values (valid or not). */
  request() {
    const v = this.values();
    const req = { trace: true };
    for (const key of REQUEST_KEYS) req[key] = v[key];
    return req;
  }

  /** The flight options for `fly`, when the core has it. */
  flight() {
    const v = this.values();
    return { speed: v.speed, max_turn_rate: v.max_turn_rate };
  }

  showError(key, text) {
    const input = this.el(key);
    const err = document.getElementById(`${FIELDS[key].id}-err`);
    if (err) err.textContent = text || '';
    if (text) input.setAttribute('aria-invalid', 'true'); else input.removeAttribute('aria-invalid');
  }

  /** Checks every field, then the whole request with the core's `validateRequest`. */
  validate() {
    const formErr = document.getElementById('params-err');
    formErr.textContent = '';
    document.getElementById('p-mode-help').textContent = MODE_HELP[this.el('mode').value] || '';
    document.getElementById('margin-field').hidden = this.el('mode').value !== 'certified';
    let ok = true;
    for (const [key, spec] of Object.entries(FIELDS)) {
      if (key === 'max_turn_rate' && !this.flyAvailable) continue;
      const r = parseField(spec, this.el(key).value);
      this.showError(key, r.error);
      if (r.error) ok = false;
    }
    if (ok) ok = this.validateWithCore(formErr);
    this.valid = ok;
    document.getElementById('btn-plan').disabled = !ok;
    return ok;
  }

  validateWithCore(formErr) {
    const req = this.request();
    delete req.trace;
    try {
      this.wasm.validateRequest(this.getMap(), req);
      return true;
    } catch (e) {
      const msg = String(e?.message ?? e);
      const f = fieldMessage(msg);
      if (f) this.showError(f.field, f.text);
      else formErr.textContent = `Cannot plan: ${msg}`;
      return false;
    }
  }
}
