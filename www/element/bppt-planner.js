//! <bppt-planner>: the planner in any page with one script tag and one element.
//!
//!   <script type="module" src="https://your.host/bppt/element/bppt-planner.js"></script>
//!   <bppt-planner map="paper-area-1" mode="paper" seed="7" autoplay></bppt-planner>
//!
//! Attributes: `map` (a collection map's name, e.g. `helsinki`, or a map file's URL), `mode`
//! (`certified`, `paper`, `prm`, `rrt`, `rrt_connect`), `seed`, `samples`, `step`, `vehicle`
//! (`multirotor`, the default, `fixed-wing` or `constant`: the CLI's `--vehicle` presets),
//! `speed` (the vehicle's cruise speed, m/s, instead of the preset's), `embed` (`map`: the map
//! and the result line; `player`, the default: also the step caption and the play controls),
//! `autoplay` (plays the paper's steps and the flight once planned). It plans on connection
//! and again whenever an attribute changes. Events (bubbling, composed): `bppt-plan` with
//! `detail = {status, reason, stats, spline, profile, map, request}` when a plan is found or
//! refused (`profile`: the speed along the curve), `bppt-error` with
//! `detail = {message}` when the map or a parameter is wrong. Its styles live in its shadow
//! root: the host page's CSS does not reach in, and none of it leaks out. Every element of a
//! page shares one planning worker (./shared-planner.js).

import { Renderer } from '../js/renderer.js';
import { Timeline, buildStages } from '../js/animation.js';
import { trajectoryFlight } from '../js/flight.js';
import { fitWidth } from '../js/view.js';
import { backgroundUrl, loadImage } from '../js/maps.js';
import { planShared } from './shared-planner.js';

const MAPS = new URL('../maps/', import.meta.url);
const MODES = ['certified', 'paper', 'prm', 'rrt', 'rrt_connect'];
const EMBEDS = ['map', 'player'];
/** The vertical limits and band of the multirotor (and the constant-speed helicopter). */
const MULTIROTOR_VERTICAL = { max_climb_rate: 3, max_descent_rate: 2, max_vertical_accel: 2, min_altitude: 10, max_altitude: 120, roof_clearance: 5 };
/** The CLI's `--vehicle` presets (src/vehicle/mod.rs, `VehicleKind::vehicle`; the element
 *  test holds them to the CLI's): the limits a plan request takes, the vertical ones included
 *  (a plan over buildings keeps them). */
export const VEHICLES = Object.freeze({
  multirotor: { speed: 5, max_turn_rate: 1, min_speed: 0, max_accel: 3, max_lateral_accel: 4, ...MULTIROTOR_VERTICAL },
  'fixed-wing': {
    speed: 12, max_turn_rate: 0.6, min_speed: 9, max_accel: 1.5, max_lateral_accel: 9.80665 * Math.tan(Math.PI / 6),
    max_climb_rate: 2.5, max_descent_rate: 2, max_vertical_accel: 1, min_altitude: 30, max_altitude: 120, roof_clearance: 10,
  },
  constant: { speed: 5, max_turn_rate: 1, min_speed: 5, max_accel: 100, max_lateral_accel: 5, ...MULTIROTOR_VERTICAL },
});
/** Tallest the map is drawn, as a share of the element's width (a wide map is shorter). */
const MAX_ASPECT = 0.75;
/** ... and as a share of the window's height, so the map and its controls fit on screen. */
const MAX_VIEWPORT = 0.8;
/** Plans waiting this long after the last attribute change, so a script setting several
 *  attributes plans once. */
const DEBOUNCE_MS = 30;

const STYLE = `
:host { all: initial; display: block; contain: content; box-sizing: border-box; max-width: 100%;
  font: 14px/1.4 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1f2733;
  background: #fff; border: 1px solid #d5dae1; border-radius: 6px; overflow: hidden; }
:host([hidden]) { display: none; }
*, *::before, *::after { box-sizing: border-box; }
/* Inherited properties (letter-spacing, word-spacing, text-transform, line-height...) cross the
   shadow boundary from the host page, whose rules on the host element itself outrank :host:
   everything inside starts again from the initial values. */
.frame { all: initial; display: flex; flex-direction: column; height: 100%;
  font: 14px/1.4 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1f2733; }
.stage { flex: 1 1 auto; min-height: 0; display: flex; justify-content: center; align-items: center; background: #f7f8fa; }
canvas { display: block; max-width: 100%; }
.caption { margin: 0; padding: 6px 10px 0; min-height: 2.8em; font-size: 13px; color: #3b4654; }
.bar { display: flex; align-items: center; gap: 8px; padding: 6px 10px; border-top: 1px solid #e6e9ee; }
button { all: unset; cursor: pointer; white-space: nowrap; padding: 3px 10px; border: 1px solid #b8c0cc; border-radius: 4px; background: #fff;
  font: inherit; font-size: 13px; color: inherit; }
button:hover { background: #eef1f5; }
button:focus-visible { outline: 2px solid #1f5fbf; outline-offset: 1px; }
button[disabled] { opacity: 0.45; cursor: default; }
.controls { flex: none; display: flex; gap: 6px; }
.status { flex: 1 1 auto; min-width: 0; overflow: hidden; text-overflow: ellipsis; white-space: nowrap; font-size: 13px; }
.status.bad { color: #b3261e; }
:host([embed="map"]) .caption, :host([embed="map"]) .controls { display: none; }
`;

