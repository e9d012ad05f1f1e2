//! The result panel: status in words, the numbers of the run, warnings and errors a person can
//! act on, and the plots.

import { linePlot, denoise } from './plots.js';
import { slowText } from './profile.js';
import { humanize, speedText } from './words.js';

/** Parameters at which the curvature is evaluated for the plot. */
export const CURVATURE_PLOT_SAMPLES = 400;
/** Curvatures below this (1/m) are rounding noise. */
const CURVATURE_NOISE = 1e-9;

const fmt = (v, d) => (Number.isFinite(v) ? Number(v).toFixed(d) : '–');
const xy = (p) => `(${fmt(p[0], 1)}, ${fmt(p[1], 1)})`;
const esc = (s) => String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);

function setStatus(text, kind) {
  const el = document.getElementById('status');
  el.textContent = text;
  el.className = `status status-${kind}`;
}

function setMessage(html, kind = 'bad') {
  const el = document.getElementById('message');
  el.hidden = !html;
  el.className = `message ${kind === 'warn' ? 'warn' : ''}`;
  el.innerHTML = html || '';
}

const dl = (rows) => `<dl class="stats">${rows.map(([k, v]) => `<dt>${k}</dt><dd>${v}</dd>`).join('')}</dl>`;

/** The result's numbers: `rows` in a student's words, `inner` (the implementation's) behind a
 *  toggle that stays open or closed from one plan to the next. */
function setStats(rows, inner = []) {
  const box = document.getElementById('stats');
  const open = box.querySelector('details')?.open ?? false;
  box.innerHTML = rows.length ? `${dl(rows)}${inner.length ? `<details class="stats-more"${open ? ' open' : ''}><summary>The program's own numbers</summary>${dl(inner)}</details>` : ''}` : '';
}

function hidePlots() {
  for (const id of ['plot-vprof-fig', 'plot-curv-fig', 'plot-turn-fig', 'plot-heading-fig', 'plot-speed-fig', 'plot-alt-fig']) document.getElementById(id).hidden = true;
}

/** The speed the "fly at" button sets: the highest flyable speed rounded down, so it stays
 *  flyable (to 0.1 m/s, or 0.01 m/s below 1 m/s). */
export function flyAtSpeed(v) {
  const scale = v >= 1 ? 10 : 100;
  return Math.max(1 / scale, Math.floor(v * scale) / scale);
}

/** Names of the flight models in the result panel. */
const MODEL_NAMES = { eq8: 'eq. (8)', eq9: 'eq. (9)', eq10: 'eq. (10)' };

export function showIdle(text = 'Not planned yet') {
  setStatus(text, 'idle');
  setMessage('');
  setStats([]);
  hidePlots();
}

export function showBusy(request) {
  setStatus(`Planning with L = ${Number(request.samples).toLocaleString('en')}…`, 'busy');
  setMessage('');
}

/** A failure to run at all (bad map, worker crash): the core's message in a sentence. */
export function showError(message) {
  setStatus('Could not plan', 'bad');
  delete document.getElementById('status').dataset.status;
  setMessage(`<p>${esc(message)}</p>`);
  setStats([]);
  hidePlots();
}

const NO_PATH_ADVICE = [
  'more positions <var>L</var> (double it)',
  'sub-area positions <var>M</var> (e.g. 20) to sample around the buildings in the way',
  'another seed (the “New seed” button)',
  'the certified mode, which searches a roadmap instead of a greedy chain',
];

/** The core's reason as a sentence. */
function sentence(text) {
  const t = String(text).trim();
  return t ? `${t.charAt(0).toUpperCase()}${t.slice(1)}${/[.!?]$/.test(t) ? '' : '.'}` : '';
}

/** What to do when the certified mode finds no path: it searched every corner, so none exists. */
const WALLED_ADVICE = [
  'open a gap in the walls between them: drag a building aside, or select it and delete it',
  'move the start (S) or the goal (G) into the open area of the other',
];

