//! The page: loads the core, restores the scenario (share link, else localStorage, else the
//! first map of the collection) and wires the editor, parameters, worker, animation and results.

import init, * as wasm from '../pkg/bppt.js';
import { MapModel, copyMap, emptyMap } from './model.js';
import { Renderer } from './renderer.js';
import { fitWidth, MAX_VIEW_HEIGHT_FRACTION } from './view.js';
import { Editor } from './editor.js';
import { Inspector } from './inspector.js';
import { ParamsPanel, DEFAULT_PARAMS } from './params.js';
import { PlannerClient } from './planner-client.js';
import { Replanner } from './replan.js';
import { FIRST_STEPS } from './lessons.js';
import { arcAtTime, profileSeries } from './profile.js';
import { Explainer } from './explain.js';
import { ComparePanel } from './compare.js';
import { SeedsPanel } from './seeds.js';
import { Presenter } from './presenter.js';
import { humanize } from './words.js';
import { Timeline, buildStages } from './animation.js';
import { buildStepChips, updatePlayer } from './player.js';
import { notify } from './notice.js';
import { ExportPanel } from './export-panel.js';
import { ShownRun } from './shown-run.js';
import { SideView, sideCut } from './sideview.js';
import { Layers } from './layers.js';
import { ZoomPan } from './zoom.js';
import { Playground } from './playground.js';
import { wireControls } from './controls.js';
import { WHOLE } from './view.js';
import { FileActions } from './file-actions.js';
import { flightOf } from './flight.js';
import { showIdle, showBusy, showError, showResult, curvatureSeries, drawPlots } from './results.js';
import { saveLocal, loadLocal, decodeScenario, readLocation } from './storage.js';
import { mapFromLink } from './share.js';
import { loadManifest, fetchMap, backgroundUrl, loadImage } from './maps.js';

/** Delay before an edit is written to localStorage, ms. */
export const SAVE_DELAY_MS = 250;
/** Typing in a parameter replans once the typing pauses this long, ms. */
export const PARAM_DEBOUNCE_MS = 200;
/** The busy banner (with Cancel) appears only for plans that take longer than this, ms. */
export const BUSY_BANNER_MS = 300;
/** A result shown while its replacement is being planned is drawn at this opacity. */
export const STALE_ALPHA = 0.35;

const $ = (id) => document.getElementById(id);
/** The map canvas's CSS border width (css/app.css #map-canvas). */
const CANVAS_BORDER_PX = 1;
const HINT = 'Drag on open ground to draw a building';
const FLY_AVAILABLE = typeof wasm.fly === 'function';

/**
 * The page's parts and its few timers, every field declared here (sealed: nothing is added
 * where it is first needed). The run on screen is `app.run`, a ShownRun (shown-run.js).
 */
const app = Object.seal({
  /** The edited map and its undo history (model.js). */
  model: null,
  /** The run on screen: its result, request, map, flight, plots, staleness (shown-run.js). */
  run: new ShownRun(() => refreshPathExport()),
  /** Which layers of the picture are switched off (layers.js). */
  layers: new Layers(),
  /** Zoom and pan of the map (zoom.js). */
  zoomPan: null,
  renderer: null, editor: null, inspector: null, params: null, timeline: null, sideView: null,
  explainer: null, presenter: null, compare: null, seeds: null, exportPanel: null, files: null,
  client: new PlannerClient(),
  replanner: null,
  /** `#embed`: only the map, the player and the result; nothing is saved. */
  embed: false,
  /** The background photo: its URL and the loaded image (null while loading or without one). */
  imageUrl: null, image: null,
  /** The collection (maps/index.json) and the file the map came from, `{file, json}` or null. */
  list: [], source: null,
  /** Timers and the frame request: saving, the busy banner, plots held during a drag, a queued redraw. */
  saveTimer: 0, busyTimer: 0, plotTimer: 0, drawQueued: false,
  /** What the canvas was last sized for (width, map size, pixel ratio). */
  viewKey: '',
});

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
  const status = app.run.result?.status;
  if (status === 'invalid_start') return { cornerCut: app.model.map.start };
  if (status === 'invalid_goal') return { cornerCut: app.model.map.goal };
  return null;
}

