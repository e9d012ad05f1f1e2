//! The side view under the map: the plan's height h(s) along its path drawn over the cut of
//! the buildings it passes (each one the path's band meets, its roof over the stretch of s
//! where the path is over or beside it), the vehicle's band, the roof clearance, the flight's
//! marker and a hover readout. The cut is sidecut.js's (from the core's own arc lengths and
//! the plan's height spline, `result.height`).

import { COLOURS } from './palette.js';
import { MARKER_WINDOW, PROJECT_FAR_M, alongPath, buildingsAt, cutHeightAt, isLow, nearestOn, pathPointAt } from './sidecut.js';

// The cut itself (sideCut, heightAt, ...) is sidecut.js's; the page and the tests take both from here.
export * from './sidecut.js';

/** A ceiling above the highest drawn thing by more than this factor is noted, not drawn to. */
export const CEILING_SHOWN_FACTOR = 2.5;
/** Plot padding, CSS pixels: left, right, top, bottom. */
const PAD = [44, 12, 16, 30];

function niceStep(span, count) {
  const raw = span / count;
  const p = 10 ** Math.floor(Math.log10(raw));
  return [1, 2, 5, 10].map((m) => m * p).find((v) => v >= raw);
}

function ticks(max, count) {
  if (!(max > 0)) return [0];
  const st = niceStep(max, count);
  const out = [];
  for (let v = 0; v <= max * 1.0001; v += st) out.push(Number(v.toPrecision(12)));
  return out;
}

const fmt = (v) => (Math.abs(v) >= 100 ? v.toFixed(0) : String(Number(v.toFixed(1))));

/** The page's colour `--name` (css/app.css), or `fallback`. */
function cssColour(name, fallback) {
  const v = getComputedStyle(document.documentElement).getPropertyValue(name).trim();
  return v || fallback;
}

/**
 * The side view's canvas, caption and readout. `set(cut)` takes a new cut (or null: hidden),
 * `draw(marker)` draws it with the flight's marker at arc length `marker` (or none);
 * `onHover(probe)` is told the point of the path pointed at, `{at: [x, y], text}`, or null.
 */
export class SideView {
  constructor({ figure, canvas, caption, readout, onHover = () => {} }) {
    Object.assign(this, { figure, canvas, caption, readout, onHover });
    this.cut = null;
    this.marker = null;
    this.hover = null;
    this.frame = null;
    canvas.addEventListener('pointermove', (e) => this.hoverAt(e));
    // The page's width changes (a phone turned, the window resized): drawn again to fit.
    new ResizeObserver(() => this.paint()).observe(canvas);
    canvas.addEventListener('pointerleave', () => { this.hover = null; this.readout.textContent = this.idleText(); this.onHover(null); this.paint(); });
  }

  /**
   * Takes a new plan's cut and flight two frames later (`compute()` makes the cut, `track`
   * is the flight's, or null): the map's own frame of the new plan is drawn first, and a
   * plan superseded before then is never cut. `data-pending` is set until then.
   */
  update(compute, track) {
    this.pending = { compute, track };
    this.figure.dataset.pending = 'true';
    requestAnimationFrame(() => requestAnimationFrame(() => {
      const p = this.pending;
      if (!p) return;
      this.set(p.compute());
      this.setFlight(p.track);
    }));
  }