/** The vehicle of the `vehicle` and `speed` attributes, or throws naming the attribute. */
function vehicleOf(el) {
  const kind = el.getAttribute('vehicle') || 'multirotor';
  if (!Object.hasOwn(VEHICLES, kind)) throw new Error(`vehicle must be one of ${Object.keys(VEHICLES).join(', ')}, got "${kind}"`);
  const v = { ...VEHICLES[kind] };
  const text = el.getAttribute('speed');
  if (text != null && text !== '') {
    const speed = Number(text);
    if (!(Number.isFinite(speed) && speed > 0)) throw new Error(`speed must be a speed > 0 in m/s, got "${text}"`);
    v.speed = speed;
    // The paper's constant-speed vehicle flies at its one speed throughout.
    if (kind === 'constant') Object.assign(v, { min_speed: speed, max_lateral_accel: Math.min(v.max_turn_rate * speed, 100) });
  }
  return v;
}

/** A whole number attribute, or undefined when absent; throws naming it. */
function intAttr(el, name) {
  const text = el.getAttribute(name);
  if (text == null || text === '') return undefined;
  const v = Number(text);
  if (!Number.isInteger(v) || v < 0) throw new Error(`${name} must be a whole number >= 0, got "${text}"`);
  return v;
}

/** The map file's URL for a `map` attribute: a collection name or a URL. */
function mapUrl(value) {
  const name = value || 'paper-area-1';
  if (/[./]/.test(name)) return new URL(name, document.baseURI);
  return new URL(`${name}.json`, MAPS);
}