function drawFrame(stage, index, progress) {
  const scene = app.layers.apply(stage ? stage.scene(progress) : blockedScene());
  const run = app.run;
  app.renderer.draw(scene, app.embed ? null : app.editor.marks(), run.stale ? STALE_ALPHA : 1);
  if (!run.present) return;
  // A current run is on the canvas: the browser tests time a drag by this (mouse move to curve).
  if (!run.stale) $('map-canvas').dispatchEvent(new CustomEvent('bppt-drawn', { detail: { map: run.map, planMs: run.result.stats.plan_ms, shownAt: run.shownAt } }));
  const flying = stage?.kind === 'flight';
  if (flying || run.marked) {
    const t = scene?.clock ?? null;
    const along = run.flight?.followsProfile && t != null ? arcAtTime(run.result.profile, t) : progress * run.result.stats.length;
    drawPlots(run.series, flying ? { s: along, t } : null);
    app.sideView.draw(flying ? along : null, flying ? scene.uav : null);
    run.marked = flying;
  }
}

/** The tallest the map may be: a share of the window, or in embed and presenter mode what the
 *  window leaves beside the player and the map's caption line (so nothing scrolls). */
function maxCanvasHeight() {
  const whole = document.body.classList.contains('embed') || document.body.classList.contains('presenter');
  if (!whole) return window.innerHeight * MAX_VIEW_HEIGHT_FRACTION;
  const col = document.querySelector('.stage-col');
  const top = col.getBoundingClientRect().top + window.scrollY;
  const rest = col.offsetHeight - $('canvas-wrap').offsetHeight;
  const padBottom = parseFloat(getComputedStyle(document.querySelector('.layout')).paddingBottom) || 0;
  return Math.max(160, window.innerHeight - top - rest - padBottom - CANVAS_BORDER_PX * 2);
}

function fitCanvas() {
  const map = app.model.map;
  const avail = $('canvas-wrap').clientWidth - CANVAS_BORDER_PX * 2;
  const width = fitWidth(map.width, map.height, avail, maxCanvasHeight());
  const key = `${width}|${map.width}|${map.height}|${window.devicePixelRatio}`;
  if (key === app.viewKey) return;
  app.viewKey = key;
  $('map-canvas').style.width = `${width}px`;
  app.renderer.resize(map, width);
  requestDraw();
}

// ---------------------------------------------------------------- planning

/** The state to plan: the map, the request and the flight, or null when a parameter is wrong. */
function snapshot() {
  if (!app.params.validate()) return null;
  return {
    map: copyMap(app.model.map),
    request: app.params.request(),
    flight: FLY_AVAILABLE ? app.params.flight() : null,
    params: app.params.values(),
  };
}

/** Asks for a plan of what is on screen now. `opts.autoplay` plays from Step 3, `opts.show`
 *  'final' shows the finished curve, otherwise the new plan stays at the step being shown. */
function replan(opts = {}, timing = {}) {
  if (!opts.autoplay && !opts.show) {
    const st = app.timeline.current();
    opts = { ...opts, keep: st ? { step: st.step, kind: st.kind, progress: app.timeline.progress } : null };
  }
  app.replanner.request(opts, timing);
}

function markStale() {
  app.run.markStale();
  const el = $('status');
  el.textContent = 'Replanning…';
  el.className = 'status status-busy';
  delete el.dataset.status;
  $('stats').classList.add('stale');
  app.sideView.markStale();
  requestDraw();
}

function onPlanStart(snap, opts) {
  clearTimeout(app.busyTimer);
  const show = () => {
    $('busy').hidden = false;
    $('busy-text').textContent = `Planning with L = ${Number(snap.request.samples).toLocaleString('en')}…`;
    showBusy(snap.request);
  };
  if (opts.explicit) show(); else app.busyTimer = setTimeout(show, BUSY_BANNER_MS);
}

function planEnded() {
  clearTimeout(app.busyTimer);
  $('busy').hidden = true;
  $('stats').classList.remove('stale');
}

function onPlanResult(reply, snap, opts) {
  planEnded();
  applyResult(reply, snap);
  const t = app.timeline;
  if (opts.autoplay) { t.play(); return; }
  const stages = t.stages;
  const final = stages.findIndex((st) => st.kind === 'final');
  if (opts.keep && opts.keep.kind !== 'final') {
    const i = stages.findIndex((st) => st.step === opts.keep.step && st.kind === opts.keep.kind);
    if (i >= 0) { t.seek(i, opts.keep.kind === 'flight' ? opts.keep.progress : 1); return; }
  }
  if (final >= 0) t.seek(final);
}

function dropRun(text, caption) {
  planEnded();
  app.run.clear();
  app.sideView.set(null);
  app.renderer.setTrace(null);
  app.timeline.clear();
  $('caption').innerHTML = caption;
  showIdle(text);
  app.explainer?.refresh();
  requestDraw();
}

