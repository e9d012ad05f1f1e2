//! The side view's data (sideview.js draws it): the cut of the buildings a plan's path passes
//! (each one the path's grown band meets, the stretch of arc length where the path runs over
//! or alongside it), the height `h(s)` along the path from the plan's height spline, and
//! flown positions placed at the arc length of their nearest point of the path. The arc
//! lengths are the core's own (`pointsAtSpacing`).

/** Buildings this far beyond the grown margin of the path are drawn as passed by, metres:
 *  a flat plan's cut shows the walls it went round. */
export const BESIDE_M = 10;
/** A building is drawn where the path comes within its least distance plus the grown margin
 *  (at least this much), metres. */
export const MIN_SLACK_M = 1;
/** Most points the path is read at (a long path is read every length / this). */
export const CUT_POINTS = 1500;
/** The least spacing of those points, metres (the core's least check step is 1 mm). */
export const MIN_CUT_STEP = 0.05;

/**
 * `h(s)` of a clamped B-spline of arc length, `{degree, knots, control_values}` (the core's
 * `HeightSpline`), by de Boor's algorithm; held at the end values outside its knots.
 */
export function heightAt(spline, s) {
  const { degree: k, knots: t, control_values: c } = spline;
  const n = c.length;
  const x = Math.min(Math.max(s, t[k]), t[n]);
  // The span j with t[j] <= x < t[j + 1], k <= j < n (the last span holds the end).
  let lo = k, hi = n - 1;
  while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (t[mid] <= x) lo = mid; else hi = mid - 1; }
  const j = lo;
  const d = c.slice(j - k, j + 1);
  for (let r = 1; r <= k; r++) {
    for (let i = k; i >= r; i--) {
      const a = j - k + i;
      const den = t[a + k - r + 1] - t[a];
      const w = den > 0 ? (x - t[a]) / den : 0;
      d[i] = (1 - w) * d[i - 1] + w * d[i];
    }
  }
  return d[k];
}

/** Distance from (x, y) to the rectangle `o` (`{x, y, w, h}`), 0 inside. */
function rectDistance(o, x, y) {
  const dx = Math.max(o.x - x, 0, x - (o.x + o.w));
  const dy = Math.max(o.y - y, 0, y - (o.y + o.h));
  return Math.sqrt(dx * dx + dy * dy);
}

/** Runs of consecutive sample indices (sorted), as `[[first, last], ...]`. */
function runs(indices) {
  const out = [];
  for (const i of indices) {
    const last = out[out.length - 1];
    if (last && i === last[1] + 1) last[1] = i; else out.push([i, i]);
  }
  return out;
}

/**
 * The side view's data for a found plan: `{length, s, h, xy, flat, cruise, top, floor, ceiling,
 * roofClearance, grow, beside, buildings, roofMargin, mapAltitude}`. `s`, `h` and `xy` (flat `[x, y, ...]`)
 * are typed arrays along the path;
 * each building is `{index, label, height (null: taller than any flight), overflown, passes,
 * over}` (every building within `grow + beside` of the path), `passes` the stretches
 * `[s0, s1]` where the path runs over or alongside it (within its least distance from the
 * path plus `max(grow, MIN_SLACK_M)`),
 * `over` where the flown band (the path grown by `grow`, the map's clearance plus the
 * margin) meets it. Null when there is no curve to cut.
 */
