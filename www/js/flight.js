//! The "UAV flying" stage: the eq. (8), (9) or (10) trajectory when the core offers `fly`, otherwise a point
//! moving along the curve at constant speed with its heading taken from the curve's tangent.

import { follows } from './profile.js';

/** Samples per path for the constant-speed stand-in. */
export const FLIGHT_SAMPLES = 800;
/** Values per trajectory row: `t, x, y, psi, u` (eq. 8 adds `v, h`; `fly` says `columns`). */
export const TRAJECTORY_STRIDE = 5;
/** Columns of an eq. (8) row: `t, x, y, psi, u, v, h`. */
export const EQ8_STRIDE = 7;

/** Constant speed along the spline: equally spaced points by arc length, heading from neighbours. */
export function constantSpeedFlight(wasm, spline, length, speed) {
  const spacing = Math.max(length / FLIGHT_SAMPLES, 1e-3);
  const pts = wasm.pointsAtSpacing(spline, spacing);
  const n = pts.length / 2;
  const duration = length / speed;
  const heading = (i) => {
    const a = Math.max(0, i - 1), b = Math.min(n - 1, i + 1);
    return Math.atan2(pts[2 * b + 1] - pts[2 * a + 1], pts[2 * b] - pts[2 * a]);
  };
  return {
    kind: 'constant',
    speed,
    duration,
    at(p) {
      const f = Math.min(1, Math.max(0, p)) * (n - 1);
      const i = Math.min(n - 2, Math.floor(f)), r = f - i;
      return {
        x: pts[2 * i] + r * (pts[2 * i + 2] - pts[2 * i]),
        y: pts[2 * i + 1] + r * (pts[2 * i + 3] - pts[2 * i + 1]),
        psi: heading(r < 0.5 ? i : i + 1),
        t: p * duration,
      };
    },
    trail: () => null,
  };
}

/** The trajectory from `fly` (flat rows `t, x, y, psi, u`, then `v, h` for eq. 8). */
export function trajectoryFlight(out, speed, maxTurnRate) {
  const tr = out.trajectory;
  const stride = out.columns ?? TRAJECTORY_STRIDE;
  const rows = tr.length / stride;
  const duration = out.duration_s ?? tr[(rows - 1) * stride];
  const xy = new Float64Array(rows * 2);
  for (let i = 0; i < rows; i++) { xy[2 * i] = tr[i * stride + 1]; xy[2 * i + 1] = tr[i * stride + 2]; }
  const rowAt = (time) => {
    let lo = 0, hi = rows - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (tr[mid * stride] <= time) lo = mid; else hi = mid; }
    return lo;
  };
  return {
    kind: 'trajectory',
    model: out.model ?? 'eq10',
    altitude: out.altitude ?? null,
    speed,
    maxTurnRate,
    duration,
    maxCrossTrack: out.max_cross_track ?? NaN,
    rmsCrossTrack: out.rms_cross_track ?? NaN,
    maxTurnRateUsed: out.max_turn_rate ?? NaN,
    turnRateLimit: out.turn_rate_limit ?? maxTurnRate,
    collisionFree: out.collision_free !== false,
    collisionAt: out.collision_at ?? null,
    reachedGoal: out.reached_goal !== false,
    feasible: out.timing?.feasible !== false,
    tightSections: out.timing?.tight_sections?.length ?? 0,
    curveMaxCurvature: out.timing?.max_curvature ?? NaN,
    at(p) {
      const time = Math.min(1, Math.max(0, p)) * duration;
      const i = rowAt(time), j = Math.min(rows - 1, i + 1);
      const t0 = tr[i * stride], t1 = tr[j * stride];
      const r = t1 > t0 ? (time - t0) / (t1 - t0) : 0;
      const lerp = (k) => tr[i * stride + k] + r * (tr[j * stride + k] - tr[i * stride + k]);
      return { x: lerp(1), y: lerp(2), psi: tr[(r < 0.5 ? i : j) * stride + 3], t: time, h: stride === EQ8_STRIDE ? lerp(6) : null };
    },
    trail(p) {
      const i = rowAt(Math.min(1, Math.max(0, p)) * duration);
      return xy.subarray(0, 2 * (i + 1));
    },
    /** Time, heading and turn-rate columns, for the plots. */
    turnRate() {
      const ts = new Float64Array(rows), us = new Float64Array(rows), psis = new Float64Array(rows);
      for (let i = 0; i < rows; i++) {
        ts[i] = tr[i * stride];
        psis[i] = tr[i * stride + 3];
        us[i] = tr[i * stride + 4];
      }
      return { ts, us, psis };
    },
    /** The rows' positions (flat `[x, y, ...]`) and flown heights, m, when the flight carries
     *  a height (7 columns: eq. 8, or any model flying a plan's height profile); else null. */
    heightTrack() {
      if (stride !== EQ8_STRIDE) return null;
      const hs = new Float64Array(rows);
      for (let i = 0; i < rows; i++) hs[i] = tr[i * stride + 6];
      return { xy, hs };
    },
    /** Eq. (8): time, speed and height columns with their commands, for the plots; else null. */
    speedHeight() {
      // A flight along a speed profile carries its speed and height for any model; only
      // eq. (8)'s autopilot has them as states worth plotting.
      if (stride !== EQ8_STRIDE || (out.model ?? 'eq10') !== 'eq8') return null;
      const ts = new Float64Array(rows), vs = new Float64Array(rows), hs = new Float64Array(rows);
      for (let i = 0; i < rows; i++) {
        ts[i] = tr[i * EQ8_STRIDE];
        vs[i] = tr[i * EQ8_STRIDE + 5];
        hs[i] = tr[i * EQ8_STRIDE + 6];
      }
      return { ts, vs, hs, speed, altitude: out.altitude };
    },
  };
}

/** The flight of a worker's `reply` (its plan, and `fly`'s trajectory when the core has it)
 *  flown with `flightParams` (`speed`, `max_turn_rate`); null without a found curve. */
export function flightOf(wasm, reply, flightParams) {
  const r = reply.result;
  if (r.status !== 'found' || !r.spline) return null;
  if (reply.trajectory) {
    const f = trajectoryFlight(reply.trajectory, flightParams.speed, flightParams.max_turn_rate);
    // The core flies the plan's speed profile when asked for its cruise speed.
    f.followsProfile = follows(r.profile, flightParams.speed);
    return f;
  }
  return constantSpeedFlight(wasm, r.spline, r.stats.length, flightParams.speed);
}