function failureMessage(result, map, request) {
  const reason = result.reason ? `<p>${esc(sentence(humanize(result.reason, map)))}</p>` : '';
  if (result.status === 'invalid_start') {
    return `<p><strong>The start lies inside an obstacle.</strong> Drag the green S marker onto open ground, or move or delete the building under it.</p>${reason}`;
  }
  if (result.status === 'invalid_goal') {
    return `<p><strong>The goal lies inside an obstacle.</strong> Drag the pink G marker onto open ground, or move or delete the building under it.</p>${reason}`;
  }
  if (request?.mode === 'certified') {
    return `<p><strong>No path exists: the goal is walled off from the start.</strong></p>${reason}<p>More positions or another seed will not help here. To plan:</p><ul>${WALLED_ADVICE.map((a) => `<li>${a}</li>`).join('')}</ul>`;
  }
  return `<p><strong>No path found with these settings.</strong></p>${reason}<p>Things to try, one at a time:</p><ul>${NO_PATH_ADVICE.map((a) => `<li>${a}</li>`).join('')}</ul>`;
}

const STATUS_TEXT = { found: 'Path found', no_path: 'No path found', invalid_start: 'Start inside an obstacle', invalid_goal: 'Goal inside an obstacle', not_flyable: 'Not flyable' };

/** Too tight for the UAV: where, how tight, the highest flyable speed and a button to fly it. */
function notFlyableMessage(result, request, map) {
  const s = result.stats;
  const head = `<p><strong>Not flyable at ${fmt(request.speed, 1)} m/s with a turn rate of ${fmt(request.max_turn_rate, 2)} rad/s</strong>${s.tight_at ? `: too tight near ${xy(s.tight_at)} (ringed on the map)` : ''}.</p>`;
  const reason = result.reason ? `<p>${esc(sentence(humanize(result.reason, map)))}</p>` : '';
  if (!(s.flyable_speed > 0)) return `${head}${reason}<p>No slower speed helps here: move the start or the goal into the open, or raise the turn rate.</p>`;
  const v = flyAtSpeed(s.flyable_speed);
  return `${head}${reason}<p>The curve drawn is the one it can fly, at up to ${speedText(s.flyable_speed)} m/s. <button type="button" id="btn-fly-at" data-speed="${v}">Fly at ${v} m/s</button></p>`;
}

/** A found path that is not simply good: it cuts a building, its flight could not be simulated,
 *  or the UAV flies it wide or into a building. Such a result is never shown plain green. */
export function flaw(result, flight, flyError) {
  if (result.status !== 'found') return null;
  if (!result.stats.continuous_clear) return 'cuts a building';
  if (flyError) return 'flight not simulated';
  if (flight?.kind === 'trajectory' && !flight.collisionFree) return 'the flight hits a building';
  if (flight?.kind === 'trajectory' && !flight.feasible) {
    return flight.maxCrossTrack >= 0.05 ? `flown up to ${fmt(flight.maxCrossTrack, 1)} m wide` : `turns too tight at ${fmt(flight.speed, 1)} m/s`;
  }
  return null;
}

const count = (n) => Number(n ?? 0).toLocaleString('en');

