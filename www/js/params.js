//! The parameters panel: reads and checks L, Δ, degree, criterion, seed, M, mode and the UAV's
//! limits; invalid values are refused at the input (message beside the field, Plan disabled).

import { METHODS, FLIGHT_MODELS, PARAMS, DEFAULT_PARAMS, REQUEST_KEYS, VEHICLES, method, requestFrom, vehicleKind } from './methods.js';

export { DEFAULT_PARAMS, REQUEST_KEYS };
/** Largest seed JavaScript holds exactly. */
export const MAX_SEED = Number.MAX_SAFE_INTEGER;

const FIELDS = Object.fromEntries(PARAMS.map((p) => [p.key, p.key === 'seed' ? { ...p, max: MAX_SEED } : p]));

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
  // Another field named in the message is named as the panel names it ("min_altitude": the floor).
  const named = m[2].replace(/\b[a-z]+(?:_[a-z]+)+\b/g, (k) => (FIELDS[k] ? `the ${FIELDS[k].label}` : k));
  const text = named.charAt(0).toUpperCase() + named.slice(1);
  return { field: m[1], text: text.endsWith('.') ? text : `${text}.` };
}

/** A value the core would take but that makes no sense for method `m`, in words; or null. */
function methodRefuses(m, key, value) {
  // The core accepts L = 0, but the methods a class is shown draw their positions at random:
  // none drawn is a slip to point out, not a run to show.
  if (key === 'samples' && value === 0 && m.uses.includes('samples')) {
    return `Enter at least 1: with L = 0 the ${m.short.toLowerCase()} method draws no random positions.`;
  }
  return null;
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
    const mode = this.el('mode');
    mode.innerHTML = '';
    for (const m of METHODS) mode.add(new Option(m.label, m.id));
    const model = this.el('model');
    model.innerHTML = '';
    for (const m of FLIGHT_MODELS) model.add(new Option(m.label, m.id));
    // Without the core's `fly` the flight is drawn along the curve: no model to choose.
    document.getElementById('model-field').hidden = !flyAvailable;
    const kind = this.el('vehicle');
    kind.innerHTML = '';
    for (const v of VEHICLES) kind.add(new Option(v.label, v.id));
    // Choosing a vehicle fills in its limits (then any of them may be changed).
    kind.addEventListener('change', () => this.fillVehicle(kind.value));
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

  /** Sets the limits of vehicle kind `id` (the constant-speed vehicle keeps only speed and
   *  turn rate: its other limits follow from them). */
  fillVehicle(id) {
    const v = vehicleKind(id);
    for (const [key, value] of Object.entries(v.limits)) this.el(key).value = String(Number(value.toPrecision(6)));
    this.changed();
  }

  setSeed(seed) {
    this.el('seed').value = String(seed);
    this.changed();
  }

  /** Sets one value as if typed (a keyboard shortcut, the compare panel). */
  setValue(key, value) {
    this.el(key).value = String(value);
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
    return requestFrom(this.values());
  }

  /** The flight options for `fly`, when the core has it. */
  flight() {
    const v = this.values();
    return { speed: v.speed, max_turn_rate: v.max_turn_rate, model: v.model };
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
    const m = method(this.el('mode').value);
    document.getElementById('p-mode-help').textContent = m.help;
    // Parameters the chosen method does not read are hidden, so nobody tunes a dead knob.
    for (const p of PARAMS) {
      if (p.flight || p.vehicle || p.preset || p.key === 'mode') continue;
      const box = this.el(p.key).closest('.field');
      if (box) box.hidden = !m.uses.includes(p.key);
    }
    // The constant-speed vehicle has one speed: its other limits are not asked.
    const kind = vehicleKind(this.el('vehicle').value);
    document.getElementById('p-vehicle-help').textContent = kind.help;
    const constant = kind.id === 'constant';
    for (const box of this.form.querySelectorAll('.vehicle-limit')) box.hidden = constant;
    let ok = true;
    for (const [key, spec] of Object.entries(FIELDS)) {
      if (constant && spec.limit) { this.showError(key, ''); continue; }
      const r = parseField(spec, this.el(key).value);
      const error = r.error ?? methodRefuses(m, key, r.value);
      this.showError(key, error);
      if (error) ok = false;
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
      // The request depends on the area only: the buildings (thousands, on every frame of a
      // drag) and the photo are left out of what the core reads here.
      const { obstacles, background, ...area } = this.getMap();
      this.wasm.validateRequest(area, req);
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
