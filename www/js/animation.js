//! The animation timeline: a plan's trace cut into stages named after the paper's steps, and
//! the clock that plays, pauses and steps through them.

import { method } from './methods.js';
import { speedText } from './words.js';
import { speedAtTime } from './profile.js';

/** Length of a stage at speed 1, milliseconds. */
export const STAGE_MS = { samples: 1800, classify: 900, subareas: 1000, roadmap: 1200, grow: 3200, chain: 1400, shortcut: 900, fit: 900, check: 700, remove: 800, final: 1100, flight: 7000 };
/** The step chips of the timeline, in order (`id` matches a stage's `step`). */
export const STEP_CHIPS = [
  { id: '3', label: 'Step 3', hint: 'random positions' },
  { id: '4', label: 'Step 4', hint: 'free positions' },
  { id: '5', label: 'Step 5', hint: 'chain' },
  { id: '6', label: 'Step 6', hint: 'fit B-spline' },
  { id: '7', label: 'Step 7', hint: 'check at Δ' },
  { id: '8', label: 'Step 8', hint: 'remove points' },
  { id: '9', label: 'Step 9', hint: 'clear curve' },
  { id: 'fly', label: 'Flight', hint: 'UAV' },
];
/** Most fits animated one by one; beyond it the middle fits are skipped (the caption says so). */
export const MAX_ANIMATED_FITS = 40;

const plural = (n, one, many = one + 's') => `${n.toLocaleString('en')} ${n === 1 ? one : many}`;
const fmt = (v, d = 1) => Number(v).toFixed(d);

/** The stages of a plan `result` (with `trace`), for `request` and the prepared `flight`. */
export function buildStages(result, request, flight) {
  const t = result.trace;
  if (!t) return [];
  const n = t.samples.length / 2;
  const free = result.stats.free_samples;
  const M = request.subarea_samples || 0;
  const certified = request.mode === 'certified';
  const baseline = method(request.mode).baseline;
  const stages = [];
  const add = (step, kind, caption, scene) => stages.push({ step, kind, caption, scene, ms: STAGE_MS[kind] });
  const samples = (count, classified, alpha = 1) => ({ count, classified, alpha });
  const background = { samples: samples(n, true, 0.35), subareas: t.subareas.length ? t.subareas : null, subareasAlpha: 0.35 };
  const quiet = { samples: samples(n, true, 0.35) };
  if (baseline === 'tree') {
    addTreeStages(add, t, result, request, samples);
    addFinalStages(add, t, result, request, quiet, flight);
    return stages;
  }

  const draws = certified || baseline || !(request.readings || {}).distinct ? '' : ', no grid point twice (the distinct reading, ours)';
  add('3', 'samples', `<strong>Step 3</strong> · ${plural(n, 'random position')} drawn on the Δ = ${fmt(request.step, 2)} m grid over the area${M ? `, ${M} more in each sub-area` : ''}${draws}.`,
    (p) => ({ samples: samples(Math.ceil(p * n), false), subareas: t.subareas.length && p > 0.5 ? t.subareas : null }));
  add('4', 'classify', `<strong>Step 4</strong> · ${plural(free, 'free position')} kept (blue), ${plural(n - free, 'position')} inside buildings rejected (red).`,
    () => ({ samples: samples(n, true), subareas: t.subareas.length ? t.subareas : null, subareasAlpha: 0.6 }));
  if (t.subareas.length) {
    add('4', 'subareas', `<strong>§4, sub-areas</strong> · ${plural(t.subareas.length / 4, 'sub-area')} around the buildings that block the straight line, ${M} extra positions each (Fig. 13).`,
      () => ({ samples: samples(n, true), subareas: t.subareas }));
  }
  if (certified) addRoadmapStages(add, t, result, background);
  else if (baseline === 'roadmap') addPrmStages(add, t, result, background);
  else {
    const r = request.readings || {};
    const pool = r.progress ? 'unused positions closer to the goal than the last (the progress reading, ours)' : 'unused positions (as printed: the chain may step away from the goal)';
    const crit = request.criterion === 'closer_of_two' ? `eq. (4): of the two nearest ${pool}, the one closer to the goal` : `eq. (3): the nearest of the ${pool}`;
    add('5', 'chain', `<strong>Step 5</strong> · a chain of ${plural(t.chain.length / 2 - 2, 'position')} from start to goal, each chosen by ${crit}.`,
      (p) => ({ ...background, chain: { points: t.chain, progress: p } }));
  }
  if (!baseline) addFitStages(add, t, result, request, quiet, certified);
  addFinalStages(add, t, result, request, quiet, flight);
  return stages;
}