/** The rows a student reads: what was drawn, what the path is, whether it can be flown. */
function plainRows(s, request, flight, found, tight, profile) {
  const rows = [
    ['Random positions drawn', count(s.samples)],
    ['… of them in free space', count(s.free_samples)],
    ['… used by the path', count(s.positions_used)],
  ];
  if (request.mode === 'certified') {
    const radius = s.curvature_bound > 0 ? fmt(1 / s.curvature_bound, 1) : '–';
    // A vehicle that may slow (any but the constant-speed one) flies a tighter corner slower.
    const slows = request.min_speed < request.speed;
    rows.push(['Tightest turn allowed', slows ? `radius ≥ ${radius} m at cruise; tighter ones slower` : `turn radius ≥ ${radius} m (speed ÷ turn rate)`],
      [slows ? 'Flyable by this vehicle' : 'Flyable at this speed', s.flyable ? 'yes' : '<span class="bad-text">no</span>']);
  }
  if (tight) {
    if (s.tight_at) rows.push(['Too tight near', xy(s.tight_at)]);
    rows.push(['Highest flyable speed', s.flyable_speed > 0 ? `<span data-stat="flyable-speed">${speedText(s.flyable_speed)}</span> m/s` : 'none']);
    if (s.length > 0) rows.push(['Length of the slower curve', `${fmt(s.length, 1)} m`]);
  }
  if (found) {
    rows.push(['Length', `${fmt(s.length, 1)} m`],
      ['Tightest turn of the path', s.max_curvature > 0 ? `radius ${fmt(1 / s.max_curvature, 1)} m` : 'none: a straight line'],
      ['Check points, every Δ', `${count(s.check_points)}, all clear`],
      ['Clear between check points', s.continuous_clear ? 'yes' : `<span class="bad-text">no, cuts a building${s.corner_cut_at ? ` near ${xy(s.corner_cut_at)}` : ''}</span>`]);
    if (profile) {
      rows.push(['Planned flight time', `<span data-stat="flight-time">${fmt(s.flight_time_s, 1)}</span> s at up to ${fmt(profile.limits.max_speed, 1)} m/s`],
        ['Where it slows', slowText(profile)]);
    }
    if (flight) rows.push(['Flown in', `${fmt(flight.duration, 1)} s ${flight.followsProfile ? 'along the planned speed' : `at ${fmt(flight.speed, 1)} m/s`}${flight.model ? `, ${MODEL_NAMES[flight.model] || flight.model}` : ''}`]);
    if (flight?.kind === 'trajectory') {
      rows.push(['Flown clear of buildings', flight.collisionFree ? 'yes' : `<span class="bad-text">no, at t = ${fmt(flight.collisionAt, 1)} s</span>`],
        ['Curve flyable at this speed', flight.feasible ? 'yes' : `<span class="bad-text">no, ${flight.tightSections} tight section${flight.tightSections === 1 ? '' : 's'}</span>`],
        ['Farthest the UAV strays', `${fmt(flight.maxCrossTrack, 2)} m from the curve`]);
      const sh = flight.speedHeight?.();
      if (sh) {
        const n = sh.ts.length - 1;
        const commanded = flight.followsProfile ? `commanded: the planned speed, up to ${fmt(sh.speed, 1)}` : `commanded ${fmt(sh.speed, 1)}`;
        rows.push(['Speed start → end', `${fmt(sh.vs[0], 2)} → ${fmt(sh.vs[n], 2)} m/s (${commanded})`],
          ['Height start → end', `${fmt(sh.hs[0], 1)} → ${fmt(sh.hs[n], 2)} m (commanded ${fmt(sh.altitude, 1)})`]);
      }
    }
  }
  rows.push(['Plan time', `${fmt(s.plan_ms, 1)} ms`]);
  return rows;
}

/** The implementation's own numbers, behind a toggle: for whoever reads the code. */
function implementationRows(result, request, flight, found) {
  const s = result.stats;
  const rows = [
    ['Status', `<span data-stat="status">${esc(result.status)}</span>`],
    ['Fit rounds (iterations)', count(s.iterations)],
    ['Control points removed', count(s.removed)],
  ];
  if (request.mode === 'certified') {
    rows.push(['Roadmap positions', count(s.roadmap_nodes)], ['Roadmap edges tested', count(s.roadmap_edges)],
      ['Densification rounds', s.densify_rounds ?? 0], ['Sharp corners', s.sharp_corners], ['Margin asked of the search', `${fmt(s.margin_used, 2)} m`],
      ['Heading search', s.heading_expansions > 0 ? `${count(s.heading_expansions)} poses (the roadmap's corners could not be turned)` : 'not needed'],
      ['Curvature bound u / v', `${fmt(s.curvature_bound, 4)} 1/m`]);
  }
  if (found) rows.push(['Max curvature', `${fmt(s.max_curvature, 4)} 1/m`]);
  // The least distance the curve keeps from a building, proven (never above the truth).
  if (found && Number.isFinite(s.clearance_kept)) rows.push(['Clearance kept', `${fmt(s.clearance_kept, 2)} m from the nearest building`]);
  if (flight?.kind === 'trajectory') rows.push(['Turn rate used / limit', `${fmt(flight.maxTurnRateUsed, 2)} / ${fmt(flight.turnRateLimit, 2)} rad/s`]);
  return rows;
}

