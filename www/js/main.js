//! The page: loads the core, restores the scenario (share link, else localStorage, else the
//! first map of the collection) and wires the editor, parameters, worker, animation and results.

import init, * as wasm from '../pkg/bppt.js';
import { MapModel, emptyMap, scaleMap } from './model.js';
import { Renderer } from './renderer.js';
import { fitWidth } from './view.js';
import { Editor } from './editor.js';
import { Inspector } from './inspector.js';
import { ParamsPanel, DEFAULT_PARAMS } from './params.js';
import { PlannerClient } from './planner-client.js';
import { Timeline, buildStages } from './animation.js';
import { buildStepChips, updatePlayer } from './player.js';
import { notify } from './notice.js';
import { constantSpeedFlight, trajectoryFlight } from './flight.js';
import { showIdle, showBusy, showError, showResult, curvatureSeries, drawPlots } from './results.js';
import { saveLocal, loadLocal, encodeScenario, decodeScenario, readLocation, shareUrl } from './storage.js';
import { loadManifest, fetchMap, parseMapText, backgroundUrl, loadImage, readPhoto, download, fileName } from './maps.js';

/** Delay before an edit is written to localStorage, ms. */
export const SAVE_DELAY_MS = 250;

const $ = (id) => document.getElementById(id);
/** The map canvas's CSS border width (css/app.css #map-canvas). */
const CANVAS_BORDER_PX = 1;
const HINT = 'Drag on open ground to draw a building';
const FLY_AVAILABLE = typeof wasm.fly === 'function';

const app = {
  model: null, renderer: null, editor: null, inspector: null, params: null, timeline: null,
  client: new PlannerClient(), embed: false, imageUrl: null, image: null,
  run: null, saveTimer: 0, drawQueued: false, viewKey: '',
};

// ---------------------------------------------------------------- drawing

function requestDraw() {
  if (app.drawQueued) return;
  app.drawQueued = true;
  requestAnimationFrame(() => {
    app.drawQueued = false;
    const t = app.timeline;
    drawFrame(t.current(), t.index, t.progress);
  });
}

/** With no stages (start or goal inside a building), a ring marks the point that is blocked. */
function blockedScene() {
  const status = app.run?.result.status;
  if (status === 'invalid_start') return { cornerCut: app.model.map.start };
  if (status === 'invalid_goal') return { cornerCut: app.model.map.goal };
  return null;
}

function drawFrame(stage, index, progress) {
  const scene = stage ? stage.scene(progress) : blockedScene();
  app.renderer.draw(scene, app.embed ? null : app.editor.marks());
  if (app.run?.series) {
    const flying = stage?.kind === 'flight';
    if (flying || app.run.marked) {
      const t = scene?.clock ?? null;
      drawPlots(app.run.series, flying ? { s: progress * app.run.result.stats.length, t } : null);
      app.run.marked = flying;
    }
  }
}

function fitCanvas() {
  const map = app.model.map;
  const avail = $('canvas-wrap').clientWidth - CANVAS_BORDER_PX * 2;
  const width = fitWidth(map.width, map.height, avail, window.innerHeight);
  const key = `${width}|${map.width}|${map.height}|${window.devicePixelRatio}`;
  if (key === app.viewKey) return;
  app.viewKey = key;
  $('map-canvas').style.width = `${width}px`;
  app.renderer.resize(map, width);
  requestDraw();
}

// ---------------------------------------------------------------- planning

function clearRun(text) {
  if (!app.run && !app.client.busy) return;
  app.client.cancel();
  $('busy').hidden = true;
  app.run = null;
  app.renderer.setTrace(null);
  app.timeline.clear();
  $('caption').innerHTML = text;
  showIdle('Not planned for this map yet');
}

function makeFlight(reply, request) {
  const r = reply.result;
  if (r.status !== 'found' || !r.spline) return null;
  const v = app.params.values();
  if (reply.trajectory) return trajectoryFlight(reply.trajectory, v.speed, v.max_turn_rate);
  return constantSpeedFlight(wasm, r.spline, r.stats.length, v.speed);
}