function addRoadmapStages(add, t, result, background) {
  add('5', 'roadmap', `<strong>Certified, Step 5 replaced</strong> · a roadmap over the free positions: ${plural(result.stats.roadmap_edges, 'edge')} tested by lazy A*.`,
    (p) => ({ ...background, roadmap: Math.min(1, p * 2) }));
  add('5', 'chain', `<strong>Certified</strong> · the shortest roadmap path from start to goal (${plural(t.chain.length / 2, 'point')}).`,
    (p) => ({ ...background, roadmap: 0.5, chain: { points: t.chain, progress: p } }));
  if (t.shortcut.length) {
    add('5', 'shortcut', `<strong>Certified</strong> · the path shortened where a straight segment is clear (${plural(t.shortcut.length / 2, 'point')} left).`,
      (p) => ({ ...background, chain: { points: t.chain, alpha: 0.3 }, shortcut: { points: t.shortcut, progress: p } }));
  }
}

/** PRM (eq. (1)): the roadmap's clear edges appear in build order, then the shortest path. */
function addPrmStages(add, t, result, background) {
  const edges = t.roadmap_edges.length / 4;
  add('5', 'grow', `<strong>PRM, eq. (1)</strong> · each free position joined to every other within maxdistance whose straight line is clear: ${plural(edges, 'edge')} of ${plural(result.stats.roadmap_edges, 'pair')} tested.`,
    (p) => ({ ...background, edges: { count: Math.ceil(p * edges) } }));
  if (result.status === 'found') {
    add('5', 'chain', `<strong>PRM query</strong> · the shortest path through the roadmap (Dijkstra): ${plural(t.chain.length / 2, 'point')}, a polyline.`,
      (p) => ({ ...background, edges: { count: edges }, chain: { points: t.chain, progress: p } }));
  }
}

/** RRT and RRT-Connect (eq. (2)): the tree grows branch by branch, then the path through it. */
function addTreeStages(add, t, result, request, samples) {
  const n = t.samples.length / 2;
  const edges = t.roadmap_edges.length / 4;
  const two = request.mode === 'rrt_connect';
  const what = two ? 'Two trees, from the start and from the goal,' : 'A tree from the start';
  add('5', 'grow', `<strong>${two ? 'RRT-Connect' : 'RRT'}, eq. (2)</strong> · ${what} grow toward ${plural(n, 'random position')} on the Δ grid, by steps of at most ε = Δ = ${fmt(request.step, 2)} m: ${plural(edges, 'branch', 'branches')}.`,
    (p) => ({ samples: samples(Math.ceil(p * n), true, 0.25), edges: { count: Math.ceil(p * edges) } }));
  if (result.status === 'found') {
    add('5', 'chain', `<strong>${two ? 'RRT-Connect' : 'RRT'}</strong> · the path through the tree${two ? 's' : ''}, start to goal: ${plural(t.chain.length / 2, 'point')}, a jagged polyline.`,
      (p) => ({ samples: samples(n, true, 0.2), edges: { count: edges }, chain: { points: t.chain, progress: p } }));
  }
}

function fitIndices(count) {
  if (count <= MAX_ANIMATED_FITS) return [...Array(count).keys()];
  const half = MAX_ANIMATED_FITS / 2;
  return [...Array(half).keys(), ...Array.from({ length: half }, (_, i) => count - half + i)];
}