  /** Takes the cut of a new plan (null hides the view); `stale` draws it faint. */
  set(cut, stale = false) {
    this.pending = null;
    delete this.figure.dataset.pending;
    this.cut = cut;
    this.marker = null;
    this.flown = null;
    delete this.figure.dataset.marker;
    delete this.figure.dataset.flownGap;
    this.figure.hidden = !cut;
    this.figure.classList.toggle('stale', stale);
    if (!cut) { delete this.figure.dataset.flat; this.hover = null; this.onHover(null); return; }
    const over = cut.buildings.filter((b) => b.overflown);
    const beside = cut.buildings.filter((b) => !b.overflown);
    Object.assign(this.figure.dataset, {
      flat: String(cut.flat), cruise: String(cut.cruise), top: String(cut.top), length: String(cut.length),
      overflown: over.map((b) => b.index).join(','), passed: beside.map((b) => b.index).join(','),
    });
    this.caption.textContent = this.summary(cut, over, beside);
    if (this.hover != null && this.hover <= cut.length) this.readout.textContent = this.readoutAt(this.hover);
    else { this.hover = null; this.readout.textContent = this.idleText(); }
    this.schedule();
  }

  /** Takes the flight's track (`{xy, hs}`: its positions and flown heights), or null: each
   *  position is placed at the arc length of its nearest point of the path, and the flown
   *  height drawn against it; `data-flown-gap` is the most the flown height strays from
   *  `h(s)` there, metres. */
  setFlight(track) {
    this.flown = null;
    delete this.figure.dataset.flownGap;
    if (!this.cut || !track) { this.schedule(); return; }
    const s = alongPath(this.cut, track.xy);
    let gap = 0;
    for (let i = 0; i < s.length; i++) gap = Math.max(gap, Math.abs(track.hs[i] - cutHeightAt(this.cut, s[i])));
    this.flown = { s, h: track.hs };
    this.figure.dataset.flownGap = String(gap);
    this.schedule();
  }

  /** The plan shown is being replaced (or its map was refused): drawn faint until then. */
  markStale() {
    this.figure.classList.add('stale');
  }

  /** The cut in words, for the caption (and a screen reader). */
  summary(cut, over, beside) {
    const n = (k, what) => `${k} ${what}${k === 1 ? '' : 's'}`;
    const lowOnes = beside.filter((b) => isLow(cut, b)).length;
    const walls = beside.length - lowOnes;
    const parts = [];
    if (walls) parts.push(`${walls} ${cut.flat ? 'at least as tall as its altitude or of no known height' : 'not climbed over'}, gone round`);
    if (lowOnes) parts.push(`${lowOnes} lower than the map's flight altitude, flown over`);
    const passes = beside.length ? ` It passes ${n(beside.length, 'building')} within ${fmt(cut.grow + cut.beside)} m of its path: ${parts.join('; ')}.` : '';
    if (cut.flat) return `One altitude, ${fmt(cut.cruise)} m, from start to goal.${passes}`;
    const margin = cut.roofMargin != null ? `, at least ${fmt(cut.roofMargin)} m above ${over.length === 1 ? 'its roof' : 'their roofs'} (proven)` : '';
    return `Climbs from ${fmt(cut.cruise)} m to at most ${fmt(cut.top)} m over ${n(over.length, 'building')}${margin}, within the band ${fmt(cut.floor)}–${fmt(cut.ceiling)} m.${passes}`;
  }

  idleText() {
    return this.cut ? 'Point at the side view to read s, h and the building there.' : '';
  }

  /** The plot's scales for the canvas's CSS size. */
  layout(cssW, cssH) {
    const cut = this.cut;
    let top = Math.max(cut.top, cut.floor);
    for (const b of cut.buildings) if (b.height != null) top = Math.max(top, b.height + (b.overflown ? cut.roofClearance : 0));
    const ceilingShown = Number.isFinite(cut.ceiling) && cut.ceiling <= top * CEILING_SHOWN_FACTOR;
    const yMax = (ceilingShown ? Math.max(cut.ceiling, top) : top) * 1.12 || 10;
    const [pl, pr, pt, pb] = PAD;
    const w = cssW - pl - pr, h = cssH - pt - pb;
    return {
      pl, pt, w, h, yMax, ceilingShown,
      X: (s) => pl + (s / cut.length) * w,
      Y: (v) => pt + h - (Math.min(v, yMax) / yMax) * h,
      S: (px) => ((px - pl) / w) * cut.length,
    };
  }