/** A Map-panel value was refused: the plan shown is not of the map the panel describes, so
 *  it is drawn faint and the status says what to fix instead of "Path found". */
function onMapInvalid() {
  app.run.markStale();
  const el = $('status');
  el.textContent = 'Fix the map value marked in red to plan';
  el.className = 'status status-bad';
  delete el.dataset.status;
  $('stats').classList.add('stale');
  app.sideView.markStale();
  requestDraw();
}

function onPlanError(err) {
  dropRun('Could not plan', 'The planner could not run on this map.');
  showError(humanize(err.message, app.model.map));
}

function onPlanInvalid() {
  dropRun('Fix the parameter marked in red to plan', 'The parameters need fixing (see the message beside the field); the map is planned again as soon as they are valid.');
}

/** While a drag goes on, the plots wait until the hand rests this long, ms (the map first). */
export const PLOT_DELAY_MS = 150;

/** Draws the run's plots: at once, or once a drag pauses (they are off the per-move path). */
function schedulePlots() {
  clearTimeout(app.plotTimer);
  const draw = () => { if (app.run.present) drawPlots(app.run.series); };
  if (app.editor.dragging) app.plotTimer = setTimeout(draw, PLOT_DELAY_MS); else draw();
}

function applyResult(reply, snap) {
  const { request, map, params } = snap;
  const result = reply.result;
  const flight = flightOf(wasm, reply, params);
  const series = {};
  if (result.status === 'found') series.curvature = curvatureSeries(wasm, result.spline);
  if (result.status === 'found' && result.profile) series.profile = profileSeries(result.profile);
  if (flight?.turnRate) series.turn = flight.turnRate();
  const autopilot = flight?.speedHeight?.();
  if (autopilot) series.autopilot = { ...autopilot, followsProfile: flight.followsProfile };
  app.run.set({ result, request, flight, series, map, params });
  app.renderer.setTrace(result.trace || null, request.step);
  showResult(result, { request, flight, flyError: reply.flyError, map });
  document.getElementById('status').dataset.seed = String(request.seed);
  // Which map the shown result is for (tests wait for it after picking a map).
  document.getElementById('status').dataset.map = map.name || 'Untitled map';
  schedulePlots();
  const stages = result.status.startsWith('invalid') ? [] : buildStages(result, request, flight);
  app.timeline.load(stages, false);
  if (!stages.length) {
    $('caption').innerHTML = result.status === 'invalid_start'
      ? '<strong>Step 2</strong> · the start lies inside an obstacle, so the planner stops before drawing positions.'
      : '<strong>Step 2</strong> · the goal lies inside an obstacle, so the planner stops before drawing positions.';
  }
  app.explainer?.refresh();
  requestDraw();
  app.sideView.update(() => sideCut(wasm, result, request, map), flight?.heightTrack?.() ?? null);
}

// ---------------------------------------------------------------- model changes

function saveSoon() {
  if (app.embed) return;
  clearTimeout(app.saveTimer);
  app.saveTimer = setTimeout(saveNow, SAVE_DELAY_MS);
}

