//! What goes in and out of the page as files and links: import a map (bppt JSON, GeoJSON, a
//! Moving AI grid, an occupancy PNG), export the map, load a photo and set its scale by two
//! clicks (measure), export the view as PNG, and the share link of what is on screen.

import { scaleMap } from './model.js';
import { notify } from './notice.js';
import { humanize } from './words.js';
import { encodeScenario, shareUrl } from './storage.js';
import { scenarioForLink } from './share.js';
import { readPhoto, download, fileName } from './maps.js';
import { PlannerClient } from './planner-client.js';

/** File types the core imports into a new map (GeoJSON footprints, Moving AI grids,
 *  occupancy images); a `.json` file is a bppt map unless it is GeoJSON. */
export const IMPORTED_BY_CORE = /\.(geojson|map|png)$/i;

/** An import still running after this long shows its notice and progress bar, ms. */
export const IMPORT_NOTICE_MS = 150;

const $ = (id) => document.getElementById(id);
const escapeHtml = (t) => String(t).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

export class FileActions {
  /**
   * `page` gives what the actions read and change: `wasm`, `model` (MapModel), `editor`,
   * `replanner`, `run` (ShownRun), `params` (ParamsPanel), `source()` (the collection file the
   * map came from, or null), `forgetSource()`, and `hint` (the editor's default hint text).
   */
  constructor(page) {
    this.page = page;
  }

  /** Imports `file` as a new map (undoable); a bad file changes nothing and says why. */
  async importFile(file) {
    const { wasm, model } = this.page;
    try {
      // The core's limit, checked before the browser reads the file into memory.
      const max = wasm.limits().maxInputBytes;
      if (file.size > max) throw new Error(`the file is ${file.size} bytes, over the limit of ${max} bytes`);
      // Every file is read in the import worker, a bppt map as well (a large one would
      // hold the page's thread, and a hostile one its memory): the page stays live.
      const name = IMPORTED_BY_CORE.test(file.name) ? file.name : file.name.replace(/\.[^.]*$|$/, '.json');
      const map = await this.convert(file, name);
      this.page.forgetSource();
      model.replace(map, null);
      // What a plan may climb over, and what it must go round (the CLI's words).
      const n = map.obstacles.length;
      const tall = map.obstacles.filter((o) => o.height == null).length;
      const heights = tall === 0 || n === 0 ? ''
        : ` ${n - tall} of them have a height; the other ${tall} are taken as taller than any flight and are never flown over.`;
      notify(`Imported ${file.name}: ${n} buildings.${heights}`);
    } catch (e) {
      if (e.cancelled) return; // another import took its place
      notify(`Could not import ${file.name}: ${humanize(e.message)}. The map was not changed.`, 'bad');
    }
  }

  /** The map the core makes of `file` (named `name`), converted in a worker of its own: the
   *  page stays live, and a notice with a progress bar says that work is going on. */
  async convert(file, name) {
    const t0 = performance.now();
    const size = file.size >= 1e6 ? `${(file.size / 1e6).toFixed(1)} MB` : `${Math.ceil(file.size / 1e3)} kB`;
    const show = (what) => notify(`<label>Importing ${escapeHtml(file.name)} (${size}): ${what} <progress class="import-progress" aria-label="Import in progress"></progress></label>`, 'info', { html: true, sticky: true });
    // A small file is done before anyone could read a notice; a large one shows it at once.
    const slow = setTimeout(() => show('converting it into buildings…'), IMPORT_NOTICE_MS);
    const tick = setInterval(() => {
      const el = document.querySelector('.import-progress');
      if (el) el.parentElement.firstChild.textContent = `Importing ${file.name} (${size}): converting it into buildings… ${((performance.now() - t0) / 1000).toFixed(1)} s `;
    }, 250);
    try {
      const bytes = new Uint8Array(await file.arrayBuffer());
      const { map } = await this.importer().importFile(name, bytes);
      return map;
    } finally {
      clearTimeout(slow);
      clearInterval(tick);
    }
  }

  /** The import worker, started on the first import (planning has its own). */
  importer() {
    this.client ??= new PlannerClient();
    return this.client;
  }

  /** Downloads the edited map as a bppt JSON file. */
  exportMap() {
    const map = this.page.model.map;
    download(fileName(map), `${JSON.stringify(map, null, 1)}\n`);
  }

  /** Downloads the view as it is on screen (photo, buildings, the stage shown), as a PNG. */
  exportView() {
    const run = this.page.run;
    $('map-canvas').toBlob((blob) => {
      if (blob) download(fileName(run.map ?? this.page.model.map).replace(/\.json$/, '-view.png'), blob, 'image/png');
      else notify('Could not export the view as PNG.', 'bad');
    }, 'image/png');
  }

