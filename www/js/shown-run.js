//! The run on screen: the one plan the map, the animation, the result panel and the exports
//! show. Every field is declared here, and only `set`, `clear`, `markStale` and
//! `allowExport` change them, so no other module grows the state where it first needs it.

/** Formats that carry the path for flying (pictures of it are always allowed). */
export const PATH_DATA_FORMATS = new Set(['plan', 'wpl', 'geojson', 'csv']);

export class ShownRun {
  /** `onChange()` is called after every change (the page refreshes its exports then). */
  constructor(onChange = () => {}) {
    this.onChange = onChange;
    /** The core's result (`status`, `stats`, `spline`, `trace`, `reason`), or null: no run. */
    this.result = null;
    /** The request it was planned with (mode, L, Δ, degree, seed, speed, ...). */
    this.request = null;
    /** The map it was planned on: a copy that later edits cannot reach. */
    this.map = null;
    /** The parameters panel's values it came from (what a share link carries). */
    this.params = null;
    /** The prepared flight (flight.js), or null when there is no path or no flight. */
    this.flight = null;
    /** The plots' data: `curvature`, `turn`, `autopilot`, each present when it applies. */
    this.series = {};
    /** True while the plots show a marker (the flight's clock), so leaving the flight redraws them once. */
    this.marked = false;
    /** True from the first edit after it until its replacement arrives: drawn faint, not exported. */
    this.stale = false;
    /** True once the user confirmed exporting a curve that cuts a building. */
    this.exportConfirmed = false;
    /** When it was set (`performance.now()`): the tests time the page's own share of a drag. */
    this.shownAt = 0;
    Object.seal(this);
  }

  /** A run is shown. */
  get present() {
    return this.result !== null;
  }

  /** A path was found (it may still cut a building or be flown wide). */
  get found() {
    return this.result?.status === 'found';
  }

  /** Shows a new run: `{result, request, map, params, flight, series}`. */
  set({ result, request, map, params, flight = null, series = {} }) {
    Object.assign(this, { result, request, map, params, flight, series, marked: false, stale: false, exportConfirmed: false, shownAt: performance.now() });
    this.onChange();
  }

  /** No run is shown (no plan possible, planning cancelled, an error). */
  clear() {
    Object.assign(this, { result: null, request: null, map: null, params: null, flight: null, series: {}, marked: false, stale: false, exportConfirmed: false });
    this.onChange();
  }

  /** The screen changed since this run was planned; its replacement is on the way. */
  markStale() {
    if (!this.present) return;
    this.stale = true;
    this.onChange();
  }

  /** The user confirmed exporting a curve that cuts a building. */
  allowExport() {
    if (!this.present) return;
    this.exportConfirmed = true;
    this.onChange();
  }

  /** The path's flying exports are held back: the curve cuts a building, and nobody confirmed. */
  get exportHeld() {
    return this.found && !this.result.stats.continuous_clear && !this.exportConfirmed;
  }

  /** Whether `format` may be exported now (pictures always; flying formats unless held). */
  mayExport(format) {
    return !(this.exportHeld && PATH_DATA_FORMATS.has(format));
  }

  /** What the export panel exports: the map and spline, or null without a found path. */
  exportable() {
    return this.result?.spline
      ? { map: this.map, spline: this.result.spline, stale: this.stale, request: this.request, params: this.params, height: this.result.height ?? null }
      : null;
  }
}