function saveNow() {
  const scenario = { map: app.model.map, base: app.model.base, params: app.params.values(), source: app.source };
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

/** The zoom buttons say how far in the map is shown; Fit is off at the whole map. */
function refreshZoom() {
  const s = app.renderer.zoom.s;
  $('btn-zoom-fit').disabled = s === 1;
  $('btn-zoom-out').disabled = s === 1;
  $('zoom-level').textContent = s === 1 ? '' : `${Number(s.toPrecision(2))}×`;
}

function onModelChange(kind) {
  const map = app.model.map;
  // Another map opens whole.
  if (kind === 'replace' && app.renderer.zoom.s !== 1) { app.renderer.zoom = WHOLE; app.viewKey = ''; refreshZoom(); }
  if (app.editor.selected != null && !map.obstacles[app.editor.selected]) app.editor.select(null);
  fitCanvas();
  // While a drag moves one building (or start or goal), only that is redrawn each move.
  if (kind === 'preview' && app.editor.dragging) {
    const moving = app.editor.dragged;
    if (moving != null) app.renderer.floatObstacle(map, moving);
  } else app.renderer.setMap(map, app.image);
  syncImage();
  if (kind === 'preview') refreshDragChrome(); else refreshChrome();
  if (kind !== 'preview') saveSoon();
  // An edited map is no longer the collection's: the box offers the collection again.
  if (kind !== 'replace') $('map-select').value = '';
  if (kind === 'replace') { app.compare?.forget(); replan({ show: 'final' }); }
  else replan();
  requestDraw();
}

/** During a drag only the selection's fields follow the hand (the rest of the chrome waits for the drop). */
function refreshDragChrome() {
  app.inspector.refresh(app.editor.selected);
}

function refreshChrome() {
  const map = app.model.map;
  $('btn-undo').disabled = !app.model.canUndo();
  $('btn-redo').disabled = !app.model.canRedo();
  $('btn-delete').disabled = app.editor.selected == null;
  $('map-name').textContent = map.name || 'Untitled map';
  const low = map.altitude != null ? map.obstacles.filter((o) => o.height != null && o.height < map.altitude).length : 0;
  $('map-size').textContent = `${map.width} × ${map.height} m · ${map.obstacles.length} building${map.obstacles.length === 1 ? '' : 's'}${map.altitude != null ? ` · flight altitude ${map.altitude} m` : ''}`;
  // Buildings lower than the flight altitude block nothing: they are drawn light, and said so.
  $('map-low').textContent = low ? `${low.toLocaleString('en')} of them lower than ${map.altitude} m: the UAV flies over them (drawn light, dashed), so they block nothing` : '';
  $('attribution').textContent = map.attribution || '';
  app.inspector.refresh(app.editor.selected);
}

// ---------------------------------------------------------------- exports

/** The export panel follows the run on screen: shown for a found one, its buttons off while
 *  stale, its flying formats held back while the curve cuts a building. */
function refreshPathExport() {
  const run = app.run;
  app.exportPanel?.refresh(run.found, app.embed);
  const held = run.exportHeld;
  $('path-export-held').hidden = !held;
  if (held) {
    const at = run.result.stats.corner_cut_at;
    $('path-export-held-text').textContent = `Held back: this curve cuts a building${at ? ` near (${at[0].toFixed(1)}, ${at[1].toFixed(1)})` : ''}, so a UAV flying the exported path would hit it.`;
  }
}

function wirePathExport() {
  app.exportPanel = new ExportPanel(wasm, () => app.run.exportable(), () => app.files.exportView());
  app.exportPanel.held = (format) => !app.run.mayExport(format);
  app.exportPanel.busy = () => app.editor.dragging;
  $('btn-export-anyway').onclick = () => {
    if (!app.run.present) return;
    app.run.allowExport();
    notify('Path exports are on for this curve, although it cuts a building: check the exported path before flying it.', 'info');
  };
}

// ---------------------------------------------------------------- wiring

/** The Cancel button: the plan in flight stops, and no run is shown. */
function cancelPlan() {
  app.replanner.cancel();
  planEnded();
  showIdle('Planning cancelled');
  if (app.run.present) { app.run.clear(); app.sideView.set(null); app.timeline.clear(); app.renderer.setTrace(null); requestDraw(); }
}

function wireMapSelect(list) {
  const sel = $('map-select');
  for (const m of list) sel.add(new Option(m.name || m.file, m.file));
  // The box shows the map that is loaded (so arrow keys walk through the collection, one map
  // per press, instead of snapping back to the placeholder).
  sel.onchange = async () => {
    const file = sel.value;
    if (!file) return;
    try {
      const { map, base } = await fetchMap(wasm, file);
      if (sel.value !== file) return;
      loadCollectionMap(file, map, base);
    } catch (e) {
      notify(`Could not load that map: ${humanize(e.message)}.`, 'bad');
      sel.value = app.source?.file ?? '';
    }
  };
}

// ---------------------------------------------------------------- start-up

async function initialScenario(list, loc) {
  if (loc.scenario) {
    try {
      const s = await decodeScenario(loc.scenario, wasm.limits().maxInputBytes);
      const { map, base, source } = await mapFromLink(wasm, s, list, fetchMap);
      return { params: s.params, map, base, source, shared: true };
    } catch (e) {
      notify(`The link's scenario could not be read (${humanize(e.message)}); showing your last map instead.`, 'bad');
    }
  }
  const saved = loc.embed ? null : loadLocal();
  if (saved?.map) {
    try {
      return { ...saved, map: wasm.validateMap(saved.map) };
    } catch { /* an unreadable save falls through to the collection */ }
  }
  if (list.length) {
    // The lesson map first (the paper's method at work where the path must bend), else the default.
    const first = list.find((m) => m.lesson) || list.find((m) => m.default) || list[0];
    try {
      const { map, base } = await fetchMap(wasm, first.file);
      return { map, base, params: { ...DEFAULT_PARAMS, ...(first.lesson || {}) }, source: sourceOf(first.file, map), firstVisit: true };
    } catch { /* fall through */ }
  }
  return { map: emptyMap(), base: null, params: DEFAULT_PARAMS, firstVisit: true };
}

function forgetSource() {
  app.source = null;
  $('map-select').value = '';
}

/** Which collection file a map came from, and its text then (a link names it while unchanged). */
function sourceOf(file, map) {
  return { file, json: JSON.stringify(map) };
}

function loadCollectionMap(file, map, base) {
  app.source = sourceOf(file, map);
  app.model.replace(map, base);
  app.source = sourceOf(file, app.model.map);
  $('map-select').value = file;
}

/** The Plan button and R: plan now and play from Step 3, with the map in view. */
function planAndShow() {
  if (app.embed) return;
  replan({ autoplay: true, explicit: true }, { now: true });
  const r = $('map-canvas').getBoundingClientRect();
  if (r.top < 0 || r.bottom > window.innerHeight) {
    const calm = window.matchMedia('(prefers-reduced-motion: reduce)').matches;
    $('canvas-wrap').scrollIntoView({ block: 'start', behavior: calm ? 'auto' : 'smooth' });
  }
}

/** Edit mode on: drags on the map edit it. Off: the map only shows, and a swipe scrolls the
 *  page (on a phone the map would otherwise trap the thumb). */
function setDrawMode(on) {
  app.editor.enabled = on && !app.embed;
  const b = $('btn-draw');
  b.setAttribute('aria-pressed', String(app.editor.enabled));
  b.textContent = app.editor.enabled ? 'Edit map: on' : 'Edit map: off';
  $('map-canvas').classList.toggle('editing', app.editor.enabled);
  $('edit-hint').textContent = app.editor.enabled ? HINT : 'Swipe to scroll; switch on Edit map to draw or move buildings';
}

function wirePanels() {
  $('first-steps-body').innerHTML = FIRST_STEPS;
  app.explainer = new Explainer(app.timeline);
  app.presenter = new Presenter({
    onChange: (on) => {
      // Map first on a projector: the player moves beside it, so the map takes the height.
      const side = document.querySelector('.side-col');
      if (on) side.insertBefore($('player'), document.querySelector('.result-panel'));
      else $('map-meta').after($('player'));
      // The result column may scroll on its own on a projector: it takes focus, so keys scroll it.
      if (!app.embed) { if (on) { side.tabIndex = 0; side.setAttribute('aria-label', 'Result'); } else { side.removeAttribute('tabindex'); side.removeAttribute('aria-label'); } }
      app.viewKey = '';
      fitCanvas();
    },
  });
  $('btn-present').onclick = () => app.presenter.toggle();
  const getParams = () => (app.params.validate() ? app.params.values() : null);
  app.compare = new ComparePanel({ wasm, getMap: () => app.model.map, getImage: () => app.image, getParams, buildStages, flyAvailable: FLY_AVAILABLE });
  app.compare.sync();
  if (!app.embed) new Playground();
  app.seeds = new SeedsPanel({ getMap: () => app.model.map, getParams });
}

async function main() {
  await init();
  const loc = readLocation();
  app.embed = loc.embed;
  document.body.classList.toggle('embed', app.embed);
  // In a frame the result column may scroll on its own: it takes focus, so keys scroll it too.
  if (app.embed) Object.assign(document.querySelector('.side-col'), { tabIndex: 0 }).setAttribute('aria-label', 'Result');
  if (app.embed) $('open-full').href = window.location.href.replace(/[?&]embed=1/, '').replace(/#embed&?/, '#').replace(/#$/, '');
  $('version').textContent = `bppt ${wasm.version()}${FLY_AVAILABLE ? '' : ' · UAV dynamics not yet available: the flight is shown along the curve'}`;
  const list = await loadManifest();
  app.list = list;
  const start = await initialScenario(list, loc);
  const previous = !app.embed && start.shared ? loadLocal() : null;
  app.model = new MapModel(previous?.map ?? start.map, previous?.map ? previous.base : start.base);
  app.source = previous?.map ? previous.source ?? null : start.source ?? null;
  app.renderer = new Renderer($('map-canvas'));
  app.sideView = new SideView({ figure: $('side-fig'), canvas: $('side-canvas'), caption: $('side-caption'), readout: $('side-readout'),
    onHover: (probe) => { app.renderer.probe = probe; requestDraw(); } });
  // Playing, each tick draws its frame at once (it runs in the frame's own callback); a seek or
  // a new plan asks for one frame, so a result that loads and seeks is drawn once, not thrice.
  app.timeline = new Timeline((stage, index, progress) => { if (app.timeline?.playing) drawFrame(stage, index, progress); else requestDraw(); },
    (t) => { updatePlayer(t); app.explainer?.follow(); });
  app.editor = new Editor($('map-canvas'), app.model, {
    getView: () => app.renderer.view,
    onChange: requestDraw,
    onSelect: () => refreshChrome(),
    onCursor: (p) => { $('cursor-pos').textContent = p ? `x ${p[0].toFixed(1)} m, y ${p[1].toFixed(1)} m` : ''; },
  });
  app.zoomPan = new ZoomPan($('map-canvas'), {
    getView: () => app.renderer.view, getMap: () => app.model.map, editor: app.editor,
    onZoom: (z) => { app.renderer.setZoom(z); refreshZoom(); requestDraw(); },
  });
  app.inspector = new Inspector(app.model, (m) => wasm.validateMap(m), { onInvalid: onMapInvalid, onValid: () => replan() });
  app.params = new ParamsPanel($('params'), {
    wasm, getMap: () => app.model.map, flyAvailable: FLY_AVAILABLE,
    onChange: () => { saveSoon(); app.compare?.sync(); replan({}, { delay: PARAM_DEBOUNCE_MS }); },
  });
  app.params.set(start.params || DEFAULT_PARAMS);
  app.replanner = new Replanner(app.client, {
    snapshot, onStale: markStale, onStart: onPlanStart, onResult: onPlanResult, onError: onPlanError, onInvalid: onPlanInvalid,
  });
  buildStepChips((li) => {
    const i = app.timeline.stages.findIndex((st) => st.step === li.dataset.step);
    if (i < 0) return;
    // The flight is a film, not a still: its chip plays it from take-off.
    if (app.timeline.stages[i].kind === 'flight') { app.timeline.seek(i, 0); app.timeline.play(); } else app.timeline.seek(i);
  });
  setDrawMode(!window.matchMedia('(pointer: coarse)').matches);
  app.files = new FileActions({
    wasm, model: app.model, editor: app.editor, replanner: app.replanner, params: app.params, hint: HINT,
    get run() { return app.run; }, source: () => app.source, forgetSource,
  });
  wireControls(app, { wasm, planAndShow, setDrawMode, forgetSource, cancelPlan });
  wirePanels();
  wireMapSelect(list);
  $('map-select').value = app.source?.file ?? '';
  if (start.firstVisit && !app.embed && window.matchMedia('(min-width: 901px)').matches) $('first-steps').open = true;
  app.layers.wire($('layers'), requestDraw);
  wirePathExport();
  app.model.subscribe(onModelChange);
  const refit = new ResizeObserver(() => fitCanvas());
  refit.observe($('canvas-wrap'));
  // In embed and presenter mode the map takes what the player leaves; the player grows when
  // the explanation opens.
  refit.observe($('player'));
  window.addEventListener('resize', fitCanvas);
  // A share link pasted into this tab changes only the hash: load it as if freshly opened.
  window.addEventListener('hashchange', () => { if (readLocation().scenario) window.location.reload(); });
  fitCanvas();
  syncImage();
  refreshChrome();
  refreshZoom();
  updatePlayer(app.timeline);
  if (previous?.map) {
    app.model.replace(start.map, start.base);
    app.source = start.source ?? null;
    $('map-select').value = app.source?.file ?? '';
    notify('Loaded the shared scenario. Undo (Ctrl+Z) brings back the map you had before.', 'info', { sticky: true });
  }
  if (start.shared && !app.embed) {
    saveNow();
    history.replaceState(null, '', window.location.pathname + window.location.search);
  }
  const calm = window.matchMedia('(prefers-reduced-motion: reduce)').matches;
  // A link, the embed and a first visit play Steps 3 to 9 and the flight once; a return visit
  // (the map kept in this browser) and reduced motion open on the finished curve.
  const play = start.shared || app.embed || start.firstVisit;
  replan(play && !calm ? { autoplay: true } : { show: 'final' }, { now: true });
  await app.replanner.settled();
  fitCanvas();
  document.body.dataset.ready = 'true';
}

main().catch((e) => {
  document.body.dataset.ready = 'error';
  showError(`The planner could not start: ${e.message}`);
});
