//! Draws the map and the algorithm's stages on the canvas. What does not change between frames
//! (background photo and buildings; the sampled positions; the roadmap) is drawn once into
//! offscreen layers and copied; only the moving parts are drawn every frame.

import { makeView } from './view.js';

/** Layer colours; mirrored in css/app.css (the legend). */
export const COLOURS = {
  areaFill: '#f7f8fa',
  grid: 'rgba(60, 72, 90, 0.08)',
  border: 'rgba(30, 40, 55, 0.55)',
  obstacleFill: 'rgba(45, 55, 72, 0.78)',
  obstacleFillOnPhoto: 'rgba(30, 38, 52, 0.62)',
  obstacleStroke: '#1f2733',
  lowFill: 'rgba(160, 174, 192, 0.35)',
  lowStroke: '#718096',
  label: 'rgba(255, 255, 255, 0.92)',
  start: '#12a150',
  goal: '#d63384',
  free: '#2b7de9',
  rejected: '#e5484d',
  // Step 3's positions before they are sorted: bright on buildings and on photos alike.
  plain: '#22d3ee',
  dotOutline: '#0b1220',
  subarea: '#f5a524',
  roadmap: 'rgba(124, 58, 237, 0.16)',
  tree: 'rgba(13, 148, 136, 0.55)',
  chain: '#7c3aed',
  shortcut: '#5b21b6',
  polygon: '#0f9aa8',
  removed: '#e5484d',
  hit: '#ff2d20',
  curve: '#ff7a00',
  curveHalo: 'rgba(255, 255, 255, 0.85)',
  uav: '#111827',
  track: '#2563eb',
  crash: '#d00000',
  selection: '#1f5fbf',
  draft: 'rgba(31, 95, 191, 0.25)',
  cornerCut: '#b3261e',
  tight: '#b45309',
};

/** Marker radius for start and goal, CSS pixels (also the editor's grab radius). */
export const MARKER_RADIUS = 10;
/** Radius of the rings that mark a cut corner or a turn too tight, CSS pixels. */
export const RING_RADIUS = 14;
/** Resize-handle half size, CSS pixels. */
export const HANDLE_SIZE = 5;

function layer(w, h) {
  const c = document.createElement('canvas');
  c.width = w;
  c.height = h;
  return c;
}

/** A `#rrggbb` colour with alpha `a` (0..255) as one little-endian RGBA pixel word, for ImageData. */
function pixel(hex, a = 255) {
  const n = parseInt(hex.slice(1), 16);
  return ((a << 24) | ((n & 0xff) << 16) | (n & 0xff00) | (n >>> 16)) >>> 0;
}

/** Sample dot colours as pixel words. */
const PACKED = {
  free: pixel(COLOURS.free),
  rejected: pixel(COLOURS.rejected),
  plain: pixel(COLOURS.plain),
  subarea: pixel(COLOURS.subarea),
  outline: pixel(COLOURS.dotOutline, 200),
};

/** Largest sample dot, CSS pixels. */
export const MAX_DOT_PX = 4;
/** Smallest sample dot that still shows on a projector, CSS pixels (before its outline). */
export const MIN_DOT_PX = 2;

/**
 * Sample dot size in CSS pixels: smaller as the positions get denser, but positions lie on the
 * Δ grid, so a dot may grow to a fraction of the grid spacing without hiding its neighbours.
 */
function dotSize(count, gridPx) {
  const byCount = count > 50000 ? 1.3 : count > 10000 ? 1.8 : count > 2000 ? 2.6 : MAX_DOT_PX;
  return Math.max(MIN_DOT_PX, Math.min(MAX_DOT_PX, Math.max(byCount, 0.45 * gridPx)));
}

/** A "nice" grid / scale-bar length near `target` metres: 1, 2 or 5 times a power of ten. */
export function niceLength(target) {
  const p = 10 ** Math.floor(Math.log10(target));
  for (const m of [1, 2, 5, 10]) if (m * p >= target) return m * p;
  return 10 * p;
}

