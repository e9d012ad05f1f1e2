//! The map and selected-building forms: keyboard-friendly editing of the same model the canvas
//! edits (area size, start, goal, altitude, clearance; a building's place, size and height).

import { scaleMap } from './model.js';

/** The tallest building the editor takes, metres (the tallest on Earth is 828 m): a taller
 *  value is a slip of the keyboard, and a building of no height is already a wall. */
export const MAX_BUILDING_HEIGHT = 1000;

const num = (el) => (el.value.trim() === '' ? null : Number(el.value));
const $ = (id) => document.getElementById(id);

/**
 * Sets the area size. With a photo covering the area, the area width is the photo's scale, so
 * the whole map (photo, buildings, start, goal) scales with it; without one, only the area changes.
 */
function resizeArea(m, width, height) {
  const bg = m.background;
  if (bg && bg.x === 0 && bg.y === 0 && Math.abs(bg.width - m.width) < 1e-6 && width !== m.width) {
    scaleMap(m, width / m.width);
    return;
  }
  m.width = width;
  m.height = height;
  const inside = ([x, y]) => [Math.min(x, width), Math.min(y, height)];
  m.start = inside(m.start);
  m.goal = inside(m.goal);
}

export class Inspector {
  /** `validate(map)` throws in the core's words when an edit would make a map it refuses
   *  (an area over the size limit, say); the edit is then not made. */
  /** `onInvalid(text)` is told when a value typed is refused (the plan shown is then not of
   *  the map in the forms), `onValid()` when the forms hold a map again. */
  constructor(model, validate = null, { onInvalid = () => {}, onValid = () => {} } = {}) {
    this.model = model;
    this.validate = validate;
    this.onInvalid = onInvalid;
    this.onValid = onValid;
    this.selected = null;
    /** Which forms hold a refused value: `{'map-form': bool, 'sel-form': bool, validated: bool}`. */
    this.invalid = {};
    $('map-form').addEventListener('change', () => this.commitMap());
    $('sel-form').addEventListener('change', () => this.commitSelection());
    for (const f of ['map-form', 'sel-form']) $(f).addEventListener('submit', (e) => e.preventDefault());
    // Clearing the height makes the building a wall of no height: always gone round.
    $('btn-height-clear').addEventListener('click', () => { $('o-height').value = ''; this.commitSelection(); });
    // The same height under the map, beside the building just selected on it.
    $('q-height').addEventListener('change', () => this.commitSelection('q-height'));
    $('btn-q-clear').addEventListener('click', () => { $('q-height').value = ''; this.commitSelection('q-height'); });
  }

  commitMap() {
    const err = $('map-err');
    const width = num($('m-width')), height = num($('m-height'));
    const start = [num($('m-sx')), num($('m-sy'))], goal = [num($('m-gx')), num($('m-gy'))];
    const alt = num($('m-alt')), clear = num($('m-clear')) ?? 0;
    const problems = [];
    const bad = (ids, text) => problems.push({ ids, text });
    if (!(width > 0)) bad(['m-width'], 'The area width must be above 0 m.');
    if (!(height > 0)) bad(['m-height'], 'The area height must be above 0 m.');
    const scaling = this.model.map.background && width !== this.model.map.width;
    for (const [name, p, ids] of [['start', start, ['m-sx', 'm-sy']], ['goal', goal, ['m-gx', 'm-gy']]]) {
      if (scaling || !(width > 0) || !(height > 0)) break;
      const off = [!Number.isFinite(p[0]) || p[0] < 0 || p[0] > width, !Number.isFinite(p[1]) || p[1] < 0 || p[1] > height];
      if (off[0] || off[1]) bad(ids.filter((_, i) => off[i]), `The ${name} must lie inside the ${width} × ${height} m area.`);
    }
    if (alt != null && !(alt >= 0)) bad(['m-alt'], 'The altitude must be 0 m or more (or empty).');
    if (!(clear >= 0)) bad(['m-clear'], 'The clearance must be 0 m or more.');
    if (!this.report('map-form', err, problems)) return;
    this.commitChecked(err, (m) => {
      m.name = $('m-name').value;
      if (!scaling) { m.start = start; m.goal = goal; }
      if (width !== m.width || height !== m.height) resizeArea(m, width, height);
      if (alt == null) delete m.altitude; else m.altitude = alt;
      if (clear) m.clearance = clear; else delete m.clearance;
    });
  }