/** Shows a plan's result; `extra` carries the flight, the fly error and the request. */
export function showResult(result, { request, flight, flyError, map }) {
  const s = result.stats;
  const found = result.status === 'found';
  const cut = found && !s.continuous_clear;
  const tight = result.status === 'not_flyable';
  const flawed = flaw(result, flight, flyError);
  const statusText = `${STATUS_TEXT[result.status] || result.status}${found ? ` · ${fmt(s.length, 1)} m` : ''}${flawed ? ` · ${flawed}` : ''}${tight ? ` at ${fmt(request.speed, 1)} m/s` : ''}`;
  setStatus(statusText, found && !flawed ? 'found' : tight || (found && !cut) ? 'warn' : 'bad');
  document.getElementById('status').dataset.status = result.status;
  if (tight) setMessage(notFlyableMessage(result, request, map), 'warn');
  else if (!found) setMessage(failureMessage(result, map, request));
  else if (cut) {
    const at = s.corner_cut_at ? ` near ${xy(s.corner_cut_at)}` : '';
    setMessage(`<p><strong>This curve cuts a building</strong>${at}, between two check points (the red ring on the map). A UAV flying it would hit the building.</p><p>The paper's Step 7 checks only points Δ apart. Try a smaller Δ, or the flyable mode, which proves the whole curve clear. The path exports are held back until you confirm.</p>`);
  } else if (flyError) setMessage(`<p>The flight could not be simulated: ${esc(flyError)}. The animation shows the curve at constant speed instead.</p>`, 'warn');
  else if (flight?.kind === 'trajectory' && (!flight.feasible || !flight.collisionFree)) setMessage(flightMessage(flight, s.max_curvature), 'warn');
  else setMessage('');
  setStats(plainRows(s, request, flight, found, tight, found ? result.profile : null), implementationRows(result, request, flight, found));
  hidePlots();
}

/** The fastest speed at which a curve of curvature `kappa` is flyable with turn-rate limit `u`
 *  (`κ v <= u`), for the advice when the flight is too fast. */
function flyableSpeed(kappa, u) {
  return kappa > 0 && u > 0 ? u / kappa : Infinity;
}

/** Below this a speed is no advice to give (m/s): the curve turns almost in place. */
const PRACTICAL_SPEED = 0.5;

/** Why the eq. (10) flight is not the curve, and what to try. */
function flightMessage(f, planKappa) {
  // The larger of the planner's and the timing law's sampled peaks, and a 5 % allowance.
  const kappa = Math.max(planKappa || 0, f.curveMaxCurvature || 0);
  const v = 0.95 * flyableSpeed(kappa, f.turnRateLimit);
  const parts = [];
  if (!f.feasible) {
    parts.push(`<p><strong>The curve is too tight for the UAV at ${fmt(f.speed, 1)} m/s:</strong> it needs up to ${fmt(f.curveMaxCurvature * f.speed, 2)} rad/s of turn rate in ${f.tightSections} place${f.tightSections === 1 ? '' : 's'}, the limit is ${fmt(f.turnRateLimit, 2)} rad/s, so it flies wide (up to ${fmt(f.maxCrossTrack, 1)} m off the curve).</p>`);
  }
  if (!f.collisionFree) parts.push(`<p><strong>The flown trajectory hits a building</strong> at t = ${fmt(f.collisionAt, 1)} s, although the curve itself is clear.</p>`);
  if (v >= PRACTICAL_SPEED) {
    parts.push(`<p>Try a speed of at most ${fmt(v, 1)} m/s, a higher turn-rate limit, or a degree-5 curve or the certified mode with a larger margin for gentler turns.</p>`);
  } else {
    // A chain that doubles back (the paper's Step 5 as printed may) turns almost in place:
    // a speed that flies it is no advice.
    parts.push(`<p>Its tightest turn has a radius of ${Number((1 / kappa).toPrecision(2))} m: only ${Number(v.toPrecision(2))} m/s or less would fly it, which is no speed to fly a city at. The path doubles back there; try another seed, eq. (4) with a degree-5 or 7 curve, or the certified mode.</p>`);
  }
  return parts.join('');
}