export function sideCut(wasm, result, request, map) {
  if (result?.status !== 'found' || !result.spline) return null;
  const hp = result.height || null;
  const length = hp ? hp.spline.knots[hp.spline.knots.length - 1] : result.stats.length;
  if (!(length > 0)) return null;
  const step = Math.max(length / CUT_POINTS, MIN_CUT_STEP);
  const pts = wasm.pointsAtSpacing(result.spline, step);
  const n = pts.length / 2;
  const s = new Float64Array(n), h = new Float64Array(n);
  const floor = Number(request.min_altitude ?? 0), ceiling = Number(request.max_altitude ?? Infinity);
  const cruise = hp ? hp.cruise_altitude : Math.max(map.altitude ?? 0, floor);
  for (let i = 0; i < n; i++) {
    s[i] = i === n - 1 ? length : Math.min(i * step, length);
    h[i] = hp ? heightAt(hp.spline, s[i]) : cruise;
  }
  const margin = request.mode === 'certified' ? (result.stats.margin_used ?? request.margin ?? 0) : 0;
  const grow = (map.clearance || 0) + margin;
  const reach = grow + BESIDE_M;
  const overflown = new Set(hp?.overflown ?? []);
  // The path's points binned in cells `cell` metres wide: each building looks at the points
  // in the cells its footprint grown by `reach` covers (none, for most of a city), so the
  // cut costs one look per building, not one per building and point.
  const cell = Math.max(4 * reach, 20);
  const grid = new Map();
  const key = (cx, cy) => cx * 1048576 + cy;
  for (let p = 0; p < n; p++) {
    const k = key(Math.floor(pts[2 * p] / cell), Math.floor(pts[2 * p + 1] / cell));
    const list = grid.get(k);
    if (list) list.push(p); else grid.set(k, [p]);
  }
  const near = new Map(), onIt = new Map(), dist = new Map();
  map.obstacles.forEach((o, i) => {
    const x0 = Math.floor((o.x - reach) / cell), x1 = Math.floor((o.x + o.w + reach) / cell);
    const y0 = Math.floor((o.y - reach) / cell), y1 = Math.floor((o.y + o.h + reach) / cell);
    let hits = null;
    for (let cx = x0; cx <= x1; cx++) for (let cy = y0; cy <= y1; cy++) {
      const list = grid.get(key(cx, cy));
      if (!list) continue;
      for (const p of list) {
        const d = rectDistance(o, pts[2 * p], pts[2 * p + 1]);
        if (d <= reach) (hits ??= []).push([p, d]);
      }
    }
    if (!hits) return;
    // In path order (the cells are visited out of it).
    hits.sort((a, b) => a[0] - b[0]);
    near.set(i, hits.map((h) => h[0]));
    dist.set(i, hits.map((h) => h[1]));
    const on = hits.filter((h) => h[1] <= grow).map((h) => h[0]);
    if (on.length) onIt.set(i, on);
  });
  // A stretch of sample points covers half a step beyond its end points.
  const stretch = ([a, b]) => [Math.max(0, s[a] - step / 2), Math.min(length, s[b] + step / 2)];
  const buildings = [...near.keys()].sort((a, b) => a - b).map((i) => {
    const o = map.obstacles[i];
    // Drawn where the path is over it or alongside it: within `slack` of its least distance
    // from the path (a building crossed spans its footprint grown by the margin, one passed
    // 8 m away the stretch of the path that runs by it).
    const ds = dist.get(i);
    const least = Math.min(...ds);
    const by = near.get(i).filter((_, k) => ds[k] <= least + Math.max(grow, MIN_SLACK_M));
    return {
      index: i,
      label: o.label || `building ${i + 1}`,
      height: o.height ?? null,
      overflown: overflown.has(i),
      passes: runs(by).map(stretch),
      over: runs(onIt.get(i) ?? []).map(stretch),
    };
  });
  return {
    length, s, h, xy: pts, flat: !hp, cruise, top: hp ? hp.top_altitude : cruise, floor, ceiling,
    roofClearance: Number(request.roof_clearance ?? 0), grow, beside: BESIDE_M, buildings,
    mapAltitude: map.altitude ?? null,
    roofMargin: hp?.roof_margin ?? null,
  };
}

/** Whether building `b` of the cut is lower than the map's flight altitude (a flat plan
 *  flies over it; the map draws it pale blue and dashed). */
export function isLow(cut, b) {
  return !b.overflown && b.height != null && cut.mapAltitude != null && b.height < cut.mapAltitude;
}

