//! Small line plots for the result panel (the planned speed and the curvature along the path,
//! turn rate over time, the eq. 8 speed and height over time).

/** Plot padding in CSS pixels: left, right, top, bottom. */
export const PLOT_PAD = [38, 8, 8, 18];

function niceTicks(max, count = 3) {
  if (!(max > 0)) return [0];
  const raw = max / count;
  const p = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw);
  const ticks = [];
  for (let v = 0; v <= max * 1.0001; v += step) ticks.push(v);
  return ticks;
}

function label(v) {
  if (v === 0) return '0';
  if (Math.abs(v) >= 100) return v.toFixed(0);
  if (Math.abs(v) >= 1) return String(Number(v.toPrecision(3)));
  return v.toPrecision(2);
}

/** Values smaller than this share of a series' scale are rounding noise (a straight flight's
 *  turn rate is ±2e-14 rad/s), drawn as zero rather than as a jagged signal. */
export const NOISE_SHARE = 1e-9;

/** `ys` with every value below `NOISE_SHARE` of `scale` (default: the largest |y|, at least 1)
 *  set to zero. */
export function denoise(ys, scale = null) {
  let big = 0;
  for (const y of ys) if (Number.isFinite(y)) big = Math.max(big, Math.abs(y));
  const floor = NOISE_SHARE * Math.max(1, scale ?? big);
  return Float64Array.from(ys, (y) => (Math.abs(y) < floor ? 0 : y));
}

/** Left padding, CSS pixels, that holds the widest y label with room to spare. */
export function leftPad(ctx, labels) {
  let w = 0;
  for (const t of labels) w = Math.max(w, ctx.measureText(t).width);
  return Math.max(PLOT_PAD[0], Math.ceil(w) + 8);
}

/** A data-range plot (`fromZero: false`) leaves this share of the range above and below. */
const RANGE_PAD = 0.08;

/** The y range: from 0 (or the lowest negative value) to the highest, or around the data and
 *  `reference` when `fromZero` is false (a 15 m to 20 m climb fills the plot). */
function yRange(ys, fromZero, reference) {
  let lo = Infinity, hi = -Infinity;
  for (const y of ys) if (Number.isFinite(y)) { lo = Math.min(lo, y); hi = Math.max(hi, y); }
  if (Number.isFinite(reference)) { lo = Math.min(lo, reference); hi = Math.max(hi, reference); }
  if (!Number.isFinite(lo)) return [0, 0, 0, 0];
  if (fromZero) return [Math.min(0, lo), Math.max(0, hi), lo, hi];
  const pad = (hi - lo || Math.abs(hi) || 1) * RANGE_PAD;
  return [lo - pad, hi + pad, lo, hi];
}

/**
 * Draws `ys` against `xs` (typed arrays) into `canvas`, with y from `yMin` (0 unless negative
 * values, or around the data when `fromZero` is false), an optional vertical `marker` at x
 * and an optional dashed horizontal `reference` at y (a commanded value). `overlays` are more
 * lines, `{xs, ys, colour, dash}` (a limit), drawn under the data and within the y range;
 * a `NaN` in them breaks the line.
 */