export class Renderer {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.view = null;
    this.map = null;
    this.image = null;
    this.trace = null;
    this.base = null;
    this.samples = null;
    this.samplesState = { count: 0, classified: false };
    this.roadmap = null;
    this.photo = null;
  }

  /** Sizes the canvas for `map` at `cssWidth` and redraws every layer. */
  resize(map, cssWidth) {
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    this.view = makeView(map.width, map.height, cssWidth, dpr);
    const { pixelWidth: w, pixelHeight: h } = this.view;
    this.canvas.width = w;
    this.canvas.height = h;
    this.canvas.style.height = `${this.view.cssHeight}px`;
    this.base = layer(w, h);
    this.samples = layer(w, h);
    this.roadmap = layer(w, h);
    this.setMap(map, this.image);
    this.setTrace(this.trace, this.step);
  }

  /** Redraws the base layer (photo, grid, buildings) for `map`. */
  setMap(map, image) {
    this.map = map;
    this.image = image;
    if (!this.view) return;
    const ctx = this.base.getContext('2d');
    const v = this.view;
    ctx.clearRect(0, 0, v.pixelWidth, v.pixelHeight);
    ctx.fillStyle = COLOURS.areaFill;
    ctx.fillRect(0, 0, v.pixelWidth, v.pixelHeight);
    const bg = map.background;
    const photo = image && bg && image.complete && image.naturalWidth > 0;
    if (photo) {
      ctx.drawImage(this.photoLayer(image, bg), 0, 0);
    } else {
      this.drawGrid(ctx);
    }
    for (const o of map.obstacles) this.drawObstacle(ctx, o, map.altitude, photo);
    this.drawScaleBar(ctx, photo);
  }

  /**
   * The photo scaled to the view, drawn once per photo, placement and size: a satellite image
   * can be thousands of pixels wide, and the base layer is redrawn on every drag.
   */
  photoLayer(image, bg) {
    const v = this.view;
    const key = `${image.src.length}:${image.src.slice(-64)}|${bg.x},${bg.y},${bg.width},${bg.height}|${v.pixelWidth}x${v.pixelHeight}`;
    if (this.photo?.key === key) return this.photo.canvas;
    const canvas = layer(v.pixelWidth, v.pixelHeight);
    const ctx = canvas.getContext('2d');
    ctx.imageSmoothingQuality = 'high';
    ctx.drawImage(image, v.px(bg.x), v.py(bg.y + bg.height), bg.width * v.k, bg.height * v.k);
    this.photo = { key, canvas };
    return canvas;
  }

  drawGrid(ctx) {
    const v = this.view;
    const step = niceLength(Math.max(v.width, v.height) / 20);
    ctx.strokeStyle = COLOURS.grid;
    ctx.lineWidth = v.dpr;
    ctx.beginPath();
    for (let x = step; x < v.width; x += step) { ctx.moveTo(v.px(x), 0); ctx.lineTo(v.px(x), v.pixelHeight); }
    for (let y = step; y < v.height; y += step) { ctx.moveTo(0, v.py(y)); ctx.lineTo(v.pixelWidth, v.py(y)); }
    ctx.stroke();
  }

  drawScaleBar(ctx, onPhoto) {
    const v = this.view;
    const len = niceLength(v.width / 6);
    const x0 = 10 * v.dpr;
    const y0 = v.pixelHeight - 10 * v.dpr;
    const w = len * v.k;
    ctx.fillStyle = onPhoto ? 'rgba(255,255,255,0.85)' : 'rgba(255,255,255,0.7)';
    ctx.fillRect(x0 - 4 * v.dpr, y0 - 18 * v.dpr, w + 8 * v.dpr + 40 * v.dpr, 22 * v.dpr);
    ctx.fillStyle = '#1c2330';
    ctx.fillRect(x0, y0 - 4 * v.dpr, w, 3 * v.dpr);
    ctx.fillRect(x0, y0 - 9 * v.dpr, 1.5 * v.dpr, 8 * v.dpr);
    ctx.fillRect(x0 + w - 1.5 * v.dpr, y0 - 9 * v.dpr, 1.5 * v.dpr, 8 * v.dpr);
    ctx.font = `${11 * v.dpr}px system-ui, sans-serif`;
    ctx.textBaseline = 'alphabetic';
    ctx.fillText(`${len} m`, x0 + w + 6 * v.dpr, y0);
  }

  drawObstacle(ctx, o, altitude, onPhoto) {
    const v = this.view;
    const x = v.px(o.x), y = v.py(o.y + o.h), w = o.w * v.k, h = o.h * v.k;
    const low = altitude != null && o.height != null && o.height < altitude;
    if (low) {
      ctx.fillStyle = COLOURS.lowFill;
      ctx.fillRect(x, y, w, h);
      ctx.save();
      ctx.beginPath();
      ctx.rect(x, y, w, h);
      ctx.clip();
      ctx.strokeStyle = COLOURS.lowStroke;
      ctx.lineWidth = v.dpr;
      ctx.beginPath();
      const gap = 6 * v.dpr;
      for (let d = -h; d < w; d += gap) { ctx.moveTo(x + d, y + h); ctx.lineTo(x + d + h, y); }
      ctx.stroke();
      ctx.restore();
      ctx.setLineDash([4 * v.dpr, 3 * v.dpr]);
      ctx.strokeStyle = COLOURS.lowStroke;
    } else {
      ctx.fillStyle = onPhoto ? COLOURS.obstacleFillOnPhoto : COLOURS.obstacleFill;
      ctx.fillRect(x, y, w, h);
      ctx.strokeStyle = COLOURS.obstacleStroke;
    }
    ctx.lineWidth = 1.2 * v.dpr;
    ctx.strokeRect(x, y, w, h);
    ctx.setLineDash([]);
    this.drawObstacleLabel(ctx, o, x, y, w, h, low);
  }

  drawObstacleLabel(ctx, o, x, y, w, h, low) {
    const v = this.view;
    const text = o.height != null ? `${o.label ? o.label + ' · ' : ''}${o.height} m` : (o.label || '');
    if (!text) return;
    ctx.font = `${10.5 * v.dpr}px system-ui, sans-serif`;
    const tw = ctx.measureText(text).width;
    if (tw > w - 6 * v.dpr || h < 16 * v.dpr) return;
    ctx.fillStyle = low ? '#3d4858' : COLOURS.label;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(text, x + w / 2, y + h / 2);
    ctx.textAlign = 'start';
  }

  /** A new plan's trace (or null): the sample and roadmap layers are rebuilt on demand. */
  setTrace(trace, step = 0) {
    this.trace = trace;
    this.step = step;
    this.samplesState = { count: 0, classified: null };
    this.samplePixels?.fill(0);
    if (!this.view) return;
    this.samples.getContext('2d').clearRect(0, 0, this.samples.width, this.samples.height);
    this.drawRoadmapLayer();
  }

  drawRoadmapLayer() {
    const ctx = this.roadmap.getContext('2d');
    ctx.clearRect(0, 0, this.roadmap.width, this.roadmap.height);
    const e = this.trace?.roadmap_edges;
    if (!e || e.length === 0) return;
    const v = this.view;
    ctx.strokeStyle = COLOURS.roadmap;
    ctx.lineWidth = v.dpr;
    ctx.beginPath();
    for (let i = 0; i + 3 < e.length; i += 4) {
      ctx.moveTo(v.px(e[i]), v.py(e[i + 1]));
      ctx.lineTo(v.px(e[i + 2]), v.py(e[i + 3]));
    }
    ctx.stroke();
  }

  /** The first `count` roadmap or tree edges of the trace, in the order they were made. */
  drawEdges(ctx, count) {
    const e = this.trace?.roadmap_edges;
    if (!e) return;
    const v = this.view;
    ctx.strokeStyle = COLOURS.tree;
    ctx.lineWidth = v.dpr;
    ctx.beginPath();
    for (let i = 0; i + 3 < Math.min(e.length, 4 * count); i += 4) {
      ctx.moveTo(v.px(e[i]), v.py(e[i + 1]));
      ctx.lineTo(v.px(e[i + 2]), v.py(e[i + 3]));
    }
    ctx.stroke();
  }

  /**
   * Brings the sample layer to the first `count` positions, drawing only the new ones. Dots are
   * written straight into the layer's pixels: a path of two million rectangles takes seconds
   * to fill, the pixels take milliseconds.
   */
  updateSamples(count, classified) {
    const t = this.trace;
    const st = this.samplesState;
    const { pixelWidth: w, pixelHeight: h } = this.view;
    if (!this.sampleImage || this.sampleImage.width !== w || this.sampleImage.height !== h) {
      this.sampleImage = new ImageData(w, h);
      this.samplePixels = new Uint32Array(this.sampleImage.data.buffer);
      st.count = 0;
      st.classified = null;
    }
    if (st.classified !== classified || count < st.count) {
      this.samplePixels.fill(0);
      st.count = 0;
      st.classified = classified;
    }
    if (count === st.count) return;
    const v = this.view;
    const size = Math.max(1, Math.round(dotSize(t.samples.length / 2, (this.step || 0) * v.cssScale) * v.dpr));
    const half = size / 2;
    // Each dot gets a dark rim one device pixel wide (when there is room between dots), so a
    // light dot shows on a light photo and a dark dot on a building.
    const rim = size >= 2 ? Math.max(1, Math.round(v.dpr * 0.75)) : 0;
    const px = this.samplePixels, pts = t.samples, origin = t.sample_origin;
    for (let i = st.count; i < count; i++) {
      // Before Step 4 classifies them, positions are told apart by where they were drawn:
      // over the whole area (dark) or in a sub-area of §4 (amber).
      const colour = classified
        ? (t.free[i] ? PACKED.free : PACKED.rejected)
        : (origin.length > 0 && origin[i] >= 0 ? PACKED.subarea : PACKED.plain);
      const x0 = Math.round(v.px(pts[2 * i]) - half), y0 = Math.round(v.py(pts[2 * i + 1]) - half);
      if (rim) fillBox(px, w, h, x0 - rim, y0 - rim, size + 2 * rim, PACKED.outline);
      fillBox(px, w, h, x0, y0, size, colour);
    }
    st.count = count;
    this.samples.getContext('2d').putImageData(this.sampleImage, 0, 0);
  }

  /** Draws one frame: the cached layers, the `scene` of the current stage, then the editor's marks. */
  draw(scene, edit, sceneAlpha = 1) {
    if (!this.view) return;
    const ctx = this.ctx;
    const v = this.view;
    ctx.clearRect(0, 0, v.pixelWidth, v.pixelHeight);
    ctx.drawImage(this.base, 0, 0);
    if (scene && sceneAlpha < 1) {
      // A plan being replaced: drawn faint into a layer, so it reads as "old" at a glance.
      const layerCtx = this.faded(v);
      this.drawScene(layerCtx, scene);
      ctx.globalAlpha = sceneAlpha;
      ctx.drawImage(layerCtx.canvas, 0, 0);
      ctx.globalAlpha = 1;
    } else if (scene) this.drawScene(ctx, scene);
    if (edit?.draft) this.drawDraft(ctx, edit.draft);
    if (edit?.measure?.length) this.drawMeasure(ctx, edit.measure);
    if (edit && edit.selected != null && this.map.obstacles[edit.selected]) this.drawSelection(ctx, this.map.obstacles[edit.selected]);
    this.drawMarker(ctx, this.map.start, COLOURS.start, 'S', edit?.active === 'start');
    this.drawMarker(ctx, this.map.goal, COLOURS.goal, 'G', edit?.active === 'goal');
    if (scene?.uav) this.drawUav(ctx, scene.uav);
  }

  /** A cleared offscreen layer the size of the view, for a faded scene. */
  faded(v) {
    if (!this.fadeLayer || this.fadeLayer.width !== v.pixelWidth || this.fadeLayer.height !== v.pixelHeight) this.fadeLayer = layer(v.pixelWidth, v.pixelHeight);
    const c = this.fadeLayer.getContext('2d');
    c.clearRect(0, 0, v.pixelWidth, v.pixelHeight);
    return c;
  }

  drawScene(ctx, sc) {
    if (sc.samples && this.trace) {
      this.updateSamples(sc.samples.count, sc.samples.classified);
      ctx.globalAlpha = sc.samples.alpha ?? 1;
      ctx.drawImage(this.samples, 0, 0);
      ctx.globalAlpha = 1;
    }
    if (sc.subareas) this.drawSubareas(ctx, sc.subareas, sc.subareasAlpha ?? 1);
    if (sc.roadmap) {
      ctx.globalAlpha = sc.roadmap;
      ctx.drawImage(this.roadmap, 0, 0);
      ctx.globalAlpha = 1;
    }
    if (sc.edges) this.drawEdges(ctx, sc.edges.count);
    if (sc.chain) this.drawPolyline(ctx, sc.chain.points, { colour: COLOURS.chain, width: 2, progress: sc.chain.progress, alpha: sc.chain.alpha, dots: 2.5 });
    if (sc.shortcut) this.drawPolyline(ctx, sc.shortcut.points, { colour: COLOURS.shortcut, width: 2.5, progress: sc.shortcut.progress, dots: 3 });
    if (sc.fit) this.drawFit(ctx, sc.fit);
    if (sc.curve) this.drawPolyline(ctx, sc.curve.points, { colour: COLOURS.curve, width: sc.curve.width ?? 3.5, progress: sc.curve.progress, halo: true });
    if (sc.cornerCut) this.drawCornerCut(ctx, sc.cornerCut);
    if (sc.tight) this.drawTight(ctx, sc.tight);
    if (sc.trail) this.drawPolyline(ctx, sc.trail, { colour: COLOURS.track, width: 2.5, dash: [7, 4], halo: true });
    if (sc.crash) this.drawCrash(ctx, sc.crash);
    if (sc.clockLabel) this.drawClock(ctx, sc.clockLabel);
  }

  /** The flight's simulated time, top right. */
  drawClock(ctx, text) {
    const v = this.view;
    ctx.font = `600 ${12 * v.dpr}px system-ui, sans-serif`;
    const w = ctx.measureText(text).width + 16 * v.dpr;
    const x = v.pixelWidth - w - 8 * v.dpr, y = 8 * v.dpr;
    ctx.fillStyle = 'rgba(22, 32, 46, 0.85)';
    ctx.beginPath();
    ctx.roundRect(x, y, w, 24 * v.dpr, 12 * v.dpr);
    ctx.fill();
    ctx.fillStyle = '#fff';
    ctx.textBaseline = 'middle';
    ctx.fillText(text, x + 8 * v.dpr, y + 12 * v.dpr);
  }

  drawSubareas(ctx, r, alpha) {
    const v = this.view;
    ctx.globalAlpha = alpha;
    ctx.strokeStyle = COLOURS.subarea;
    ctx.fillStyle = 'rgba(245, 165, 36, 0.08)';
    ctx.lineWidth = 1.5 * v.dpr;
    ctx.setLineDash([5 * v.dpr, 4 * v.dpr]);
    for (let i = 0; i + 3 < r.length; i += 4) {
      const x = v.px(r[i]), y = v.py(r[i + 3]), w = (r[i + 2] - r[i]) * v.k, h = (r[i + 3] - r[i + 1]) * v.k;
      ctx.fillRect(x, y, w, h);
      ctx.strokeRect(x, y, w, h);
    }
    ctx.setLineDash([]);
    ctx.globalAlpha = 1;
  }

  /** A flat `[x0, y0, ...]` polyline, the first `progress` fraction of it. */
  drawPolyline(ctx, pts, { colour, width, progress = 1, alpha = 1, dots = 0, halo = false, dash = null }) {
    const v = this.view;
    const n = pts.length / 2;
    if (n < 2) return;
    const last = Math.max(1, Math.min(n - 1, progress * (n - 1)));
    const path = new Path2D();
    path.moveTo(v.px(pts[0]), v.py(pts[1]));
    const whole = Math.floor(last);
    for (let i = 1; i <= whole; i++) path.lineTo(v.px(pts[2 * i]), v.py(pts[2 * i + 1]));
    const f = last - whole;
    if (f > 0 && whole + 1 < n) {
      const x = pts[2 * whole] + f * (pts[2 * whole + 2] - pts[2 * whole]);
      const y = pts[2 * whole + 1] + f * (pts[2 * whole + 3] - pts[2 * whole + 1]);
      path.lineTo(v.px(x), v.py(y));
    }
    ctx.globalAlpha = alpha;
    ctx.lineJoin = 'round';
    ctx.lineCap = 'round';
    if (halo) {
      ctx.strokeStyle = COLOURS.curveHalo;
      ctx.lineWidth = (width + 3) * v.dpr;
      ctx.stroke(path);
    }
    if (dash) ctx.setLineDash(dash.map((d) => d * v.dpr));
    ctx.strokeStyle = colour;
    ctx.lineWidth = width * v.dpr;
    ctx.stroke(path);
    ctx.setLineDash([]);
    if (dots) {
      ctx.fillStyle = colour;
      for (let i = 0; i <= whole; i++) {
        ctx.beginPath();
        ctx.arc(v.px(pts[2 * i]), v.py(pts[2 * i + 1]), dots * v.dpr, 0, Math.PI * 2);
        ctx.fill();
      }
    }
    ctx.globalAlpha = 1;
  }

  drawFit(ctx, fit) {
    const v = this.view;
    const cp = fit.controlPoints;
    if (fit.curve) this.drawPolyline(ctx, fit.curve, { colour: COLOURS.curve, width: 2.5, progress: fit.curveProgress ?? 1, alpha: 0.9, halo: true });
    this.drawPolyline(ctx, cp, { colour: COLOURS.polygon, width: 1.5, dash: [6, 4], alpha: 0.95 });
    ctx.fillStyle = COLOURS.polygon;
    const s = 3.2 * v.dpr;
    for (let i = 0; i < cp.length / 2; i++) ctx.fillRect(v.px(cp[2 * i]) - s, v.py(cp[2 * i + 1]) - s, 2 * s, 2 * s);
    if (fit.showHits) {
      ctx.fillStyle = COLOURS.hit;
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = v.dpr;
      const d = 5 * v.dpr;
      for (let i = 0; i + 1 < fit.hits.length; i += 2) {
        const x = v.px(fit.hits[i]), y = v.py(fit.hits[i + 1]);
        ctx.beginPath();
        ctx.moveTo(x, y - d); ctx.lineTo(x + d, y); ctx.lineTo(x, y + d); ctx.lineTo(x - d, y); ctx.closePath();
        ctx.fill();
        ctx.stroke();
      }
    }
    if (fit.showRemoved) {
      const r = 7 * v.dpr;
      ctx.strokeStyle = COLOURS.removed;
      ctx.lineWidth = 2.2 * v.dpr;
      for (const i of fit.removed) {
        const x = v.px(cp[2 * i]), y = v.py(cp[2 * i + 1]);
        ctx.beginPath();
        ctx.arc(x, y, r, 0, Math.PI * 2);
        ctx.moveTo(x - r * 0.6, y - r * 0.6); ctx.lineTo(x + r * 0.6, y + r * 0.6);
        ctx.moveTo(x + r * 0.6, y - r * 0.6); ctx.lineTo(x - r * 0.6, y + r * 0.6);
        ctx.stroke();
      }
    }
  }

  /** Where the flown track hits a building: a red ring and cross, with the time beside it. */
  drawCrash(ctx, { x, y, t }) {
    const v = this.view;
    const cx = v.px(x), cy = v.py(y), r = 11 * v.dpr;
    ctx.lineWidth = 3 * v.dpr;
    ctx.strokeStyle = '#fff';
    ctx.beginPath(); ctx.arc(cx, cy, r + 1.5 * v.dpr, 0, Math.PI * 2); ctx.stroke();
    ctx.strokeStyle = COLOURS.crash;
    ctx.lineWidth = 2.5 * v.dpr;
    ctx.beginPath();
    ctx.arc(cx, cy, r, 0, Math.PI * 2);
    ctx.moveTo(cx - r * 0.6, cy - r * 0.6); ctx.lineTo(cx + r * 0.6, cy + r * 0.6);
    ctx.moveTo(cx + r * 0.6, cy - r * 0.6); ctx.lineTo(cx - r * 0.6, cy + r * 0.6);
    ctx.stroke();
    const text = `collision, t = ${t.toFixed(1)} s`;
    ctx.font = `600 ${11 * v.dpr}px system-ui, sans-serif`;
    const tw = ctx.measureText(text).width;
    const tx = Math.min(cx + r + 4 * v.dpr, v.pixelWidth - tw - 6 * v.dpr), ty = Math.max(cy - r, 14 * v.dpr);
    ctx.fillStyle = 'rgba(255,255,255,0.9)';
    ctx.fillRect(tx - 3 * v.dpr, ty - 12 * v.dpr, tw + 6 * v.dpr, 16 * v.dpr);
    ctx.fillStyle = COLOURS.crash;
    ctx.textBaseline = 'alphabetic';
    ctx.fillText(text, tx, ty);
  }

  /** Where a paper-mode curve cuts a building between check points: a red ring, labelled. */
  drawCornerCut(ctx, [x, y]) {
    this.drawRing(ctx, [x, y], COLOURS.cornerCut, 'cuts a building here', true);
  }

  /** Where a plan is too tight for the UAV's speed: an amber ring, labelled. */
  drawTight(ctx, { at, label }) {
    this.drawRing(ctx, at, COLOURS.tight, label);
  }

  /** A ring with a white halo and a label on a light box beside it, or under it with `below`
   *  (kept inside the canvas). */
  drawRing(ctx, [x, y], colour, text, below = false) {
    const v = this.view;
    const cx = v.px(x), cy = v.py(y), r = RING_RADIUS * v.dpr;
    ctx.lineWidth = 5 * v.dpr;
    ctx.strokeStyle = '#fff';
    ctx.beginPath(); ctx.arc(cx, cy, r, 0, Math.PI * 2); ctx.stroke();
    ctx.strokeStyle = colour;
    ctx.lineWidth = 3 * v.dpr;
    ctx.beginPath(); ctx.arc(cx, cy, r, 0, Math.PI * 2); ctx.stroke();
    ctx.font = `700 ${12 * v.dpr}px system-ui, sans-serif`;
    const tw = ctx.measureText(text).width;
    const right = cx + r + 6 * v.dpr + tw + 6 * v.dpr <= v.pixelWidth;
    const side = right ? cx + r + 6 * v.dpr : Math.max(6 * v.dpr, cx - r - 6 * v.dpr - tw);
    const tx = below ? Math.min(Math.max(6 * v.dpr, cx - tw / 2), v.pixelWidth - tw - 6 * v.dpr) : side;
    const ty = Math.min(Math.max(cy + (below ? r + 17 : 4) * v.dpr, 16 * v.dpr), v.pixelHeight - 6 * v.dpr);
    ctx.fillStyle = 'rgba(255,255,255,0.92)';
    ctx.fillRect(tx - 4 * v.dpr, ty - 13 * v.dpr, tw + 8 * v.dpr, 18 * v.dpr);
    ctx.fillStyle = colour;
    ctx.textBaseline = 'alphabetic';
    ctx.fillText(text, tx, ty);
  }

  drawMarker(ctx, [x, y], colour, letter, active) {
    const v = this.view;
    const r = (active ? MARKER_RADIUS + 2 : MARKER_RADIUS) * v.dpr;
    ctx.beginPath();
    ctx.arc(v.px(x), v.py(y), r, 0, Math.PI * 2);
    fillLifted(ctx, colour, 0.35, 4 * v.dpr, 2 * v.dpr);
    ctx.fillStyle = '#fff';
    ctx.font = `bold ${11 * v.dpr}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(letter, v.px(x), v.py(y) + 0.5 * v.dpr);
    ctx.textAlign = 'start';
  }

  drawDraft(ctx, r) {
    const v = this.view;
    const x = v.px(r.x), y = v.py(r.y + r.h), w = r.w * v.k, h = r.h * v.k;
    ctx.fillStyle = COLOURS.draft;
    ctx.fillRect(x, y, w, h);
    ctx.strokeStyle = COLOURS.selection;
    ctx.setLineDash([5 * v.dpr, 3 * v.dpr]);
    ctx.lineWidth = 1.5 * v.dpr;
    ctx.strokeRect(x, y, w, h);
    ctx.setLineDash([]);
    ctx.fillStyle = COLOURS.selection;
    ctx.font = `${11 * v.dpr}px system-ui, sans-serif`;
    ctx.fillText(`${r.w.toFixed(1)} × ${r.h.toFixed(1)} m`, x + 4 * v.dpr, y - 5 * v.dpr);
  }

  drawMeasure(ctx, pts) {
    const v = this.view;
    ctx.strokeStyle = COLOURS.selection;
    ctx.fillStyle = COLOURS.selection;
    ctx.lineWidth = 2 * v.dpr;
    ctx.setLineDash([6 * v.dpr, 4 * v.dpr]);
    if (pts.length === 2) {
      ctx.beginPath();
      ctx.moveTo(v.px(pts[0][0]), v.py(pts[0][1]));
      ctx.lineTo(v.px(pts[1][0]), v.py(pts[1][1]));
      ctx.stroke();
    }
    ctx.setLineDash([]);
    for (const [x, y] of pts) {
      ctx.beginPath();
      ctx.arc(v.px(x), v.py(y), 4 * v.dpr, 0, Math.PI * 2);
      ctx.fill();
    }
  }

  drawSelection(ctx, o) {
    const v = this.view;
    const x = v.px(o.x), y = v.py(o.y + o.h), w = o.w * v.k, h = o.h * v.k;
    ctx.strokeStyle = COLOURS.selection;
    ctx.lineWidth = 2 * v.dpr;
    ctx.strokeRect(x, y, w, h);
    const s = HANDLE_SIZE * v.dpr;
    ctx.fillStyle = '#fff';
    ctx.lineWidth = 1.5 * v.dpr;
    for (const [hx, hy] of handlePoints(o)) {
      ctx.fillRect(v.px(hx) - s, v.py(hy) - s, 2 * s, 2 * s);
      ctx.strokeRect(v.px(hx) - s, v.py(hy) - s, 2 * s, 2 * s);
    }
  }

  drawUav(ctx, { x, y, psi }) {
    const v = this.view;
    const s = 9 * v.dpr;
    ctx.save();
    ctx.translate(v.px(x), v.py(y));
    ctx.rotate(-psi);
    ctx.beginPath();
    ctx.moveTo(s * 1.3, 0);
    ctx.lineTo(-s * 0.8, s * 0.8);
    ctx.lineTo(-s * 0.35, 0);
    ctx.lineTo(-s * 0.8, -s * 0.8);
    ctx.closePath();
    fillLifted(ctx, COLOURS.uav, 0.4, 5 * v.dpr, 1.5 * v.dpr);
    ctx.restore();
  }
}

/** Fills a `size` x `size` box at (x0, y0) of a `w` x `h` pixel buffer, clipped to it. */
function fillBox(px, w, h, x0, y0, size, colour) {
  const xa = Math.max(0, x0), xb = Math.min(w, x0 + size), ya = Math.max(0, y0), yb = Math.min(h, y0 + size);
  for (let y = ya; y < yb; y++) px.fill(colour, y * w + xa, y * w + xb);
}

/** The eight resize handles of an obstacle: `[x, y, id]` with id naming the edges it moves. */
export function handlePoints(o) {
  const xm = o.x + o.w / 2, ym = o.y + o.h / 2, x1 = o.x + o.w, y1 = o.y + o.h;
  return [
    [o.x, o.y, 'sw'], [xm, o.y, 's'], [x1, o.y, 'se'], [x1, ym, 'e'],
    [x1, y1, 'ne'], [xm, y1, 'n'], [o.x, y1, 'nw'], [o.x, ym, 'w'],
  ];
}

/** Fills the current path with a soft shadow under it and a white outline: markers that stand
 *  out on any photo. */
function fillLifted(ctx, colour, shadowAlpha, blur, outline) {
  ctx.fillStyle = colour;
  ctx.shadowColor = `rgba(0,0,0,${shadowAlpha})`;
  ctx.shadowBlur = blur;
  ctx.fill();
  ctx.shadowBlur = 0;
  ctx.strokeStyle = '#fff';
  ctx.lineWidth = outline;
  ctx.stroke();
}