  /** Draws the view; `marker` is the flight's arc length (null: none) and `uav` the map's
   *  flight marker then (`{x, y, h}`; the marker goes to its nearest point of the path, kept
   *  as `data-marker-xy` beside `data-uav-xy`, so the two are seen to move in step). */
  draw(marker = null, uav = null) {
    // The map's UAV placed at its nearest point of the path near where its schedule has it
    // (`marker`): the two markers show one place even where the flight runs behind or ahead.
    if (marker != null && uav && this.cut && this.cut.s.length > 1) {
      const { s } = this.cut, m = s.length;
      let lo = 0, hi = m - 1;
      while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (s[mid] <= marker) lo = mid; else hi = mid; }
      let near = nearestOn(this.cut, uav.x, uav.y, Math.max(0, lo - MARKER_WINDOW), Math.min(m - 1, lo + MARKER_WINDOW));
      if (near.d > PROJECT_FAR_M) near = nearestOn(this.cut, uav.x, uav.y, 0, m - 1);
      marker = near.at;
    }
    this.marker = marker;
    if (marker == null) delete this.figure.dataset.marker;
    if (uav) this.figure.dataset.uavXy = `${uav.x},${uav.y}`;
    // The UAV's own height then, when its flight carries one: the marker sits at it.
    this.uavH = uav && Number.isFinite(uav.h) ? uav.h : null;
    this.paint();
  }

  /** Asks for one paint at the next frame (a new cut and its flight paint once). */
  schedule() {
    this.dirty = true;
    if (this.queued) return;
    this.queued = true;
    requestAnimationFrame(() => { this.queued = false; this.paint(); });
  }

  /** The cached picture (drawn again only when the cut, the flight or the size changed),
   *  then the markers: a frame of the flight costs a copy and two dots. */
  paint() {
    const cut = this.cut;
    if (!cut || this.figure.hidden) return;
    const c = this.canvas;
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const cssW = c.clientWidth || 600, cssH = c.clientHeight || 180;
    if (c.width !== Math.round(cssW * dpr)) c.width = Math.round(cssW * dpr);
    if (c.height !== Math.round(cssH * dpr)) c.height = Math.round(cssH * dpr);
    const key = `${c.width}x${c.height}`;
    if (this.dirty || this.layerKey !== key) {
      this.layer ??= document.createElement('canvas');
      this.layer.width = c.width;
      this.layer.height = c.height;
      this.renderLayer(cssW, cssH, dpr);
      this.layerKey = key;
      this.dirty = false;
    }
    const ctx = c.getContext('2d');
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, c.width, c.height);
    ctx.drawImage(this.layer, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const L = this.frame;
    if (this.marker != null) this.drawMarker(ctx, L, this.marker, cssColour('--c-uav', COLOURS.uav), true);
    if (this.hover != null) this.drawMarker(ctx, L, this.hover, cssColour('--accent', '#1f5fbf'), false);
  }

  /** Draws the band, the buildings, h(s), the flight's height and the axes into the layer. */
  renderLayer(cssW, cssH, dpr) {
    const cut = this.cut;
    const ctx = this.layer.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, cssW, cssH);
    const L = this.layout(cssW, cssH);
    this.frame = L;
    const { pl, pt, w, h, X, Y, yMax } = L;
    const ink = cssColour('--muted', '#5d6778'), line = cssColour('--line', '#dde1e7');
    ctx.font = '11px system-ui, sans-serif';
    // Outside the band: shaded (below the floor, above the ceiling).
    ctx.fillStyle = 'rgba(93, 103, 120, 0.07)';
    ctx.fillRect(pl, Y(cut.floor), w, Y(0) - Y(cut.floor));
    if (L.ceilingShown) ctx.fillRect(pl, pt, w, Y(cut.ceiling) - pt);
    // Grid and ticks.
    ctx.strokeStyle = line; ctx.fillStyle = ink; ctx.lineWidth = 1;
    ctx.textAlign = 'right'; ctx.textBaseline = 'middle';
    for (const v of ticks(yMax / 1.12, 4)) {
      ctx.beginPath(); ctx.moveTo(pl, Y(v)); ctx.lineTo(pl + w, Y(v)); ctx.stroke();
      ctx.fillText(fmt(v), pl - 5, Y(v));
    }
    ctx.textBaseline = 'top';
    const xt = ticks(cut.length, Math.max(2, Math.floor(w / 80)));
    xt.forEach((v, i) => {
      ctx.beginPath(); ctx.moveTo(X(v), pt + h); ctx.lineTo(X(v), pt + h + 4); ctx.stroke();
      const last = X(v) + ctx.measureText(fmt(v)).width / 2 > pl + w + PAD[1];
      ctx.textAlign = last ? 'right' : i === 0 ? 'left' : 'center';
      ctx.fillText(fmt(v), X(v), pt + h + 6);
    });
    ctx.textAlign = 'right';
    ctx.fillText('s along the path (m)', pl + w, pt + h + 17);
    ctx.save();
    ctx.translate(11, pt + h / 2); ctx.rotate(-Math.PI / 2); ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
    ctx.fillText('height h (m)', 0, 0);
    ctx.restore();
    this.drawBuildings(ctx, L);
    // The band's floor and ceiling.
    ctx.setLineDash([6, 4]); ctx.strokeStyle = ink; ctx.fillStyle = ink; ctx.lineWidth = 1;
    ctx.textAlign = 'left'; ctx.textBaseline = 'bottom';
    const backed = (text, x, y) => {
      const tw = ctx.measureText(text).width;
      ctx.save(); ctx.fillStyle = 'rgba(251, 252, 253, 0.85)'; ctx.fillRect(x - 2, y - 12, tw + 4, 12); ctx.restore();
      ctx.fillText(text, x, y);
    };
    const bandLine = (v) => { ctx.beginPath(); ctx.moveTo(pl, Y(v)); ctx.lineTo(pl + w, Y(v)); ctx.stroke(); };
    if (cut.floor > 0) bandLine(cut.floor);
    if (L.ceilingShown) bandLine(cut.ceiling);
    ctx.setLineDash([]);
    ctx.textAlign = 'left';
    if (cut.floor > 0) backed(`floor ${fmt(cut.floor)} m`, pl + 4, Y(cut.floor) - 2);
    if (L.ceilingShown) backed(`ceiling ${fmt(cut.ceiling)} m`, pl + 4, Y(cut.ceiling) - 2);
    else if (Number.isFinite(cut.ceiling)) { ctx.textAlign = 'right'; ctx.fillText(`ceiling ${fmt(cut.ceiling)} m: above the chart`, pl + w, pt - 2); }
    // The height profile, in the map's curve colour.
    const curve = cssColour('--c-curve', COLOURS.curve);
    ctx.strokeStyle = 'rgba(255, 255, 255, 0.9)'; ctx.lineWidth = 5; ctx.lineJoin = 'round';
    const trace = () => { ctx.beginPath(); for (let i = 0; i < cut.s.length; i++) { const px = X(cut.s[i]), py = Y(cut.h[i]); if (i) ctx.lineTo(px, py); else ctx.moveTo(px, py); } ctx.stroke(); };
    trace();
    ctx.strokeStyle = curve; ctx.lineWidth = 2.4;
    trace();
    this.clearanceLines();
    if (this.flown) {
      // The flight's own height, in the map's flown-track colour.
      const f = this.flown;
      ctx.strokeStyle = cssColour('--c-track', COLOURS.track); ctx.lineWidth = 1.6; ctx.setLineDash([5, 3]);
      ctx.beginPath();
      // About two points a pixel: a long flight has many thousand rows.
      const every = Math.max(1, Math.floor(f.s.length / (2 * w)));
      for (let i = 0; i < f.s.length; i += every) { if (i) ctx.lineTo(X(f.s[i]), Y(f.h[i])); else ctx.moveTo(X(f.s[i]), Y(f.h[i])); }
      ctx.lineTo(X(f.s[f.s.length - 1]), Y(f.h[f.h.length - 1]));
      ctx.stroke();
      ctx.setLineDash([]);
    }
    // Axes.
    ctx.strokeStyle = ink; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(pl, pt); ctx.lineTo(pl, pt + h); ctx.lineTo(pl + w, pt + h); ctx.stroke();
  }

  drawBuildings(ctx, L) {
    const cut = this.cut;
    const { X, Y, pt } = L;
    const obst = cssColour('--c-obst', '#4a5568');
    // Three kinds, as on the map: climbed over (dark), lower than the map's flight altitude
    // (pale blue, dashed: a flat plan flies over it too), a wall passed by (grey). Opaque
    // colours, so a row of buildings one behind another does not darken into one block;
    // the taller first, so a low one in front of a tall one shows.
    const rank = (b) => (b.overflown ? 2 : isLow(cut, b) ? 1 : 0);
    const order = [...cut.buildings].sort((a, b) => rank(a) - rank(b) || (b.height ?? Infinity) - (a.height ?? Infinity));
    const labels = [];
    for (const b of order) {
      const tall = b.height == null;
      const yTop = tall ? pt : Y(b.height);
      const kind = rank(b);
      for (const [a, e] of b.passes) {
        const x0 = X(a), x1 = Math.max(X(e), x0 + 1);
        ctx.fillStyle = kind === 2 ? obst : kind === 1 ? '#dbe7f5' : '#c5ccd6';
        ctx.fillRect(x0, yTop, x1 - x0, Y(0) - yTop);
        ctx.strokeStyle = kind === 2 ? '#1f2733' : kind === 1 ? COLOURS.lowStroke : '#7d8796';
        ctx.lineWidth = 1;
        ctx.setLineDash(kind === 1 ? [3, 2] : []);
        ctx.strokeRect(x0 + 0.5, yTop + 0.5, x1 - x0 - 1, Y(0) - yTop - 1);
        ctx.setLineDash([]);
        if (tall) {
          // No height: taller than any flight; a zigzag top says it does not end here.
          ctx.beginPath();
          for (let x = x0, up = true; x <= x1; x += 4, up = !up) ctx.lineTo(x, pt + (up ? 0 : 4));
          ctx.strokeStyle = '#ffffff'; ctx.stroke();
        }
        labels.push({ text: String(b.index + 1), x: (x0 + x1) / 2, w: x1 - x0, y: (tall ? pt + 14 : yTop) - 2, strong: kind === 2 });
      }
    }
    // The roof clearance: over each roof climbed over, the height the plan keeps above it.
    const bad = cssColour('--bad', '#b3261e');
    for (const b of cut.buildings) {
      if (!b.overflown || b.height == null) continue;
      for (const [a, e] of b.over) {
        ctx.fillStyle = 'rgba(179, 38, 30, 0.12)';
        ctx.fillRect(X(a), Y(b.height + cut.roofClearance), X(e) - X(a), Y(b.height) - Y(b.height + cut.roofClearance));
      }
    }
    this.clearanceLines = () => {
      ctx.strokeStyle = bad; ctx.setLineDash([4, 3]); ctx.lineWidth = 1.3;
      for (const b of cut.buildings) {
        if (!b.overflown || b.height == null) continue;
        for (const [a, e] of b.over) { ctx.beginPath(); ctx.moveTo(X(a), Y(b.height + cut.roofClearance)); ctx.lineTo(X(e), Y(b.height + cut.roofClearance)); ctx.stroke(); }
      }
      ctx.setLineDash([]);
    };
    // Numbers as on the map ("building 6" is 6), where there is room and none overlaps.
    ctx.textAlign = 'center'; ctx.textBaseline = 'bottom'; ctx.font = '10px system-ui, sans-serif';
    const taken = [];
    for (const l of labels.sort((p, q) => Number(q.strong) - Number(p.strong) || q.w - p.w)) {
      const half = ctx.measureText(l.text).width / 2 + 2;
      if (l.w < 2 * half - 4 && !l.strong) continue;
      if (taken.some((t) => Math.abs(t.x - l.x) < t.half + half && Math.abs(t.y - l.y) < 11)) continue;
      taken.push({ x: l.x, y: l.y, half });
      ctx.fillStyle = l.strong ? cssColour('--ink', '#1c2330') : cssColour('--muted', '#5d6778');
      ctx.fillText(l.text, l.x, Math.max(l.y, pt + 11));
    }
  }

  drawMarker(ctx, L, at, colour, dot) {
    const x = L.X(Math.min(Math.max(at, 0), this.cut.length));
    ctx.strokeStyle = colour; ctx.lineWidth = 1; ctx.setLineDash(dot ? [3, 3] : []);
    ctx.beginPath(); ctx.moveTo(x, L.pt); ctx.lineTo(x, L.pt + L.h); ctx.stroke();
    ctx.setLineDash([]);
    const y = L.Y(dot && this.uavH != null ? this.uavH : cutHeightAt(this.cut, at));
    ctx.fillStyle = colour; ctx.strokeStyle = '#ffffff'; ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.arc(x, y, dot ? 5 : 3.5, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    if (dot) {
      this.figure.dataset.marker = String(at);
      this.figure.dataset.markerXy = pathPointAt(this.cut, at).join(',');
    }
  }

  /** The readout for arc length `at`: s, h and the building there. */
  readoutAt(at) {
    const cut = this.cut;
    const here = buildingsAt(cut, at);
    const hNow = cutHeightAt(cut, at);
    const parts = [`s ${fmt(at)} m`, `h ${hNow.toFixed(1)} m`];
    if (this.flown) {
      // The flight's height at the flown position nearest this arc length.
      const f = this.flown;
      let k = 0;
      for (let i = 1; i < f.s.length; i++) if (Math.abs(f.s[i] - at) < Math.abs(f.s[k] - at)) k = i;
      parts.push(`flown ${f.h[k].toFixed(1)} m`);
    }
    if (!here.length) parts.push('no building beside the path here');
    else {
      const b = here[0];
      const roof = b.height == null ? 'no height given: taller than any flight' : `roof ${fmt(b.height)} m`;
      const on = b.over.some(([a, e]) => at >= a && at <= e);
      const where = b.overflown ? (on ? 'climbed over' : 'beside the climb') : isLow(cut, b) ? (on ? 'lower than the flight altitude: flown over' : 'lower than the flight altitude, beside') : on ? 'beside, at the margin' : 'passed by';
      parts.push(`${b.label[0].toUpperCase()}${b.label.slice(1)} (${roof}), ${where}${b.height != null && b.height < hNow && on ? `: ${(hNow - b.height).toFixed(1)} m above its roof` : ''}`);
      if (here.length > 1) parts.push(`and ${here.length - 1} more`);
    }
    return parts.join(' · ');
  }

  hoverAt(e) {
    if (!this.cut || !this.frame) return;
    const r = this.canvas.getBoundingClientRect();
    const at = this.frame.S(e.clientX - r.left);
    if (at < 0 || at > this.cut.length) {
      this.hover = null; this.readout.textContent = this.idleText(); this.onHover(null);
    } else {
      this.hover = at; this.readout.textContent = this.readoutAt(at);
      this.onHover({ at: pathPointAt(this.cut, at), text: `s ${fmt(at)} m · h ${cutHeightAt(this.cut, at).toFixed(1)} m` });
    }
    this.paint();
  }
}