/** Plans the current map; `showFinal` leaves the animation on the finished curve instead of at Step 3. */
async function plan({ autoplay = true, showFinal = false } = {}) {
  if (!app.params.validate()) return;
  const map = JSON.parse(JSON.stringify(app.model.map));
  const request = app.params.request();
  showBusy(request);
  $('busy').hidden = false;
  $('busy-text').textContent = `Planning with L = ${Number(request.samples).toLocaleString('en')}…`;
  let reply;
  try {
    reply = await app.client.plan(map, request, FLY_AVAILABLE ? app.params.flight() : null);
  } catch (e) {
    if (!e.cancelled) showError(e.message);
    else if (!app.client.busy) showIdle('Planning cancelled');
    return;
  } finally {
    if (!app.client.busy) $('busy').hidden = true;
  }
  applyResult(reply, request, map);
  if (autoplay) app.timeline.play();
  else if (showFinal) {
    const i = app.timeline.stages.findIndex((st) => st.kind === 'final');
    if (i >= 0) app.timeline.seek(i);
  }
}

function applyResult(reply, request, map) {
  const result = reply.result;
  const flight = makeFlight(reply, request);
  const series = {};
  if (result.status === 'found') series.curvature = curvatureSeries(wasm, result.spline);
  if (flight?.turnRate) series.turn = flight.turnRate();
  app.run = { result, request, flight, series, marked: false, map };
  refreshPathExport();
  app.renderer.setTrace(result.trace || null, request.step);
  showResult(result, { request, flight, flyError: reply.flyError });
  drawPlots(series);
  const stages = result.status.startsWith('invalid') ? [] : buildStages(result, request, flight);
  app.timeline.load(stages, false);
  if (!stages.length) {
    $('caption').innerHTML = result.status === 'invalid_start'
      ? '<strong>Step 2</strong> · the start lies inside an obstacle, so the planner stops before drawing positions.'
      : '<strong>Step 2</strong> · the goal lies inside an obstacle, so the planner stops before drawing positions.';
  }
  requestDraw();
}

// ---------------------------------------------------------------- model changes

function saveSoon() {
  if (app.embed) return;
  clearTimeout(app.saveTimer);
  app.saveTimer = setTimeout(saveNow, SAVE_DELAY_MS);
}

function saveNow() {
  const scenario = { map: app.model.map, base: app.model.base, params: app.params.values() };
  if (saveLocal(scenario)) return;
  const { background, ...rest } = app.model.map;
  saveLocal({ ...scenario, map: rest });
  notify('The photo is too large to keep in this browser across reloads; the map is kept without it.', 'info');
}

async function syncImage() {
  const url = backgroundUrl(app.model.map, app.model.base);
  if (url === app.imageUrl) return;
  app.imageUrl = url;
  const img = await loadImage(url);
  if (url !== app.imageUrl) return;
  if (url && !img) notify(`The background photo ${app.model.map.background.image} could not be loaded; the map is shown without it.`, 'info');
  app.image = img;
  app.renderer.setMap(app.model.map, img);
  requestDraw();
}

function onModelChange(kind) {
  const map = app.model.map;
  clearRun('The map changed. Press <strong>Plan</strong> to plan again.');
  if (app.editor.selected != null && !map.obstacles[app.editor.selected]) app.editor.select(null);
  fitCanvas();
  app.renderer.setMap(map, app.image);
  syncImage();
  refreshChrome();
  if (kind !== 'preview') { app.params.validate(); saveSoon(); }
  requestDraw();
}

function refreshChrome() {
  const map = app.model.map;
  $('btn-undo').disabled = !app.model.canUndo();
  $('btn-redo').disabled = !app.model.canRedo();
  $('btn-delete').disabled = app.editor.selected == null;
  $('map-name').textContent = map.name || 'Untitled map';
  $('map-size').textContent = `${map.width} × ${map.height} m · ${map.obstacles.length} building${map.obstacles.length === 1 ? '' : 's'}${map.altitude != null ? ` · flight altitude ${map.altitude} m` : ''}`;
  $('attribution').textContent = map.attribution || '';
  app.inspector.refresh(app.editor.selected);
}

// ---------------------------------------------------------------- file actions

/** File types the core imports into a new map (GeoJSON footprints, Moving AI grids,
 *  occupancy images); a `.json` file is a bppt map unless it is GeoJSON. */
const IMPORTED_BY_CORE = /\.(geojson|map|png)$/i;

async function importFile(file) {
  try {
    let map;
    const text = IMPORTED_BY_CORE.test(file.name) ? null : await file.text();
    if (text !== null && !/"type"\s*:\s*"(FeatureCollection|Feature)"/.test(text.slice(0, 4096))) {
      map = parseMapText(wasm, text);
    } else {
      const name = text !== null ? file.name.replace(/\.json$/i, '.geojson') : file.name;
      map = wasm.validateMap(wasm.importFile(name, new Uint8Array(await file.arrayBuffer()), {}));
    }
    app.model.replace(map, null);
    notify(`Imported ${file.name}: ${map.obstacles.length} buildings.`);
  } catch (e) {
    notify(`Could not import ${file.name}: ${e.message}. The map was not changed.`, 'bad');
  }
}