  /** A photo of the user's own over the whole area, its scale still to be set. */
  async loadPhoto(file) {
    try {
      const { url, aspect } = await readPhoto(file);
      this.page.model.commit((m) => {
        const height = Math.round(m.width * aspect * 100) / 100;
        m.background = { image: url, x: 0, y: 0, width: m.width, height };
        m.height = height;
        m.start = [Math.min(m.start[0], m.width), Math.min(m.start[1], height)];
        m.goal = [Math.min(m.goal[0], m.width), Math.min(m.goal[1], height)];
      });
      notify('Photo loaded. Set its scale: “Area width (m)” in the Map panel, or Measure and click two points a known distance apart.', 'info', { sticky: true });
    } catch (e) {
      notify(`Could not use that photo: ${e.message}.`, 'bad');
    }
  }

  /** Two clicks on a known distance, then its length in metres: the whole map scales to match.
   *  Pressed again while measuring, it stops. */
  measure() {
    const { editor, model, hint } = this.page;
    if (editor.measure) { editor.stopMeasure(); $('edit-hint').textContent = hint; return; }
    $('edit-hint').textContent = 'Click two points a known distance apart (Escape cancels)';
    editor.startMeasure((a, b) => {
      $('edit-hint').textContent = hint;
      if (!a) { editor.stopMeasure(); return; }
      const d = Math.hypot(b[0] - a[0], b[1] - a[1]);
      notify(`<label>Those points are <strong>${d.toFixed(1)} m</strong> apart on the map. Their real distance: <input id="measure-m" type="number" min="0.1" step="any" value="${d.toFixed(1)}" style="width:7em"> m</label> <button type="button" id="measure-apply">Apply scale</button>`, 'info', { html: true, sticky: true });
      const input = $('measure-m');
      input.focus();
      input.select();
      const apply = () => {
        const real = Number(input.value);
        if (!(real > 0) || !(d > 0)) { input.setAttribute('aria-invalid', 'true'); return; }
        editor.stopMeasure();
        model.commit((m) => scaleMap(m, real / d));
        notify(`Scaled the map by ${(real / d).toFixed(3)}: it is now ${model.map.width} × ${model.map.height} m.`);
      };
      $('measure-apply').onclick = apply;
      input.onkeydown = (e) => { if (e.key === 'Enter') apply(); if (e.key === 'Escape') { editor.stopMeasure(); $('notice').hidden = true; } };
    });
  }

  /** A link to exactly what is on screen: the plan's own map and parameters, once any replan
   *  in flight has landed. A collection map that was not edited travels by name. */
  async share() {
    const { replanner, model, params: panel } = this.page;
    await replanner.settled();
    const run = this.page.run;
    const params = run.present ? run.params : panel.values();
    const map = run.present ? run.map : model.map;
    const { scenario, dropped } = scenarioForLink(map, model.base, params, this.page.source());
    const code = await encodeScenario(scenario);
    const url = shareUrl(code, false);
    const embedUrl = shareUrl(code, true);
    let copied = false;
    try { await navigator.clipboard.writeText(url); copied = true; } catch { /* shown below instead */ }
    const notes = [];
    if (dropped) notes.push('Your own photo is not included (it lives only in this browser).');
    if (!run.present) notes.push('The parameters have an error, so the link shows no plan until it is fixed.');
    if (location.protocol === 'file:') notes.push('This page is a file on this computer, so the link opens only here: put bppt.html on a web server (or a course page) to share it.');
    const note = notes.length ? ` ${notes.join(' ')}` : '';
    notify(`${copied ? 'Link copied' : 'Share link'} (${url.length.toLocaleString('en')} characters): <input class="share-url" readonly aria-label="Share link" value="${url}"> <a href="${embedUrl}" target="_blank" rel="noopener">embed version</a>.${note}`, 'info', { html: true, sticky: true });
  }

  /** Wires the file buttons and inputs of the top bar and the map toolbar. */
  wire() {
    $('btn-export').onclick = () => this.exportMap();
    $('btn-import').onclick = () => $('file-import').click();
    $('file-import').onchange = (e) => { const f = e.target.files[0]; e.target.value = ''; if (f) this.importFile(f); };
    $('btn-photo').onclick = () => $('file-photo').click();
    $('file-photo').onchange = (e) => { const f = e.target.files[0]; e.target.value = ''; if (f) this.loadPhoto(f); };
    $('btn-measure').onclick = () => this.measure();
    $('btn-share').onclick = () => this.share().catch((e) => notify(`Could not make the link: ${e.message}`, 'bad'));
  }

  /** A file dropped on the map: a photo becomes the background, a map file is imported. */
  dropped(f) {
    if (f.type.startsWith('image/')) this.loadPhoto(f);
    else if (/\.(json|geojson|map)$/i.test(f.name) || f.type === 'application/json') this.importFile(f);
    else notify(`${f.name} is neither a photo nor a map file.`, 'bad');
  }
}