  /** Commits the Selected-building form, its height read from field `from` (`o-height`, or
   *  `q-height` under the map). */
  commitSelection(from = 'o-height') {
    const i = this.selected;
    if (i == null) return;
    const err = $('sel-err');
    const x = num($('o-x')), y = num($('o-y')), w = num($('o-w')), h = num($('o-h')), height = num($(from));
    const problems = [];
    const bad = (ids, text) => problems.push({ ids, text });
    if (![x, y].every(Number.isFinite)) bad([['o-x', x], ['o-y', y]].filter(([, v]) => !Number.isFinite(v)).map(([id]) => id), 'Enter the corner as numbers.');
    if (!(w > 0) || !(h > 0)) bad([['o-w', w], ['o-h', h]].filter(([, v]) => !(v > 0)).map(([id]) => id), 'Width and depth must be above 0 m.');
    // A number input holding what is not a number reads as empty: never take that for "clear".
    if ($(from).validity.badInput) bad([from], 'The building height is not a number: enter metres, or press Clear for a building taller than any flight.');
    else if (height != null && !(height >= 0 && height <= MAX_BUILDING_HEIGHT)) bad([from], `The building height must be between 0 and ${MAX_BUILDING_HEIGHT} m, got ${$(from).value} m (empty, or Clear: taller than any flight).`);
    if (!this.report('sel-form', err, problems)) return;
    const label = $('o-label').value.trim();
    this.commitChecked(err, (m) => {
      const o = m.obstacles[i];
      Object.assign(o, { x, y, w, h });
      if (height == null) delete o.height; else o.height = height;
      if (label) o.label = label; else delete o.label;
    });
  }

  /**
   * Marks the fields of `problems` (`[{ids, text}]`) in form `formId` and says why in `err`;
   * true when there are none. The page is told either way, so a refused value never leaves
   * "Path found" standing beside it.
   */
  report(formId, err, problems) {
    for (const el of this.inputs(formId)) el.removeAttribute('aria-invalid');
    for (const p of problems) for (const id of p.ids) $(id).setAttribute('aria-invalid', 'true');
    err.textContent = problems.map((p) => p.text).join(' ');
    if (formId === 'sel-form') $('q-err').textContent = err.textContent;
    const was = Object.values(this.invalid).some(Boolean);
    this.invalid = { ...this.invalid, [formId]: problems.length > 0 };
    if (problems.length) this.onInvalid(err.textContent);
    else if (was && !Object.values(this.invalid).some(Boolean)) this.onValid();
    return problems.length === 0;
  }

  /** The inputs of form `formId` (the selection's include its height under the map). */
  inputs(formId) {
    const own = [...$(formId).querySelectorAll('input')];
    return formId === 'sel-form' ? [...own, $('q-height')] : own;
  }

  /** Commits `mutate` when the core accepts the map it makes; else shows why in `err`. */
  commitChecked(err, mutate) {
    if (this.validate) {
      const candidate = JSON.parse(JSON.stringify(this.model.map));
      mutate(candidate);
      try {
        this.validate(candidate);
      } catch (e) {
        err.textContent = `${e.message}. The map was not changed.`;
        if (err.id === 'sel-err') $('q-err').textContent = err.textContent;
        this.invalid = { ...this.invalid, validated: true };
        this.onInvalid(err.textContent);
        return;
      }
    }
    if (this.invalid?.validated) { this.invalid.validated = false; if (!Object.values(this.invalid).some(Boolean)) this.onValid(); }
    this.model.commit(mutate);
  }

  /** Shows the map's values (and the selection's) in the forms, leaving a field being typed in alone. */
  refresh(selected) {
    this.selected = selected;
    const m = this.model.map;
    const put = (id, v) => { const el = $(id); if (document.activeElement !== el) el.value = v ?? ''; };
    // A form left with a refused value shows the map's values again (the map was not changed).
    for (const [formId, errId] of [['map-form', 'map-err'], ['sel-form', 'sel-err']]) {
      if (!this.invalid[formId] || this.inputs(formId).includes(document.activeElement)) continue;
      for (const el of this.inputs(formId)) el.removeAttribute('aria-invalid');
      $(errId).textContent = '';
      if (formId === 'sel-form') $('q-err').textContent = '';
      this.invalid[formId] = false;
    }
    put('m-name', m.name || '');
    put('m-width', m.width); put('m-height', m.height);
    put('m-sx', m.start[0]); put('m-sy', m.start[1]);
    put('m-gx', m.goal[0]); put('m-gy', m.goal[1]);
    put('m-alt', m.altitude); put('m-clear', m.clearance || 0);
    const o = selected != null ? m.obstacles[selected] : null;
    $('sel-panel').hidden = !o;
    $('quick-height').hidden = !o;
    if (!o) return;
    $('q-name').textContent = o.label || `Building ${selected + 1}`;
    put('q-height', o.height);
    put('o-label', o.label || ''); put('o-x', o.x); put('o-y', o.y); put('o-w', o.w); put('o-h', o.h); put('o-height', o.height);
  }
}