/** Path exports of the last found plan, written by the core (`exportPath`). */
const PATH_EXPORTS = {
  plan: { ext: 'plan', type: 'application/json' },
  wpl: { ext: 'waypoints', type: 'text/plain' },
  geojson: { ext: 'geojson', type: 'application/geo+json' },
  csv: { ext: 'csv', type: 'text/csv' },
  svg: { ext: 'svg', type: 'image/svg+xml' },
};

function refreshPathExport() {
  const box = $('path-export');
  const found = app.run?.result?.status === 'found';
  box.hidden = !found || app.embed;
  if (!found) return;
  const geo = Boolean(app.run.map?.origin);
  for (const b of box.querySelectorAll('button')) b.disabled = !geo && (b.dataset.format === 'plan' || b.dataset.format === 'wpl');
  $('path-export-note').textContent = geo
    ? 'Waypoints every 10 m along the curve, at the map\'s flight altitude.'
    : 'Missions need a geo-referenced map (an "origin"); GeoJSON is then in local metres.';
}

function wirePathExport() {
  $('path-export').addEventListener('click', (e) => {
    const format = e.target?.dataset?.format;
    if (!format || !app.run?.result?.spline) return;
    if (format === 'png') {
      // The view as it is on screen (photo, buildings, the stage shown), as drawn by the page.
      $('map-canvas').toBlob((blob) => {
        if (blob) download(fileName(app.run.map).replace(/\.json$/, '-view.png'), blob, 'image/png');
        else notify('Could not export the view as PNG.', 'bad');
      }, 'image/png');
      return;
    }
    try {
      const speed = Number(app.params.flight?.()?.speed) || undefined;
      const text = wasm.exportPath(app.run.map, app.run.result.spline, format, { spacing: 10, ...(speed ? { speed } : {}) });
      const { ext, type } = PATH_EXPORTS[format];
      download(fileName(app.run.map).replace(/\.json$/, `-path.${ext}`), text, type);
    } catch (err) {
      notify(`Could not export the path: ${err.message}.`, 'bad');
    }
  });
}