/** Curvature along the path (by arc length) from the core's `evalCurve`; returns the plot's data. */
export function curvatureSeries(wasm, spline) {
  const k = spline.degree;
  const lo = spline.knots[k], hi = spline.knots[spline.knots.length - k - 1];
  const ts = new Float64Array(CURVATURE_PLOT_SAMPLES);
  for (let i = 0; i < ts.length; i++) ts[i] = lo + ((hi - lo) * i) / (ts.length - 1);
  const out = wasm.evalCurve(spline, ts);
  const s = new Float64Array(ts.length);
  for (let i = 1; i < ts.length; i++) {
    s[i] = s[i - 1] + Math.hypot(out.points[2 * i] - out.points[2 * i - 2], out.points[2 * i + 1] - out.points[2 * i - 1]);
  }
  // Rounding noise on straight pieces (|κ| ~ 1e-19) is zero, not a scale for the plot.
  return { s, kappa: out.curvature.map((k) => (Math.abs(k) < CURVATURE_NOISE ? 0 : Math.abs(k))) };
}

/** Draws the plots; `marker` (metres along the path, seconds of flight) follows the UAV. */
export function drawPlots(series, marker = null) {
  if (series.profile) {
    const p = series.profile;
    const end = p.s[p.s.length - 1];
    const flat = (v) => ({ xs: [0, end], ys: [v, v], dash: [5, 3] });
    // What each tight corner allows, a dotted step over it (NaN breaks the line between them).
    const caps = { xs: [], ys: [], dash: [1.5, 2.5], colour: '#b42318' };
    for (const c of p.slow) caps.xs.push(c.s_start, c.s_end, c.s_end), caps.ys.push(c.speed, c.speed, NaN);
    const overlays = [flat(p.maxSpeed), caps];
    if (p.minSpeed > 0) overlays.push({ ...flat(p.minSpeed), colour: '#b42318' });
    document.getElementById('plot-vprof-min').textContent = p.minSpeed > 0 ? ' and the least speed' : '';
    document.getElementById('plot-vprof-fig').hidden = false;
    linePlot(document.getElementById('plot-vprof'), p.s, p.v, { colour: '#0f7b4f', marker: marker?.s ?? null, overlays });
  }
  if (series.curvature) {
    document.getElementById('plot-curv-fig').hidden = false;
    linePlot(document.getElementById('plot-curv'), series.curvature.s, series.curvature.kappa, { marker: marker?.s ?? null });
  }
  if (series.turn) {
    document.getElementById('plot-heading-fig').hidden = false;
    linePlot(document.getElementById('plot-heading'), series.turn.ts, series.turn.psis, { colour: '#111827', marker: marker?.t ?? null, fill: false });
    document.getElementById('plot-turn-fig').hidden = false;
    // Against the turn-rate limit: on a straight flight ±2e-14 rad/s is rounding, drawn as 0.
    series.turn.usClean ??= denoise(series.turn.us, series.turn.limit);
    linePlot(document.getElementById('plot-turn'), series.turn.ts, series.turn.usClean, { colour: '#1f5fbf', marker: marker?.t ?? null, fill: false });
  }
  if (series.autopilot) {
    const a = series.autopilot;
    document.getElementById('plot-speed-fig').hidden = false;
    linePlot(document.getElementById('plot-speed'), a.ts, a.vs, { colour: '#0f7b4f', marker: marker?.t ?? null, fill: false, fromZero: false, reference: a.followsProfile ? null : a.speed });
    document.getElementById('plot-alt-fig').hidden = false;
    linePlot(document.getElementById('plot-alt'), a.ts, a.hs, { colour: '#7b3fbf', marker: marker?.t ?? null, fill: false, fromZero: false, reference: a.altitude });
  }
}