function addFitStages(add, t, result, request, background, certified) {
  const fits = t.fits;
  const indices = fitIndices(fits.length);
  const degreeName = { 1: 'linear', 2: 'quadratic', 3: 'cubic' }[request.degree] || `degree-${request.degree}`;
  const under = certified && t.shortcut.length ? { shortcut: { points: t.shortcut, alpha: 0.35 } } : { chain: { points: t.chain, alpha: 0.25 } };
  indices.forEach((i, k) => {
    const f = fits[i];
    const skipped = k > 0 && indices[k - 1] !== i - 1 ? ` (fits ${indices[k - 1] + 2} to ${i} not shown)` : '';
    const label = `fit ${i + 1} of ${fits.length}${skipped}`;
    const removed = new Set(f.removed);
    const base = { ...background, ...under, samples: { ...background.samples, alpha: 0.2 } };
    const fitScene = (extra) => (p) => ({ ...base, fit: { controlPoints: f.control_points, curve: f.curve, curveProgress: extra.grow ? p : 1, hits: f.hits, removed, ...extra } });
    add('6', 'fit', `<strong>Step 6</strong> · ${label}: a clamped uniform ${degreeName} B-spline on ${plural(f.control_points.length / 2, 'control point')}.`, fitScene({ grow: true }));
    const nh = f.hits.length / 2;
    if (certified) {
      if (nh) add('7', 'check', `<strong>Certified check</strong> · ${label}: ${plural(nh, 'corner')} where the curve would leave free space are tightened.`, fitScene({ showHits: true }));
      return;
    }
    const checkText = nh
      ? `${plural(nh, 'check point')} at spacing Δ ${nh === 1 ? 'lies' : 'lie'} inside a building (red diamonds).`
      : 'every check point at spacing Δ is clear.';
    const dense = (request.readings || {}).dense_check ? ' (with the dense-check reading, ours: each span also at points ≤ Δ apart by its speed bound)' : '';
    add('7', 'check', `<strong>Step 7</strong> · ${label}: ${checkText}${dense}`, fitScene({ showHits: true }));
    if (f.removed.length) {
      add('8', 'remove', `<strong>Step 8</strong> · ${label}: ${plural(f.removed.length, 'control point')} carrying a colliding point removed (circled); refit.`, fitScene({ showHits: true, showRemoved: true }));
    }
  });
}

/** Not flyable at the request's speed: the slower curve it returned, its tight place ringed. */
function addTightStage(add, t, result, request, background) {
  const s = result.stats;
  if (result.status !== 'not_flyable' || t.curve.length < 4) return;
  const slower = s.flyable_speed > 0 ? `the curve drawn flies at up to ${speedText(s.flyable_speed)} m/s` : 'no slower speed helps';
  const tight = s.tight_at ? { at: s.tight_at, label: `too tight at ${fmt(request.speed)} m/s` } : null;
  add('9', 'final', `<strong>Not flyable</strong> · at ${fmt(request.speed)} m/s and ${fmt(request.max_turn_rate, 2)} rad/s the UAV cannot turn tightly enough near the ring; ${slower}.`,
    () => ({ ...background, samples: { ...background.samples, alpha: 0.2 }, curve: { points: t.curve, progress: 1 }, tight }));
}