export class BpptPlanner extends HTMLElement {
  static observedAttributes = ['map', 'mode', 'seed', 'samples', 'step', 'vehicle', 'speed', 'embed', 'autoplay'];

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.innerHTML = `<style>${STYLE}</style>
      <div class="frame" part="frame">
        <div class="stage"><canvas part="canvas" role="img" aria-label="Planner map"></canvas></div>
        <p class="caption" part="caption" aria-live="polite"></p>
        <div class="bar" part="bar">
          <span class="controls"><button class="play" type="button">Play</button>
          <button class="step" type="button" aria-label="Next step">Step ›</button></span>
          <span class="status" part="status" role="status">Loading…</span>
        </div>
      </div>`;
    this.$ = (sel) => root.querySelector(sel);
    this.renderer = new Renderer(this.$('canvas'));
    this.timeline = new Timeline((stage, i, p) => this.drawFrame(stage, p), (t) => this.updateControls(t));
    this.$('.play').addEventListener('click', () => this.timeline.toggle());
    this.$('.step').addEventListener('click', () => this.timeline.seek(this.timeline.index + 1));
    this.map = null;
    this.mapKey = null;
    this.image = null;
    this.generation = 0;
    this.resizer = new ResizeObserver(() => this.fit());
  }

  connectedCallback() {
    this.resizer.observe(this);
    this.schedule();
  }

  disconnectedCallback() {
    this.resizer.disconnect();
    this.timeline.pause();
    clearTimeout(this.timer);
  }

  attributeChangedCallback(name, old, value) {
    if (old === value || !this.isConnected) return;
    if (name === 'embed') { this.fit(); return; }
    if (name === 'autoplay') return;
    this.schedule();
  }

  /** The last plan's result, or null. */
  get result() {
    return this.run?.result ?? null;
  }

  schedule() {
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.plan(), DEBOUNCE_MS);
  }

  /** The plan request and the vehicle from the attributes; throws naming a wrong one. */
  request() {
    const mode = this.getAttribute('mode') || 'certified';
    if (!MODES.includes(mode)) throw new Error(`mode must be one of ${MODES.join(', ')}, got "${mode}"`);
    const embed = this.getAttribute('embed');
    if (embed != null && !EMBEDS.includes(embed)) throw new Error(`embed must be map or player, got "${embed}"`);
    const request = { mode, seed: intAttr(this, 'seed') ?? 1, trace: true, ...vehicleOf(this) };
    const samples = intAttr(this, 'samples');
    if (samples !== undefined) request.samples = samples;
    const stepText = this.getAttribute('step');
    if (stepText != null && stepText !== '') {
      const step = Number(stepText);
      if (!(step > 0)) throw new Error(`step must be a length > 0 in metres, got "${stepText}"`);
      request.step = step;
    }
    return request;
  }

  async loadMap() {
    const url = mapUrl(this.getAttribute('map'));
    if (this.mapKey === url.href) return;
    const res = await fetch(url);
    if (!res.ok) throw new Error(`could not load the map ${url.pathname.split('/').pop()} (HTTP ${res.status})`);
    const map = await res.json();
    this.image = await loadImage(backgroundUrl(map, new URL('.', url).href));
    this.map = map;
    this.mapKey = url.href;
    this.viewKey = null;
    this.fit();
  }

  async plan() {
    const generation = ++this.generation;
    try {
      const request = this.request();
      await this.loadMap();
      if (generation !== this.generation) return;
      this.status('Planning…');
      const flight = { speed: request.speed, max_turn_rate: request.max_turn_rate, model: 'eq10' };
      const reply = await planShared(this.map, request, flight);
      if (generation !== this.generation) return;
      this.show(reply, request, flight);
    } catch (e) {
      if (generation !== this.generation) return;
      this.timeline.clear();
      this.status(e.message, true);
      this.dispatchEvent(new CustomEvent('bppt-error', { bubbles: true, composed: true, detail: { message: e.message } }));
    }
  }

  show(reply, request, flightParams) {
    const result = reply.result;
    const flight = result.status === 'found' && reply.trajectory
      ? trajectoryFlight(reply.trajectory, flightParams.speed, flightParams.max_turn_rate)
      : null;
    this.run = { result, request };
    this.renderer.setTrace(result.trace || null, request.step ?? 5);
    const stages = result.status.startsWith('invalid') ? [] : buildStages(result, request, flight);
    this.timeline.load(stages, false);
    if (stages.length && !this.hasAttribute('autoplay')) this.timeline.seek(stages.length - 1);
    else if (stages.length) this.timeline.play();
    const s = result.stats;
    const time = s.flight_time_s != null ? `, ${s.flight_time_s.toFixed(1)} s at up to ${request.speed} m/s` : '';
    this.status(result.status === 'found'
      ? `Found: ${s.length.toFixed(1)} m${time}${s.flyable ? ', flyable' : ''} (${s.plan_ms.toFixed(0)} ms)`
      : `${result.status.replace('_', ' ')}: ${result.reason ?? ''}`, result.status !== 'found');
    const detail = {
      status: result.status, reason: result.reason ?? null, stats: result.stats, spline: result.spline,
      profile: result.profile ?? null, map: this.map, request,
    };
    this.dispatchEvent(new CustomEvent('bppt-plan', { bubbles: true, composed: true, detail }));
  }

  status(text, bad = false) {
    const el = this.$('.status');
    el.textContent = text;
    el.title = text;
    el.classList.toggle('bad', bad);
  }

  /** Sizes the canvas to the element's width, at most MAX_ASPECT of it and MAX_VIEWPORT of
   *  the window tall. */
  fit() {
    if (!this.map) return;
    const avail = Math.max(120, this.clientWidth);
    const maxHeight = Math.min(avail * MAX_ASPECT, window.innerHeight * MAX_VIEWPORT);
    const width = Math.floor(fitWidth(this.map.width, this.map.height, avail, maxHeight));
    const key = `${width}|${this.mapKey}|${window.devicePixelRatio}`;
    if (key === this.viewKey) return;
    this.viewKey = key;
    this.$('canvas').style.width = `${width}px`;
    this.renderer.image = this.image;
    this.renderer.resize(this.map, width);
    this.drawFrame(this.timeline.current(), this.timeline.progress);
  }

  drawFrame(stage, progress) {
    if (!this.map || !this.renderer.view) return;
    this.renderer.draw(stage ? stage.scene(progress) : null, null, 1);
    this.$('.caption').innerHTML = stage?.caption ?? '';
  }

  updateControls(t) {
    this.$('.play').textContent = t.playing ? 'Pause' : 'Play';
    this.$('.play').disabled = !t.stages.length;
    this.$('.step').disabled = !t.stages.length || t.index >= t.stages.length - 1;
  }
}

if (!customElements.get('bppt-planner')) customElements.define('bppt-planner', BpptPlanner);