/** `h` at arc length `at` on the cut (linear between its points). */
export function cutHeightAt(cut, at) {
  const { s, h } = cut;
  if (at <= 0) return h[0];
  if (at >= cut.length) return h[h.length - 1];
  let lo = 0, hi = s.length - 1;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (s[mid] <= at) lo = mid; else hi = mid; }
  const w = s[hi] > s[lo] ? (at - s[lo]) / (s[hi] - s[lo]) : 0;
  return h[lo] + w * (h[hi] - h[lo]);
}

/** The point of the path at arc length `at` (linear between the cut's points). */
export function pathPointAt(cut, at) {
  const { s, xy } = cut;
  let lo = 0, hi = s.length - 1;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (s[mid] <= at) lo = mid; else hi = mid; }
  const w = s[hi] > s[lo] ? Math.min(Math.max((at - s[lo]) / (s[hi] - s[lo]), 0), 1) : 0;
  return [xy[2 * lo] + w * (xy[2 * hi] - xy[2 * lo]), xy[2 * lo + 1] + w * (xy[2 * hi + 1] - xy[2 * lo + 1])];
}

/** Segments of the path searched ahead of the last flown position's, for the next one (a
 *  flight step is far shorter than a segment). */
export const PROJECT_AHEAD = 16;
/** A flown position farther than this from the segments searched, metres, is looked for
 *  in a wider stretch (the flight strayed from a tight corner): `PROJECT_WIDE` ahead. */
export const PROJECT_FAR_M = 3;
export const PROJECT_WIDE = 512;
/** Segments either side of where the flight's schedule has the UAV that its marker is
 *  looked for in. */
export const MARKER_WINDOW = 128;

/** The nearest point of the cut's segments `[from, to)` to (x, y): `{d, k, at}` (distance,
 *  segment, arc length). */
export function nearestOn(cut, x, y, from, to) {
  const { s, xy: p } = cut;
  let d = Infinity, k = from, at = s[from];
  for (let j = from; j < to; j++) {
    const ax = p[2 * j], ay = p[2 * j + 1], dx = p[2 * j + 2] - ax, dy = p[2 * j + 3] - ay;
    const len2 = dx * dx + dy * dy;
    const u = len2 > 0 ? Math.min(1, Math.max(0, ((x - ax) * dx + (y - ay) * dy) / len2)) : 0;
    const ex = ax + u * dx - x, ey = ay + u * dy - y;
    const e = ex * ex + ey * ey;
    if (e < d) { d = e; k = j; at = s[j] + u * (s[j + 1] - s[j]); }
  }
  return { d: Math.sqrt(d), k, at };
}

/**
 * The arc length of the nearest point of the cut's path to each position of `xy` (flat), a
 * flight's positions in order: each is looked for near the last one's segment (a few back,
 * `PROJECT_AHEAD` ahead), farther along only when none there is within `PROJECT_FAR_M`, so
 * a path that passes near itself is not jumped along and a long flight costs a few segments
 * a position.
 */
export function alongPath(cut, xy) {
  const m = cut.s.length, n = xy.length / 2;
  const out = new Float64Array(n);
  if (m < 2) return out;
  let k = 0;
  for (let i = 0; i < n; i++) {
    const x = xy[2 * i], y = xy[2 * i + 1];
    let best = nearestOn(cut, x, y, Math.max(0, k - 2), Math.min(m - 1, k + PROJECT_AHEAD));
    if (best.d > PROJECT_FAR_M) best = nearestOn(cut, x, y, Math.max(0, k - 64), Math.min(m - 1, k + PROJECT_WIDE));
    k = best.k;
    out[i] = best.at;
  }
  return out;
}

/** The buildings under or beside the path at arc length `at`, those flown over first. */
export function buildingsAt(cut, at) {
  const inside = (list) => list.some(([a, b]) => at >= a && at <= b);
  return cut.buildings.filter((b) => inside(b.passes)).sort((a, b) => Number(b.overflown) - Number(a.overflown) || Number(inside(b.over)) - Number(inside(a.over)));
}