export function linePlot(canvas, xs, ys, { colour = '#ff7a00', marker = null, fill = true, fromZero = true, reference = null, overlays = [] } = {}) {
  const dpr = Math.min(window.devicePixelRatio || 1, 2);
  const cssW = canvas.clientWidth || 300, cssH = canvas.clientHeight || 120;
  if (canvas.width !== Math.round(cssW * dpr)) canvas.width = Math.round(cssW * dpr);
  if (canvas.height !== Math.round(cssH * dpr)) canvas.height = Math.round(cssH * dpr);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, cssW, cssH);
  const [, pr, pt, pb] = PLOT_PAD;
  let xMax = 0;
  for (let i = 0; i < xs.length; i++) xMax = Math.max(xMax, xs[i]);
  const all = overlays.length ? [...ys, ...overlays.flatMap((o) => [...o.ys])] : ys;
  const [yMin, yMax, yLo, yHi] = yRange(all, fromZero, reference);
  ctx.font = '10px system-ui, sans-serif';
  // Around the data, the ticks are its lowest and highest values (4 → 5 m/s reads as such).
  const yTicks = !fromZero ? [yLo, yHi] : yMin < 0 ? [yMin, 0, yMax] : niceTicks(yMax);
  const yLabels = yTicks.map(label);
  const pl = leftPad(ctx, yLabels);
  const w = cssW - pl - pr, h = cssH - pt - pb;
  const span = yMax - yMin || 1;
  const X = (x) => pl + (x / (xMax || 1)) * w;
  const Y = (y) => pt + h - ((y - yMin) / span) * h;
  ctx.fillStyle = '#5d6778';
  ctx.strokeStyle = '#e3e7ec';
  ctx.lineWidth = 1;
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  // A label is kept inside the plot: the top one hangs below the top edge, the bottom one sits on it.
  yTicks.forEach((v, i) => {
    ctx.beginPath(); ctx.moveTo(pl, Y(v)); ctx.lineTo(pl + w, Y(v)); ctx.stroke();
    ctx.fillText(yLabels[i], pl - 4, Math.min(cssH - 6, Math.max(6, Y(v))));
  });
  ctx.textBaseline = 'top';
  const xTicks = niceTicks(xMax, 4);
  xTicks.forEach((v, i) => {
    // The last x label is right-aligned at its tick, so it never runs off the canvas.
    const last = i === xTicks.length - 1 && X(v) + ctx.measureText(label(v)).width / 2 > cssW;
    ctx.textAlign = last ? 'right' : 'center';
    ctx.fillText(label(v), last ? Math.min(X(v), cssW - 1) : X(v), pt + h + 4);
  });
  if (Number.isFinite(reference)) {
    ctx.strokeStyle = '#5d6778';
    ctx.setLineDash([4, 3]);
    ctx.beginPath(); ctx.moveTo(pl, Y(reference)); ctx.lineTo(pl + w, Y(reference)); ctx.stroke();
    ctx.setLineDash([]);
  }
  for (const o of overlays) {
    ctx.strokeStyle = o.colour || '#5d6778';
    ctx.lineWidth = 1.2;
    ctx.setLineDash(o.dash || [4, 3]);
    ctx.beginPath();
    let pen = false;
    for (let i = 0; i < o.xs.length; i++) {
      if (!Number.isFinite(o.ys[i])) { pen = false; continue; }
      if (pen) ctx.lineTo(X(o.xs[i]), Y(o.ys[i])); else ctx.moveTo(X(o.xs[i]), Y(o.ys[i]));
      pen = true;
    }
    ctx.stroke();
    ctx.setLineDash([]);
  }
  ctx.beginPath();
  for (let i = 0; i < xs.length; i++) {
    const y = Number.isFinite(ys[i]) ? ys[i] : 0;
    if (i === 0) ctx.moveTo(X(xs[i]), Y(y)); else ctx.lineTo(X(xs[i]), Y(y));
  }
  ctx.strokeStyle = colour;
  ctx.lineWidth = 1.6;
  ctx.stroke();
  if (fill && fromZero && yMin >= 0) {
    ctx.lineTo(X(xs[xs.length - 1]), Y(0));
    ctx.lineTo(X(xs[0]), Y(0));
    ctx.closePath();
    ctx.globalAlpha = 0.12;
    ctx.fillStyle = colour;
    ctx.fill();
    ctx.globalAlpha = 1;
  }
  if (marker != null) {
    ctx.strokeStyle = '#111827';
    ctx.setLineDash([3, 3]);
    ctx.beginPath(); ctx.moveTo(X(marker), pt); ctx.lineTo(X(marker), pt + h); ctx.stroke();
    ctx.setLineDash([]);
  }
}

/** Bars in a histogram. */
export const HISTOGRAM_BINS = 20;

/** A histogram of `values` (sorted or not) into `canvas`, with the range on the x axis. */
export function histogram(canvas, values, { colour = '#ff7a00', bins = HISTOGRAM_BINS } = {}) {
  const dpr = Math.min(window.devicePixelRatio || 1, 2);
  const cssW = canvas.clientWidth || 300, cssH = canvas.clientHeight || 110;
  canvas.width = Math.round(cssW * dpr);
  canvas.height = Math.round(cssH * dpr);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, cssW, cssH);
  const [pl, pr, pt, pb] = PLOT_PAD;
  const w = cssW - pl - pr, h = cssH - pt - pb;
  ctx.font = '10px system-ui, sans-serif';
  ctx.fillStyle = '#5d6778';
  if (!values.length) { ctx.fillText('no runs yet', pl, pt + h / 2); return; }
  let lo = Infinity, hi = -Infinity;
  for (const v of values) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  const span = hi - lo || 1;
  const counts = new Array(bins).fill(0);
  for (const v of values) counts[Math.min(bins - 1, Math.floor(((v - lo) / span) * bins))] += 1;
  const most = Math.max(...counts);
  ctx.fillStyle = colour;
  const bw = w / bins;
  counts.forEach((c, i) => {
    const bh = (c / most) * h;
    ctx.fillRect(pl + i * bw + 1, pt + h - bh, bw - 2, bh);
  });
  ctx.fillStyle = '#5d6778';
  ctx.textBaseline = 'top';
  ctx.textAlign = 'left';
  ctx.fillText(label(lo), pl, pt + h + 4);
  ctx.textAlign = 'right';
  ctx.fillText(label(hi), pl + w, pt + h + 4);
  ctx.textBaseline = 'middle';
  ctx.fillText(String(most), pl - 4, pt + 4);
  ctx.fillText('0', pl - 4, pt + h);
}