async function loadPhoto(file) {
  try {
    const { url, aspect } = await readPhoto(file);
    app.model.commit((m) => {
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

/** Two clicks on a known distance, then its length in metres: the whole map scales to match. */
function measure() {
  if (app.editor.measure) { app.editor.stopMeasure(); $('edit-hint').textContent = HINT; return; }
  $('edit-hint').textContent = 'Click two points a known distance apart (Escape cancels)';
  app.editor.startMeasure((a, b) => {
    $('edit-hint').textContent = HINT;
    if (!a) { app.editor.stopMeasure(); return; }
    const d = Math.hypot(b[0] - a[0], b[1] - a[1]);
    notify(`<label>Those points are <strong>${d.toFixed(1)} m</strong> apart on the map. Their real distance: <input id="measure-m" type="number" min="0.1" step="any" value="${d.toFixed(1)}" style="width:7em"> m</label> <button type="button" id="measure-apply">Apply scale</button>`, 'info', { html: true, sticky: true });
    const input = $('measure-m');
    input.focus();
    input.select();
    const apply = () => {
      const real = Number(input.value);
      if (!(real > 0) || !(d > 0)) { input.setAttribute('aria-invalid', 'true'); return; }
      app.editor.stopMeasure();
      app.model.commit((m) => scaleMap(m, real / d));
      notify(`Scaled the map by ${(real / d).toFixed(3)}: it is now ${app.model.map.width} × ${app.model.map.height} m.`);
    };
    $('measure-apply').onclick = apply;
    input.onkeydown = (e) => { if (e.key === 'Enter') apply(); if (e.key === 'Escape') { app.editor.stopMeasure(); $('notice').hidden = true; } };
  });
}

function scenarioForLink() {
  const map = JSON.parse(JSON.stringify(app.model.map));
  let dropped = false;
  if (map.background?.image?.startsWith('data:')) { delete map.background; dropped = true; }
  return { scenario: { map, base: app.model.base, params: app.params.values() }, dropped };
}

async function share() {
  const { scenario, dropped } = scenarioForLink();
  const code = await encodeScenario(scenario);
  const url = shareUrl(code, false);
  const embedUrl = shareUrl(code, true);
  let copied = false;
  try { await navigator.clipboard.writeText(url); copied = true; } catch { /* shown below instead */ }
  const note = dropped ? ' Your own photo is not included (it lives only in this browser).' : '';
  notify(`${copied ? 'Link copied.' : 'Share link:'} <input class="share-url" readonly aria-label="Share link" value="${url}"> <a href="${embedUrl}" target="_blank" rel="noopener">embed version</a>.${note}`, 'info', { html: true, sticky: true });
}

// ---------------------------------------------------------------- wiring

function wireButtons() {
  $('btn-undo').onclick = () => app.model.undo();
  $('btn-redo').onclick = () => app.model.redo();
  $('btn-delete').onclick = () => app.editor.deleteSelected();
  $('btn-add').onclick = () => {
    const m = app.model.map;
    const w = Math.round(m.width / 8), h = Math.round(m.height / 8);
    app.model.commit((map) => map.obstacles.push({ x: Math.round(m.width / 2 - w / 2), y: Math.round(m.height / 2 - h / 2), w, h }));
    app.editor.select(app.model.map.obstacles.length - 1);
    $('map-canvas').focus();
  };
  $('btn-new').onclick = () => app.model.replace(emptyMap(), null);
  $('btn-export').onclick = () => download(fileName(app.model.map), `${JSON.stringify(app.model.map, null, 1)}\n`);
  $('btn-import').onclick = () => $('file-import').click();
  $('file-import').onchange = (e) => { const f = e.target.files[0]; e.target.value = ''; if (f) importFile(f); };
  $('btn-photo').onclick = () => $('file-photo').click();
  $('file-photo').onchange = (e) => { const f = e.target.files[0]; e.target.value = ''; if (f) loadPhoto(f); };
  $('btn-measure').onclick = measure;
  $('btn-photo-clear').onclick = () => app.model.commit((m) => { delete m.background; });
  $('btn-share').onclick = () => share().catch((e) => notify(`Could not make the link: ${e.message}`, 'bad'));
  $('btn-seed').onclick = () => app.params.setSeed(wasm.randomSeed());
  $('btn-cancel').onclick = () => app.client.cancel();
  $('params').addEventListener('submit', (e) => { e.preventDefault(); plan(); });
  $('btn-play').onclick = () => app.timeline.toggle();
  $('btn-next').onclick = () => app.timeline.next();
  $('btn-prev').onclick = () => app.timeline.prev();
  $('scrub').oninput = (e) => app.timeline.seek(Number(e.target.value));
  $('speed').oninput = (e) => {
    app.timeline.speed = 2 ** Number(e.target.value);
    $('speed-out').textContent = `${Number(app.timeline.speed.toPrecision(2))}×`;
  };
}

function wireMapSelect(list) {
  const sel = $('map-select');
  for (const m of list) sel.add(new Option(m.name || m.file, m.file));
  sel.onchange = async () => {
    const file = sel.value;
    sel.value = '';
    if (!file) return;
    try {
      const { map, base } = await fetchMap(wasm, file);
      app.model.replace(map, base);
    } catch (e) {
      notify(`Could not load that map: ${e.message}.`, 'bad');
    }
  };
}

function wireDrop() {
  const wrap = $('canvas-wrap');
  const on = (v) => { wrap.classList.toggle('dragover', v); $('drop-hint').hidden = !v; };
  wrap.addEventListener('dragover', (e) => { if (app.embed) return; e.preventDefault(); on(true); });
  wrap.addEventListener('dragleave', () => on(false));
  wrap.addEventListener('drop', (e) => {
    if (app.embed) return;
    e.preventDefault();
    on(false);
    const f = e.dataTransfer.files[0];
    if (!f) return;
    if (f.type.startsWith('image/')) loadPhoto(f);
    else if (/\.(json|geojson|map)$/i.test(f.name) || f.type === 'application/json') importFile(f);
    else notify(`${f.name} is neither a photo nor a map file.`, 'bad');
  });
}

function isTyping(el) {
  return el && (el.tagName === 'INPUT' || el.tagName === 'SELECT' || el.tagName === 'TEXTAREA' || el.isContentEditable);
}

function wireKeys() {
  document.addEventListener('keydown', (e) => {
    if (isTyping(e.target)) return;
    const mod = e.ctrlKey || e.metaKey;
    const k = e.key.toLowerCase();
    if (mod && !app.embed && k === 'z' && !e.shiftKey) { e.preventDefault(); app.model.undo(); return; }
    if (mod && !app.embed && (k === 'y' || (k === 'z' && e.shiftKey))) { e.preventDefault(); app.model.redo(); return; }
    if (mod || e.target.tagName === 'BUTTON') return;
    const onCanvasWithSelection = e.target.id === 'map-canvas' && app.editor.selected != null;
    if (e.key === ' ' ) { e.preventDefault(); app.timeline.toggle(); }
    else if (e.key === '.' || (e.key === 'ArrowRight' && !onCanvasWithSelection)) { e.preventDefault(); app.timeline.next(); }
    else if (e.key === ',' || (e.key === 'ArrowLeft' && !onCanvasWithSelection)) { e.preventDefault(); app.timeline.prev(); }
  });
}

// ---------------------------------------------------------------- start-up

async function initialScenario(list, loc) {
  if (loc.scenario) {
    try {
      const s = await decodeScenario(loc.scenario);
      return { ...s, map: wasm.validateMap(s.map), shared: true };
    } catch (e) {
      notify(`The link's scenario could not be read (${e.message}); showing your last map instead.`, 'bad');
    }
  }
  const saved = loc.embed ? null : loadLocal();
  if (saved?.map) {
    try {
      return { ...saved, map: wasm.validateMap(saved.map) };
    } catch { /* an unreadable save falls through to the collection */ }
  }
  if (list.length) {
    const first = list.find((m) => m.default) || list[0];
    try {
      return { ...(await fetchMap(wasm, first.file)), params: DEFAULT_PARAMS };
    } catch { /* fall through */ }
  }
  return { map: emptyMap(), base: null, params: DEFAULT_PARAMS };
}

async function main() {
  await init();
  const loc = readLocation();
  app.embed = loc.embed;
  document.body.classList.toggle('embed', app.embed);
  if (app.embed) $('open-full').href = window.location.href.replace(/[?&]embed=1/, '').replace(/#embed&?/, '#').replace(/#$/, '');
  $('version').textContent = `bppt ${wasm.version()}${FLY_AVAILABLE ? '' : ' · UAV dynamics not yet available: the flight is shown along the curve'}`;
  const list = await loadManifest();
  const start = await initialScenario(list, loc);
  const previous = !app.embed && start.shared ? loadLocal() : null;
  app.model = new MapModel(previous?.map ?? start.map, previous?.map ? previous.base : start.base);
  app.renderer = new Renderer($('map-canvas'));
  app.timeline = new Timeline(drawFrame, updatePlayer);
  app.editor = new Editor($('map-canvas'), app.model, {
    getView: () => app.renderer.view,
    onChange: requestDraw,
    onSelect: () => refreshChrome(),
    onCursor: (p) => { $('cursor-pos').textContent = p ? `x ${p[0].toFixed(1)} m, y ${p[1].toFixed(1)} m` : ''; },
  });
  app.editor.enabled = !app.embed;
  app.inspector = new Inspector(app.model);
  app.params = new ParamsPanel($('params'), { wasm, getMap: () => app.model.map, onChange: saveSoon, flyAvailable: FLY_AVAILABLE });
  app.params.set(start.params || DEFAULT_PARAMS);
  buildStepChips((li) => {
    const i = app.timeline.stages.findIndex((st) => st.step === li.dataset.step);
    if (i >= 0) app.timeline.seek(i);
  });
  wireButtons();
  wireMapSelect(list);
  wireDrop();
  wirePathExport();
  wireKeys();
  app.model.subscribe(onModelChange);
  new ResizeObserver(() => fitCanvas()).observe($('canvas-wrap'));
  window.addEventListener('resize', fitCanvas);
  // A share link pasted into this tab changes only the hash: load it as if freshly opened.
  window.addEventListener('hashchange', () => { if (readLocation().scenario) window.location.reload(); });
  fitCanvas();
  syncImage();
  refreshChrome();
  updatePlayer(app.timeline);
  if (previous?.map) {
    app.model.replace(start.map, start.base);
    notify('Loaded the shared scenario. Undo (Ctrl+Z) brings back the map you had before.', 'info', { sticky: true });
  }
  if (start.shared && !app.embed) {
    saveNow();
    history.replaceState(null, '', window.location.pathname + window.location.search);
  }
  const calm = window.matchMedia('(prefers-reduced-motion: reduce)').matches;
  if (start.shared || app.embed) await plan({ autoplay: !calm, showFinal: calm });
  else await plan({ autoplay: false, showFinal: true });
  document.body.dataset.ready = 'true';
}

main().catch((e) => {
  document.body.dataset.ready = 'error';
  showError(`The planner could not start: ${e.message}`);
});