function addFinalStages(add, t, result, request, background, flight) {
  const s = result.stats;
  addTightStage(add, t, result, request, background);
  if (result.status !== 'found' || t.curve.length < 4) return;
  const clear = s.continuous_clear
    ? 'clear everywhere, not only at the check points'
    : `<span class="bad-text">clear at the check points but it cuts a building between them (red ring)</span>`;
  const crash = crashPoint(flight);
  add('9', 'final', `<strong>Step 9</strong> · the curve: ${fmt(s.length)} m long, ${plural(s.check_points, 'check point')} clear; ${clear}.`,
    (p) => ({ ...background, samples: { ...background.samples, alpha: 0.2 }, curve: { points: t.curve, progress: 1 }, cornerCut: s.corner_cut_at ?? null, crash }));
  if (flight) {
    const pace = flight.followsProfile ? `along the planned speed (up to ${fmt(flight.speed)} m/s, slower where it turns tight)` : `at ${fmt(flight.speed)} m/s`;
    const what = flight.kind === 'trajectory'
      ? `the eq. (${(flight.model || 'eq10').slice(2)}) trajectory ${pace}${flight.model === 'eq8' ? ' (the autopilot brings speed and height to their commands, plotted beside)' : ''}, turn rate limited to ${fmt(flight.maxTurnRate, 2)} rad/s; largest cross-track error ${fmt(flight.maxCrossTrack, 2)} m`
      : `curve at constant speed ${fmt(flight.speed)} m/s, heading along the tangent (UAV dynamics not simulated)`;
    const hit = crash ? `; <span class="bad-text">the flown track (blue, dashed) hits a building at t = ${fmt(crash.t)} s (red cross)</span>` : '';
    add('fly', 'flight', `<strong>Flight</strong> · ${what}${hit}.`,
      (p) => {
        const st = flight.at(p);
        const v = flight.followsProfile ? speedAtTime(result.profile, st.t) : flight.speed;
        const label = `t = ${fmt(st.t)} s of ${fmt(flight.duration)} s · ${fmt(v)} m/s`;
        return { samples: { ...background.samples, alpha: 0.12 }, curve: { points: t.curve, width: 3 }, cornerCut: s.corner_cut_at ?? null, trail: flight.trail(p), uav: st, clock: st.t, clockLabel: label, crash };
      });
  }
}

/** Where and when a simulated flight hits a building, or null. */
function crashPoint(flight) {
  if (!flight || flight.collisionFree !== false || !Number.isFinite(flight.collisionAt)) return null;
  const at = flight.at(flight.collisionAt / flight.duration);
  return { x: at.x, y: at.y, t: flight.collisionAt };
}

/**
 * Plays `stages`: `onFrame(stage, index, progress)` is called on every frame while playing
 * and on every seek. Stepping pauses and shows the stage complete.
 */
export class Timeline {
  constructor(onFrame, onState) {
    this.onFrame = onFrame;
    this.onState = onState;
    this.stages = [];
    this.index = 0;
    this.progress = 0;
    this.playing = false;
    this.speed = 1;
    this.last = 0;
    this.raf = 0;
  }

  load(stages, autoplay) {
    this.pause();
    this.stages = stages;
    this.index = 0;
    this.progress = stages.length ? 0 : 1;
    this.emit();
    if (autoplay && stages.length) this.play();
  }

  clear() {
    this.load([], false);
  }

  current() {
    return this.stages[this.index] || null;
  }

  emit() {
    this.onFrame(this.current(), this.index, this.progress);
    this.onState(this);
  }

  play() {
    if (!this.stages.length) return;
    // At the end, Play plays the last stage again when it is a film (the flight), else all of it.
    if (this.index === this.stages.length - 1 && this.progress >= 1) {
      if (this.current().kind !== 'flight') this.index = 0;
      this.progress = 0;
    }
    this.playing = true;
    this.last = performance.now();
    this.onState(this);
    this.raf = requestAnimationFrame((now) => this.tick(now));
  }

  pause() {
    this.playing = false;
    cancelAnimationFrame(this.raf);
    this.onState(this);
  }

  toggle() {
    if (this.playing) this.pause(); else this.play();
  }

  tick(now) {
    if (!this.playing) return;
    const dt = Math.min(100, now - this.last) * this.speed;
    this.last = now;
    const stage = this.current();
    this.progress += dt / stage.ms;
    if (this.progress >= 1) {
      if (this.index < this.stages.length - 1) { this.index += 1; this.progress = 0; }
      else { this.progress = 1; this.playing = false; }
    }
    this.emit();
    if (this.playing) this.raf = requestAnimationFrame((t) => this.tick(t));
  }

  seek(index, progress = 1) {
    if (!this.stages.length) return;
    this.pause();
    this.index = Math.max(0, Math.min(this.stages.length - 1, index));
    this.progress = progress;
    this.emit();
  }

  next() {
    if (this.progress < 1 && !this.playing) this.seek(this.index, 1);
    else this.seek(this.index + 1);
  }

  prev() {
    this.seek(this.index - 1);
  }
}
