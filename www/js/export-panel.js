// The path export panel: the mission choices (end, yaw, chord tolerance, fence budget; the
// vehicle is the one the shown plan was made for), the files written by the core (`exportPath`), and what the autopilot will do with
// the mission, in the core's own sentences (the same the CLI prints).

import { download, fileName } from './maps.js';
import { notify } from './notice.js';

/** File name ending and MIME type of each text export. */
export const PATH_EXPORTS = {
  plan: { ext: 'plan', type: 'application/json' },
  wpl: { ext: 'waypoints', type: 'text/plain' },
  geojson: { ext: 'geojson', type: 'application/geo+json' },
  csv: { ext: 'csv', type: 'text/csv' },
  svg: { ext: 'svg', type: 'image/svg+xml' },
};

/** The choices' defaults: the core's (`MissionOptions::default`). */
export const MISSION_DEFAULTS = { end: 'land', yaw: 'unchanged', tolerance: 0.5, fence_vertices: 64 };

/** The plan request's vehicle fields, which the mission flies. */
export const VEHICLE_KEYS = ['speed', 'max_turn_rate', 'min_speed', 'max_accel', 'max_lateral_accel'];

/** While a drag goes on, the mission notes wait this long and look again, ms. */
export const NOTES_DELAY_MS = 150;

/** Formats that need a geo-referenced map. */
const MISSION_FORMATS = new Set(['plan', 'wpl']);

export class ExportPanel {
  /**
   * @param {object} wasm the core's bindings
   * @param {() => {map: object, spline: object, stale: boolean, request: object, params: object, height: object | null} | null} current
   *   the plan to export, with the request and parameters it was planned with
   * @param {(format: string) => void} exportView exports what the page draws (PNG)
   */
  constructor(wasm, current, exportView) {
    this.wasm = wasm;
    this.current = current;
    this.exportView = exportView;
    this.box = document.getElementById('path-export');
    this.notes = document.getElementById('mission-notes');
    this.note = document.getElementById('path-export-note');
    this.box.addEventListener('click', (e) => this.onClick(e.target?.dataset?.format));
    for (const el of this.box.querySelectorAll('.mission-options select, .mission-options input')) {
      el.addEventListener('change', () => this.refresh());
    }
  }

  /** The options the core reads: the choices, and the vehicle the shown plan was made for. */
  options() {
    const v = (id) => document.getElementById(id).value;
    const number = (id, fallback) => {
      const n = Number(v(id));
      return v(id) !== '' && Number.isFinite(n) ? n : fallback;
    };
    const run = this.current();
    const out = {
      // The autopilot's airframe follows the vehicle planned for, as on the command line.
      vehicle: run?.params?.vehicle === 'fixed-wing' ? 'fixed_wing' : 'multirotor',
      end: v('mission-end'),
      yaw: v('mission-yaw'),
      tolerance: number('mission-tolerance', MISSION_DEFAULTS.tolerance),
      fence_vertices: Math.round(number('mission-fence', MISSION_DEFAULTS.fence_vertices)),
    };
    for (const key of VEHICLE_KEYS) {
      if (Number.isFinite(run?.request?.[key])) out[key] = run.request[key];
    }
    return out;
  }

  /** Shows or hides the panel for the current plan and says what the mission will do. */
  refresh(found, hidden) {
    if (found !== undefined) this.found = found;
    if (hidden !== undefined) this.hidden = hidden;
    this.box.hidden = !this.found || this.hidden;
    if (this.box.hidden) return;
    const run = this.current();
    const geo = Boolean(run?.map?.origin);
    for (const b of this.box.querySelectorAll('button')) {
      b.disabled = !run || run.stale || (!geo && MISSION_FORMATS.has(b.dataset.format))
        || Boolean(this.held?.(b.dataset.format));
    }
    this.notes.replaceChildren();
    clearTimeout(this.notesTimer);
    if (!run || run.stale) return;
    // The notes come from building the whole mission in the core (the map crosses into wasm):
    // after the frame, and not at all while a drag goes on (`busy()`), only once it rests.
    const later = () => { if (this.busy?.()) this.notesTimer = setTimeout(later, NOTES_DELAY_MS); else this.writeNotes(); };
    this.notesTimer = setTimeout(later, 0);
  }

  /** What the autopilot will do with the mission, in the core's sentences. */
  writeNotes() {
    const run = this.current();
    if (!run || run.stale || this.box.hidden) return;
    this.notes.replaceChildren();
    const geo = Boolean(run.map?.origin);
    if (!geo) {
      this.note.textContent = 'Missions need a geo-referenced map (an "origin"); GeoJSON is then in local metres.';
      return;
    }
    try {
      const { notes } = this.wasm.exportPath(run.map, run.spline, 'plan', this.options(), run.height ?? null);
      for (const n of notes) {
        const li = document.createElement('li');
        li.textContent = n;
        if (/^Warning/.test(n)) li.className = 'warn';
        this.notes.append(li);
      }
      this.note.textContent = 'What the autopilot will do with the mission (.plan; the WPL holds the same items, without the fence):';
    } catch (err) {
      this.note.textContent = `No mission: ${err.message}.`;
    }
  }

  onClick(format) {
    const run = this.current();
    if (!format || !run || run.stale) return;
    if (format === 'png') {
      this.exportView(format);
      return;
    }
    try {
      const { text } = this.wasm.exportPath(run.map, run.spline, format, this.options(), run.height ?? null);
      const { ext, type } = PATH_EXPORTS[format];
      download(fileName(run.map).replace(/\.json$/, `-path.${ext}`), text, type);
    } catch (err) {
      notify(`Could not export the path: ${err.message}.`, 'bad');
    }
  }
}
