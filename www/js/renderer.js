//! Draws the map and the algorithm's stages on the canvas. What does not change between frames
//! (background photo and buildings; the sampled positions; the roadmap) is drawn once into
//! offscreen layers and copied; only the moving parts are drawn every frame.

import { makeView, WHOLE } from './view.js';
import { COLOURS, MARKER_RADIUS, RING_RADIUS, HANDLE_SIZE } from './palette.js';
import { drawClock, drawCrash, drawCornerCut, drawTight, drawMarker, drawDraft, drawMeasure, drawSelection, drawUav, drawRing } from './marks.js';

export { COLOURS, MARKER_RADIUS, RING_RADIUS, HANDLE_SIZE };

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
    this.roadmapDirty = false;
    this.photo = null;
    /** The building drawn over the base layer instead of into it (being dragged), or null. */
    /** The side view's pointed-at point of the path, `{at: [x, y], text}`, or null. */
    this.probe = null;
    this.floating = null;
    this.onPhoto = false;
    /** The zoom shown (view.js `{s, cx, cy}`). */
    this.zoom = WHOLE;
  }

  /** Sizes the canvas for `map` at `cssWidth` (showing the window of `zoom`, view.js) and
   *  redraws every layer. */
  resize(map, cssWidth, zoom = this.zoom) {
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    this.zoom = zoom;
    this.view = makeView(map.width, map.height, cssWidth, dpr, zoom);
    this.zoom = this.view.zoom;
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

  /**
   * While building `index` is dragged, the base layer is drawn once without it and the
   * building is drawn over it every frame: redrawing thousands of buildings and their labels
   * on every mouse move is what made a drag on a city lag. `null` ends it (the next `setMap`
   * draws the building back into the layer).
   */
  floatObstacle(map, index) {
    this.map = map;
    if (index === this.floating) return;
    this.floating = index;
    this.setMap(map, this.image, index);
  }

  /** Shows the window of `zoom` (view.js `{s, cx, cy}`), every layer redrawn for it. */
  setZoom(zoom) {
    if (this.view && this.map) this.resize(this.map, this.view.cssWidth, zoom);
  }

  /** Redraws the base layer (photo, grid, buildings) for `map`, without building `except`. */
  setMap(map, image, except = null) {
    this.map = map;
    this.image = image;
    this.floating = except;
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
    this.onPhoto = photo;
    map.obstacles.forEach((o, i) => { if (i !== except) this.drawObstacle(ctx, o, map.altitude, photo); });
    this.drawScaleBar(ctx, photo);
  }

  /**
   * The photo scaled to the view, drawn once per photo, placement and size: a satellite image
   * can be thousands of pixels wide, and the base layer is redrawn on every drag.
   */
  photoLayer(image, bg) {
    const v = this.view;
    const key = `${image.src.length}:${image.src.slice(-64)}|${bg.x},${bg.y},${bg.width},${bg.height}|${v.pixelWidth}x${v.pixelHeight}|${v.zoom.s},${v.zoom.cx},${v.zoom.cy}`;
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
    const step = niceLength(Math.max(v.viewWidth, v.viewHeight) / 20);
    ctx.strokeStyle = COLOURS.grid;
    ctx.lineWidth = v.dpr;
    ctx.beginPath();
    for (let x = step; x < v.width; x += step) { ctx.moveTo(v.px(x), 0); ctx.lineTo(v.px(x), v.pixelHeight); }
    for (let y = step; y < v.height; y += step) { ctx.moveTo(0, v.py(y)); ctx.lineTo(v.pixelWidth, v.py(y)); }
    ctx.stroke();
  }

  drawScaleBar(ctx, onPhoto) {
    const v = this.view;
    const len = niceLength(v.viewWidth / 6);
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
      ctx.setLineDash([3 * v.dpr, 2 * v.dpr]);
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
    // Drawn when a stage first shows it: a new plan's final curve (every result of a drag)
    // does not wait for thousands of roadmap edges.
    this.roadmapDirty = true;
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
    const floating = this.floating != null ? this.map.obstacles[this.floating] : null;
    if (floating) this.drawObstacle(ctx, floating, this.map.altitude, this.onPhoto);
    if (scene && sceneAlpha < 1) {
      // A plan being replaced: drawn faint into a layer, so it reads as "old" at a glance.
      const layerCtx = this.faded(v);
      this.drawScene(layerCtx, scene);
      ctx.globalAlpha = sceneAlpha;
      ctx.drawImage(layerCtx.canvas, 0, 0);
      ctx.globalAlpha = 1;
    } else if (scene) this.drawScene(ctx, scene);
    if (edit?.draft) drawDraft(ctx, v, edit.draft);
    if (edit?.measure?.length) drawMeasure(ctx, v, edit.measure);
    if (edit && edit.selected != null && this.map.obstacles[edit.selected]) drawSelection(ctx, v, this.map.obstacles[edit.selected]);
    drawMarker(ctx, v, this.map.start, COLOURS.start, 'S', edit?.active === 'start');
    drawMarker(ctx, v, this.map.goal, COLOURS.goal, 'G', edit?.active === 'goal');
    if (scene?.uav) drawUav(ctx, v, scene.uav);
    // The point of the path the side view is pointed at (sideview.js).
    if (this.probe) drawRing(ctx, v, this.probe.at, COLOURS.selection, this.probe.text);
  }

  /** A cleared offscreen layer the size of the view, for a faded scene. */
  faded(v) {
    if (!this.fadeLayer || this.fadeLayer.width !== v.pixelWidth || this.fadeLayer.height !== v.pixelHeight) this.fadeLayer = layer(v.pixelWidth, v.pixelHeight);
    const c = this.fadeLayer.getContext('2d');
    c.clearRect(0, 0, v.pixelWidth, v.pixelHeight);
    return c;
  }

  drawScene(ctx, sc) {
    const v = this.view;
    if (sc.samples && this.trace) {
      this.updateSamples(sc.samples.count, sc.samples.classified);
      ctx.globalAlpha = sc.samples.alpha ?? 1;
      ctx.drawImage(this.samples, 0, 0);
      ctx.globalAlpha = 1;
    }
    if (sc.subareas) this.drawSubareas(ctx, sc.subareas, sc.subareasAlpha ?? 1);
    if (sc.roadmap) {
      if (this.roadmapDirty) { this.drawRoadmapLayer(); this.roadmapDirty = false; }
      ctx.globalAlpha = sc.roadmap;
      ctx.drawImage(this.roadmap, 0, 0);
      ctx.globalAlpha = 1;
    }
    if (sc.edges) this.drawEdges(ctx, sc.edges.count);
    if (sc.chain) this.drawPolyline(ctx, sc.chain.points, { colour: COLOURS.chain, width: 2, progress: sc.chain.progress, alpha: sc.chain.alpha, dots: 2.5 });
    if (sc.shortcut) this.drawPolyline(ctx, sc.shortcut.points, { colour: COLOURS.shortcut, width: 2.5, progress: sc.shortcut.progress, dots: 3 });
    if (sc.fit) this.drawFit(ctx, sc.fit);
    if (sc.curve) this.drawPolyline(ctx, sc.curve.points, { colour: COLOURS.curve, width: sc.curve.width ?? 3.5, progress: sc.curve.progress, halo: true });
    if (sc.cornerCut) drawCornerCut(ctx, v, sc.cornerCut);
    if (sc.tight) drawTight(ctx, v, sc.tight);
    if (sc.trail) this.drawPolyline(ctx, sc.trail, { colour: COLOURS.track, width: 2.5, dash: [7, 4], halo: true });
    if (sc.crash) drawCrash(ctx, v, sc.crash);
    if (sc.clockLabel) drawClock(ctx, v, sc.clockLabel);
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
    if (!fit.hidePolygon) {
      this.drawPolyline(ctx, cp, { colour: COLOURS.polygon, width: 1.5, dash: [6, 4], alpha: 0.95 });
      ctx.fillStyle = COLOURS.polygon;
      const s = 3.2 * v.dpr;
      for (let i = 0; i < cp.length / 2; i++) ctx.fillRect(v.px(cp[2 * i]) - s, v.py(cp[2 * i + 1]) - s, 2 * s, 2 * s);
    }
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









}

/** Fills a `size` x `size` box at (x0, y0) of a `w` x `h` pixel buffer, clipped to it. */
function fillBox(px, w, h, x0, y0, size, colour) {
  const xa = Math.max(0, x0), xb = Math.min(w, x0 + size), ya = Math.max(0, y0), yb = Math.min(h, y0 + size);
  for (let y = ya; y < yb; y++) px.fill(colour, y * w + xa, y * w + xb);
}
